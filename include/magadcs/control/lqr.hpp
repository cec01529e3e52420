// The constant-coefficient LQR in the nonlinear loop (thesis sec. 5.2.2, 5.2.5).
//
// The state of the quaternion model, x = [q; q-dot] of q_bo (eq. 5.21; q taken with q4 >= 0,
// q-dot from eq. 3.42 with w_bo), is fed back through a constant gain, M~ = -K x (eq. 5.42,
// 5.49), and mapped perpendicular to B (eq. 5.50 with the sign of eq. 5.5, thesis-errata item
// 2) or, with MomentLaw::projection, taken as a desired torque and projected (eq. 4.13).
#pragma once

#include <Eigen/Core>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

class LqrController final : public Controller {
 public:
  // K acts on the quaternion-form state [q; q-dot]. Throws Error for non-finite gains or a
  // negative sample period.
  LqrController(const Eigen::Matrix<double, 3, 6>& K, MomentLaw law, double sample_period_s = 0.0);
  [[nodiscard]] std::string name() const override { return "lqr"; }
  Eigen::Vector3d command(const Measurement& m) override;
  [[nodiscard]] double sample_period_s() const override { return period_; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<LqrController>(*this);
  }
  [[nodiscard]] const Eigen::Matrix<double, 3, 6>& gain() const { return K_; }
  // The law's output before it is made perpendicular to B: -K x.
  [[nodiscard]] Eigen::Vector3d demand(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps) const;

 private:
  Eigen::Matrix<double, 3, 6> K_;
  MomentLaw law_;
  double period_;
};

// The quaternion-form state [q; q-dot] of an attitude (q4 >= 0, eq. 3.42).
Eigen::Matrix<double, 6, 1> quaternion_state(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps);

}  // namespace magadcs::control
