// The nonlinear simulator against an independent implementation: tests/sim/reference_dop853.py
// (numpy/scipy, Hamilton quaternions, DOP853 at rtol 1e-12) on the thesis's sec. 6.2 cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

// Two orbits of each case (the reference costs ~2 s an orbit in Python); both integrators at
// tight tolerance, so the attitudes agree to 1e-7 rad (the angle of R_mag^T R_ref) and the
// rates to 1e-9 rad/s: far below the 0.1 deg scale on which the thesis's figures 6.1-6.2 show
// the linear and nonlinear motions part.
void compare_with_scipy(const std::string& example) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import scipy' 2>/dev/null"), 0)
      << "python3-scipy is missing: tools/bootstrap.sh installs it";
  assemble::LoadedScenario ls = assemble::load_scenario(test::source_path("examples/thesis/" + example));
  Scenario& sc = ls.scenario;
  sc.integrator.method = Integrator::rkf78;
  sc.integrator.rtol = 1e-13;
  sc.integrator.atol = 1e-15;
  sc.duration_s = 2 * 5536.0;
  sc.output_step_s = 300.0;
  const Result r = simulate(sc, *ls.controller);

  nlohmann::json in;
  in["inertia"] = {{sc.spacecraft.inertia.matrix()(0, 0), sc.spacecraft.inertia.matrix()(0, 1),
                    sc.spacecraft.inertia.matrix()(0, 2)},
                   {sc.spacecraft.inertia.matrix()(1, 0), sc.spacecraft.inertia.matrix()(1, 1),
                    sc.spacecraft.inertia.matrix()(1, 2)},
                   {sc.spacecraft.inertia.matrix()(2, 0), sc.spacecraft.inertia.matrix()(2, 1),
                    sc.spacecraft.inertia.matrix()(2, 2)}};
  in["mu"] = sc.mu;
  in["r0"] = {sc.orbit0.r_eci_m.x(), sc.orbit0.r_eci_m.y(), sc.orbit0.r_eci_m.z()};
  in["v0"] = {sc.orbit0.v_eci_mps.x(), sc.orbit0.v_eci_mps.y(), sc.orbit0.v_eci_mps.z()};
  const Eigen::Vector4d q = sc.q_bo0.coeffs();
  in["q_bo0"] = {q[0], q[1], q[2], q[3]};
  ASSERT_EQ(sc.w0_frame, RateFrame::body_inertial);
  in["w_bi0"] = {sc.w0_radps.x(), sc.w0_radps.y(), sc.w0_radps.z()};
  std::vector<double> times;
  for (const auto& s : r.history) times.push_back(s.t_s);
  in["times"] = times;
  const std::string dir = testing::TempDir();
  const std::string fin = dir + "/magadcs_ref_in_" + example + ".json";  // per case: ctest runs them in parallel
  const std::string fout = dir + "/magadcs_ref_out_" + example + ".json";
  std::ofstream(fin) << in.dump();
  const std::string cmd = "/usr/bin/python3 '" + test::source_path("tests/sim/reference_dop853.py") +
                          "' < '" + fin + "' > '" + fout + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json out = nlohmann::json::parse(std::ifstream(fout));
  ASSERT_EQ(out["R_bo"].size(), r.history.size());
  double worst_angle = 0.0, worst_rate = 0.0, max_error = 0.0;
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    Eigen::Matrix3d Rref;
    for (int i = 0; i < 9; ++i)
      Rref(i / 3, i % 3) = out["R_bo"][k][static_cast<std::size_t>(i)].get<double>();
    const Eigen::Matrix3d D = r.history[k].q_bo.matrix().transpose() * Rref;
    worst_angle = std::max(worst_angle, Quaternion::from_matrix(D).angle_rad());
    Eigen::Vector3d w;
    for (int i = 0; i < 3; ++i) w[i] = out["w_bi"][k][static_cast<std::size_t>(i)].get<double>();
    worst_rate = std::max(worst_rate, (w - r.history[k].w_bi_radps).norm());
    max_error = std::max(max_error, r.history[k].pointing_error_rad);
  }
  EXPECT_LT(worst_angle, 1e-7) << example;
  EXPECT_LT(worst_rate, 1e-9) << example;
  std::cout << "[ measured ] " << example << " vs scipy DOP853, 2 orbits: attitude " << worst_angle
            << " rad, rate " << worst_rate << " rad/s; largest pointing error " << max_error * 180 / M_PI
            << " deg\n";
}

TEST(ScipyReference, Thesis62NoControl14deg) { compare_with_scipy("6_2_no_control_14deg.yaml"); }
TEST(ScipyReference, Thesis62NoControl6deg) { compare_with_scipy("6_2_no_control_6deg.yaml"); }

}  // namespace
}  // namespace magadcs::sim
