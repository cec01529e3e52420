// The flight computer (control/flight_computer.hpp) is given readings and nothing of the plant.
// Reference: the simulator's own run of the same scenario. Its cycles are recorded
// (sim::FlightObserver) and replayed into a fresh flight computer (sim::make_flight_computer):
// the commands must come back bit for bit (the flight computer is a function of its readings),
// and again when what the readings carry but the flight software cannot use is changed (the
// ideal attitude, which is the truth, where a filter flies; the perfect model's reference field
// where the flight software has a model of its own). The tolerance is zero: the same operations
// on the same numbers. That the comparison can fail is shown by a reading that is used: the
// magnetometer's, turned by 1e-9 of its size, moves the commands.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "../support.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/control/flight_computer.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::sim {
namespace {

struct Recorder final : FlightObserver {
  std::vector<control::FlightReadings> in;
  std::vector<Eigen::Vector3d> command, applied;
  void cycle(const control::FlightReadings& r, const Eigen::Vector3d& c, const Eigen::Vector3d& a) override {
    in.push_back(r);
    command.push_back(c);
    applied.push_back(a);
  }
};

// The cycles (of n) whose command differs from the recorded one when the readings are replayed
// through edit into a fresh flight computer.
template <class Edit>
int replay_differences(const Scenario& sc, const control::Controller& law, const Recorder& rec, Edit edit) {
  control::FlightComputer fc = make_flight_computer(sc, law);
  int differ = 0;
  for (std::size_t k = 0; k < rec.in.size(); ++k) {
    control::FlightReadings r = rec.in[k];
    edit(r);
    if (fc.cycle(r) != rec.command[k]) ++differ;
    fc.applied(rec.applied[k]);
  }
  return differ;
}

void check_scenario(const std::string& example, double duration_s, bool with_filter, bool drop_gyro = false) {
  SCOPED_TRACE(example);
  assemble::LoadedScenario ls = assemble::load_scenario(test::source_path(example));
  ls.scenario.duration_s = duration_s;
  if (drop_gyro) ls.scenario.hardware.gyro.reset();
  Recorder rec;
  (void)simulate(ls.scenario, *ls.controller, nullptr, &rec);
  ASSERT_GT(rec.in.size(), 100u);
  ASSERT_EQ(rec.in.front().attitude.has_value(), !with_filter);
  // 1. replayed as recorded
  EXPECT_EQ(replay_differences(ls.scenario, *ls.controller, rec, [](control::FlightReadings&) {}), 0);
  // 2. what the flight software cannot use changed: with a filter the ideal attitude (the truth),
  // given here as a wrong one; without one the filter's readings and reference
  const Quaternion wrong = Quaternion::from_axis_angle(Eigen::Vector3d(1, 2, 3).normalized(), 2.0);
  const auto unseen = [&](control::FlightReadings& r) {
    if (with_filter) {
      r.attitude = control::FlightReadings::Attitude{wrong, wrong, Eigen::Vector3d(0.1, 0.2, 0.3),
                                                     Eigen::Vector3d(-0.3, 0.2, 0.1)};
      if (ls.scenario.hardware.flight_field) r.sensors.B_ref_eci_T = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
    } else {
      r.sensors.B_ref_eci_T = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
      r.sensors.gyro_w_bi_radps = Eigen::Vector3d(1, 1, 1);
    }
  };
  EXPECT_EQ(replay_differences(ls.scenario, *ls.controller, rec, unseen), 0);
  // 3. and the comparison can fail: the magnetometer's reading turned by 1e-9 rad
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const int moved = replay_differences(ls.scenario, *ls.controller, rec, [&](control::FlightReadings& r) {
    r.sensors.B_body_T = turn * r.sensors.B_body_T;
  });
  EXPECT_GT(moved, static_cast<int>(rec.in.size()) / 2);
  std::cout << "[ measured ] " << example << ": " << rec.in.size()
            << " cycles replayed bit for bit; a 1e-9 rad "
            << "turn of the magnetometer's reading moves " << moved << " commands\n";
}

TEST(FlightComputer, CommandsFollowFromTheReadingsAlone) {
  // the MEKF with gyro, Sun sensors and camera on a noisy magnetometer and the flight field model
  check_scenario("examples/hokiesat_determination.yaml", 3000.0, true);
  // the gyro-less MEKF (its model's rate from the moment applied) on the CubeSat's suite
  check_scenario("examples/cubesat_determination.yaml", 3000.0, true, true);
  // no filter: the mode manager (B-dot, capture, P-D) on a noisy, biased magnetometer with PWM
  check_scenario("examples/cubesat_3u_detumble.yaml", 3000.0, false);
}

TEST(FlightComputer, AContinuousLawHasNone) {
  assemble::LoadedScenario ls = assemble::load_scenario(test::source_path("examples/thesis/6_3_gg_lqr.yaml"));
  test::expect_error([&] { (void)make_flight_computer(ls.scenario, *ls.controller); }, "continuous");
}

}  // namespace
}  // namespace magadcs::sim
