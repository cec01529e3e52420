// The multiplicative extended Kalman filter of attitude and gyro bias (Lefferts, Markley &
// Shuster 1982; the form of Markley & Crassidis 2014, ch. 6, and Crassidis & Junkins, ch. 7).
//
// State: the attitude q_br (reference -> body, eq. 3.24, the thesis's scalar-last quaternion)
// and the gyro bias b [rad/s], with the rate gyro model
//   w_meas = w_br + b + eta_v,   db/dt = eta_u,
// eta_v and eta_u white with spectral densities sigma_v^2 [rad^2/s] (angle random walk) and
// sigma_u^2 [rad^2/s^3] (rate random walk). The filter estimates the error state
//   x = [dtheta; db],  q_true = dq(dtheta) * q_est (A_true = (1 - [dtheta]x) A_est),
// six components, body axes, with covariance P [rad^2, rad^2/s, rad^2/s^2].
// Propagation over dt with the held rate w = w_meas - b_est (a zero-order hold of the gyro):
//   q <- exp(1/2 Omega(w) dt) q   (eq. 3.42's kinematics, exactly for constant w),
//   P <- Phi P Phi^T + Qd,
//   Phi = [ Phi11  Phi12 ; 0  1 ],  with s = sin(|w| dt), c = cos(|w| dt), W = [w]x:
//     Phi11 = 1 - W s/|w| + W^2 (1 - c)/|w|^2,
//     Phi12 = W (1 - c)/|w|^2 - 1 dt - W^2 (|w| dt - s)/|w|^3   (their limits as |w| -> 0),
//   Qd = [ (sigma_v^2 dt + sigma_u^2 dt^3/3) 1   -(sigma_u^2 dt^2/2) 1 ;
//          -(sigma_u^2 dt^2/2) 1                  (sigma_u^2 dt) 1 ].
// Update with a unit vector measured in body axes, b = A_true r + noise (sigma [rad] per axis,
// perpendicular to b as in QUEST's model; the filter uses R = sigma^2 1):
//   H = [ [A_est r]x  0 ],  K = P H^T (H P H^T + R)^-1,  x = K (b - A_est r),
//   q <- dq(x_theta) * q (normalised), b <- b + x_b,  P <- (1 - K H) P (1 - K H)^T + K R K^T
// (Joseph's form, which keeps P symmetric and positive definite).
// The gyro-less variant is the same filter propagated with a rate that is not measured (the
// dynamics model's) as w_meas: the bias states then carry the error of that rate, a random walk
// of density sigma_u, and set_bias() moves their estimate into the model (control/attitude_estimator.hpp).
#pragma once

#include <Eigen/Core>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/determination/wahba.hpp"

namespace magadcs::determination {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct GyroNoise {
  double sigma_v = 0.0;  // angle random walk [rad/s^(1/2)] (rad/s/sqrt(Hz))
  double sigma_u = 0.0;  // rate random walk [rad/s^(3/2)] (rad/s^2/sqrt(Hz))
};

class Mekf {
 public:
  // Throws Error for a P0 that is not symmetric positive definite, negative or non-finite noise.
  Mekf(const Quaternion& q_br, const Eigen::Vector3d& bias_radps, const Matrix6d& P0, const GyroNoise& noise);

  // dt_s > 0 and finite; w_meas_radps finite (Error otherwise).
  void propagate(const Eigen::Vector3d& w_meas_radps, double dt_s);
  // One vector measurement (its sigma_rad > 0); Error for a zero or non-finite vector. Returns
  // the normalised innovation squared, nu^T S^-1 nu (chi-square with 3 degrees of freedom
  // where the filter is consistent, to first order).
  double update(const VectorObservation& obs);

  [[nodiscard]] const Quaternion& q_br() const { return q_; }
  [[nodiscard]] const Eigen::Vector3d& bias_radps() const { return b_; }
  // Sets the bias estimate, the covariance unchanged: the gyro-less filter moves the estimated
  // error of its model's rate into the model (control/attitude_estimator.hpp) and zeroes it here.
  void set_bias(const Eigen::Vector3d& b_radps) { b_ = b_radps; }
  [[nodiscard]] const Matrix6d& P() const { return P_; }
  // The rate estimate at the last propagation: w_meas - bias
  [[nodiscard]] const Eigen::Vector3d& w_br_radps() const { return w_; }

  // The error state of an estimate against the truth: [dtheta; b_true - b_est] with
  // dtheta = 2 vec(q_true q_est^-1) (q4 >= 0), the quantity P is the covariance of.
  static Eigen::Matrix<double, 6, 1> error(const Quaternion& q_true, const Eigen::Vector3d& b_true,
                                           const Quaternion& q_est, const Eigen::Vector3d& b_est);

 private:
  Quaternion q_;
  Eigen::Vector3d b_;
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero();
  Matrix6d P_;
  GyroNoise noise_;
};

// exp(1/2 Omega(w) dt) q: the quaternion after dt at the constant body rate w (eq. 3.42).
Quaternion propagate_attitude(const Quaternion& q_br, const Eigen::Vector3d& w_radps, double dt_s);

}  // namespace magadcs::determination
