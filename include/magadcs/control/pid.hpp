// A sampled P-D with integral action (docs/control.md, section 7e): the P-D of pd.hpp plus the
// integral of the attitude error,
//   u_k = -(kp (theta_k + z_k / T_i) + kd w_bo,k),   z_(k+1) = clip(z_k + theta_k T, +-z_max),
// theta = 2 sign(q4) q of q_bo, scalar gains, made perpendicular to B as `law` says. The integral
// supplies in the mean the constant body torque a proportional law gives only with an error:
// the gravity-gradient torque of an attitude that is not the truth's equilibrium (the law is
// designed on a nominal inertia), and the constant part of the disturbances. The clip bounds
// z / T_i at `integral_limit_rad` per axis (anti-windup: the integral never asks for more than
// the torque of that error). The state is reset by reset() (the mode manager resets a law as it
// takes over).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

class PidController final : public Controller {
 public:
  // Throws Error for gains, an integral time or a limit not positive and finite (kd >= 0), or a
  // sample period not positive (the integral is a sampled sum).
  PidController(double kp, double kd, double integral_time_s, double integral_limit_rad, MomentLaw law,
                double sample_period_s);
  [[nodiscard]] std::string name() const override { return "pid"; }
  Eigen::Vector3d command(const Measurement& m) override;
  [[nodiscard]] double sample_period_s() const override { return period_; }
  void reset() override { z_.setZero(); }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override { return std::make_unique<PidController>(*this); }
  // z / T_i [rad]: the error the integral stands for
  [[nodiscard]] Eigen::Vector3d integral_rad() const { return z_ / Ti_; }

 private:
  double kp_, kd_, Ti_, limit_rad_;
  MomentLaw law_;
  double period_;
  Eigen::Vector3d z_ = Eigen::Vector3d::Zero();  // [rad s]
};

}  // namespace magadcs::control
