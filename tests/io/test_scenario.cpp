// Scenario files: every example loads; every kind of bad input is an error naming the file,
// the line and the key path.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "magadcs/error.hpp"
#include "magadcs/io/scenario.hpp"
#include "support.hpp"

namespace magadcs::io {
namespace {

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
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

void expect_error(const std::string& text, int line, const std::string& key, const std::string& cause) {
  try {
    (void)parse_scenario(text, "s.yaml");
    ADD_FAILURE() << "no error for " << key;
  } catch (const Error& e) {
    const std::string m = e.what();
    const std::string where = "s.yaml:" + std::to_string(line) + ": " + key;
    EXPECT_NE(m.find(where), std::string::npos) << "want '" << where << "' in: " << m;
    EXPECT_NE(m.find(cause), std::string::npos) << "want '" << cause << "' in: " << m;
  }
}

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
  expect_error(edit("name: t", "name: t\ncolour: red"), 2, "colour", "unknown key");
  expect_error(edit("  inertia_kgm2:", "  inertia_kg:"), 4, "spacecraft.inertia_kg", "unknown key");
  expect_error(edit("duration_s: 100", "duration_s: long"), 16, "duration_s", "'long' is not a number");
  expect_error(edit("  q_bo: [0, 0, 0, 1]", "  q_bo: [0, 0, 1]"), 10, "attitude.q_bo", "list of 4 numbers");
  expect_error(edit("  type: pd", "  type: lqg"), 13, "controller.type", "'lqg' is not one of");
  expect_error(edit("  Kd: [5.0e-3, 5.0e-3, 5.0e-3]\n", ""), 13, "controller.Kd", "required key is missing");
  expect_error(edit("epoch: 1999-07-27T02:51:34.6\n", ""), 1, "epoch", "required key is missing");
  expect_error(edit("epoch: 1999-07-27T02:51:34.6", "epoch: 1999-13-27"), 2, "epoch", "month");
  expect_error(edit("  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}", "  elements: 5"), 6,
               "orbit.elements", "mapping");
  expect_error(edit("  model: thesis-b1", "  model: igrf-99"), 8, "field", "unknown field model");
  expect_error(edit("  model: thesis-b1", "  model: thesis-b1\n  degree: 11"), 9, "field.degree",
               "exceeds the degree 10");
  expect_error(edit("duration_s: 100", "duration_s: 100\nduration_orbits: 2"), 1, "duration_s", "either");
  try {
    (void)parse_scenario("a: [1, 2", "s.yaml");
    ADD_FAILURE() << "no error for broken YAML";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:1: not valid YAML"), std::string::npos) << e.what();
  }
}

// The LQR section: weights of the wrong size or not (semi-)definite, gains of the wrong shape,
// keys of the other law, and the thesis conventions' fixed choices.
TEST(Scenario, LqrControllerErrors) {
  const std::string pd = "  type: pd\n  Kp: [1.0e-4, 1.0e-4, 1.0e-4]\n  Kd: [5.0e-3, 5.0e-3, 5.0e-3]\n";
  auto lqr = [&](const std::string& body) { return edit(pd, "  type: lqr\n" + body); };
  EXPECT_NO_THROW((void)parse_scenario(lqr("  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]\n"), "s.yaml"));
  expect_error(lqr("  Q: [1, 1, 1]\n"), 14, "controller.Q", "6x6");
  expect_error(lqr("  Q: [1, 1, 1, 1, 1, -1]\n"), 14, "controller.Q", "positive semi-definite");
  expect_error(lqr("  Q: [[1,0,0,0,0,0],[1,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]\n"),
               14, "controller.Q", "symmetric");
  expect_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  R: [1, 0, 1]\n"), 15, "controller.R", "positive definite");
  expect_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  R: [1, 1]\n"), 15, "controller.R", "3x3 matrix");
  expect_error(lqr("  K: [[1, 2, 3, 4, 5, 6], [1, 2, 3]]\n"), 14, "controller.K", "three rows");
  expect_error(lqr("  K: [[1,2,3,4,5,6],[1,2,3,4,5,6],[1,2,3,4,5]]\n"), 14, "controller.K[2]", "list of 6");
  expect_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  Kp: [1, 1, 1]\n"), 15, "controller.Kp", "P-D only");
  expect_error(lqr("  R: [1, 1, 1]\n"), 13, "controller.Q", "required key is missing");
  expect_error(lqr("  Q: [1, 1, 1, 1, 1, 1]\n  orbits: 0\n"), 15, "controller.orbits", "whole number");
  expect_error(edit(pd, "  type: none\n  Q: [1, 1, 1, 1, 1, 1]\n"), 14, "controller.Q", "type none");
  expect_error(edit("duration_s: 100", "duration_s: 100\nconventions: matlab"), 17, "conventions", "not one of");
  expect_error(edit(pd, "  type: lqr\n  Q: [1, 1, 1, 1, 1, 1]\n  R: [2, 2, 2]\n") + "conventions: thesis\n", 15,
               "controller.R", "R = identity");
  // a design that cannot exist: no weight on the attitude and none on the rates of an unstable
  // axis is undetectable -> the Riccati error, reported at the controller section
  try {
    (void)parse_scenario(lqr("  Q: [0, 0, 0, 0, 0, 0]\n"), "s.yaml");
    ADD_FAILURE() << "no error for an undetectable design";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:13: controller:"), std::string::npos) << e.what();
  }
}

// The physical checks of the API, reached through the file, each naming its key.
TEST(Scenario, OrbitPropagation) {
  const std::string el = "  elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}";
  EXPECT_EQ(parse_scenario(kGood, "s.yaml").scenario.orbit_propagation, sim::OrbitPropagation::numerical);
  EXPECT_EQ(parse_scenario(edit(el, el + "\n  propagation: kepler"), "s.yaml").scenario.orbit_propagation,
            sim::OrbitPropagation::kepler);
  expect_error(edit(el, el + "\n  propagation: analytic"), 7, "orbit.propagation", "not one of");
  expect_error(edit(el, el + "\n  propagation: kepler\n  j2: true"), 7, "orbit.propagation", "J2");
}

TEST(Scenario, OutOfRangeValues) {
  expect_error(edit("e: 0.001", "e: 1.2"), 6, "orbit.elements", "e");
  expect_error(edit("a_km: 6764.44", "a_km: 6000"), 6, "orbit.elements", "perigee");
  expect_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1, 1, 2.5]"), 4, "spacecraft.inertia_kgm2",
               "triangle");
  expect_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]"), 4,
               "spacecraft.inertia_kgm2", "symmetric");
  expect_error(edit("inertia_kgm2: [1, 1.4, 0.6]", "inertia_kgm2: [1, -1.4, 0.6]"), 4,
               "spacecraft.inertia_kgm2", "positive definite");
  expect_error(edit("q_bo: [0, 0, 0, 1]", "q_bo: [0, 0, 0, 0]"), 10, "attitude.q_bo", "zero");
  expect_error(edit("duration_s: 100", "duration_s: 0"), 16, "duration_s", "positive");
  expect_error(edit("duration_s: 100", "duration_s: 100\nintegrator: {step_s: -1}"), 17, "integrator.step_s",
               "positive");
  expect_error(edit("duration_s: 100", "duration_s: 100\noutput_step_s: .nan"), 17, "output_step_s",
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
  expect_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0.2, 0, 0, 0.98]"), 12,
               "attitude.target_q_bo", "not an equilibrium");
  expect_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0.2, 0, 0, 0.98]"), 12,
               "attitude.target_q_bo", "N m");
  expect_error(edit("  w_radps: [0, 0, 0]", "  w_radps: [0, 0, 0]\n  target_q_bo: [0, 0, 0, 0]"), 12,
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
  expect_error(wrong, 15, "controller.gain_step_s", "periodic_lqr only");
  std::string k = lqr;
  k.replace(k.find("  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]"), 38, "  K: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0]]");
  expect_error(k, 14, "controller.K", "no given K");
}

TEST(Scenario, MissingFileIsAnError) { EXPECT_THROW((void)load_scenario("/nonexistent/s.yaml"), Error); }

}  // namespace
}  // namespace magadcs::io
