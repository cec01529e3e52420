// The P-D law of the thesis (eq. 5.40-5.41) with full 3x3 gain matrices:
//   u = -(Kp theta + Kd theta-dot),
// theta the attitude error of the body relative to the orbital frame and theta-dot its rate.
// Here theta = 2 sign(q4) q of q_bo (the small-angle Euler angles of sec. 5.1.3, exact to
// second order, and continuous through 180 deg of error), and theta-dot = w_bo.
// With MomentLaw::projection, u is a torque [N m] and Kp [N m/rad], Kd [N m s/rad]; with
// MomentLaw::mapping, u is the moment demand M~ [A m^2] (Kp [A m^2/rad], Kd [A m^2 s/rad]).
// Either way the result is made perpendicular to B (control/actuation.hpp).
#pragma once

#include <Eigen/Core>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

class PdController final : public Controller {
 public:
  // Throws Error for non-finite gains or a negative sample period.
  PdController(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd, MomentLaw law,
               double sample_period_s = 0.0);
  [[nodiscard]] std::string name() const override { return "pd"; }
  Eigen::Vector3d command(const Measurement& m) override;
  [[nodiscard]] double sample_period_s() const override { return period_; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<PdController>(*this);
  }

  // The law's output before it is made perpendicular to B.
  [[nodiscard]] Eigen::Vector3d demand(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps) const;

 private:
  Eigen::Matrix3d Kp_;
  Eigen::Matrix3d Kd_;
  MomentLaw law_;
  double period_;
};

// The attitude error vector theta = 2 sign(q4) q (rad, small-angle Euler angles).
Eigen::Vector3d attitude_error(const Quaternion& q_bo);

}  // namespace magadcs::control
