#include "magadcs/determination/mekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::determination {
namespace {

void check_finite(const Eigen::Vector3d& v, const char* what) {
  if (!v.allFinite()) throw Error(std::string("MEKF: ") + what + " is not finite");
}

// sin(x)/x, (1 - cos x)/x^2 and (x - sin x)/x^3, by their series where the closed forms cancel
struct RotationSeries {
  double a, b, c;
};
RotationSeries series(double x) {
  if (x < 1e-3) {
    const double x2 = x * x;
    return {1.0 - x2 / 6.0 + x2 * x2 / 120.0, 0.5 - x2 / 24.0 + x2 * x2 / 720.0, 1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0};
  }
  return {std::sin(x) / x, (1.0 - std::cos(x)) / (x * x), (x - std::sin(x)) / (x * x * x)};
}

}  // namespace

Quaternion propagate_attitude(const Quaternion& q_br, const Eigen::Vector3d& w_radps, double dt_s) {
  // the body turns by |w| dt about w: A(t + dt) = exp(-[w]x dt) A(t), whose quaternion (eq.
  // 3.36) is [w/|w| sin(|w| dt/2); cos(|w| dt/2)], composed on the left (R(a b) = R(a) R(b))
  const double angle = w_radps.norm() * dt_s;
  const double half = 0.5 * angle;
  // sin(half)/|w| = dt/2 sinc(half): exact also as |w| -> 0
  const double k = 0.5 * dt_s * (half < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half);
  const Quaternion dq(k * w_radps.x(), k * w_radps.y(), k * w_radps.z(), std::cos(half));
  return (dq * q_br).normalized();
}

Mekf::Mekf(const Quaternion& q_br, const Eigen::Vector3d& bias_radps, const Matrix6d& P0, const GyroNoise& noise)
    : q_(q_br.normalized()), b_(bias_radps), P_(P0), noise_(noise) {
  check_finite(bias_radps, "initial bias");
  if (!P0.allFinite()) throw Error("MEKF: initial covariance P0 is not finite");
  if (!P0.isApprox(P0.transpose(), 1e-12))
    throw Error("MEKF: initial covariance P0 is not symmetric");
  const Eigen::LLT<Matrix6d> llt(P0);
  if (llt.info() != Eigen::Success) throw Error("MEKF: initial covariance P0 is not positive definite");
  for (auto [v, name] : {std::pair{noise.sigma_v, "sigma_v"}, std::pair{noise.sigma_u, "sigma_u"}})
    if (!std::isfinite(v) || v < 0.0)
      throw Error(std::string("MEKF: gyro noise ") + name + " " + format_number(v) + " must be finite and >= 0");
  P_ = 0.5 * (P0 + P0.transpose());
}

void Mekf::propagate(const Eigen::Vector3d& w_meas_radps, double dt_s) {
  check_finite(w_meas_radps, "rate measurement");
  if (!std::isfinite(dt_s) || dt_s <= 0.0) throw Error("MEKF: time step " + format_number(dt_s) + " must be positive");
  w_ = w_meas_radps - b_;
  const double wn = w_.norm();
  const RotationSeries r = series(wn * dt_s);
  const Eigen::Matrix3d W = skew(w_);
  const Eigen::Matrix3d W2 = W * W;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Matrix6d Phi = Matrix6d::Identity();
  Phi.topLeftCorner<3, 3>() = I - W * (dt_s * r.a) + W2 * (dt_s * dt_s * r.b);
  Phi.topRightCorner<3, 3>() = W * (dt_s * dt_s * r.b) - I * dt_s - W2 * (dt_s * dt_s * dt_s * r.c);
  const double v2 = noise_.sigma_v * noise_.sigma_v, u2 = noise_.sigma_u * noise_.sigma_u;
  Matrix6d Qd = Matrix6d::Zero();
  Qd.topLeftCorner<3, 3>() = (v2 * dt_s + u2 * dt_s * dt_s * dt_s / 3.0) * I;
  Qd.topRightCorner<3, 3>() = -(u2 * dt_s * dt_s / 2.0) * I;
  Qd.bottomLeftCorner<3, 3>() = -(u2 * dt_s * dt_s / 2.0) * I;
  Qd.bottomRightCorner<3, 3>() = (u2 * dt_s) * I;
  q_ = propagate_attitude(q_, w_, dt_s);
  const Matrix6d P = Phi * P_ * Phi.transpose() + Qd;
  P_ = 0.5 * (P + P.transpose());
}

double Mekf::update(const VectorObservation& obs) {
  const double nb = obs.b_body.norm(), nr = obs.r_ref.norm();
  if (!std::isfinite(nb) || !std::isfinite(nr) || !obs.b_body.allFinite() || !obs.r_ref.allFinite())
    throw Error("MEKF: measurement vector is not finite");
  if (nb == 0.0 || nr == 0.0) throw Error("MEKF: measurement vector is zero");
  if (!std::isfinite(obs.sigma_rad) || obs.sigma_rad <= 0.0)
    throw Error("MEKF: measurement sigma_rad " + format_number(obs.sigma_rad) + " must be positive");
  const Eigen::Vector3d b = obs.b_body / nb;
  const Eigen::Vector3d predicted = q_.matrix() * (obs.r_ref / nr);
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>() = skew(predicted);
  const Eigen::Matrix3d R = obs.sigma_rad * obs.sigma_rad * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 6, 3> PHt = P_ * H.transpose();
  const Eigen::Matrix3d S = H * PHt + R;
  // S is symmetric positive definite (P is, and R = sigma^2 1 > 0): its 3x3 inverse in closed
  // form, a fifth of the time of a Cholesky solve with six right-hand sides
  const Eigen::Matrix3d Si = S.inverse();
  const Eigen::Matrix<double, 6, 3> K = PHt * Si;
  const Eigen::Vector3d nu = b - predicted;
  const Eigen::Matrix<double, 6, 1> x = K * nu;
  const Eigen::Vector3d dtheta = x.head<3>();
  // dq(dtheta) = [dtheta/2; 1], normalised: the exact rotation by |dtheta| would differ at third order
  q_ = (Quaternion(0.5 * dtheta.x(), 0.5 * dtheta.y(), 0.5 * dtheta.z(), 1.0).normalized() * q_).normalized();
  b_ += x.tail<3>();
  const Matrix6d IKH = Matrix6d::Identity() - K * H;
  const Matrix6d P = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P + P.transpose());
  return nu.dot(Si * nu);
}

Eigen::Matrix<double, 6, 1> Mekf::error(const Quaternion& q_true, const Eigen::Vector3d& b_true, const Quaternion& q_est,
                                        const Eigen::Vector3d& b_est) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = 2.0 * (q_true * q_est.conjugate()).canonical().vec();
  e.tail<3>() = b_true - b_est;
  return e;
}

}  // namespace magadcs::determination
