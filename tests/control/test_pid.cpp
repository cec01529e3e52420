// The capture law's integral action (control/pid.hpp, docs/control.md section 7e): the sampled
// sum and its clip against their closed forms, the reset, and the constant torque it supplies in
// flight where the proportional law leaves an error: the gravity-gradient torque of a law designed
// on a nominal inertia and flown on another (a campaign's dispersed truth).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "magadcs/assemble/assemble.hpp"
#include "magadcs/control/actuation.hpp"
#include "magadcs/control/pid.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A constant error theta: after k samples z = k theta T until |z / T_i| reaches the limit, and
// the command is the projection of -kp (theta + z / T_i) (kd = 0, w = 0): closed forms, to
// rounding (1e-12 relative).
TEST(Pid, TheSumAndItsClipFollowTheirClosedForms) {
  const double kp = 2e-7, Ti = 1000.0, limit = 0.05, T = 1.0;
  PidController pid(kp, 0.0, Ti, limit, MomentLaw::projection, T);
  Measurement m;
  m.q_bo = Quaternion::from_axis_angle(Eigen::Vector3d(1.0, 0.0, 0.0), 0.02);  // theta = 2 sin(0.01) on x
  m.B_body_T = Eigen::Vector3d(0.0, 0.0, 3e-5);                               // x torque fully available
  const double theta = 2.0 * std::sin(0.01);
  for (int k = 0; k < 4000; ++k) {
    const double z_over_Ti = std::min(k * theta * T / Ti, limit);
    const Eigen::Vector3d u(-kp * (theta + z_over_Ti), 0.0, 0.0);
    const Eigen::Vector3d expect = moment_from_torque(u, m.B_body_T, m.B_body_T.squaredNorm());
    const Eigen::Vector3d got = pid.command(m);
    ASSERT_NEAR((got - expect).norm(), 0.0, 1e-12 * expect.norm()) << "sample " << k;
  }
  EXPECT_NEAR(pid.integral_rad().x(), limit, 1e-15);  // clipped: 4000 samples ask for 0.08 rad
  pid.reset();
  EXPECT_EQ(pid.integral_rad().norm(), 0.0);
  test::expect_error([] { PidController(1e-7, 1e-4, 1000.0, 0.1, MomentLaw::projection, 0.0); }, "sample period");
  test::expect_error([] { PidController(1e-7, 1e-4, 0.0, 0.1, MomentLaw::projection, 1.0); }, "integral time");
}

const std::string kScenario = R"(name: pid
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [[0.035, 0.0002, 0.0], [0.0002, 0.034, 0.0001], [0.0, 0.0001, 0.007]]
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4, raan_deg: 45.0}
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_degps: [0.01, -0.005, 0.01]
  w_frame: body_orbit
modes:
  sample_period_s: 1.0
  detumble: {law: normalised, gain: 1.0e-5}
  to_capture: {below_degps: 0.5, hold_s: 300}
  capture: {type: scaled_pd, integral_orbits: 2}
  to_pointing: {below_deg: 0.001, hold_s: 1.0e9}
  pointing: {type: pd, law: projection, Kp: [2.57e-7, 2.57e-7, 2.57e-7], Kd: [3.49e-4, 3.49e-4, 3.49e-4]}
  to_detumble: {above_degps: 2.0}
  start: capture
integrator: {method: rk4, step_s: 0.5}
duration_orbits: 10
output_step_s: 60
)";

// The error to the law's own target (the nominal's equilibrium) over the last two orbits, flying
// on a truth whose products of inertia put its equilibrium elsewhere (offset_deg: how far).
double late_error_deg(const std::string& text, double* offset_deg = nullptr) {
  assemble::LoadedScenario ls = assemble::parse_scenario(text, "s.yaml");
  const Quaternion target = sim::equilibrium(ls.scenario).q_bo;
  ls.scenario.spacecraft.inertia =
      Inertia(Eigen::Matrix3d{{0.035, 0.0006, 0.0004}, {0.0006, 0.034, -0.0003}, {0.0004, -0.0003, 0.007}});
  if (offset_deg != nullptr)
    *offset_deg = (target.conjugate() * sim::equilibrium(ls.scenario).q_bo).angle_rad() / kDeg;
  const sim::Result r = sim::simulate(ls.scenario, *ls.controller);
  const double t_end = r.history.back().t_s;
  double worst = 0.0;
  for (const sim::Sample& s : r.history)
    if (s.t_s > t_end - 2 * 5676.98) worst = std::max(worst, (target.conjugate() * s.q_bo).angle_rad() / kDeg);
  return worst;
}

TEST(Pid, SuppliesTheHoldingTorqueTheProportionalLawLeavesAnErrorFor) {
  double offset = 0.0;
  const double with = late_error_deg(kScenario, &offset);
  const double without =
      late_error_deg(test::replace_first(kScenario, "{type: scaled_pd, integral_orbits: 2}", "{type: scaled_pd}"));
  EXPECT_GT(offset, 1.0);  // the case is the one it says: a target off the truth's equilibrium
  EXPECT_LT(with, 0.5 * without);
  std::cout << "[ measured ] held " << offset << " deg off the truth's equilibrium: worst error over the last two "
            << "orbits " << without << " deg proportional, " << with << " deg with the integral\n";
}

}  // namespace
}  // namespace magadcs::control
