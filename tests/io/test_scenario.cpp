// Scenario files: every example loads; every kind of bad input is an error naming the file,
// the line and the key path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "io/scenario_error.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::io {
namespace {
using assemble::LoadedScenario;
using assemble::load_scenario;
using assemble::parse_scenario;

const std::string kGood = R"(name: t
epoch: 1999-07-27T02:51:34.6
spacecraft:
  inertia_kgm2: [1, 1.4, 0.6]
orbit:
  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}
field:
  model: thesis-b1
attitude:
  q_bo: [0, 0, 0, 1]
  w_radps: [0, 0, 0]
controller:
  type: pd
  Kp: [1.0e-4, 1.0e-4, 1.0e-4]
  Kd: [5.0e-3, 5.0e-3, 5.0e-3]
duration_s: 100
)";

// Replaces the first occurrence of `from` in kGood by `to`.
std::string edit(const std::string& from, const std::string& to) { return test::replace_first(kGood, from, to); }

using test::expect_scenario_error;

TEST(Scenario, GoodFileLoads) {
  const LoadedScenario ls = parse_scenario(kGood, "s.yaml");
  EXPECT_EQ(ls.scenario.name, "t");
  EXPECT_EQ(ls.controller->name(), "pd");
  EXPECT_DOUBLE_EQ(ls.scenario.duration_s, 100.0);
  EXPECT_NEAR(ls.scenario.orbit0.r_eci_m.norm(), 6764.44e3 * (1 - 0.001), 1e-3);
  const LoadedScenario d = parse_scenario(edit("  w_radps: [0, 0, 0]", "  w_degps: [1, 0, 0]"), "s.yaml");
  EXPECT_NEAR(d.scenario.w0_radps.x(), M_PI / 180, 1e-16);
}

TEST(Scenario, EveryExampleLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_path("examples"))) {
    if (e.path().extension() != ".yaml") continue;
    if (e.path().parent_path().filename() == "requirements")  // magadcs tune's requirements files
      EXPECT_NO_THROW((void)load_requirements(e.path().string())) << e.path();
    else
      EXPECT_NO_THROW((void)load_scenario(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(Scenario, UnknownKeysWrongTypesMissingKeys) {
  expect_scenario_error(edit("name: t", "name: t\ncolour: red"), 2, "colour", "unknown key");
  expect_scenario_error(edit("  inertia_kgm2:", "  inertia_kg:"), 4, "spacecraft.inertia_kg", "unknown key");
  expect_scenario_error(edit("duration_s: 100", "duration_s: long"), 16, "duration_s", "'long' is not a number");
  expect_scenario_error(edit("  q_bo: [0, 0, 0, 1]", "  q_bo: [0, 0, 1]"), 10, "attitude.q_bo", "list of 4 numbers");
  expect_scenario_error(edit("  type: pd", "  type: lqg"), 13, "controller.type", "'lqg' is not one of");
  expect_scenario_error(edit("  Kd: [5.0e-3, 5.0e-3, 5.0e-3]\n", ""), 13, "controller.Kd", "required key is missing");
  expect_scenario_error(edit("epoch: 1999-07-27T02:51:34.6\n", ""), 1, "epoch", "required key is missing");
  expect_scenario_error(edit("epoch: 1999-07-27T02:51:34.6", "epoch: 1999-13-27"), 2, "epoch", "month");
  expect_scenario_error(edit("  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}", "  elements: 5"), 6,
               "orbit.elements", "mapping");
  expect_scenario_error(edit("  model: thesis-b1", "  model: igrf-99"), 8, "field", "unknown field model");
  expect_scenario_error(edit("  model: thesis-b1", "  model: thesis-b1\n  degree: 11"), 9, "field.degree",
               "exceeds the degree 10");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 100\nduration_orbits: 2"), 1, "duration_s", "either");
  test::expect_error([&] { (void)parse_scenario("a: [1, 2", "s.yaml"); }, "s.yaml:1: not valid YAML");
}

// The LQR section: weights of the wrong size or not (semi-)definite, gains of the wrong shape,
// keys of the other law, and the thesis conventions' fixed choices.
TEST(Scenario, LqrControllerErrors) {
  const std::string pd = "  type: pd\n  Kp: [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: [5.0e-3, 5.0e-3, 5.0e-3]\n";
  auto lqr = [&](const std::string& body) { return edit(pd, "  type: lqr\n" + body); };
  EXPECT_NO_THROW((void)parse_scenario(lqr("  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]\n"), "s.yaml"));
  expect_scenario_error(lqr("  Q: [1, 1, 1]\n"), 14, "controller.Q", "6x6");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, -1]\n"), 14, "controller.Q", "positive semi-definite");
  expect_scenario_error(lqr("  Q: [[1,0,0,0,0,0],[1,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]\n"),
               14, "controller.Q", "symmetric");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  R: [1, 0, 1]\n"), 15, "controller.R", "positive definite");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  R: [1, 1]\n"), 15, "controller.R", "3x3 matrix");
  expect_scenario_error(lqr("  K: [[1, 2, 3, 4, 5, 6], [1, 2, 3]]\n"), 14, "controller.K", "three rows");
  expect_scenario_error(lqr("  K: [[1,2,3,4,5,6],[1,2,3,4,5,6],[1,2,3,4,5]]\n"), 14, "controller.K[2]", "list of 6");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  Kp: [1, 1, 1]\n"), 15, "controller.Kp", "P-D only");
  expect_scenario_error(lqr("  R: [1, 1, 1]\n"), 13, "controller.Q", "required key is missing");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  orbits: 0\n"), 15, "controller.orbits", "whole number");
  expect_scenario_error(edit(pd, "  type: none\n  Q: [1, 1, 1, 1, 1, 1]\n"), 14, "controller.Q", "type none");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 100\nconventions: matlab"), 17, "conventions", "not one of");
  expect_scenario_error(edit(pd, "  type: lqr\n  Q: [1, 1, 1, 1, 1, 1]\n  R: [2, 2, 2]\n") + "conventions: thesis\n", 15,
               "controller.R", "R = identity");
  // a design that cannot exist: no weight on the attitude and none on the rates of an unstable
  // axis is undetectable -> the Riccati error, reported at the controller section
  // the scale of Q against R (Q = 1e300 I was "not detectable", 1e8 I ended in bad_alloc)
  expect_scenario_error(lqr("  Q: [1.0e300, 1.0e300, 1.0e300, 1.0e300, 1.0e300, 1.0e300]\n"), 14, "controller.Q",
               "its largest weight 1e+300 is 1e+300 times R's smallest eigenvalue 1, more than 1e6");
  expect_scenario_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  R: [1.0e-8, 1, 1]\n"), 14, "controller.Q",
               "lower Q or raise R");
  expect_scenario_error(lqr("  Q: [1.0e-20, 0, 0, 1.0e-20, 0, 0]\n"), 14, "controller.Q",
               "less than 1e-15: the Riccati solver cannot tell it from zero; raise Q or lower R");
  EXPECT_NO_THROW((void)parse_scenario(
      lqr("  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]\n  R: [1.0e-6, 1.0e-6, 1.0e-6]\n"), "s.yaml"));
  test::expect_error([&] { (void)parse_scenario(lqr("  Q: [0, 0, 0, 0, 0, 0]\n"), "s.yaml"); },
                     "s.yaml:13: controller:");
}

// The elements' angles are degrees in the file: the initial state's orbit normal is
// (sin i sin RAAN, -sin i cos RAAN, cos i) and its position direction that of the argument of
// latitude u = argp + nu (the textbook rotation 3-1-3, Vallado eq. 2-84), to 1e-12 (rounding of
// the state's 7000 km and 7.5 km/s). A degree read as a radian (the mutation check's slip on
// raan_deg) moves them by far more.
TEST(Scenario, ElementAnglesAreDegrees) {
  const double i = 51.6, O = 30.0, w = 40.0, nu = 50.0, d = M_PI / 180.0;
  const std::string el = "  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}";
  const sim::Scenario sc =
      parse_scenario(
          edit(el,
               "  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6, raan_deg: 30, argp_deg: 40, nu_deg: 50}"),
          "s.yaml")
          .scenario;
  const Eigen::Vector3d h = sc.orbit0.r_eci_m.cross(sc.orbit0.v_eci_mps).normalized();
  const Eigen::Vector3d h_want(std::sin(i * d) * std::sin(O * d), -std::sin(i * d) * std::cos(O * d),
                               std::cos(i * d));
  EXPECT_LT((h - h_want).norm(), 1e-12) << h.transpose();
  const double u = (w + nu) * d;
  const Eigen::Vector3d r_want(
      std::cos(O * d) * std::cos(u) - std::sin(O * d) * std::sin(u) * std::cos(i * d),
      std::sin(O * d) * std::cos(u) + std::cos(O * d) * std::sin(u) * std::cos(i * d),
      std::sin(u) * std::sin(i * d));
  EXPECT_LT((sc.orbit0.r_eci_m.normalized() - r_want).norm(), 1e-12) << sc.orbit0.r_eci_m.transpose();
}

// The physical checks of the API, reached through the file, each naming its key.
TEST(Scenario, OrbitPropagation) {
  const std::string el = "  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}";
  EXPECT_EQ(parse_scenario(kGood, "s.yaml").scenario.orbit_propagation, sim::OrbitPropagation::numerical);
  EXPECT_EQ(parse_scenario(edit(el, el + "\n  propagation: kepler"), "s.yaml").scenario.orbit_propagation,
            sim::OrbitPropagation::kepler);
  expect_scenario_error(edit(el, el + "\n  propagation: analytic"), 7, "orbit.propagation", "not one of");
  expect_scenario_error(edit(el, el + "\n  propagation: kepler\n  j2: true"), 7, "orbit.propagation", "J2");
}

TEST(Scenario, OutOfRangeValues) {
  expect_scenario_error(edit("e: 0.001", "e: 1.2"), 6, "orbit.elements", "e");
  expect_scenario_error(edit("a_km: 6764.44", "a_km: 6000"), 6, "orbit.elements", "perigee");
  expect_scenario_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1, 1, 2.5]"), 4, "spacecraft.inertia_kgm2",
               "triangle");
  expect_scenario_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]"), 4,
               "spacecraft.inertia_kgm2", "symmetric");
  expect_scenario_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1, -1.4, 0.6]"), 4,
               "spacecraft.inertia_kgm2", "positive definite");
  expect_scenario_error(edit("q_bo: [0, 0, 0, 1]", "q_bo: [0, 0, 0, 0]"), 10, "attitude.q_bo", "zero");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 0"), 16, "duration_s", "positive");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 100\nintegrator: {step_s: -1}"), 17, "integrator.step_s",
               "positive");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 100\noutput_step_s: .nan"), 17, "output_step_s",
               "finite");
}

// attitude.target_q_bo: a principal equilibrium given to 4 digits loads (the long axis y on the
// orbit normal, 90 deg about o1); one the gravity-gradient and gyroscopic torques cannot hold is
// an error naming the line, the key and the torque; a zero quaternion too.
TEST(Scenario, TargetAttitude) {
  const LoadedScenario ls =
      parse_scenario(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0.7071, 0, 0, 0.7071]"), "s.yaml");
  ASSERT_TRUE(ls.scenario.q_bo_target.has_value());
  EXPECT_NEAR(sim::equilibrium(ls.scenario).offset_rad, M_PI / 2, 1e-12);
  expect_scenario_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0.2, 0, 0, 0.98]"), 12,
               "attitude.target_q_bo", "not an equilibrium");
  expect_scenario_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0.2, 0, 0, 0.98]"), 12,
               "attitude.target_q_bo", "N m");
  expect_scenario_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0, 0, 0, 0]"), 12,
               "attitude.target_q_bo", "zero");
}

// controller.type periodic_lqr: loads and builds its controller; gain_step_s belongs to it only,
// and given gains K are refused.
TEST(Scenario, PeriodicLqr) {
  const std::string lqr = edit("  type: pd\n  Kp: [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: [5.0e-3, 5.0e-3, 5.0e-3]",
                               "  type: periodic_lqr\n  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]\n  gain_step_s: 20");
  const LoadedScenario ls = parse_scenario(lqr, "s.yaml");
  EXPECT_EQ(ls.controller->name(), "periodic-lqr");
  EXPECT_EQ(ls.design.gain_step_s, 20.0);
  std::string wrong = lqr;
  wrong.replace(wrong.find("periodic_lqr"), 12, "lqr");
  expect_scenario_error(wrong, 15, "controller.gain_step_s", "periodic_lqr only");
  std::string k = lqr;
  k.replace(k.find("  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]"), 38, "  K: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0]]");
  expect_scenario_error(k, 14, "controller.K", "no given K");
}

TEST(Scenario, MissingFileIsAnError) {
  test::expect_error([&] { (void)load_scenario("/nonexistent/s.yaml"); },
                     "/nonexistent/s.yaml: cannot open the scenario file");
}

TEST(Scenario, FolderIsNotAScenarioFile) {
  test::expect_error([&] { (void)load_scenario(test::source_path("examples")); },
                     "examples: is a folder, not a scenario file");
}

// yaml-cpp keeps a repeated key and answers with the first: the second value, valid or not,
// was never read. Every repetition is an error naming both lines, at any depth, in block and
// flow style; a list or mapping as a key is an error, not yaml-cpp's "bad conversion"; a node
// used twice through an alias is no repetition.
TEST(Scenario, DuplicateAndNonScalarKeys) {
  expect_scenario_error(edit("duration_s: 100", "duration_s: 100\nduration_s: long"), 17, "duration_s",
               "given twice, on line 16 and on line 17");
  expect_scenario_error(
      edit("  inertia_kgm2: [1, 1.4, 0.6]", "  inertia_kgm2: [1, 1.4, 0.6]\n  inertia_kgm2: [1, 1, 3]"), 5,
      "spacecraft.inertia_kgm2", "given twice, on line 4 and on line 5");
  expect_scenario_error(edit("{a_km: 6764.44, e: 0.001, i_deg: 51.6}", "{a_km: 6764.44, e: 0.001, i_deg: 51.6, e: 2}"),
               6, "orbit.elements.e", "given twice, on line 6 and on line 6");
  expect_scenario_error(edit("name: t", "name: t\n? [a, b]\n: 1"), 2, "(top level)",
               "a key must be a plain name, not a list");
  expect_scenario_error(edit("  model: thesis-b1", "  model: thesis-b1\n  {a: 1}: 2"), 9, "field",
               "a key must be a plain name, not a mapping");
  EXPECT_NO_THROW((void)parse_scenario(edit("  Kp: [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: [5.0e-3, 5.0e-3, 5.0e-3]",
                                            "  Kp: &g [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: *g"),
                                       "s.yaml"));
  test::expect_error(
      [&] { (void)parse_requirements("floquet_radius_max: 0.5\nfloquet_radius_max: 2\n", "r.yaml"); },
      "r.yaml:2: floquet_radius_max: given twice, on line 1 and on line 2");
}

// The name names the run's files and folders (the report's case folder) and goes into JSON:
// refused up front unless short, valid UTF-8 without control characters or path separators
// (a 300-character name failed only after the whole run, ".." wrote into the report's root,
// invalid UTF-8 failed in the JSON writer after the run).
TEST(Scenario, NamesAreCheckedUpFront) {
  // (\xff in a double-quoted YAML string is U+00FF, valid; the raw byte 0xFF is not)
  EXPECT_EQ(parse_scenario(edit("name: t", "name: \"a\\xffb\""), "s.yaml").scenario.name,
            "a\xC3\xBF"
            "b");
  expect_scenario_error(edit("name: t",
                    "name: a\xff"
                    "b"),
               1, "name", "is not valid UTF-8, 0xFF at byte 2");
  expect_scenario_error(edit("name: t", "name: \"a\\x01b\""), 1, "name", "has a control character, 0x01 at byte 2");
  expect_scenario_error(edit("name: t", "name: " + std::string(101, 'x')), 1, "name",
               "is 101 bytes long, more than the limit of 100");
  expect_scenario_error(edit("name: t", "name: \"..\""), 1, "name", "'..' starts with '.'");
  expect_scenario_error(edit("name: t", "name: ../up"), 1, "name", "has a path separator");
  expect_scenario_error(edit("name: t", "name: a\\b"), 1, "name", "has a path separator");
  expect_scenario_error(edit("name: t", "name: \"\""), 1, "name", "is empty");
  EXPECT_NO_THROW((void)parse_scenario(edit("name: t", "name: " + std::string(100, 'x')), "s.yaml"));
  EXPECT_NO_THROW((void)parse_scenario(edit("name: t", "name: \"\xC3\x98rsted it's $(x)\""), "s.yaml"));
  // a UTF-16 surrogate, not a character
  test::expect_error([&] { check_scenario_name("\xED\xA0\x80"); },
                     "name: is not valid UTF-8, 0xA0 at byte 2");
}

// write_results through the API: a name the JSON writer cannot take (invalid UTF-8 failed in it
// after the history was written and left .history.csv.tmp and .summary.json.tmp) and an output
// folder that is a file are refused before anything is written.
TEST(Results, RefusedBeforeAnythingIsWritten) {
  LoadedScenario ls = parse_scenario(kGood, "s.yaml");
  sim::Result r;
  r.history.resize(2);
  r.history[1].t_s = 1.0;
  sim::summarise_history(r);
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "results_refused";
  std::filesystem::remove_all(dir);
  ls.scenario.name =
      "a\xff"
      "b";
  test::expect_error([&] { write_results(dir.string(), ls.scenario, r, "pd"); },
                     "name: is not valid UTF-8, 0xFF at byte 2");
  EXPECT_FALSE(std::filesystem::exists(dir));
  ls.scenario.name = "t";
  std::ofstream(dir.string()) << "a file";
  test::expect_error([&] { write_results(dir.string(), ls.scenario, r, "pd"); },
                     "results_refused: exists and is not a folder");
  std::filesystem::remove(dir);
  write_results(dir.string(), ls.scenario, r, "pd");
  EXPECT_TRUE(std::filesystem::exists(dir / "history.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / ".history.csv.tmp"));
  std::filesystem::remove_all(dir);
}

// Every column of history.csv holds the quantity its header names, in the header's unit: one
// sample whose every value is distinct, written and read back by name. The reference is the
// sample itself (a column swapped, or the quaternion written scalar first, fails); %.10g keeps
// 10 significant digits, so each value is compared to 1e-9 relative.
TEST(Results, HistoryColumnsCarryTheirValues) {
  sim::Result r;
  sim::Sample x;
  int k = 0;
  auto next = [&k] { return 0.1 + 0.0137 * ++k; };  // distinct, none a multiple of another's unit
  auto vec = [&] {
    const double a = next(), b = next(), c = next();
    return Eigen::Vector3d(a, b, c);
  };
  x.t_s = 12.5;
  x.q_bo = Quaternion(0.1, -0.2, 0.3, std::sqrt(1.0 - 0.14));
  x.euler123_rad = vec(), x.w_bo_radps = vec(), x.w_bi_radps = vec();
  x.B_body_T = 1e-6 * vec(), x.B_orbit_T = 1e-6 * vec();
  x.M_cmd_Am2 = vec(), x.M_applied_Am2 = vec(), x.torque_gg_Nm = vec(), x.torque_mag_Nm = vec();
  x.pointing_error_rad = next(), x.body_error_rad = next();
  x.torque_residual_Nm = vec(), x.torque_drag_Nm = vec(), x.torque_srp_Nm = vec();
  x.density_kgpm3 = next(), x.sun_fraction = next();
  x.mode = 3;
  x.B_measured_body_T = 1e-6 * vec(), x.duty = vec(), x.coil_power_W = next();
  x.B_measurement_error_T = 1e-6 * vec();
  r.history.push_back(x);
  std::ostringstream o;
  write_history_csv(o, r);
  std::istringstream in(o.str());
  std::string head, row;
  std::getline(in, head), std::getline(in, row);
  std::map<std::string, double> v;
  std::istringstream hs(head), rs(row);
  for (std::string h, c; std::getline(hs, h, ',') && std::getline(rs, c, ',');) v[h] = std::stod(c);
  const double deg = 180.0 / M_PI;
  std::vector<std::pair<std::string, double>> want = {{"t_s", x.t_s},
                                                      {"q1_bo", 0.1},
                                                      {"q2_bo", -0.2},
                                                      {"q3_bo", 0.3},
                                                      {"q4_bo", std::sqrt(1.0 - 0.14)},
                                                      {"pointing_error_deg", x.pointing_error_rad * deg},
                                                      {"body_axes_error_deg", x.body_error_rad * deg},
                                                      {"density_kgpm3", x.density_kgpm3},
                                                      {"sun_fraction", x.sun_fraction},
                                                      {"mode", 3.0},
                                                      {"coil_power_W", x.coil_power_W}};
  auto add3 = [&](const std::string& pre, const std::string& post, const Eigen::Vector3d& a, double scale) {
    for (int i = 0; i < 3; ++i) want.emplace_back(pre + std::to_string(i + 1) + post, a[i] * scale);
  };
  want.emplace_back("roll_deg", x.euler123_rad[0] * deg),
      want.emplace_back("pitch_deg", x.euler123_rad[1] * deg);
  want.emplace_back("yaw_deg", x.euler123_rad[2] * deg);
  add3("w", "_bo_radps", x.w_bo_radps, 1.0), add3("w", "_bi_radps", x.w_bi_radps, 1.0);
  add3("B", "_body_nT", x.B_body_T, 1e9), add3("B", "_orbit_nT", x.B_orbit_T, 1e9);
  add3("M", "_cmd_Am2", x.M_cmd_Am2, 1.0), add3("M", "_Am2", x.M_applied_Am2, 1.0);
  add3("g", "_gg_Nm", x.torque_gg_Nm, 1.0), add3("g", "_mag_Nm", x.torque_mag_Nm, 1.0);
  add3("g", "_residual_Nm", x.torque_residual_Nm, 1.0), add3("g", "_drag_Nm", x.torque_drag_Nm, 1.0);
  add3("g", "_srp_Nm", x.torque_srp_Nm, 1.0);
  add3("Bm", "_body_nT", x.B_measured_body_T, 1e9), add3("duty", "", x.duty, 1.0);
  add3("dBm", "_nT", x.B_measurement_error_T, 1e9);
  EXPECT_EQ(v.size(), want.size()) << head;  // every column is one of these, none twice
  for (const auto& [name, value] : want) {
    ASSERT_TRUE(v.count(name)) << "no column " << name << " in " << head;
    EXPECT_NEAR(v[name], value, 1e-9 * std::abs(value)) << name;
  }
}

// The work a run asks for is bounded (sim/simulator.hpp): refused at the key to change, saying
// how much was asked and the limit (controller.sample_period_s: 1e-300 hung; output_step_s:
// 1e-6 over a long run ended in std::bad_alloc).
TEST(Scenario, WorkIsBounded) {
  expect_scenario_error(edit("duration_s: 100", "duration_s: 1.0e9\noutput_step_s: 1.0e-6"), 17, "output_step_s",
               "asks for 1e+15 history samples, more than the limit of 1e7");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 1.0e9"), 16, "duration_s",
               "asks for 1e+08 history samples, more than the limit of 1e7");
  expect_scenario_error(
      edit("  Kd: [5.0e-3, 5.0e-3, 5.0e-3]", "  Kd: [5.0e-3, 5.0e-3, 5.0e-3]\n  sample_period_s: 1.0e-300"),
      16, "controller.sample_period_s", "asks for 1e+302 controller samples");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 1000\nintegrator: {method: rk4, step_s: 1.0e-7}"), 17,
               "integrator.step_s", "asks for 1e+10 steps, more than the limit of 1e9");
  expect_scenario_error(
      edit("duration_s: 100", "duration_s: 1.0e11\noutput_step_s: 1.0e5\nintegrator: {max_step_s: 1}"), 18,
      "integrator.max_step_s", "asks for at least 1e+11 steps of at most 1 s (max_step_s)");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 1.0e13\noutput_step_s: 1.0e7"), 16, "duration_s",
               "asks for at least 1.66667e+11 steps of at most 60 s");
  const std::string periodic =
      edit("  type: pd\n  Kp: [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: [5.0e-3, 5.0e-3, 5.0e-3]",
           "  type: periodic_lqr\n  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]\n  gain_step_s: 1.0e-300");
  expect_scenario_error(periodic, 15, "controller.gain_step_s", "gain table nodes, more than the limit of 1e6");
}

// Diagnoses that named the wrong thing: a huge RK4 step and an orbit of e = 0.99 were blamed on
// the field model's range (no file, line or word of the step or the orbit); inertias of 1e+-300
// and quaternion components of 1e200 passed and failed the run as "diverged" or "not finite".
TEST(Scenario, MagnitudesAreCheckedWithTheKeyToChange) {
  expect_scenario_error(edit("duration_s: 100", "duration_s: 20000\nintegrator: {method: rk4, step_s: 1000}"), 17,
               "integrator.step_s", "an RK4 step of 1000 s cannot follow the orbit (period 5536");
  expect_scenario_error(edit("duration_s: 100", "duration_s: 20000\nintegrator: {method: rk4, step_s: 1000}"), 17,
               "integrator.step_s", "at most period / 50 = 110.7");
  expect_scenario_error(edit("a_km: 6764.44, e: 0.001", "a_km: 700000, e: 0.99"), 6, "orbit.elements",
               "the apogee radius 1.393e+06 km (a 700000 km, e 0.99, perigee altitude 621.863 km) is beyond "
               "the range");
  expect_scenario_error(edit("a_km: 6764.44, e: 0.001", "a_km: 700000, e: 0.99"), 6, "orbit.elements",
               "lower e or a_km, or set field.extrapolate: true");
  expect_scenario_error(edit("  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}",
                    "  state: {r_km: [7000, 0, 0], v_kmps: [0, 10.5, 0]}"),
               6, "orbit.state", "the apogee radius");
  std::string far = edit("a_km: 6764.44, e: 0.001", "a_km: 700000, e: 0.99");
  far.replace(far.find("  model: thesis-b1"), 18, "  model: thesis-b1\n  extrapolate: true");
  EXPECT_NO_THROW((void)parse_scenario(far, "s.yaml"));
  expect_scenario_error(edit("duration_s: 100", "duration_s: 3.2e8\noutput_step_s: 1000"), 16, "duration_s",
               "the run ends in 2009.7");
  // the thesis's conventions fly a dipole fixed at the epoch: no span to leave
  EXPECT_NO_THROW((void)parse_scenario(
      edit("duration_s: 100", "duration_s: 3.2e8\noutput_step_s: 1000\nconventions: thesis"), "s.yaml"));
  expect_scenario_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1.0e300, 1.4e300, 0.6e300]"), 4,
               "spacecraft.inertia_kgm2", "a moment of 1.4e+300 kg m^2 is outside 1e-9..1e12 kg m^2");
  expect_scenario_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1.0e-300, 1.4e-300, 0.6e-300]"), 4,
               "spacecraft.inertia_kgm2", "(check the unit: kg m^2)");
  expect_scenario_error(edit("q_bo: [0, 0, 0, 1]", "q_bo: [1.0e200, 0, 0, 1.0e200]"), 10, "attitude.q_bo",
               "a component of 1e+200: give a unit quaternion");
  expect_scenario_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0, 0, 1.0e200, 0]"), 12,
               "attitude.target_q_bo", "a component of 1e+200");
}

// Numbers as YAML reads them: a subnormal is a number, hexadecimal is not.
TEST(Scenario, NumberForms) {
  EXPECT_NO_THROW((void)parse_scenario(
      edit("duration_s: 100", "duration_s: 100\nsettling: {angle_deg: 1, hold_s: 1.0e-320}"), "s.yaml"));
  expect_scenario_error(edit("duration_s: 100", "duration_s: 0x10"), 16, "duration_s", "'0x10' is not a number");
}

// Found by fuzzing (docs/robustness.md, fuzz/regressions/scenario/): the built-in default model
// was looked up for the epoch even where field.model names one, so an epoch no built-in covers
// was refused, with a message that named neither the file nor the key, and told the user to
// name a coefficient file when one was named.
TEST(Scenario, DefaultModelOnlyWhereNoneIsNamed) {
  const auto in_2015 = [](const std::string& from, const std::string& to) {
    std::string t = edit("epoch: 1999-07-27T02:51:34.6", "epoch: 2015-03-01T00:00:00");
    return t.replace(t.find(from), from.size(), to);
  };
  const LoadedScenario ls =
      parse_scenario(in_2015("  model: thesis-b1", "  model: thesis-b1\n  extrapolate: true"), "s.yaml");
  EXPECT_EQ(ls.scenario.field.model->name(), "thesis-b1");
  // none named: the default, IGRF-14 (WMM-2025 does not reach back to 2015)
  const LoadedScenario dflt = parse_scenario(in_2015("field:\n  model: thesis-b1\n", ""), "s.yaml");
  EXPECT_EQ(dflt.scenario.field.model->name(), "igrf-14");
  // and where no built-in applies, the error asks for a file, at the epoch's line
  std::string t2031 = edit("epoch: 1999-07-27T02:51:34.6", "epoch: 2031-03-01T00:00:00");
  t2031.replace(t2031.find("field:\n  model: thesis-b1\n"), 26, "");
  expect_scenario_error(t2031, 2, "field.model", "not given, and no built-in field model covers 2031.16");
  expect_scenario_error(edit("  model: thesis-b1", "  model: ''"), 8, "field.model", "is empty");
}

}  // namespace
}  // namespace magadcs::io
