// The flight software's estimate of the spacecraft's own magnetic dipole, and its cancellation
// (docs/control.md, "Residual dipole"). Flight software: it reads what the flight computer has
// (the attitude and body rate it flies on, the magnetometer's reading, its orbit, the moment it
// applied) and nothing of the plant.
//
// Over each flight cycle [t_(k-1), t_k] Euler's equations (eq. 3.34) with the gravity-gradient
// torque (eq. 3.43) and the coils' mean moment f m_(k-1) (f = d (T - t_b) / T, the share of the
// period the drive has them on) give, with the trapezoid for the integrals,
//
//   y_k = J (w_k - w_(k-1)) - dt [ -w x (J w) + g_gg + f m_(k-1) x B ]  =  dt (m_res x B) = H_k m_res,
//   H_k = -dt [B x],
//
// w, g_gg and B the means of the two ends (body axes). m_res is the least-squares solution of the
// stacked H_k m = y_k with exponential forgetting (time constant tau: the information and the
// right-hand side decay by exp(-dt / tau) each cycle; tau = 0 keeps every cycle). The cycles are
// used only while |w| is under max_rate at both ends (the trapezoid's error grows with
// (|w| dt)^2, and a tumbling body's gyroscopic term dwarfs the dipole's torque). Disturbances the model leaves out (drag, solar pressure) go into the estimate. The estimate
// is given once the field has turned enough to make every axis observable: the information
// matrix's smallest eigenvalue at least a fifth of its mean one, after min_time_s of cycles used.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"

namespace magadcs::control {

struct DipoleEstimatorSpec {
  double time_constant_s = 0.0;         // tau (0: no forgetting)
  double max_rate_radps = 0.0175;       // cycles with |w_bi| above this are not used (1 deg/s)
  double min_time_s = 5400.0;           // of cycles used before an estimate is given
  bool compensate = true;               // the law's command has the estimate's cancellation added
};

// Throws Error naming the scenario key for a negative or non-finite time constant, a rate bound
// not positive, a negative time.
void validate(const DipoleEstimatorSpec& s);

// What the flight software knows of its spacecraft for the estimate.
struct DipoleEstimatorModel {
  Inertia inertia = Inertia::diagonal(1.0, 1.0, 1.0);
  double mu_m3ps2 = 3.986004418e14;
  double on_fraction = 1.0;  // f: the coils' mean moment over a period per unit of target
};

class DipoleEstimator {
 public:
  DipoleEstimator(const DipoleEstimatorSpec& spec, const DipoleEstimatorModel& model);
  // One cycle's data: the attitude and rate the flight software flies on, the magnetometer's
  // reading [T, body] and the orbit position [m, ECI].
  void cycle(double t_s, const Quaternion& q_bo, const Eigen::Vector3d& w_bi_radps, const Eigen::Vector3d& B_body_T,
             const Eigen::Vector3d& r_eci_m);
  // The moment the torquers were set to from this cycle on (after the limits and the duty steps).
  void applied(const Eigen::Vector3d& m_Am2) { m_applied_ = m_Am2; }
  // The estimate [A m^2, body axes], once it is observable (see above).
  [[nodiscard]] std::optional<Eigen::Vector3d> estimate() const;
  // The moment the law adds to cancel the estimate: -estimate / f (zero before an estimate, or
  // without compensation).
  [[nodiscard]] Eigen::Vector3d cancellation() const;
  [[nodiscard]] double time_used_s() const { return used_s_; }
  [[nodiscard]] const DipoleEstimatorSpec& spec() const { return spec_; }

 private:
  struct Point {
    double t_s;
    Eigen::Vector3d w, B, g_gg;
  };
  DipoleEstimatorSpec spec_;
  DipoleEstimatorModel model_;
  std::optional<Point> last_;
  Eigen::Vector3d m_applied_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d A_ = Eigen::Matrix3d::Zero();  // sum of H^T H (forgotten)
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();  // sum of H^T y
  double used_s_ = 0.0;
};

}  // namespace magadcs::control
