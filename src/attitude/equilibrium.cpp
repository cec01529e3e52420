// The orbit-pointing equilibria of a rigid body. See equilibrium.hpp.
#include "magadcs/attitude/equilibrium.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs {
namespace {

// Principal moments closer than this (relative to the largest) are one principal subspace:
// the eigenvectors of a 3x3 symmetric matrix are then only determined to eps / gap, so within
// 1e-12 they are arbitrary and are chosen nearest the target instead.
constexpr double kDegenerate = 1e-12;

// The 24 rotation matrices that permute the axes with signs (det +1).
std::array<Eigen::Matrix3d, 24> signed_permutations() {
  std::array<Eigen::Matrix3d, 24> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::size_t k = 0;
  for (const auto& p : perms)
    for (int s = 0; s < 8; ++s) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int c = 0; c < 3; ++c) P(p[c], c) = (s >> c) & 1 ? -1.0 : 1.0;
      if (P.determinant() > 0.0) out[k++] = P;
    }
  return out;
}

// Of the principal frames of I (columns: principal axes in body components, det +1), the one
// nearest R_target (largest trace(R_target^T R), i.e. smallest rotation between them).
Eigen::Matrix3d nearest_principal(const Inertia& I, const Eigen::Matrix3d& R_target) {
  Eigen::Vector3d J;
  Eigen::Matrix3d V;
  if (I.is_diagonal()) {  // the body axes are principal, exactly
    J = I.matrix().diagonal();
    V.setIdentity();
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I.matrix());
    J = es.eigenvalues();
    V = es.eigenvectors();
    if (V.determinant() < 0.0) V.col(2) *= -1.0;
  }
  const double tol = kDegenerate * J.maxCoeff();
  if (J.maxCoeff() - J.minCoeff() <= tol) return R_target;  // a sphere: every frame is principal
  // a degenerate pair (two equal moments), as indices into V's columns
  int pa = -1, pb = -1;
  for (int a = 0; a < 3 && pa < 0; ++a)
    for (int b = a + 1; b < 3; ++b)
      if (std::abs(J[a] - J[b]) <= tol) {
        pa = a;
        pb = b;
        break;
      }

  Eigen::Matrix3d best = V;
  double best_trace = -4.0;
  for (const Eigen::Matrix3d& P : signed_permutations()) {
    Eigen::Matrix3d R = V * P;  // column c of R is V's column perm(c), signed
    if (pa >= 0) {
      // the two columns of R spanning the degenerate subspace: replace them by the orthonormal
      // pair of that plane nearest the target's columns (polar factor of the projection)
      int cols[2], n = 0;
      for (int c = 0; c < 3; ++c) {
        int src = 0;
        for (int r = 0; r < 3; ++r)
          if (P(r, c) != 0.0) src = r;
        if (src == pa || src == pb) cols[n++] = c;
      }
      Eigen::Matrix<double, 3, 2> basis, target;
      basis << V.col(pa), V.col(pb);
      target << R_target.col(cols[0]), R_target.col(cols[1]);
      const Eigen::Matrix<double, 3, 2> M = basis * (basis.transpose() * target);
      const Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
      if (svd.singularValues()(1) > 1e-8) {
        const Eigen::Matrix<double, 3, 2> Uw = svd.matrixU().leftCols<2>() * svd.matrixV().transpose();
        R.col(cols[0]) = Uw.col(0);
        R.col(cols[1]) = Uw.col(1);
        if (R.determinant() < 0.0) {
          const int flip = R_target.col(cols[0]).dot(R.col(cols[0])) < R_target.col(cols[1]).dot(R.col(cols[1]))
                               ? cols[0]
                               : cols[1];
          R.col(flip) *= -1.0;
        }
      }
    }
    const double tr = (R_target.transpose() * R).trace();
    if (tr > best_trace) {
      best_trace = tr;
      best = R;
    }
  }
  return best;
}

Equilibrium make(const Inertia& I, const Eigen::Matrix3d& R_be) {
  Equilibrium e;
  e.R_be = R_be;
  e.q_bo = Quaternion::from_matrix(R_be).canonical();
  for (int i = 0; i < 3; ++i) e.moments_kgm2[i] = R_be.col(i).dot(I.matrix() * R_be.col(i));
  e.offset_rad = e.q_bo.angle_rad();
  return e;
}

double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const double c = std::clamp(0.5 * ((A.transpose() * B).trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

std::string vec_str(const Eigen::Vector3d& v) {
  return "[" + format_number(v.x(), 4) + ", " + format_number(v.y(), 4) + ", " + format_number(v.z(), 4) + "]";
}

}  // namespace

Eigen::Vector3d holding_torque(const Inertia& I, const Quaternion& q_bo, double wc) {
  const Eigen::Matrix3d R_bo = q_bo.normalized().matrix();
  const Eigen::Vector3d o2 = R_bo.col(1), o3 = R_bo.col(2);
  const Eigen::Matrix3d& J = I.matrix();
  // w = -w_c o2 (eq. 3.29 with w_bo = 0); w x (I w) - 3 w_c^2 o3 x (I o3) (eq. 3.34, 3.43)
  return wc * wc * (o2.cross(J * o2) - 3.0 * o3.cross(J * o3));
}

Equilibrium orbit_pointing_equilibrium(const Inertia& I) {
  if (I.is_diagonal()) {
    Equilibrium e;
    e.moments_kgm2 = I.matrix().diagonal();
    return e;
  }
  return make(I, nearest_principal(I, Eigen::Matrix3d::Identity()));
}

Equilibrium commanded_equilibrium(const Inertia& I, const Quaternion& q_bo_target, double wc, double tolerance_rad,
                                  const std::string& what) {
  if (!(tolerance_rad >= 0.0) || !std::isfinite(tolerance_rad))
    throw Error(what + ": the tolerance must be finite and >= 0");
  if (!std::isfinite(wc) || !(wc > 0.0)) throw Error(what + ": the orbital rate must be positive");
  const Quaternion qt = q_bo_target.normalized();
  const Eigen::Matrix3d R_t = qt.matrix();
  const Eigen::Matrix3d R = nearest_principal(I, R_t);
  const double off = angle_between(R_t, R);
  if (off > tolerance_rad) {
    const Eigen::Vector3d g = holding_torque(I, qt, wc);
    const Equilibrium near = make(I, R);
    throw Error(what + ": not an equilibrium of the gravity-gradient and gyroscopic torques: holding it needs a "
                       "constant torque of " + vec_str(g) + " N m (body axes, |g| = " + format_number(g.norm(), 4) +
                " N m), which magnetorquers cannot supply (never along B); the nearest equilibrium (principal "
                "axes on the orbital axes) is q_bo = [" + format_number(near.q_bo.coeffs()[0], 6) + ", " +
                format_number(near.q_bo.coeffs()[1], 6) + ", " + format_number(near.q_bo.coeffs()[2], 6) + ", " +
                format_number(near.q_bo.coeffs()[3], 6) + "], " + format_number(off * 180.0 / M_PI, 4) +
                " deg away (tolerance " + format_number(tolerance_rad * 180.0 / M_PI, 4) + " deg)");
  }
  return make(I, R);
}

}  // namespace magadcs
