// The periodic Riccati solver (control/periodic_riccati.hpp) against independent truth: a
// rotated LTI system whose periodic solution is the rotated CARE solution (scipy's), a
// manufactured closed-form solution, a scipy DOP853 integration of the Riccati ODE, and on the
// attitude models the Floquet multipliers of F - G(t) K(t) by control::floquet_general; every
// rejected input.
//
// Tolerances (relative, Frobenius norm unless said):
//  - 1e-8 against exact solutions (rotated system, manufactured solution): the solver's own
//    error budget at the default options.tolerance 1e-10 is the a-priori RK4 figure (<= 1e-10)
//    plus the Hermite interpolation error (bounded a priori by 1e-10 and measured at every
//    interval's midpoint, ~1e-12 here) amplified by at most the conditioning of the map from the
//    interval maps to P (a few units for these well-damped loops); 1e-8 leaves two orders for
//    the looseness of the a-priori bounds, while a wrong sign or a transposed term in the
//    Hamiltonian is off by O(1) (tried: +Q for -Q in the Hamiltonian fails all 8 tests).
//  - 1e-8 against scipy's DOP853 (rtol 1e-12): the reference's own error is ~1e-11 (its dense
//    output, rtol 1e-12 over 7 periods of contraction), so the same 1e-8 holds with the same
//    margin.
//  - Floquet multipliers, solver against floquet_general (RK4 with its automatic step, 1e-10
//    relative) on the interpolated gain: 1e-6 relative to the largest |mu|; the gain between
//    nodes carries the Hermite error of P (~1e-10) into the closed loop, and the multipliers of a
//    non-normal monodromy move by up to its eigenvector condition times that.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "magadcs/design/design.hpp"
#include "magadcs/design/floquet.hpp"
#include "magadcs/design/linear_model.hpp"
#include "magadcs/design/periodic_riccati.hpp"
#include "magadcs/design/riccati.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/json_matrix.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

using Eigen::MatrixXd;
using Fn = std::function<MatrixXd(double)>;

constexpr double kExactRelTol = 1e-8;
constexpr double kScipyRelTol = 1e-8;
constexpr double kMultiplierRelTol = 1e-6;
constexpr double kDeg = M_PI / 180.0;

bool have_scipy() { return std::system("/usr/bin/python3 -c 'import scipy' >/dev/null 2>&1") == 0; }

#define MAGADCS_REQUIRE_SCIPY()                                                                 \
  do {                                                                                          \
    if (!have_scipy())                                                                          \
      GTEST_SKIP() << "/usr/bin/python3 with scipy is missing: tools/bootstrap.sh installs it"; \
  } while (0)

// Runs the reference script with `mode`, feeding it `input` (JSON) on stdin through a file.
nlohmann::json reference(const std::string& mode, const nlohmann::json& input) {
  char path[] = "/tmp/magadcs_periodic_riccati_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) return {};
  FILE* f = fdopen(fd, "w");
  const std::string text = input.dump();
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  const std::string cmd = "/usr/bin/python3 '" +
                          test::source_path("tests/control/periodic_riccati_reference.py") + "' " + mode +
                          " < " + path;
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p != nullptr) {
    char buf[65536];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
    if (pclose(p) != 0) out.clear();
  }
  std::remove(path);
  return out.empty() ? nlohmann::json() : nlohmann::json::parse(out);
}


Eigen::Matrix2d rot(double th) {
  Eigen::Matrix2d R;
  R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  return R;
}

// The residual of eq. (1) at t with P and P-dot from the result (Hermite derivative not
// available: central difference of P_at with step d), relative to the terms' sizes.
double ode_residual(const PeriodicRiccatiResult& r, const Fn& A, const Fn& B, const MatrixXd& Q,
                    const MatrixXd& R, double t, double d) {
  const MatrixXd P = r.P_at(t), Pd = (r.P_at(t + d) - r.P_at(t - d)) / (2 * d);
  const MatrixXd At = A(t), Bt = B(t);
  const MatrixXd PSP = P * Bt * R.llt().solve(Bt.transpose() * P);
  const MatrixXd res = Pd + At.transpose() * P + P * At - PSP + Q;
  return res.norm() / ((At.transpose() * P).norm() + (P * At).norm() + PSP.norm() + Q.norm());
}

// ---- 1. the rotated LTI system --------------------------------------------------------------------
// x' = A0 x + B0 u, cost x^T Q x + u^T R u with Q = I, R = 1. With z = Rot(w t) x:
//   z' = Rot' x + Rot x' = (Rot A0 Rot^T + Rot' Rot^T) z + Rot B0 u,   Rot' Rot^T = w [0 -1; 1 0]
// and x^T Q x = z^T (Rot Q Rot^T) z = z^T z. The problem in z is the same problem in other
// coordinates, so its optimal cost-to-go is x^T P0 x = z^T (Rot P0 Rot^T) z: P_z(t) = Rot(wt) P0
// Rot(wt)^T, periodic with pi / w (B(t) with 2 pi / w = pi at w = 2), and the closed loop in z
// has the monodromy Rot(w T) exp((A0 - B0 K0) T) = exp((A0 - B0 K0) pi): multipliers
// exp(lambda_i pi). (Johansson, Kagstrom, Shiriaev & Varga, "Comparing one-shot and multi-shot
// methods for solving periodic Riccati differential equations", IFAC PSYCO 2007, use a test
// problem of this kind.)
struct Rotated {
  Eigen::Matrix2d A0 = (Eigen::Matrix2d() << 1.0, 0.5, 3.0, 5.0).finished();
  Eigen::Vector2d B0{3.0, 1.0};
  double w = 2.0;  // rad/s
  [[nodiscard]] double period() const { return 2.0 * M_PI / w; }
  [[nodiscard]] Fn A() const {
    return [*this](double t) -> MatrixXd {
      Eigen::Matrix2d J;
      J << 0, -w, w, 0;
      return rot(w * t) * A0 * rot(w * t).transpose() + J;
    };
  }
  [[nodiscard]] Fn B() const {
    return [*this](double t) -> MatrixXd { return rot(w * t) * B0; };
  }
};

TEST(PeriodicRiccati, RotatedSystemMatchesRotatedScipyCare) {
  MAGADCS_REQUIRE_SCIPY();
  const Rotated s;
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  const nlohmann::json ref = reference(
      "--care", {{"A", io::matrix_json(s.A0)}, {"B", io::matrix_json(MatrixXd(s.B0))}, {"Q", io::matrix_json(Q)}, {"R", io::matrix_json(R)}});
  ASSERT_TRUE(ref.contains("P")) << "periodic_riccati_reference.py --care failed";
  const MatrixXd P0 = io::matrix_from_json(ref.at("P"));

  const double t0 = 0.3;  // not a multiple of anything
  const auto start = std::chrono::steady_clock::now();
  const PeriodicRiccatiResult r = solve_periodic_riccati(s.A(), s.B(), Q, R, t0, s.period());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  auto exact = [&](double t) -> MatrixXd { return rot(s.w * t) * P0 * rot(s.w * t).transpose(); };
  double worst_node = 0.0, worst_between = 0.0, worst_K = 0.0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    worst_node = std::max(worst_node, (r.P[k] - exact(r.t_s[k])).norm() / P0.norm());
    worst_node = std::max(worst_node, (r.P_at(r.t_s[k]) - exact(r.t_s[k])).norm() / P0.norm());
  }
  // between nodes, over two periods before and after t0 (P_at takes t modulo the period)
  const MatrixXd K0 = s.B0.transpose() * P0;  // R = 1
  for (int i = 0; i <= 4000; ++i) {
    const double t = t0 - 2 * s.period() + 4 * s.period() * i / 4000.0 + 1e-4 * std::sin(i);
    worst_between = std::max(worst_between, (r.P_at(t) - exact(t)).norm() / P0.norm());
    // K_z(t) = R^-1 B(t)^T P_z(t) = K0 Rot(wt)^T
    worst_K = std::max(worst_K, (r.K_at(t) - K0 * rot(s.w * t).transpose()).norm() / K0.norm());
  }
  EXPECT_LT(worst_node, kExactRelTol);
  EXPECT_LT(worst_between, kExactRelTol);
  EXPECT_LT(worst_K, kExactRelTol);
  EXPECT_LT(r.residual, 1e-12);  // rounding of the doubling against the sweep
  EXPECT_LT(r.interpolation_error, 1e-10);
  EXPECT_LT((r.P.front() - r.P.back()).norm(), 1e-300);
  // multipliers exp(lambda_i pi), lambda_i the closed-loop eigenvalues of the LTI design
  const Eigen::VectorXcd lam = Eigen::EigenSolver<MatrixXd>(s.A0 - s.B0 * K0, false).eigenvalues();
  ASSERT_EQ(r.multipliers.size(), 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    const std::complex<double> mu = std::exp(lam(i) * s.period());
    EXPECT_LT((r.multipliers.array() - mu).abs().minCoeff(), kExactRelTol * std::abs(mu)) << mu;
  }
  std::cout << "[ measured ] rotated system: " << r.intervals << " intervals x " << r.substeps
            << " RK4 steps, max rel error at nodes " << worst_node << ", between nodes " << worst_between
            << ", K " << worst_K << ", residual " << r.residual << ", interpolation " << r.interpolation_error
            << ", doublings " << r.doublings << ", multipliers " << r.multipliers.transpose() << ", " << ms
            << " ms\n";
}

// ---- 2a. a manufactured closed-form solution --------------------------------------------------------
// Pick P(t) periodic SPD, B(t), Q > 0, R; set M = -P' + P S P - Q and A = P^-1 (M / 2 + Omega)
// with Omega skew. Then A^T P + P A = M, i.e. P solves eq. (1); and P is the stabilising
// solution: V = x^T P x decreases along x' = (A - S P) x at the rate x^T (P S P + Q) x > 0,
// so the closed loop is exponentially stable, and the stabilising solution is unique.
struct Manufactured {
  static Eigen::Matrix2d P(double t) {
    Eigen::Matrix2d p;
    p << 2.0 + std::sin(t), 0.3 * std::cos(2 * t), 0.3 * std::cos(2 * t), 1.0 + 0.5 * std::sin(t + 1.0);
    return p;
  }
  static Eigen::Matrix2d Pd(double t) {
    Eigen::Matrix2d p;
    p << std::cos(t), -0.6 * std::sin(2 * t), -0.6 * std::sin(2 * t), 0.5 * std::cos(t + 1.0);
    return p;
  }
  static MatrixXd B(double t) {
    MatrixXd b(2, 1);
    b << 0.5 + 0.2 * std::cos(t), 1.0 + 0.4 * std::sin(3 * t);
    return b;
  }
  static MatrixXd Q() { return (Eigen::Matrix2d() << 1.0, 0.2, 0.2, 0.5).finished(); }
  static MatrixXd R() { return MatrixXd::Constant(1, 1, 0.7); }
  static MatrixXd A(double t) {
    const MatrixXd Bt = B(t);
    const MatrixXd S = Bt * Bt.transpose() / 0.7;
    const MatrixXd M = -Pd(t) + P(t) * S * P(t) - Q();
    Eigen::Matrix2d Om;
    Om << 0, 0.8 + 0.3 * std::sin(t), -(0.8 + 0.3 * std::sin(t)), 0;
    return P(t).inverse() * (0.5 * M + Om);
  }
};

TEST(PeriodicRiccati, ManufacturedClosedFormSolution) {
  const PeriodicRiccatiResult r = solve_periodic_riccati(Manufactured::A, Manufactured::B, Manufactured::Q(),
                                                         Manufactured::R(), 0.0, 2 * M_PI);
  double worst = 0.0, worst_dot = 0.0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k)
    worst_dot = std::max(
        worst_dot, (r.P_dot[k] - Manufactured::Pd(r.t_s[k])).norm() / Manufactured::Pd(r.t_s[k]).norm());
  for (int i = 0; i <= 3000; ++i) {
    const double t = -1.0 + 8.0 * M_PI * i / 3000.0;
    worst = std::max(worst, (r.P_at(t) - Manufactured::P(t)).norm() / Manufactured::P(t).norm());
  }
  EXPECT_LT(worst, kExactRelTol);
  EXPECT_LT(worst_dot, kExactRelTol);  // P-dot at the nodes is eq. (1) at P: the same error budget
  EXPECT_LT(r.spectral_radius, 1.0);
  // the equation itself between nodes (central difference of the Hermite cubic, step 1e-4:
  // truncation ~1e-9, rounding ~1e-12)
  double worst_ode = 0.0;
  for (int i = 0; i < 200; ++i)
    worst_ode = std::max(worst_ode, ode_residual(r, Manufactured::A, Manufactured::B, Manufactured::Q(),
                                                 Manufactured::R(), 0.0313 * i, 1e-4));
  EXPECT_LT(worst_ode, 1e-7);
  std::cout << "[ measured ] manufactured solution: " << r.intervals << " x " << r.substeps
            << ", max rel error " << worst << ", P_dot " << worst_dot << ", ODE residual " << worst_ode
            << ", rho " << r.spectral_radius << "\n";
}

// ---- 2b. scipy: the Riccati ODE integrated backward until periodic ------------------------------------
TEST(PeriodicRiccati, TimeVaryingSystemMatchesScipyOde) {
  MAGADCS_REQUIRE_SCIPY();
  // the system of periodic_riccati_reference.py (A constant and unstable, B(t) time-varying)
  const Fn A = [](double) -> MatrixXd { return (Eigen::Matrix2d() << 0.1, 1.0, -1.0, 0.05).finished(); };
  const Fn B = [](double t) -> MatrixXd {
    return Eigen::Vector2d(0.3 * std::cos(t), 1.0 + 0.5 * std::sin(2 * t));
  };
  const MatrixXd Q = Eigen::Vector2d(1.0, 0.1).asDiagonal(), R = MatrixXd::Constant(1, 1, 0.5);
  std::vector<double> times;
  times.reserve(157);
  for (int i = 0; i < 157; ++i) times.push_back(0.04 * i + 0.001 * (i % 7));
  const nlohmann::json ref = reference("--periodic", {{"times", times}});
  ASSERT_TRUE(ref.contains("P")) << "periodic_riccati_reference.py --periodic failed";
  ASSERT_LT(ref.at("last_change").get<double>(), 1e-13) << "the reference did not become periodic";
  const PeriodicRiccatiResult r = solve_periodic_riccati(A, B, Q, R, 0.0, 2 * M_PI);
  double worst = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const MatrixXd P_ref = io::matrix_from_json(ref.at("P").at(i));
    worst = std::max(worst, (r.P_at(times[i]) - P_ref).norm() / P_ref.norm());
  }
  EXPECT_LT(worst, kScipyRelTol);
  EXPECT_LT(r.spectral_radius, 1.0);
  std::cout << "[ measured ] scipy DOP853 reference (" << ref.at("periods").get<int>()
            << " periods to periodicity): max rel difference " << worst << ", " << r.intervals << " x "
            << r.substeps << ", rho " << r.spectral_radius << "\n";
}

// ---- 3. the attitude models ---------------------------------------------------------------------------
// The HokieSat orbit and epoch of thesis sec. 6.1.1 on the thesis's IGRF table (Appendix B).
sim::Scenario hokiesat(const Eigen::Vector3d& inertia) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.spacecraft.inertia = Inertia::diagonal(inertia.x(), inertia.y(), inertia.z());
  return sc;
}

struct AttitudeCheck {
  PeriodicRiccatiResult r;
  double ms = 0.0;
  FloquetResultN independent;
};

// Solves on the model over one orbit and checks F - G(t) K(t) by floquet_general.
AttitudeCheck attitude_case(const std::string& name, const LinearModel& model, const Mat6& Q) {
  const MatrixXd F = model.F();
  const Fn A = [F](double) { return F; };
  const Fn B = [&model](double t) -> MatrixXd { return model.G(t); };
  AttitudeCheck c;
  const auto start = std::chrono::steady_clock::now();
  c.r = solve_periodic_riccati(A, B, Q, MatrixXd::Identity(3, 3), model.t0_s(), model.period_s());
  c.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const PeriodicRiccatiResult& r = c.r;
  // independent: the closed loop F - G(t) K(t), K from P_at between nodes, by floquet_general
  // (RKF78 with step control: the gain has a fast layer near t0 + T, see periodic_riccati.hpp;
  // the Liouville check is not asserted: the smallest multipliers, 1e-17 here, are below the
  // integrator's absolute tolerance, so their product is not resolved)
  FloquetOptions fo;
  fo.method = FloquetOptions::Method::rkf78;
  const auto fstart = std::chrono::steady_clock::now();
  c.independent = floquet_general([&](double t) -> MatrixXd { return F - model.G(t) * r.K_at(t); }, 6,
                                  model.t0_s(), model.period_s(), fo);
  const double fms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fstart).count();
  EXPECT_LT(c.independent.spectral_radius, 1.0) << name;
  EXPECT_NEAR(c.independent.spectral_radius, r.spectral_radius, kMultiplierRelTol * r.spectral_radius)
      << name;
  for (Eigen::Index i = 0; i < 6; ++i)
    EXPECT_LT((c.independent.multipliers.array() - r.multipliers(i)).abs().minCoeff(),
              kMultiplierRelTol * r.spectral_radius)
        << name << " mu " << r.multipliers(i);
  EXPECT_LT(r.residual, 1e-10) << name;
  EXPECT_LT(r.interpolation_error, 1e-8) << name;
  EXPECT_GE(r.min_eigenvalue_rel, -1e-10) << name;
  for (std::size_t k = 0; k < r.P.size(); ++k)
    EXPECT_LT((r.P[k] - r.P[k].transpose()).norm(), 1e-300) << name;
  std::cout << "[ measured ] " << name << ": " << c.ms << " ms (" << r.evaluations << " evaluations of G, "
            << r.intervals << " intervals x " << r.substeps << " RK4 steps of " << r.step_s << " s, "
            << r.doublings << " doublings), rho " << r.spectral_radius << " (floquet_general "
            << c.independent.spectral_radius << " in " << fms << " ms), residual " << r.residual
            << ", interpolation " << r.interpolation_error << " (" << r.bisections
            << " bisections), RK4 estimate " << r.integration_error_estimate << "\n  |mu|:";
  for (Eigen::Index i = 0; i < r.multipliers.size(); ++i) std::cout << " " << std::abs(r.multipliers(i));
  std::cout << "\n";
  return c;
}

Mat6 diag6(double a, double b) {
  Mat6 Q = Mat6::Zero();
  Q.diagonal() << a, a, a, b, b, b;
  return Q;
}

TEST(PeriodicRiccati, HokieSatThesisWeightsOneOrbit) {
  const LinearModel model(hokiesat({1.0, 1.4, 0.6}));
  const AttitudeCheck c = attitude_case("HokieSat, Q eq. 6.6", model, diag6(1e-3, 1.0));
  // the constant-coefficient design of sec. 6.3.2 is stable (rho 0.55): the periodic one is
  // the optimum of the same cost, so it is expected stable too and of similar damping
  EXPECT_LT(c.r.spectral_radius, 0.9);
}

TEST(PeriodicRiccati, I618IdentityWeightsWhereTheConstantDesignIsUnstable) {
  const sim::Scenario sc = hokiesat({1.0, 0.6, 1.4});  // eq. 6.18
  DesignSpec spec;
  spec.kind = LawKind::lqr;
  spec.Q = Mat6::Identity();
  const Design lti = design(sc, spec);
  EXPECT_GT(lti.floquet.spectral_radius, 10.0) << "the G-bar design (docs/thesis.md 6.5.2: rho 131)";
  const AttitudeCheck c = attitude_case("I618, Q = I", lti.model, Mat6::Identity());
  std::cout << "  constant-coefficient (G-bar) design: rho " << lti.floquet.spectral_radius << "\n";
}

TEST(PeriodicRiccati, CubeSatScaleInertia) {
  // a 2U-like CubeSat on the HokieSat orbit: G ~ 1e-3, Q up to 10 (closed-loop rates times the
  // period of tens: the doubling never forms exp(|lambda| T))
  const LinearModel model(hokiesat({0.02, 0.025, 0.012}));
  const AttitudeCheck c = attitude_case("CubeSat 0.02 kg m^2, Q = diag(1, 10)", model, diag6(1.0, 10.0));
  EXPECT_LT(c.r.spectral_radius, 0.1);  // 0.008 measured: the mode along the mean field is slow
}

// ---- errors ---------------------------------------------------------------------------------------
TEST(PeriodicRiccatiBadInput, ErrorsNameTheArgument) {
  const Rotated s;
  const Fn A = s.A(), B = s.B();
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  const double T = s.period(), nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  auto solve = [&](const Fn& a, const Fn& b, const MatrixXd& q, const MatrixXd& r, double t0, double per,
                   PeriodicRiccatiOptions o = {}) { (void)solve_periodic_riccati(a, b, q, r, t0, per, o); };
  test::expect_error([&] { solve(Fn(), B, Q, R, 0, T); }, "A is empty");
  test::expect_error([&] { solve(A, Fn(), Q, R, 0, T); }, "B is empty");
  // sizes
  test::expect_error([&] { solve(A, B, MatrixXd::Identity(2, 3), R, 0, T); }, "Q must be square");
  test::expect_error([&] { solve(A, B, MatrixXd(), R, 0, T); }, "Q must be square");
  test::expect_error([&] { solve(A, B, Q, MatrixXd::Identity(1, 2), 0, T); }, "R must be square");
  test::expect_error([&] { solve(A, B, MatrixXd::Identity(3, 3), R, 0, T); }, "A(t) at t = 0 s is 2 x 2");
  test::expect_error([&] { solve(A, B, Q, MatrixXd::Identity(2, 2), 0, T); }, "B(t) at t = 0 s is 2 x 1");
  test::expect_error(
      [&] {
        solve([](double) { return MatrixXd::Identity(2, 2); },
              [](double t) -> MatrixXd { return t > 1.0 ? MatrixXd::Zero(2, 2) : MatrixXd::Ones(2, 1); }, Q,
              R, 0, T);
      },
      "B(t) at t = ");
  // non-finite
  MatrixXd Qn = Q;
  Qn(0, 1) = Qn(1, 0) = nan;
  test::expect_error([&] { solve(A, B, Qn, R, 0, T); }, "Q has a non-finite entry");
  test::expect_error([&] { solve(A, B, Q, MatrixXd::Constant(1, 1, inf), 0, T); },
                     "R has a non-finite entry");
  test::expect_error(
      [&] {
        solve([&](double t) -> MatrixXd { return t > 2.0 ? MatrixXd::Constant(2, 2, nan) : A(t); }, B, Q, R,
              0, T);
      },
      "A(t) has a non-finite entry at t = ");
  test::expect_error(
      [&] {
        solve(
            A, [&](double t) -> MatrixXd { return t > 0.5 ? MatrixXd::Constant(2, 1, inf) : B(t); }, Q, R, 0,
            T);
      },
      "B(t) has a non-finite entry at t = ");
  // definiteness and symmetry
  test::expect_error([&] { solve(A, B, (Eigen::Matrix2d() << 1, 0, 0, -1e-3).finished(), R, 0, T); },
                     "Q is not positive semi-definite");
  test::expect_error([&] { solve(A, B, (Eigen::Matrix2d() << 1, 0.5, 0.4, 1).finished(), R, 0, T); },
                     "Q is not symmetric");
  test::expect_error([&] { solve(A, B, Q, MatrixXd::Zero(1, 1), 0, T); }, "R is not positive definite");
  test::expect_error([&] { solve(A, B, Q, MatrixXd::Constant(1, 1, -1), 0, T); },
                     "R is not positive definite");
  test::expect_error(
      [&] {
        solve(
            A, [](double) -> MatrixXd { return MatrixXd::Ones(2, 2); }, Q,
            (Eigen::Matrix2d() << 1, 0.3, 0.2, 1).finished(), 0, T);
      },
      "R is not symmetric");
  // time arguments
  test::expect_error([&] { solve(A, B, Q, R, nan, T); }, "t0_s is not finite");
  test::expect_error([&] { solve(A, B, Q, R, inf, T); }, "t0_s is not finite");
  test::expect_error([&] { solve(A, B, Q, R, 0, 0.0); }, "period_s must be positive");
  test::expect_error([&] { solve(A, B, Q, R, 0, -T); }, "period_s must be positive");
  test::expect_error([&] { solve(A, B, Q, R, 0, nan); }, "period_s must be positive");
  test::expect_error([&] { solve(A, B, Q, R, 0, inf); }, "period_s must be positive");
  // options
  PeriodicRiccatiOptions o;
  o.nodes = -1;
  test::expect_error([&] { solve(A, B, Q, R, 0, T, o); }, "options.nodes");
  o = {};
  o.substeps = -2;
  test::expect_error([&] { solve(A, B, Q, R, 0, T, o); }, "options.substeps");
  for (double tol : {0.0, -1e-10, 1e-2, nan}) {
    o = {};
    o.tolerance = tol;
    test::expect_error([&] { solve(A, B, Q, R, 0, T, o); }, "options.tolerance");
  }
  o = {};
  o.max_doublings = 0;
  test::expect_error([&] { solve(A, B, Q, R, 0, T, o); }, "options.max_doublings");
  // the result's own inputs
  const PeriodicRiccatiResult r = solve_periodic_riccati(A, B, Q, R, 0, T);
  test::expect_error([&] { (void)r.P_at(nan); }, "t_s is not finite");
  test::expect_error([&] { (void)r.K_at(0.0, MatrixXd::Ones(3, 1)); }, "B(t) is 3 x 1");
  test::expect_error([&] { (void)PeriodicRiccatiResult().P_at(0.0); }, "empty result");
  test::expect_error([&] { (void)PeriodicRiccatiResult().K_at(0.0); }, "empty result");
}

// No periodic stabilising solution: the error says why.
TEST(PeriodicRiccatiBadInput, NotStabilisableOrNotDetectable) {
  const double T = 2.0;
  const MatrixXd I2 = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  // the unstable mode x1 (multiplier e^T) is not reached by B(t) = [0; b(t)]
  const Fn A = [](double) -> MatrixXd { return (Eigen::Matrix2d() << 0.5, 0.0, 0.0, -1.0).finished(); };
  const Fn B = [](double t) -> MatrixXd { return Eigen::Vector2d(0.0, 1.0 + 0.5 * std::sin(M_PI * t)); };
  test::expect_error([&] { (void)solve_periodic_riccati(A, B, I2, R, 0.0, T); },
                     "(A, B) is not stabilisable");
  test::expect_error([&] { (void)solve_periodic_riccati(A, B, I2, R, 0.0, T); },
                     "|mu| = 2.7182818");  // e^(0.5 T)
  // a mode reached only through a B(t) that vanishes on the whole period is as unreachable
  const Fn B0 = [](double) -> MatrixXd { return MatrixXd::Zero(2, 1); };
  test::expect_error([&] { (void)solve_periodic_riccati(A, B0, I2, R, 0.0, T); },
                     "(A, B) is not stabilisable");
  // a marginal mode (multiplier 1) that Q does not see: no stabilising solution
  const Fn A1 = [](double) -> MatrixXd { return (Eigen::Matrix2d() << 0.0, 0.0, 0.0, -1.0).finished(); };
  const Fn B1 = [](double t) -> MatrixXd { return Eigen::Vector2d(1.0 + 0.5 * std::sin(M_PI * t), 1.0); };
  const MatrixXd Q1 = Eigen::Vector2d(0.0, 1.0).asDiagonal();
  test::expect_error([&] { (void)solve_periodic_riccati(A1, B1, Q1, R, 0.0, T); },
                     "(A, Q) is not detectable");
  // with the mode weighted the same problem is solved
  EXPECT_LT(solve_periodic_riccati(A1, B1, I2, R, 0.0, T).spectral_radius, 1.0);
}

}  // namespace
}  // namespace magadcs::control
