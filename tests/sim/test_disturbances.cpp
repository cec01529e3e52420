// The environment's torques in the simulator (drag, solar radiation pressure, eclipses; parts in
// include/magadcs/sim/parts/) against closed forms and the small-angle pitch balance, and the
// scenario keys that switch them on, with their bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "io/scenario_error.hpp"
#include "magadcs/env/atmosphere.hpp"
#include "magadcs/env/sun.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/orbit/earth_rotation.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kEarthA_m = 6378137.0;

// A spacecraft on a circular equatorial orbit at 400 km in the exponential atmosphere: the
// height above the ellipsoid and the flow relative to the co-rotating air are constant, so the
// drag on a single ram-facing plate whose centre of pressure sits d below the mass centre
// (along nadir, body z) is a constant pitch torque -d q cd A, q = rho |v_rel|^2 / 2.
Scenario drag_scenario(double d_m) {
  Scenario sc;
  sc.epoch = Epoch::parse("2025-03-01T00:00:00");
  sc.spacecraft.inertia = Inertia::diagonal(1.2, 1.4, 0.2);
  env::Plate ram;
  ram.area_m2 = 0.01;
  ram.normal_body = Eigen::Vector3d::UnitX();
  ram.cp_body_m = Eigen::Vector3d(0.0, 0.0, d_m);
  ram.cd = 2.2;
  sc.spacecraft.plates = {ram};
  sc.orbit0 = orbit::to_state({kEarthA_m + 400e3, 0.0, 0.0, 0.0, 0.0, 0.0});
  sc.orbit_propagation = OrbitPropagation::kepler;
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  sc.environment.atmosphere = AtmosphereModel::exponential;
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 10.0;
  return sc;
}

double flow_dynamic_pressure(const Scenario& sc) {
  const double r = sc.orbit0.r_eci_m.norm();
  const double v_rel = sc.orbit0.v_eci_mps.norm() - orbit::kEarthRotationRate_radps * r;
  return 0.5 * env::exponential_density_kgpm3(r - kEarthA_m) * v_rel * v_rel;
}

// The drag torque the run records at its first sample (body on the orbital axes) against the
// closed form -d q cd A about pitch, zero about roll and yaw: to 1e-12 relative (the flow is
// along o1 to rounding; the recorder's and the closed form's products round differently).
TEST(Disturbances, DragTorqueOnAPlateIsTheClosedForm) {
  Scenario sc = drag_scenario(0.02);
  sc.duration_s = 60.0;
  sc.output_step_s = 60.0;
  const Result r = simulate(sc, control::NoControl());
  const Eigen::Vector3d g = r.history.front().torque_drag_Nm;
  const double want = -0.02 * flow_dynamic_pressure(sc) * 2.2 * 0.01;
  EXPECT_NEAR(g.y(), want, 1e-12 * std::abs(want));
  EXPECT_LT(std::abs(g.x()), 1e-12 * std::abs(want));
  EXPECT_LT(std::abs(g.z()), 1e-12 * std::abs(want));
  EXPECT_NEAR(r.history.front().density_kgpm3, env::exponential_density_kgpm3(400e3), 1e-9 * 3e-12);
}

// 30 days with the drag offset: the body librates in pitch about the angle where gravity
// gradient balances drag, 3 n^2 (I1 - I3) theta = g_drag (the pitch equation of sec. 5.1 with a
// constant torque; the rate n of the circular orbit), so the mean pitch over the run is that
// bias. Small-angle and plate-cosine errors are O(theta^2) ~ 1e-4 relative at theta = 0.01 rad;
// the libration (amplitude theta, ~700 cycles in 30 days, sampled at 97 s) leaves ~1e-3 in
// the mean: bound 1 %. |q_bi| stays 1 to 1e-12 at every sample (renormalised each step).
TEST(Disturbances, ThirtyDaysOfDragGiveThePitchBias) {
  Scenario sc = drag_scenario(0.02);
  sc.duration_s = 30 * 86400.0;
  sc.output_step_s = 97.0;
  const Result r = simulate(sc, control::NoControl());
  const double n = orbit::mean_motion_radps(sc.orbit0.r_eci_m.norm(), sc.mu);
  const double g = -0.02 * flow_dynamic_pressure(sc) * 2.2 * 0.01;
  const double want = g / (3.0 * n * n * (1.2 - 0.2));
  double mean = 0.0, worst_q = 0.0;
  for (const Sample& s : r.history) {
    mean += s.euler123_rad.y();
    worst_q = std::max(worst_q, std::abs(s.q_bi.norm() - 1.0));
    ASSERT_TRUE(s.w_bi_radps.allFinite());
  }
  mean /= static_cast<double>(r.history.size());
  EXPECT_NEAR(mean, want, 0.01 * std::abs(want));
  EXPECT_LT(worst_q, 1e-12);
  std::cout << "[ measured ] 30 days, drag offset 2 cm: mean pitch " << mean / kDeg << " deg, analytic "
            << want / kDeg << " deg; worst | |q| - 1 | " << worst_q << "\n";
}

// Solar radiation pressure on a black plate facing the Sun: the force is -P A s, so with its
// centre of pressure at c the torque is c x (-P A s), P = 4.56e-6 N/m^2 (1 AU / d)^2; the
// attitude is set so that the plate faces the Sun at t = 0. In the Earth's umbra the torque
// and the sun fraction are zero. Bound 1e-9 relative: the Sun's track is interpolated (8 mm
// of 1.5e11 m, docs/environment.md) and the direction from the spacecraft is the track's.
TEST(Disturbances, SrpOnAPlateAndNoneInUmbra) {
  Scenario sc;
  sc.epoch = Epoch::parse("2025-06-21T12:00:00");
  sc.spacecraft.inertia = Inertia::diagonal(1.2, 1.4, 0.2);
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  sc.environment.srp = true;
  sc.environment.shadow = ShadowModel::conical;
  env::Plate p;
  p.area_m2 = 0.02;
  p.normal_body = Eigen::Vector3d::UnitX();
  p.cp_body_m = Eigen::Vector3d(0.01, 0.03, -0.02);
  sc.spacecraft.plates = {p};
  const Eigen::Vector3d sun = env::sun_position_eci_m(sc.epoch);
  // the orbit's position at t = 0 on the Sun's side (sunlit), then on the far side (umbra)
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d r0 = side * (kEarthA_m + 500e3) * sun.normalized();
    const Eigen::Vector3d h = sun.normalized().cross(Eigen::Vector3d::UnitZ()).normalized();
    sc.orbit0 = {r0, std::sqrt(sc.mu / r0.norm()) * h.cross(r0.normalized())};
    sc.duration_s = 10.0;
    sc.output_step_s = 10.0;
    // q_bo0 so that body x is the Sun's direction from the spacecraft: R_bi rows; q_bo = q_bi q_oi^-1
    const Eigen::Vector3d s = (sun - r0).normalized();
    Eigen::Matrix3d R_bi;
    const Eigen::Vector3d y = s.cross(Eigen::Vector3d::UnitZ()).normalized();
    R_bi.row(0) = s;
    R_bi.row(1) = y;
    R_bi.row(2) = s.cross(y);
    const Eigen::Matrix3d R_oi = orbit::R_oi(sc.orbit0);
    sc.q_bo0 = Quaternion::from_matrix(R_bi * R_oi.transpose());
    sc.w0_frame = RateFrame::body_inertial;
    const Result r = simulate(sc, control::NoControl());
    const Sample& s0 = r.history.front();
    if (side > 0) {
      const double P = 4.56e-6 * std::pow(env::kAstronomicalUnit_m / (sun - r0).norm(), 2);
      const Eigen::Vector3d want = p.cp_body_m.cross(Eigen::Vector3d(-P * p.area_m2, 0.0, 0.0));
      EXPECT_LT((s0.torque_srp_Nm - want).norm(), 1e-9 * want.norm()) << s0.torque_srp_Nm.transpose();
      EXPECT_EQ(s0.sun_fraction, 1.0);
    } else {
      EXPECT_EQ(s0.sun_fraction, 0.0);
      EXPECT_EQ(s0.torque_srp_Nm.norm(), 0.0);
    }
  }
}

// An orbit that reaches below the atmosphere model's floor stops with a clear error naming the
// time and the height, never a NaN.
TEST(Disturbances, BelowTheAtmosphereFloorIsAnError) {
  Scenario sc = drag_scenario(0.0);
  sc.environment.atmosphere = AtmosphereModel::harris_priester;
  sc.orbit0 = orbit::to_state({(2 * kEarthA_m + 95e3 + 300e3) / 2, (300e3 - 95e3) / (2 * kEarthA_m + 395e3), 0.0,
                               0.0, 0.0, 180.0 * kDeg});  // apogee 300 km at t = 0, perigee 95 km
  sc.duration_s = 6000.0;
  sc.output_step_s = 60.0;
  test::expect_error([&] { (void)simulate(sc, control::NoControl()); },
                     {"drag at t = ", "below the model's floor"});
  // drag with no surface
  Scenario bare = drag_scenario(0.0);
  bare.spacecraft.plates.clear();
  test::expect_error([&] { (void)simulate(bare, control::NoControl()); }, "act on the spacecraft's surface: give spacecraft.surface");
}

const std::string kDisturbed = R"(name: t
epoch: 2025-03-01T00:00:00
spacecraft:
  inertia_kgm2: [0.03, 0.035, 0.01]
  surface:
    box: {size_m: [0.1, 0.1, 0.3], com_offset_m: [0, 0, 0.02], cd: 2.2, specular: 0.1, diffuse: 0.3}
orbit:
  elements: {a_km: 6778.137, e: 0.0, i_deg: 51.6}
environment:
  atmosphere: {model: harris-priester, f107_sfu: 200, cos_exponent: 6}
  srp: true
attitude:
  q_bo: [0, 0, 0, 1]
  w_radps: [0, 0, 0]
duration_s: 100
)";

std::string edited(const std::string& from, const std::string& to) {
  std::string s = kDisturbed;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

using test::expect_scenario_error;

TEST(Disturbances, ScenarioKeys) {
  const assemble::LoadedScenario ls = assemble::parse_scenario(kDisturbed, "s.yaml");
  const Scenario& sc = ls.scenario;
  ASSERT_EQ(sc.spacecraft.plates.size(), 6u);
  EXPECT_EQ(sc.environment.atmosphere, AtmosphereModel::harris_priester);
  EXPECT_EQ(*sc.environment.f107_sfu, 200.0);
  EXPECT_EQ(sc.environment.hp_cos_exponent, 6.0);
  EXPECT_TRUE(sc.environment.srp);
  EXPECT_EQ(sc.environment.shadow, ShadowModel::conical);  // eclipses on by default with an environment
  // the box: the +z face (area 0.1 x 0.1) has its centre of pressure 0.15 - 0.02 m along z
  bool found = false;
  for (const env::Plate& p : sc.spacecraft.plates)
    if (p.normal_body.z() > 0.5) {
      found = true;
      EXPECT_NEAR(p.area_m2, 0.01, 1e-15);
      EXPECT_NEAR(p.cp_body_m.z(), 0.13, 1e-15);
    }
  EXPECT_TRUE(found);
  const Result r = simulate(sc, *ls.controller);
  EXPECT_GT(r.history.front().density_kgpm3, 1e-13);
  EXPECT_GT(r.history.front().torque_drag_Nm.norm(), 0.0);
}

TEST(Disturbances, BadSurfaceAndEnvironmentKeys) {
  const std::string plate = "  surface:\n    - {area_m2: 0.01, normal: [1, 0, 0], cp_m: [0, 0, 0.01]}\n";
  const std::string box = "  surface:\n    box: {size_m: [0.1, 0.1, 0.3], com_offset_m: [0, 0, 0.02], cd: 2.2, specular: 0.1, diffuse: 0.3}\n";
  const auto with_plate = [&](const std::string& p) { return edited(box, p); };
  EXPECT_NO_THROW((void)assemble::parse_scenario(with_plate(plate), "s.yaml"));
  expect_scenario_error(with_plate("  surface:\n    - {area_m2: 0, normal: [1, 0, 0], cp_m: [0, 0, 0]}\n"), 6,
               "spacecraft.surface[0].area_m2", "must be positive");
  expect_scenario_error(with_plate("  surface:\n    - {area_m2: 0.01, normal: [1, 1, 0], cp_m: [0, 0, 0]}\n"), 6,
               "spacecraft.surface[0].normal", "must be a unit vector");
  expect_scenario_error(with_plate("  surface:\n    - {area_m2: 0.01, normal: [1, 0, 0], cp_m: [0, 0, 0], specular: 0.7, diffuse: 0.5}\n"),
               6, "spacecraft.surface[0]", "specular + diffuse");
  expect_scenario_error(with_plate("  surface:\n    box: {size_m: [0.1, 0, 0.3]}\n"), 6, "spacecraft.surface.box.size_m",
               "must be positive");
  expect_scenario_error(with_plate("  surface: []\n"), 5, "spacecraft.surface", "expected a list of plates");
  expect_scenario_error(edited("model: harris-priester, f107_sfu: 200", "model: msis"), 10, "environment.atmosphere.model",
               "'msis' is not one of");
  expect_scenario_error(edited("f107_sfu: 200", "f107_sfu: 20"), 10, "environment.atmosphere.f107_sfu", "[65, 275]");
  expect_scenario_error(edited("model: harris-priester, f107_sfu: 200", "model: exponential, f107_sfu: 200"), 10,
               "environment.atmosphere.f107_sfu", "only the harris-priester");
  expect_scenario_error(edited("cos_exponent: 6", "cos_exponent: 40"), 10, "environment.atmosphere.cos_exponent", "[1, 12]");
  expect_scenario_error(edited("  srp: true", "  srp: true\n  eclipses: sometimes"), 12, "environment.eclipses", "is not one of");
  // (a mapping's line is that of its first key: yaml-cpp's mark)
  expect_scenario_error(edited(box, ""), 8, "environment", "give spacecraft.surface");
}

}  // namespace
}  // namespace magadcs::sim

namespace magadcs::sim {
namespace {

// 30 days with every model on: the ISS's element set by SGP4, the tilted dipole, gravity
// gradient, a residual dipole, drag in Harris-Priester at F10.7 = 200, solar radiation pressure
// and conical eclipses on a 3U box with a 1 cm offset, RK4 at 2 s: |q_bi| stays 1 to 1e-12, no
// value is NaN, the Sun is eclipsed for part of every orbit (at 420 km the shadow covers at most
// 39 % of an orbit, at beta = 0, less as beta grows; the run measures 35 %, and 30-42 % guards
// against eclipses gone missing or doubled), and the density moves with the diurnal bulge
// (max / min over the run above 1.5).
TEST(Disturbances, ThirtyDaysWithEveryModelOn) {
  Scenario sc;
  sc.epoch = Epoch::parse("2025-10-02T00:00:00");
  sc.spacecraft.inertia = Inertia::diagonal(0.035, 0.034, 0.007);
  sc.spacecraft.residual_dipole_Am2 = Eigen::Vector3d(2e-4, 0.0, -1e-4);
  sc.spacecraft.plates = env::box_plates(0.1, 0.1, 0.34, Eigen::Vector3d(0.0, 0.0, 0.01), 2.2, 0.05, 0.25);
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("wmm-2025").coefficients_at(2025.75));
  sc.environment.atmosphere = AtmosphereModel::harris_priester;
  sc.environment.f107_sfu = 200.0;
  sc.environment.srp = true;
  sc.environment.shadow = ShadowModel::conical;
  set_tle_orbit(sc, orbit::parse_tle("1 25544U 98067A   25274.49975208  .00018288  00000-0  33242-3 0  9998",
                                     "2 25544  51.6325 140.1428 0001055 183.8834 176.2147 15.49589290531650"));
  sc.w0_radps = Eigen::Vector3d(1e-3, -2e-3, 1.5e-3);
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 2.0;
  sc.duration_s = 30 * 86400.0;
  sc.output_step_s = 60.0;
  const Result r = simulate(sc, control::NoControl());
  double worst_q = 0.0, rho_min = 1.0, rho_max = 0.0;
  long dark = 0;
  for (const Sample& s : r.history) {
    worst_q = std::max(worst_q, std::abs(s.q_bi.norm() - 1.0));
    ASSERT_TRUE(s.w_bi_radps.allFinite() && s.torque_drag_Nm.allFinite() && s.torque_srp_Nm.allFinite() &&
                std::isfinite(s.density_kgpm3))
        << "t = " << s.t_s;
    rho_min = std::min(rho_min, s.density_kgpm3), rho_max = std::max(rho_max, s.density_kgpm3);
    if (s.sun_fraction < 1.0) ++dark;
  }
  const double dark_share = static_cast<double>(dark) / static_cast<double>(r.history.size());
  EXPECT_LT(worst_q, 1e-12);
  EXPECT_GT(dark_share, 0.30);
  EXPECT_LT(dark_share, 0.42);
  EXPECT_GT(rho_max / rho_min, 1.5);
  std::cout << "[ measured ] 30 days, every model on: | |q| - 1 | " << worst_q << ", eclipsed " << dark_share
            << " of the samples, density " << rho_min << ".." << rho_max << " kg/m^3, wall "
            << r.summary.wall_time_s << " s\n";
}

}  // namespace
}  // namespace magadcs::sim
