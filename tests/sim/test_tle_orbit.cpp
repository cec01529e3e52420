// The simulator on an orbit from a two-line element set (OrbitPropagation::sgp4, parts/orbit.hpp:
// TleOrbit): the interpolated orbit against SGP4 itself at random times, the run's frame, and
// the scenario key orbit.tle with its bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/orbit/sgp4.hpp"
#include "magadcs/orbit/teme.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/parts/orbit.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

// A near-circular LEO set of Vallado's verification file (28057, 800 km sun-synchronous) and a
// 350 km one (06251), read from python3-sgp4's copy.
std::vector<orbit::Tle> verification_sets() {
  const std::string path = "/usr/lib/python3/dist-packages/sgp4/SGP4-VER.TLE";
  std::vector<orbit::Tle> out;
  if (!std::filesystem::exists(path)) return out;
  std::istringstream in(test::read_text(path));
  std::string l1, l2;
  while (std::getline(in, l1)) {
    if (l1.rfind("1 28057", 0) != 0 && l1.rfind("1 06251", 0) != 0) continue;
    std::getline(in, l2);
    out.push_back(orbit::parse_tle(l1.substr(0, 69), l2.substr(0, 69), path));
  }
  return out;
}

// The cubic Hermites between SGP4 nodes 30 s apart against SGP4 at 2000 random times over two
// days. SGP4's velocity is not its position's derivative (by dv ~ 3 cm/s here): the position's
// Hermite, whose tangents are SGP4's velocities, then parts from SGP4's position by up to about
// h dv / 4 ~ 0.2 m (a pure interpolation error would be h^4 n^4 r / 384 ~ 3 mm): bound 0.25 m.
// The velocity's Hermite (tangents: point mass + J2 accelerations) is off by the terms beyond
// J2, mostly the drag, h |da| / 4 with |da| up to 5e-5 m/s^2 at 350 km: bound 5e-4 m/s (5e-8 of v). At a node both agree to
// rounding.
TEST(TleOrbit, InterpolationAgreesWithSgp4) {
  const std::vector<orbit::Tle> sets = verification_sets();
  if (sets.size() < 2) GTEST_SKIP() << "python3-sgp4's SGP4-VER.TLE is absent";
  std::mt19937_64 rng(11);
  for (const orbit::Tle& tle : sets) {
    const Epoch epoch = tle.epoch.plus_seconds(3600.0);
    parts::TleOrbit track(tle, epoch, orbit::kMuEarth_m3ps2, 30.0);
    std::uniform_real_distribution<double> u(0.0, 2 * 86400.0);
    double worst_r = 0.0, worst_v = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const double t = i == 0 ? 0.0 : u(rng);
      parts::OrbitStage o;
      track.stage(t, o);
      const orbit::State s = track.exact(t);
      worst_r = std::max(worst_r, (Eigen::Vector3d(o.r[0], o.r[1], o.r[2]) - s.r_eci_m).norm());
      worst_v = std::max(worst_v, (Eigen::Vector3d(o.v[0], o.v[1], o.v[2]) - s.v_eci_mps).norm());
      if (i == 0) {
        EXPECT_LT((Eigen::Vector3d(o.r[0], o.r[1], o.r[2]) - s.r_eci_m).norm(), 1e-8);
      }
    }
    EXPECT_LT(worst_r, 0.25) << tle.catalog_number;
    EXPECT_LT(worst_v, 5e-4) << tle.catalog_number;
    std::cout << "[ measured ] TLE " << tle.catalog_number << ", 30 s nodes, 2000 times: |dr| " << worst_r
              << " m, |dv| " << worst_v << " m/s\n";
  }
}

// A run on the TLE orbit: the orbital frame the recorder reports is that of SGP4's state (turned
// into ECI by orbit::teme_to_eci) at the output times: B in orbital axes equals R_oi(SGP4) B_eci
// to the interpolation (2 cm of 7000 km: 3e-9 rad); here checked through the body attitude:
// with no torques and no rate in inertial space, q_bi stays, and q_bo = q_bi q_oi^-1 follows
// SGP4's frame: the angle between the run's q_bo and the one built from SGP4 within 1e-7 rad.
TEST(TleOrbit, RunFollowsSgp4sFrame) {
  const std::vector<orbit::Tle> sets = verification_sets();
  if (sets.empty()) GTEST_SKIP() << "python3-sgp4's SGP4-VER.TLE is absent";
  Scenario sc;
  sc.epoch = sets.front().epoch;
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.0, 1.0);
  sc.gravity_gradient = false;
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  set_tle_orbit(sc, sets.front());
  sc.q_bo0 = Quaternion::identity();
  sc.w0_frame = RateFrame::body_inertial;  // zero inertial rate: q_bi constant
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 5.0;
  sc.duration_s = 6000.0;
  sc.output_step_s = 600.0;
  const Result r = simulate(sc, control::NoControl());
  const orbit::Sgp4 sgp4(sets.front());
  double worst = 0.0;
  for (const Sample& s : r.history) {
    const orbit::Sgp4State st = sgp4.at(sc.epoch.plus_seconds(s.t_s));
    const orbit::State eci = orbit::teme_to_eci(st.r_teme_m, st.v_teme_mps, sc.epoch);
    const Quaternion q_oi = Quaternion::from_matrix(orbit::R_oi(eci));
    const Quaternion q_bo = s.q_bi * q_oi.conjugate();
    worst = std::max(worst, (q_bo.conjugate() * s.q_bo).angle_rad());
  }
  EXPECT_LT(worst, 1e-7);
  std::cout << "[ measured ] run on TLE " << sets.front().catalog_number << ": frame against SGP4's " << worst
            << " rad\n";
}

const std::string kTleScenario = R"(name: t
epoch: 2025-10-02T00:00:00
spacecraft:
  inertia_kgm2: [0.035, 0.034, 0.007]
orbit:
  tle: |
    ISS (ZARYA)
    1 25544U 98067A   25274.49975208  .00018288  00000-0  33242-3 0  9998
    2 25544  51.6325 140.1428 0001055 183.8834 176.2147 15.49589290531650
attitude:
  q_bo: [0, 0, 0, 1]
  w_radps: [0, 0, 0]
duration_s: 100
)";

std::string tle_edited(const std::string& from, const std::string& to) {
  std::string s = kTleScenario;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// The message of the error the scenario text gives (every one names the file, s.yaml:LINE:); the
// callers check the key and cause.
std::string error_of(const std::string& text) {
  return test::expect_error([&] { (void)assemble::parse_scenario(text, "s.yaml"); }, "s.yaml:");
}

TEST(TleOrbit, ScenarioKeyAndBadSets) {
  const assemble::LoadedScenario ls = assemble::parse_scenario(kTleScenario, "s.yaml");
  const Scenario& sc = ls.scenario;
  EXPECT_EQ(sc.orbit_propagation, OrbitPropagation::sgp4);
  ASSERT_TRUE(sc.tle.has_value());
  EXPECT_EQ(sc.tle->catalog_number, 25544);
  EXPECT_NEAR(sc.orbit0.r_eci_m.norm(), 6.79e6, 3e4);  // the ISS at about 420 km
  EXPECT_NO_THROW((void)simulate(sc, *ls.controller));
  // a digit changed: the checksum
  std::string m = error_of(tle_edited("51.6325 140.1428", "51.6326 140.1428"));
  EXPECT_NE(m.find("s.yaml:6: orbit.tle:3: checksum"), std::string::npos) << m;  // the block's third line
  // a line cut short
  m = error_of(tle_edited(" 15.49589290531650", " 15.4958929053165"));
  EXPECT_NE(m.find("orbit.tle"), std::string::npos) << m;
  EXPECT_NE(m.find("69"), std::string::npos) << m;
  // an epoch far past the set's decay: SGP4's own error, named
  m = error_of(tle_edited("epoch: 2025-10-02T00:00:00", "epoch: 2029-10-02T00:00:00"));
  EXPECT_NE(m.find("s.yaml:6: orbit.tle: SGP4 at t = 0"), std::string::npos) << m;
  EXPECT_NE(m.find("decayed"), std::string::npos) << m;
  // two orbits
  m = error_of(tle_edited("orbit:\n", "orbit:\n  elements: {a_km: 6778, e: 0, i_deg: 51.6}\n"));
  EXPECT_NE(m.find("give one of elements, state or tle"), std::string::npos) << m;
  m = error_of(tle_edited("orbit:\n", "orbit:\n  j2: true\n"));
  EXPECT_NE(m.find("orbit.j2: SGP4 (orbit.tle) includes J2 itself"), std::string::npos) << m;
  m = error_of(tle_edited("orbit:\n", "orbit:\n  tle_node_step_s: 6000\n"));
  EXPECT_NE(m.find("orbit.tle_node_step_s: must be at most 600 s"), std::string::npos) << m;
  m = error_of(tle_edited("  tle: |", "  tle: {file: no-such-file.tle}\n  x: |"));
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}


// orbit.tle as a file: a TLE file with two sets chosen by catalog or name, relative to the
// scenario's folder, and the errors of a choice that matches none or both.
TEST(TleOrbit, ScenarioKeyFromAFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "magadcs_tle_orbit_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "two.tle");
    f << "ISS (ZARYA)\n1 25544U 98067A   25274.49975208  .00018288  00000-0  33242-3 0  9998\n"
         "2 25544  51.6325 140.1428 0001055 183.8834 176.2147 15.49589290531650\n"
         "ISS COPY\n1 25545U 98067A   25274.49975208  .00018288  00000-0  33242-3 0  9999\n"
         "2 25545  51.6325 140.1428 0001055 183.8834 176.2147 15.49589290531651\n";
  }
  const auto with = [&](const std::string& tle) {
    std::string s = kTleScenario;
    const auto a = s.find("  tle: |");
    const auto b = s.find("attitude:");
    return s.replace(a, b - a, tle + "\n");
  };
  const assemble::LoadedScenario by_catalog =
      assemble::parse_scenario(with("  tle: {file: two.tle, catalog: 25545}"), "s.yaml", dir.string());
  EXPECT_EQ(by_catalog.scenario.tle->catalog_number, 25545);
  const assemble::LoadedScenario by_name =
      assemble::parse_scenario(with("  tle: {file: two.tle, name: ISS (ZARYA)}"), "s.yaml", dir.string());
  EXPECT_EQ(by_name.scenario.tle->catalog_number, 25544);
  test::expect_error(
      [&] { (void)assemble::parse_scenario(with("  tle: {file: two.tle}"), "s.yaml", dir.string()); },
      "s.yaml:6: orbit.tle: 2 element sets");
  test::expect_error(
      [&] { (void)assemble::parse_scenario(with("  tle: {file: two.tle, catalog: 1}"), "s.yaml", dir.string()); },
      {"s.yaml:6: orbit.tle:", "no element set"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace magadcs::sim
