// Moments perpendicular to B, actuator limits, the P-D law, and sampled control in the simulator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/control/actuation.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

const Eigen::Vector3d kB(2.1e-5, -1.3e-5, 3.4e-5);

// Projection (eq. 4.11-4.13): M is perpendicular to B and M x B is the part of the ideal
// torque perpendicular to B, to rounding (1e-12 relative).
TEST(Actuation, ProjectionGivesThePerpendicularTorque) {
  const Eigen::Vector3d g(1e-6, 2e-6, -0.5e-6);
  const Eigen::Vector3d M = moment_from_torque(g, kB);
  EXPECT_NEAR(M.dot(kB), 0.0, 1e-12 * M.norm() * kB.norm());
  const Eigen::Vector3d Bh = kB.normalized();
  const Eigen::Vector3d want = g - g.dot(Bh) * Bh;
  EXPECT_LT((magnetic_torque(M, kB) - want).norm(), 1e-12 * want.norm());
}

// Mapping (eq. 5.4 with eq. 5.5's sign): I^-1 (M x B) = G M~ with G = -I^-1 B^x B^x / |B|
// (eq. 5.37); the printed eq. 5.4 (M~ x B / |B|) gives -G M~ (thesis-errata item 2).
TEST(Actuation, MappingAgreesWithEq537) {
  const Inertia I = Inertia::diagonal(1.0, 1.4, 0.6);
  const Eigen::Vector3d Mt(0.3, -0.2, 0.5);
  const Eigen::Matrix3d Bx = skew(kB);
  const Eigen::Matrix3d G = -I.inverse() * Bx * Bx / kB.norm();
  const Eigen::Vector3d lhs = I.inverse() * magnetic_torque(moment_from_mapping(Mt, kB), kB);
  EXPECT_LT((lhs - G * Mt).norm(), 1e-12 * (G * Mt).norm());
  const Eigen::Vector3d printed = Mt.cross(kB) / kB.norm();
  EXPECT_LT((I.inverse() * magnetic_torque(printed, kB) + G * Mt).norm(), 1e-12 * (G * Mt).norm());
  // mapping a torque demand g / |B| is the projection of g
  const Eigen::Vector3d g(1e-6, 2e-6, -0.5e-6);
  EXPECT_LT((moment_from_mapping(g / kB.norm(), kB) - moment_from_torque(g, kB)).norm(),
            1e-12 * moment_from_torque(g, kB).norm());
}

TEST(Actuation, ZeroFieldIsAnError) {
  test::expect_error(
      [&] {
        (void)moment_from_torque({1, 0, 0}, Eigen::Vector3d::Zero());
      },
      {"magnetic field is zero", "eq. 4.13"});
  test::expect_error(
      [&] {
        (void)moment_from_mapping({1, 0, 0}, Eigen::Vector3d::Zero());
      },
      {"magnetic field is zero", "eq. 4.13, 5.4"});
  test::expect_error(
      [&] {
        (void)moment_from_mapping({1, 0, 0}, Eigen::Vector3d(NAN, 0, 0));
      },
      "magnetic field is not finite");
}

TEST(Actuation, LimitsClipOrScale) {
  MomentLimits lim;
  lim.max_Am2 = Eigen::Vector3d(0.9, 0.9, 0.5);
  const Eigen::Vector3d M(1.8, -0.3, 0.2);
  EXPECT_LT((apply_limits(M, lim) - Eigen::Vector3d(0.9, -0.3, 0.2)).norm(), 1e-15);
  lim.keep_direction = true;
  EXPECT_LT((apply_limits(M, lim) - M * 0.5).norm(), 1e-15);
  EXPECT_LT((apply_limits(M, MomentLimits{}) - M).norm(), 1e-15);  // no limits
  test::expect_error([&] { (void)apply_limits(Eigen::Vector3d(NAN, 0, 0), lim); },
                     "commanded magnetic moment is not finite");
}

TEST(PdLaw, Eq540WithFullGains) {
  Eigen::Matrix3d Kp, Kd;
  Kp << 1, 0.1, 0, 0, 2, 0, 0.2, 0, 3;
  Kd << 4, 0, 0, 0, 5, 0.3, 0, 0, 6;
  const PdController pd(Kp, Kd, MomentLaw::projection);
  const Quaternion q = Quaternion::from_axis_angle({1, 2, 3}, 0.1);
  const Eigen::Vector3d w(0.01, -0.02, 0.03);
  const Eigen::Vector3d theta = 2 * q.vec();
  EXPECT_LT((pd.demand(q, w) + Kp * theta + Kd * w).norm(), 1e-15);
  // -q is the same attitude: the same demand
  EXPECT_LT((pd.demand(Quaternion(-q.coeffs()), w) - pd.demand(q, w)).norm(), 1e-15);
  test::expect_error([&] { PdController(Eigen::Matrix3d::Constant(NAN), Kd, MomentLaw::mapping); },
                     "P-D controller: gains are not finite");
  test::expect_error([&] { PdController(Kp, Kd, MomentLaw::mapping, -1.0); },
                     "P-D controller: sample period must be >= 0");
}

// A sampled controller with internal state: called exactly once per sample period, its
// command held in between (zero-order hold).
class CountingController final : public Controller {
 public:
  explicit CountingController(double period) : period_(period) {}
  [[nodiscard]] std::string name() const override { return "counting"; }
  Eigen::Vector3d command(const Measurement& m) override {
    ++calls_;
    return {1e-3 * calls_, 0.0, m.t_s * 1e-6};
  }
  [[nodiscard]] double sample_period_s() const override { return period_; }
  void reset() override { calls_ = 0; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<CountingController>(*this);
  }

 private:
  double period_;
  int calls_ = 0;
};

// A circular HokieSat-like orbit with the thesis's 2000 tilted dipole.
sim::Scenario circular_scenario() {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 0.0, 51.6 * M_PI / 180, 0.0, 0.0, 0.0});
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  return sc;
}

TEST(SampledControl, ZeroOrderHold) {
  sim::Scenario sc = circular_scenario();
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 0.7;  // not a divisor of the period: steps must end on sample times
  sc.duration_s = 100.0;
  sc.output_step_s = 1.0;
  const sim::Result r = sim::simulate(sc, CountingController(5.0));
  for (const auto& s : r.history) {
    const double k = std::floor(s.t_s / 5.0 + 1e-9);  // samples at 0, 5, 10, ...
    EXPECT_NEAR(s.M_cmd_Am2.x(), 1e-3 * (k + 1), 1e-15) << s.t_s;
    EXPECT_NEAR(s.M_cmd_Am2.z(), 5.0 * k * 1e-6, 1e-12) << s.t_s;
  }
  EXPECT_NEAR(r.history.back().M_cmd_Am2.x(), 1e-3 * 21, 1e-15);  // 21 samples in [0, 100]
}

// Limits hold in the simulator: the applied moment never exceeds them.
TEST(SampledControl, LimitsInTheSimulator) {
  sim::Scenario sc = circular_scenario();
  sc.spacecraft.limits.max_Am2 = Eigen::Vector3d::Constant(1e-4);
  sc.q_bo0 = Quaternion::from_axis_angle({1, 0, 0}, 0.3);
  sc.duration_s = 600.0;
  sc.output_step_s = 10.0;
  const PdController pd(Eigen::Matrix3d::Identity() * 1.0, Eigen::Matrix3d::Identity() * 10.0,
                        MomentLaw::mapping);
  const sim::Result r = sim::simulate(sc, pd);
  for (const auto& s : r.history) {
    EXPECT_LE(s.M_applied_Am2.cwiseAbs().maxCoeff(), 1e-4 + 1e-18);
    EXPECT_GT(s.M_cmd_Am2.cwiseAbs().maxCoeff(), 1e-4);  // the command is larger: the limit acts
  }
}

}  // namespace
}  // namespace magadcs::control
