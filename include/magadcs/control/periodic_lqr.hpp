// The periodic LQR in the loop: a gain table K(t) over the design's span (control/design.hpp
// designs it from control::solve_periodic_riccati) and the controller that interpolates it.
//
// The table holds K at t0 + k h, k = 0 .. N (N h = span; K at the last node equals the first
// only for an exactly periodic field), as a flight computer would store it. Between nodes K is
// interpolated by Catmull-Rom cubics (C1, exact for cubics; the tangents from the neighbouring
// nodes, wrapping around the period), t taken modulo the span from t0. The controller feeds back
// the quaternion-form state like LqrController: M~ = -K(t) x, x = [q; q-dot] of q_bo (eq. 5.21),
// mapped perpendicular to B (eq. 5.50, sign of eq. 5.5) or projected (eq. 4.13).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

class GainTable {
 public:
  using Gain = Eigen::Matrix<double, 3, 6>;
  // Throws Error for fewer than 2 nodes, a non-positive or non-finite step, a non-finite t0 or
  // a non-finite gain (naming the node).
  GainTable(double t0_s, double step_s, std::vector<Gain> K);
  [[nodiscard]] Gain at(double t_s) const;
  [[nodiscard]] double t0_s() const { return t0_; }
  [[nodiscard]] double step_s() const { return h_; }
  [[nodiscard]] double span_s() const { return h_ * static_cast<double>(K_.size() - 1); }
  [[nodiscard]] const std::vector<Gain>& nodes() const { return K_; }
  [[nodiscard]] Gain mean() const;  // trapezoidal mean over the span
  // The same table times a factor (the model state -> quaternion state, quaternion_gain_factor).
  [[nodiscard]] GainTable scaled(double f) const;

 private:
  double t0_, h_;
  std::vector<Gain> K_;
};

class PeriodicLqrController final : public Controller {
 public:
  // K acts on the quaternion-form state. Throws Error for an empty table or a negative sample period.
  PeriodicLqrController(std::shared_ptr<const GainTable> K, MomentLaw law, double sample_period_s = 0.0);
  [[nodiscard]] std::string name() const override { return "periodic-lqr"; }
  Eigen::Vector3d command(const Measurement& m) override;
  [[nodiscard]] double sample_period_s() const override { return period_; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<PeriodicLqrController>(*this);
  }
  [[nodiscard]] const GainTable& table() const { return *K_; }

 private:
  std::shared_ptr<const GainTable> K_;
  MomentLaw law_;
  double period_;
};

}  // namespace magadcs::control
