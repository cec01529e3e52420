#include "magadcs/determination/wahba.hpp"

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <string>
#include <vector>

#include "magadcs/error.hpp"

namespace magadcs::determination {
namespace {

struct Unit {
  Eigen::Vector3d b, r;
  double inv_var;  // 1 / sigma^2 [rad^-2]
};

Eigen::Vector3d unit(const Eigen::Vector3d& v, std::size_t i, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n)) throw Error("observation " + std::to_string(i) + ": " + what + " is not finite");
  if (n == 0.0) throw Error("observation " + std::to_string(i) + ": " + what + " is zero");
  return v / n;
}

std::vector<Unit> checked(std::span<const VectorObservation> obs) {
  if (obs.size() < 2)
    throw Error("attitude determination needs two or more vector observations, got " + std::to_string(obs.size()));
  std::vector<Unit> u;
  u.reserve(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double s = obs[i].sigma_rad;
    if (!std::isfinite(s) || s <= 0.0)
      throw Error("observation " + std::to_string(i) + ": sigma_rad " + format_number(s) + " is not positive");
    u.push_back({unit(obs[i].b_body, i, "b_body"), unit(obs[i].r_ref, i, "r_ref"), 1.0 / (s * s)});
  }
  // the attitude is determined once two of the directions are not parallel, in both frames
  const double min_sin = std::sin(kMinSeparation_rad);
  double best_b = 0.0, best_r = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (std::size_t j = i + 1; j < u.size(); ++j) {
      best_b = std::max(best_b, u[i].b.cross(u[j].b).norm());
      best_r = std::max(best_r, u[i].r.cross(u[j].r).norm());
    }
  if (best_b < min_sin || best_r < min_sin)
    throw Error("the " + std::to_string(u.size()) + " observations are parallel (" +
                std::string(best_b < min_sin ? "b_body" : "r_ref") +
                "): two independent directions are needed to determine an attitude");
  return u;
}

struct Davenport {
  Eigen::Matrix3d S;
  Eigen::Vector3d z;
  double sigma;
  double lambda0;  // sum of the weights (1)
};

Davenport davenport(const std::vector<Unit>& u) {
  double total = 0.0;
  for (const Unit& o : u) total += o.inv_var;
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  double sum_a = 0.0;
  for (const Unit& o : u) {
    const double a = o.inv_var / total;  // a_i = sigma_tot^2 / sigma_i^2
    B += a * o.b * o.r.transpose();
    z += a * o.b.cross(o.r);
    sum_a += a;
  }
  return {B + B.transpose(), z, B.trace(), sum_a};
}

Eigen::Matrix4d k_matrix(const Davenport& d) {
  Eigen::Matrix4d K;
  K.topLeftCorner<3, 3>() = d.S - d.sigma * Eigen::Matrix3d::Identity();
  K.topRightCorner<3, 1>() = d.z;
  K.bottomLeftCorner<1, 3>() = d.z.transpose();
  K(3, 3) = d.sigma;
  return K;
}

double loss_of(const std::vector<Unit>& u, const Quaternion& q) {
  double total = 0.0;
  for (const Unit& o : u) total += o.inv_var;
  const Eigen::Matrix3d A = q.matrix();
  double L = 0.0;
  for (const Unit& o : u) L += 0.5 * (o.inv_var / total) * (o.b - A * o.r).squaredNorm();
  return L;
}

Eigen::Matrix3d covariance_of(const std::vector<Unit>& u) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  for (const Unit& o : u) F += o.inv_var * (Eigen::Matrix3d::Identity() - o.b * o.b.transpose());
  return F.inverse();
}

// lambda_max of K by Newton-Raphson on its characteristic polynomial (Shuster & Oh 1981):
//   lambda^4 - (a + b) lambda^2 - c lambda + (a b + c sigma - d) = 0,
//   a = sigma^2 - kappa, b = sigma^2 + z.z, c = Delta + z.S z, d = z.S^2 z,
//   kappa = tr adj(S), Delta = det S.
double quest_lambda(const Davenport& d) {
  const Eigen::Matrix3d& S = d.S;
  const double kappa = S(1, 1) * S(2, 2) - S(1, 2) * S(2, 1) + S(0, 0) * S(2, 2) - S(0, 2) * S(2, 0) +
                       S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  const double delta = S.determinant();
  const double s2 = d.sigma * d.sigma;
  const double a = s2 - kappa;
  const double b = s2 + d.z.squaredNorm();
  const double c = delta + d.z.dot(S * d.z);
  const double dd = d.z.dot(S * (S * d.z));
  const double e = a * b + c * d.sigma - dd;
  double lambda = d.lambda0;
  for (int it = 0; it < 50; ++it) {
    const double l2 = lambda * lambda;
    const double f = (l2 - (a + b)) * l2 - c * lambda + e;
    const double fp = 4.0 * l2 * lambda - 2.0 * (a + b) * lambda - c;
    if (fp == 0.0) break;
    const double step = f / fp;
    lambda -= step;
    if (std::abs(step) <= 1e-15 * std::abs(lambda)) break;
  }
  return lambda;
}

// The optimal q from lambda_max through the Gibbs vector (Shuster & Oh 1981, eq. 68-70 of
// their paper: ((lambda + sigma) 1 - S) y = z, q = [y; 1] / sqrt(1 + y.y)).
Quaternion quest_gibbs(const Davenport& d, double lambda) {
  const Eigen::Matrix3d M = (lambda + d.sigma) * Eigen::Matrix3d::Identity() - d.S;
  const Eigen::Vector3d y = M.partialPivLu().solve(d.z);
  const Eigen::Vector4d q(y[0], y[1], y[2], 1.0);
  return Quaternion(q / q.norm());
}

}  // namespace

Eigen::Matrix3d wahba_covariance(std::span<const VectorObservation> obs) { return covariance_of(checked(obs)); }

AttitudeEstimate q_method(std::span<const VectorObservation> obs) {
  const std::vector<Unit> u = checked(obs);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(k_matrix(davenport(u)));
  if (es.info() != Eigen::Success) throw Error("q-method: the eigen-solver did not converge");
  const Quaternion q = Quaternion(Eigen::Vector4d(es.eigenvectors().col(3))).normalized().canonical();  // ascending
  return {q, covariance_of(u), loss_of(u, q)};
}

AttitudeEstimate quest(std::span<const VectorObservation> obs) {
  const std::vector<Unit> u = checked(obs);
  // lambda_max is K's eigenvalue, the same in every frame the references are turned to
  const double lambda = quest_lambda(davenport(u));
  // The Gibbs vector solves ((lambda + sigma) 1 - S) y = z, singular at a rotation of 180 deg
  // (y = q/q4). Shuster & Oh's sequential rotations: the references turned by 180 deg about
  // axis k (r' = R_k r, R_k = 2 e_k e_k^T - 1, the matrix of q = [e_k; 0]) leave the rotation
  // A' = A R_k, whose q' has scalar part q_k; of the original frame and the three turned ones,
  // the one whose matrix has the largest |determinant| is the farthest from 180 deg (the
  // determinant vanishes with q4). Then A = A' R_k, q = q' * [e_k; 0].
  int best_k = -1;
  double best_det = -1.0;
  Davenport best = davenport(u);
  for (int k = -1; k < 3; ++k) {
    std::vector<Unit> turned = u;
    if (k >= 0)
      for (Unit& o : turned) {
        const double keep = o.r[k];
        o.r = -o.r;
        o.r[k] = keep;
      }
    const Davenport d = davenport(turned);
    const double det = std::abs(((lambda + d.sigma) * Eigen::Matrix3d::Identity() - d.S).determinant());
    if (det > best_det) {
      best_det = det;
      best_k = k;
      best = d;
    }
  }
  Quaternion q = quest_gibbs(best, lambda);
  // The quartic's coefficients cancel, leaving lambda with an error of a few eps of their
  // size, which the solve divides by the gap to K's next eigenvalue. The Rayleigh quotient
  // q^T K q of this q is correct to the square of q's error: one more solve with it.
  q = quest_gibbs(best, q.coeffs().dot(k_matrix(best) * q.coeffs()));
  if (best_k >= 0) {
    Eigen::Vector4d ek = Eigen::Vector4d::Zero();
    ek[best_k] = 1.0;
    q = q * Quaternion(ek);
  }
  q = q.normalized().canonical();
  return {q, covariance_of(u), loss_of(u, q)};
}

AttitudeEstimate triad(const VectorObservation& first, const VectorObservation& second) {
  const VectorObservation pair[2] = {first, second};
  const std::vector<Unit> u = checked(pair);
  // the triads t1 = v1, t2 = v1 x v2 / |v1 x v2|, t3 = t1 x t2 in both frames; A = T_b T_r^T
  auto frame = [](const Eigen::Vector3d& v1, const Eigen::Vector3d& v2) {
    Eigen::Matrix3d T;
    T.col(0) = v1;
    T.col(1) = v1.cross(v2).normalized();
    T.col(2) = T.col(0).cross(T.col(1));
    return T;
  };
  const Eigen::Matrix3d A = frame(u[0].b, u[1].b) * frame(u[0].r, u[1].r).transpose();
  const Quaternion q = Quaternion::from_matrix(A).canonical();
  // Shuster (2004): the covariance of TRIAD with the first vector kept exactly
  const Eigen::Vector3d& b1 = u[0].b;
  const Eigen::Vector3d& b2 = u[1].b;
  const double s1 = 1.0 / u[0].inv_var, s2 = 1.0 / u[1].inv_var;  // sigma^2
  const double c = b1.dot(b2);
  const double n2 = b1.cross(b2).squaredNorm();
  const Eigen::Matrix3d P = s1 * Eigen::Matrix3d::Identity() +
                            ((s2 - s1) * b1 * b1.transpose() + s1 * c * (b1 * b2.transpose() + b2 * b1.transpose())) / n2;
  return {q, P, loss_of(u, q)};
}

}  // namespace magadcs::determination
