// The CARE solver (thesis eq. 5.43-5.45 in steady state) against scipy.linalg.solve_continuous_are
// (tests/control/care_reference.py), closed forms, and every rejected input.
//
// Tolerances against scipy: ||S - S_scipy||_F / ||S_scipy||_F <= 1e-8. Both solvers are backward
// stable (ordered QZ on a Hamiltonian pencil, SLICOT's with R kept in the extended pencil, scipy's
// balanced), so each is within about cond * eps of the exact S, cond being the first-order
// relative condition number of the CARE; the script keeps only systems with cond * eps <= 1e-10,
// so two correct solvers agree to ~2e-10 and 1e-8 leaves a factor of 50 for the constants of the
// bounds, while a wrong solution (another root, a transposed gain) is off by O(1).
// Residual: residual_rel < 1e-10, where a backward-stable S gives a few hundred eps at most
// (1e-14..1e-13 measured); 1e-10 is still four orders below a wrong root's O(1).
// Designs of the thesis's and a CubeSat's scale (RandomDesigns, the opt-in RiccatiCampaign): F and
// G-bar from the linear model of random scenarios, against scipy refined to rounding by Newton
// steps at 40-digit residuals (care_reference.py --solve), tolerances stated at the tests.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "magadcs/design/design.hpp"
#include "magadcs/design/linear_model.hpp"
#include "magadcs/design/riccati.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/json_matrix.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

using Eigen::MatrixXd;

constexpr double kScipyRelTol = 1e-8;
constexpr double kResidualTol = 1e-10;

bool have_scipy() { return std::system("/usr/bin/python3 -c 'import scipy' >/dev/null 2>&1") == 0; }

#define MAGADCS_REQUIRE_SCIPY()                                                                 \
  do {                                                                                          \
    if (!have_scipy())                                                                          \
      GTEST_SKIP() << "/usr/bin/python3 with scipy is missing: tools/bootstrap.sh installs it"; \
  } while (0)


std::string script() {
  return "/usr/bin/python3 '" + test::source_path("tests/control/care_reference.py") + "'";
}


// The residual of eq. 5.43 (S-dot = 0) recomputed here, independently of the solver's own figure.
double residual_rel(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                    const MatrixXd& S) {
  const MatrixXd SGS = S * B * R.llt().solve(B.transpose() * S);
  const MatrixXd Res = A.transpose() * S + S * A - SGS + Q;
  return Res.norm() / ((A.transpose() * S).norm() + (S * A).norm() + SGS.norm() + Q.norm());
}

struct Agreement {
  double s_rel = 0.0, k_rel = 0.0, residual = 0.0, own_residual = 0.0;
};

// Solves with magadcs and compares with scipy's S (and the gain that follows from it).
Agreement compare(const std::string& name, const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                  const MatrixXd& R, const MatrixXd& S_ref) {
  const CareResult r = solve_care(A, B, Q, R);
  Agreement a;
  a.s_rel = (r.S - S_ref).norm() / S_ref.norm();
  const MatrixXd K_ref = R.llt().solve(B.transpose() * S_ref);
  a.k_rel = (r.K - K_ref).norm() / K_ref.norm();
  a.residual = residual_rel(A, B, Q, R, r.S);
  a.own_residual = r.residual_rel;
  EXPECT_LE(a.s_rel, kScipyRelTol) << name;
  EXPECT_LE(a.k_rel, kScipyRelTol) << name;  // K is linear in S: the same bound
  EXPECT_LT(a.residual, kResidualTol) << name;
  EXPECT_LT(r.residual_rel, kResidualTol) << name;
  EXPECT_LE((r.S - r.S.transpose()).norm(), 0.0) << name << ": S is symmetrised exactly";
  // the reported eigenvalues are those of A - B K (recomputed) and all stable
  const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(A - B * r.K, false).eigenvalues();
  EXPECT_EQ(r.closed_loop_eigenvalues.size(), A.rows()) << name;
  for (Eigen::Index k = 0; k < r.closed_loop_eigenvalues.size(); ++k) {
    EXPECT_LT(r.closed_loop_eigenvalues(k).real(), 0.0) << name;
    EXPECT_LT((ev.array() - r.closed_loop_eigenvalues(k)).abs().minCoeff(),
              1e-12 * std::max(1.0, std::abs(r.closed_loop_eigenvalues(k))))
        << name;
  }
  return a;
}

TEST(RiccatiScipy, RandomSystems) {
  MAGADCS_REQUIRE_SCIPY();
  int status = 0;
  const std::string out = test::run_command(script() + " --random", &status);
  ASSERT_EQ(status, 0) << "care_reference.py --random failed";
  const nlohmann::json j = nlohmann::json::parse(out);
  const auto& systems = j.at("systems");
  ASSERT_GE(systems.size(), 50u);
  Agreement worst;
  std::string worst_name;
  int rank_deficient = 0, fewer_inputs = 0, ill = 0;
  for (const auto& s : systems) {
    const std::string name = s.at("name").get<std::string>();
    const MatrixXd A = io::matrix_from_json(s.at("A")), B = io::matrix_from_json(s.at("B")), Q = io::matrix_from_json(s.at("Q")),
                   R = io::matrix_from_json(s.at("R")), S_ref = io::matrix_from_json(s.at("S"));
    ASSERT_LT(s.at("scipy_residual_rel").get<double>(), kResidualTol) << name << ": the reference itself";
    ASSERT_LE(s.at("condition").get<double>() * std::numeric_limits<double>::epsilon(), 1e-10)
        << name << ": too ill-conditioned for 1e-8";
    const Agreement a = compare(name, A, B, Q, R, S_ref);
    if (a.s_rel > worst.s_rel) worst_name = name;
    worst.s_rel = std::max(worst.s_rel, a.s_rel);
    worst.k_rel = std::max(worst.k_rel, a.k_rel);
    worst.residual = std::max(worst.residual, a.residual);
    worst.own_residual = std::max(worst.own_residual, a.own_residual);
    rank_deficient += Eigen::SelfAdjointEigenSolver<MatrixXd>(Q).eigenvalues()(0) < 1e-12 * Q.norm();
    fewer_inputs += B.cols() < A.rows();
    ill += name.find("illscaled") != std::string::npos;
  }
  // the set covers what it claims
  EXPECT_GE(rank_deficient, 10);
  EXPECT_GE(fewer_inputs, 30);
  EXPECT_GE(ill, 10);
  std::cout << "[ measured ] " << systems.size() << " random systems (n 2-12) vs scipy "
            << j.at("scipy").get<std::string>() << ": max ||S - S_scipy||_F/||S_scipy||_F " << worst.s_rel
            << " (" << worst_name << "), max K error " << worst.k_rel << ", max residual_rel "
            << worst.residual << " (solver's own " << worst.own_residual << ")\n";
}

// The thesis-like design: F of eq. 5.34 at w_c = 1.1e-3 rad/s with sigma_i of eq. 5.19 for
// I = diag(1, 1.4, 0.6) kg m^2; input [0; G] with G symmetric PSD of size ~1e-5 (the shape of the
// orbit-averaged G-bar: the mean of (|b|^2 I - b b^T) / |b| over field vectors b of ~3e-5 T);
// Q = diag(1e-3, 1e-3, 1e-3, 1, 1, 1), R = I (the thesis's R, called B there).
// Tolerances as for the random systems. The norm-wise condition estimate of the script is ~3e9
// here, a loose bound for this badly scaled F (a unit identity block beside 1e-6 gravity-gradient
// terms), so it is reported, not used to filter; SB02OD alone leaves a residual of ~5e-10 on this
// system, which a Newton step takes to rounding (measured agreement with scipy ~1e-14); balanced
// (riccati.cpp), SB02OD reaches rounding without it (~1e-15, newton_steps printed). Its balanced
// condition estimate (CareResult::condition) is printed beside the script's unbalanced one.
struct Thesis6 {
  MatrixXd A, B, Q, R;
};

Thesis6 thesis_system() {
  const double wc = 1.1e-3;
  const double I1 = 1.0, I2 = 1.4, I3 = 0.6;
  const double s1 = (I2 - I3) / I1, s2 = (I3 - I1) / I2, s3 = (I1 - I2) / I3;  // eq. 5.19
  Thesis6 t;
  t.A = MatrixXd::Zero(6, 6);  // eq. 5.34
  t.A.topRightCorner(3, 3).setIdentity();
  t.A(3, 0) = -4 * wc * wc * s1;
  t.A(3, 5) = wc - wc * s1;
  t.A(4, 1) = 3 * wc * wc * s2;
  t.A(5, 2) = wc * wc * s3;
  t.A(5, 3) = -wc - wc * s3;
  const Eigen::Vector3d b[] = {{2.1e-5, -1.3e-5, 3.4e-5},
                               {-1.8e-5, 0.4e-5, 2.6e-5},
                               {0.9e-5, 2.2e-5, -3.0e-5},
                               {2.7e-5, 1.1e-5, 0.8e-5}};
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  for (const auto& v : b)
    G += (v.squaredNorm() * Eigen::Matrix3d::Identity() - v * v.transpose()) / v.norm() / 4;
  t.B = MatrixXd::Zero(6, 3);
  t.B.bottomRows(3) = G;
  t.Q = Eigen::VectorXd((Eigen::VectorXd(6) << 1e-3, 1e-3, 1e-3, 1, 1, 1).finished()).asDiagonal();
  t.R = MatrixXd::Identity(3, 3);
  return t;
}

TEST(RiccatiScipy, ThesisLike6x6) {
  MAGADCS_REQUIRE_SCIPY();
  const Thesis6 t = thesis_system();
  nlohmann::json in;
  in["systems"] = {{{"name", "thesis6"},
                    {"A", io::matrix_json(t.A)},
                    {"B", io::matrix_json(t.B)},
                    {"Q", io::matrix_json(t.Q)},
                    {"R", io::matrix_json(t.R)}}};
  const std::string fin = testing::TempDir() + "/magadcs_care_thesis6.json";
  std::ofstream(fin) << in.dump();
  int status = 0;
  const std::string out = test::run_command(script() + " --solve < '" + fin + "'", &status);
  ASSERT_EQ(status, 0) << "care_reference.py --solve failed";
  const nlohmann::json s = nlohmann::json::parse(out).at("systems").at(0);
  const double cond = s.at("condition").get<double>();
  const Agreement a = compare("thesis6", t.A, t.B, t.Q, t.R, io::matrix_from_json(s.at("S")));
  const CareResult r = solve_care(t.A, t.B, t.Q, t.R);
  double slowest = -1e300;
  for (Eigen::Index k = 0; k < 6; ++k) slowest = std::max(slowest, r.closed_loop_eigenvalues(k).real());

  // time per solve: the Q optimiser calls this ~1000 times
  const int reps = 2000;
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (int k = 0; k < reps; ++k) sink += solve_care(t.A, t.B, t.Q, t.R).S(0, 0);
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  EXPECT_GT(sink, 0.0);
  std::cout << "[ measured ] thesis-like 6x6 vs scipy: ||S - S_scipy||/||S_scipy|| " << a.s_rel << ", K "
            << a.k_rel << ", residual_rel " << a.residual << ", CARE condition " << cond
            << " (balanced, solver's estimate " << r.condition << "), method " << to_string(r.method) << " + "
            << r.newton_steps << " Newton steps, slowest closed-loop Re " << slowest << " 1/s; " << us
            << " us per solve\n";
}

// Several threads at once give the same answer as one: no shared mutable state.
TEST(RiccatiThreads, ConcurrentSolvesAgree) {
  const Thesis6 t = thesis_system();
  const MatrixXd S0 = solve_care(t.A, t.B, t.Q, t.R).S;
  std::atomic<int> mismatches{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < 4; ++k)
    pool.emplace_back([&] {
      for (int i = 0; i < 50; ++i)
        if ((solve_care(t.A, t.B, t.Q, t.R).S - S0).cwiseAbs().maxCoeff() != 0.0) ++mismatches;
    });
  for (auto& th : pool) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

// Scalar CARE 2 a s - s^2 b^2 / r + q = 0: s = r (a + sqrt(a^2 + b^2 q / r)) / b^2, closed loop
// -sqrt(a^2 + b^2 q / r). A perfectly conditioned problem: rounding-level agreement, 1e-13
// relative (~450 eps).
TEST(RiccatiAnalytic, Scalar) {
  const double a = 0.5, b = 2.0, q = 3.0, r = 0.7;  // unstable open loop
  const CareResult res = solve_care(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b),
                                    MatrixXd::Constant(1, 1, q), MatrixXd::Constant(1, 1, r));
  const double root = std::sqrt(a * a + b * b * q / r);
  const double s = r * (a + root) / (b * b);
  EXPECT_NEAR(res.S(0, 0), s, 1e-13 * s);
  EXPECT_NEAR(res.K(0, 0), b * s / r, 1e-13 * b * s / r);
  EXPECT_NEAR(res.closed_loop_eigenvalues(0).real(), -root, 1e-13 * root);
  EXPECT_EQ(res.closed_loop_eigenvalues(0).imag(), 0.0);
  EXPECT_LT(res.residual_rel, 1e-14);
}

// Double integrator x'' = u: A = [0 1; 0 0], B = [0; 1], Q = diag(q1, q2), R = r.
// s12 = sqrt(q1 r), s22 = sqrt(r (q2 + 2 s12)), s11 = s12 s22 / r; closed loop
// lambda^2 + (s22 / r) lambda + s12 / r = 0. Well conditioned: 1e-13 relative.
TEST(RiccatiAnalytic, DoubleIntegrator) {
  const double q1 = 4.0, q2 = 0.3, r = 0.25;
  MatrixXd A(2, 2), B(2, 1), Q(2, 2), R(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q << q1, 0, 0, q2;
  R << r;
  const CareResult res = solve_care(A, B, Q, R);
  const double s12 = std::sqrt(q1 * r), s22 = std::sqrt(r * (q2 + 2 * s12)), s11 = s12 * s22 / r;
  MatrixXd S(2, 2);
  S << s11, s12, s12, s22;
  EXPECT_LT((res.S - S).norm(), 1e-13 * S.norm());
  MatrixXd K(1, 2);
  K << s12 / r, s22 / r;
  EXPECT_LT((res.K - K).norm(), 1e-13 * K.norm());
  // roots of lambda^2 + c1 lambda + c0
  const double c1 = s22 / r, c0 = s12 / r, disc = c1 * c1 - 4 * c0;
  ASSERT_LT(disc, 0.0);  // underdamped with these weights
  const std::complex<double> l1(-c1 / 2, std::sqrt(-disc) / 2);
  for (Eigen::Index k = 0; k < 2; ++k) {
    const std::complex<double> l = res.closed_loop_eigenvalues(k);
    EXPECT_LT(std::min(std::abs(l - l1), std::abs(l - std::conj(l1))), 1e-13 * std::abs(l1));
  }
}

// Not detectable in the strict sense but with a stabilising solution: the unstable mode is not
// weighted (Q = 0), the LQR mirrors it. Scalar: s = 2 a r / b^2, closed loop -a.
TEST(RiccatiAnalytic, UnweightedUnstableModeIsMirrored) {
  const double a = 0.8, b = 1.5, r = 2.0;
  const CareResult res = solve_care(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b),
                                    MatrixXd::Zero(1, 1), MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(res.S(0, 0), 2 * a * r / (b * b), 1e-13 * 2 * a * r / (b * b));
  EXPECT_NEAR(res.closed_loop_eigenvalues(0).real(), -a, 1e-13 * a);
}

// ---- rejected input: each message names the matrix and the problem

void expect_error(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  const std::vector<std::string>& words) {
  const std::string msg = test::expect_error([&] { (void)solve_care(A, B, Q, R); }, words.front());
  for (std::size_t i = 1; i < words.size() && !msg.empty(); ++i) {
    EXPECT_NE(msg.find(words[i]), std::string::npos) << "'" << words[i] << "' not in: " << msg;
  }
}

struct Small {
  MatrixXd A = (MatrixXd(2, 2) << 0, 1, -2, -0.5).finished();
  MatrixXd B = (MatrixXd(2, 1) << 0, 1).finished();
  MatrixXd Q = MatrixXd::Identity(2, 2);
  MatrixXd R = MatrixXd::Identity(1, 1);
};

TEST(RiccatiErrors, ValidSmallSystemSolves) {
  const Small s;
  EXPECT_NO_THROW((void)solve_care(s.A, s.B, s.Q, s.R));
}

TEST(RiccatiErrors, ANotSquare) {
  const Small s;
  expect_error(MatrixXd::Ones(2, 3), s.B, s.Q, s.R, {"A is 2 x 3", "square"});
}

TEST(RiccatiErrors, AEmpty) {
  expect_error(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), MatrixXd::Identity(1, 1), {"A is empty"});
}

TEST(RiccatiErrors, BRowsMismatch) {
  const Small s;
  expect_error(s.A, MatrixXd::Ones(3, 1), s.Q, s.R, {"B is 3 x 1", "n = 2 rows"});
}

TEST(RiccatiErrors, BWithoutColumns) {
  const Small s;
  expect_error(s.A, MatrixXd(2, 0), s.Q, MatrixXd(0, 0), {"B has no columns"});
}

TEST(RiccatiErrors, QWrongSize) {
  const Small s;
  expect_error(s.A, s.B, MatrixXd::Identity(3, 3), s.R, {"Q is 3 x 3", "n x n"});
}

TEST(RiccatiErrors, RWrongSize) {
  const Small s;
  expect_error(s.A, s.B, s.Q, MatrixXd::Identity(2, 2), {"R is 2 x 2", "m x m"});
}

TEST(RiccatiErrors, NonFiniteEntries) {
  Small s;
  MatrixXd A = s.A, B = s.B, Q = s.Q, R = s.R;
  A(1, 0) = NAN;
  expect_error(A, s.B, s.Q, s.R, {"A has a non-finite entry at (1, 0)"});
  B(1, 0) = INFINITY;
  expect_error(s.A, B, s.Q, s.R, {"B has a non-finite entry at (1, 0)"});
  Q(0, 1) = Q(1, 0) = NAN;
  expect_error(s.A, s.B, Q, s.R, {"Q has a non-finite entry"});
  R(0, 0) = -INFINITY;
  expect_error(s.A, s.B, s.Q, R, {"R has a non-finite entry at (0, 0)"});
}

TEST(RiccatiErrors, QNotSymmetric) {
  Small s;
  s.Q(0, 1) = 1e-9;  // relative asymmetry 1e-9 > 1e-12
  expect_error(s.A, s.B, s.Q, s.R, {"Q is not symmetric"});
  s.Q(0, 1) = 1e-13;  // within 1e-12 relative: accepted
  EXPECT_NO_THROW((void)solve_care(s.A, s.B, s.Q, s.R));
}

TEST(RiccatiErrors, QNotPositiveSemiDefinite) {
  Small s;
  s.Q << 1, 0, 0, -1e-6;
  expect_error(s.A, s.B, s.Q, s.R, {"Q is not positive semi-definite", "smallest eigenvalue"});
  s.Q << 1, 2, 2, 1;  // indefinite with a positive diagonal
  expect_error(s.A, s.B, s.Q, s.R, {"Q is not positive semi-definite"});
}

TEST(RiccatiErrors, RNotSymmetric) {
  Small s;
  s.B = MatrixXd::Identity(2, 2);
  s.R = (MatrixXd(2, 2) << 1, 0.1, 0.2, 1).finished();
  expect_error(s.A, s.B, s.Q, s.R, {"R is not symmetric"});
}

TEST(RiccatiErrors, RNotPositiveDefinite) {
  Small s;
  expect_error(s.A, s.B, s.Q, MatrixXd::Zero(1, 1), {"R is not positive definite"});
  expect_error(s.A, s.B, s.Q, -MatrixXd::Identity(1, 1), {"R is not positive definite"});
  s.B = MatrixXd::Identity(2, 2);
  expect_error(s.A, s.B, s.Q, (MatrixXd(2, 2) << 1, 1, 1, 1).finished(), {"R is not positive definite"});
}

// An unstable mode that B cannot reach.
TEST(RiccatiErrors, NotStabilisable) {
  MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, -1;
  B << 0, 1;
  expect_error(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1),
               {"no stabilising solution", "(A, B) is not stabilisable", "mode of A at 1"});
}

// An undamped oscillation that B cannot reach (eigenvalues +-i on the imaginary axis).
TEST(RiccatiErrors, NotStabilisableOnTheAxis) {
  MatrixXd A = MatrixXd::Zero(3, 3), B(3, 1);
  A << 0, 1, 0, -1, 0, 0, 0, 0, -2;
  B << 0, 0, 1;
  expect_error(A, B, MatrixXd::Identity(3, 3), MatrixXd::Identity(1, 1), {"(A, B) is not stabilisable"});
}

// Double integrator weighting only the rate: the position mode (lambda = 0) is unobserved by Q,
// and no feedback from Q's optimum moves it.
TEST(RiccatiErrors, NotDetectable) {
  MatrixXd A(2, 2), B(2, 1), Q(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q << 0, 0, 0, 1;
  expect_error(A, B, Q, MatrixXd::Identity(1, 1), {"no stabilising solution", "(A, Q) is not detectable"});
}

// The thesis system with no attitude weight: its undamped librations are unobserved by Q.
TEST(RiccatiErrors, ThesisWithoutAttitudeWeightIsNotDetectable) {
  Thesis6 t = thesis_system();
  t.Q.topLeftCorner(3, 3).setZero();
  t.Q.bottomRightCorner(3, 3).setZero();
  expect_error(t.A, t.B, t.Q, t.R, {"(A, Q) is not detectable"});
}

// ---- designs of the thesis's scale: F and G-bar from the linear model of a scenario

constexpr double kDeg = M_PI / 180.0;

// One LQR design problem: a spacecraft on an orbit in a field, weights Q (diagonal), R = I.
struct DesignCase {
  std::string name;
  Eigen::Vector3d inertia_kgm2;  // principal moments
  Eigen::Matrix<double, 6, 1> q_diag;
  bool thesis_conventions = false;  // apply_thesis_conventions (tilted dipole of the model)
  std::string model = "thesis-b1";  // built-in field model
  bool axial_dipole = false;        // the model's centred axial dipole instead of the model
  std::string epoch_iso;            // UTC; empty: epoch_year
  double epoch_year = 2000.0;
  orbit::Elements el{};
};

// The models, parsed once per test (a built-in model is a few hundred coefficients).
struct Models {
  std::shared_ptr<const field::FieldModel> get(const std::string& name) {
    for (const auto& [n, m] : cache)
      if (n == name) return m;
    cache.emplace_back(name, std::make_shared<const field::FieldModel>(field::builtin_model(name)));
    return cache.back().second;
  }
  std::vector<std::pair<std::string, std::shared_ptr<const field::FieldModel>>> cache;
};

struct CareProblem {
  MatrixXd A, B, Q, R;
};

CareProblem problem_of(const DesignCase& c, Models& models) {
  sim::Scenario sc;
  sc.epoch = c.epoch_iso.empty() ? Epoch::from_decimal_year(c.epoch_year) : Epoch::parse(c.epoch_iso);
  sc.orbit0 = orbit::to_state(c.el);
  sc.field.model = models.get(c.model);
  if (c.axial_dipole)
    sc.field.dipole = field::DipoleField::axial(*sc.field.model, sc.epoch.decimal_year());
  sc.spacecraft.inertia = Inertia::diagonal(c.inertia_kgm2(0), c.inertia_kgm2(1), c.inertia_kgm2(2));
  if (c.thesis_conventions) sc = apply_thesis_conventions(sc);
  const LinearModel lm(sc);
  CareProblem p;
  p.A = lm.F();
  p.B = lm.G_bar();
  p.Q = c.q_diag.asDiagonal();
  p.R = MatrixXd::Identity(3, 3);
  return p;
}

// The failing case of the INFO = 4 report: thesis conventions, the orbit and epoch of
// examples/thesis/6_3_gg_lqr.yaml, a random inertia and Q of the thesis's scale.
DesignCase info4_case() {
  DesignCase c;
  c.name = "info4";
  c.inertia_kgm2 << 1.5345631754348656, 1.9364818439593152, 1.1382687123646476;
  c.q_diag << 0.013439233310268818, 0.0030889109456896592, 0.001118413490944324, 2.403330498555943,
      0.4391863064315656, 1.4241452427433492;
  c.thesis_conventions = true;
  c.epoch_iso = "1999-07-27T02:51:34.6";
  c.el = {6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg};
  return c;
}

// Deterministic draws: std::mt19937_64's sequence is fixed by the C++ standard, the
// distributions of <random> are not, so the doubles are made here (53 random bits).
struct Draw {
  std::mt19937_64 g;
  explicit Draw(std::uint64_t seed) : g(seed) {}
  double u() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * u(); }
  double log_uniform(double a, double b) { return a * std::pow(b / a, u()); }
};

// A random design of the thesis's scale (principal moments 0.5-2 kg m^2) or of a CubeSat's
// (0.001-0.1 kg m^2, log-uniform), satisfying the triangle inequality; Q diagonal log-uniform in
// 3e-4..0.1 (attitude) and 0.3..10 (rates), R = I; physical or thesis conventions on thesis-b1
// (epoch 1950-2005) or wmm-2025 (2025.0-2029.5); altitude 300-1000 km, circular or e < 0.01,
// inclination 20-98 deg, the other angles uniform.
DesignCase random_design(Draw& d, bool cubesat, const std::string& name) {
  DesignCase c;
  c.name = name;
  for (;;) {
    for (int k = 0; k < 3; ++k) c.inertia_kgm2(k) = cubesat ? d.log_uniform(1e-3, 0.1) : d.uniform(0.5, 2.0);
    const Eigen::Vector3d& I = c.inertia_kgm2;
    if (I(0) < I(1) + I(2) && I(1) < I(0) + I(2) && I(2) < I(0) + I(1)) break;
  }
  for (int k = 0; k < 3; ++k) c.q_diag(k) = d.log_uniform(3e-4, 0.1);
  for (int k = 3; k < 6; ++k) c.q_diag(k) = d.log_uniform(0.3, 10.0);
  c.thesis_conventions = d.u() < 0.5;
  const double alt = d.uniform(300e3, 1000e3);
  const double e = d.u() < 0.5 ? 0.0 : d.uniform(0.0, 0.01);
  const double a = 6378.137e3 + alt;
  // the WMM is stated valid to 850 km above the ellipsoid: higher orbits take the IGRF table
  const bool wmm = d.u() < 0.5 && a * (1.0 + e) < 6378.137e3 + 840e3;
  c.model = wmm ? "wmm-2025" : "thesis-b1";
  c.epoch_year = wmm ? d.uniform(2025.0, 2029.5) : d.uniform(1950.0, 2005.0);
  c.el = {a, e, d.uniform(20.0, 98.0) * kDeg, d.uniform(0.0, 360.0) * kDeg,
          d.uniform(0.0, 360.0) * kDeg, d.uniform(0.0, 360.0) * kDeg};
  return c;
}

std::vector<DesignCase> random_designs(std::uint64_t seed, int thesis_scale, int cubesat) {
  Draw d(seed);
  std::vector<DesignCase> out;
  for (int k = 0; k < thesis_scale + cubesat; ++k)
    out.push_back(random_design(d, k >= thesis_scale, (k >= thesis_scale ? "cubesat_" : "design_") + std::to_string(k)));
  return out;
}

// Designs against the scipy reference (care_reference.py --solve: scipy's S refined by Newton's
// method with the residual at 40 digits, so the reference is right to its float64 rounding).
struct DesignStats {
  int total = 0, solved = 0;
  double worst_s_rel = 0.0, worst_k_rel = 0.0, worst_condition = 0.0, worst_residual = 0.0;
  double worst_scipy_residual = 0.0, worst_scipy_vs_refined = 0.0, worst_ref_residual = 0.0;
  std::string worst_name, worst_condition_name;
  int by_method[3] = {0, 0, 0};
  int max_newton = 0;
  std::vector<std::string> failures;
};

std::vector<CareProblem> problems_of(const std::vector<DesignCase>& cases) {
  Models models;
  std::vector<CareProblem> out;
  for (const auto& c : cases) out.push_back(problem_of(c, models));
  return out;
}

// The scipy references of the problems, in order (one call of the script for all).
std::vector<nlohmann::json> scipy_references(const std::vector<DesignCase>& cases,
                                             const std::vector<CareProblem>& problems) {
  nlohmann::json in;
  in["systems"] = nlohmann::json::array();
  for (std::size_t k = 0; k < cases.size(); ++k)
    in["systems"].push_back({{"name", cases[k].name},
                             {"A", io::matrix_json(problems[k].A)},
                             {"B", io::matrix_json(problems[k].B)},
                             {"Q", io::matrix_json(problems[k].Q)},
                             {"R", io::matrix_json(problems[k].R)}});
  const std::string fin = testing::TempDir() + "/magadcs_care_designs.json";
  {
    std::ofstream f(fin);
    f.precision(17);  // nlohmann writes doubles round-trip exactly
    f << in.dump();
  }
  int status = 0;
  const std::string out = test::run_command(script() + " --solve < '" + fin + "'", &status);
  if (status != 0) {
    ADD_FAILURE() << "care_reference.py --solve exited with status " << status;
    return {};
  }
  std::vector<nlohmann::json> refs;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const auto& s : j.at("systems")) refs.push_back(s);
  return refs;
}

DesignStats against_scipy(const std::vector<DesignCase>& cases, const std::vector<CareProblem>& problems,
                          const std::vector<nlohmann::json>& refs, const CareOptions& opt = {}) {
  DesignStats st;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CareProblem& p = problems[k];
    const nlohmann::json& ref = refs.at(k);
    ++st.total;
    st.worst_scipy_residual = std::max(st.worst_scipy_residual, ref.at("scipy_residual_rel").get<double>());
    st.worst_scipy_vs_refined = std::max(st.worst_scipy_vs_refined, ref.at("scipy_vs_refined").get<double>());
    st.worst_ref_residual = std::max(st.worst_ref_residual, ref.at("residual_rel").get<double>());
    CareResult r;
    try {
      r = solve_care(p.A, p.B, p.Q, p.R, opt);
    } catch (const Error& e) {
      st.failures.push_back(cases[k].name + ": " + e.what());
      continue;
    }
    const MatrixXd S_ref = io::matrix_from_json(ref.at("S"));
    const double s_rel = (r.S - S_ref).norm() / S_ref.norm();
    const MatrixXd K_ref = p.R.llt().solve(p.B.transpose() * S_ref);
    const double k_rel = (r.K - K_ref).norm() / K_ref.norm();
    if (s_rel > kScipyRelTol || k_rel > kScipyRelTol) {
      st.failures.push_back(cases[k].name + ": ||S - S_ref||/||S_ref|| = " + std::to_string(s_rel) +
                            ", K " + std::to_string(k_rel) + " (" + to_string(r.method) + ")");
      continue;
    }
    ++st.solved;
    if (s_rel > st.worst_s_rel) st.worst_name = cases[k].name;
    st.worst_s_rel = std::max(st.worst_s_rel, s_rel);
    st.worst_k_rel = std::max(st.worst_k_rel, k_rel);
    st.worst_residual = std::max(st.worst_residual, residual_rel(p.A, p.B, p.Q, p.R, r.S));
    if (r.condition > st.worst_condition) st.worst_condition_name = cases[k].name;
    st.worst_condition = std::max(st.worst_condition, r.condition);
    ++st.by_method[static_cast<int>(r.method)];
    st.max_newton = std::max(st.max_newton, r.newton_steps);
  }
  return st;
}

std::string summary(const DesignStats& st) {
  std::ostringstream o;
  o << st.solved << " of " << st.total << " solved and within " << kScipyRelTol
    << " of the reference; max ||S - S_ref||_F/||S_ref||_F " << st.worst_s_rel << " (" << st.worst_name
    << "), K " << st.worst_k_rel << ", residual_rel " << st.worst_residual << "; worst condition "
    << st.worst_condition << " (" << st.worst_condition_name << "); methods schur_balanced "
    << st.by_method[0] << ", schur " << st.by_method[1] << ", sign_function " << st.by_method[2]
    << ", max Newton steps " << st.max_newton << "; reference: scipy's own residual up to "
    << st.worst_scipy_residual << ", scipy vs refined up to " << st.worst_scipy_vs_refined
    << ", refined residual up to " << st.worst_ref_residual;
  for (std::size_t k = 0; k < st.failures.size() && k < 10; ++k) o << "\n  " << st.failures[k];
  return o.str();
}

constexpr std::uint64_t kDesignSeed = 20010504;

// A fixed sample of the campaign's designs (same seed): the reported INFO = 4 case, 12 designs
// that SB02OD without balancing refuses with INFO = 4 (found by the campaign: indices 14, 137,
// ..., 677 of the thesis-scale set), the first 22 thesis-scale designs and 5 CubeSat-scale ones.
// Tolerance: ||S - S_ref||_F / ||S_ref||_F <= 1e-8 with S_ref scipy's solution refined to its
// float64 rounding (care_reference.py: residual <= 4e-16 at 40 digits). A backward-stable solver's
// error is about condition * eps; the balanced condition estimates of the campaign are <= 2e3, so
// a correct S is within ~1e-12 (2.4e-13 worst measured) and 1e-8 leaves four orders for the
// constants of the bounds, while another root or a wrong scaling is off by O(1). K = R^-1 B^T S is
// linear in S: the same bound. Each method alone is held to the same, so the fallback is tested
// on every problem, not only where the first method fails.
TEST(RiccatiScipy, RandomDesigns) {
  MAGADCS_REQUIRE_SCIPY();
  const std::vector<DesignCase> all = random_designs(kDesignSeed, 1000, 200);
  std::vector<DesignCase> cases{info4_case()};
  const std::vector<int> unbalanced_info4 = {14, 137, 206, 250, 252, 325, 411, 426, 454, 609, 652, 677};
  for (int k : unbalanced_info4) cases.push_back(all[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 22; ++k) cases.push_back(all[static_cast<std::size_t>(k)]);
  for (int k = 1000; k < 1005; ++k) cases.push_back(all[static_cast<std::size_t>(k)]);
  const std::vector<CareProblem> problems = problems_of(cases);
  const std::vector<nlohmann::json> refs = scipy_references(cases, problems);
  ASSERT_EQ(refs.size(), cases.size()) << "care_reference.py --solve failed";

  const DesignStats st = against_scipy(cases, problems, refs);
  EXPECT_EQ(st.solved, st.total) << summary(st);
  EXPECT_LT(st.worst_residual, kResidualTol);
  CareOptions balanced_schur, sign, old;
  balanced_schur.schur = balanced_schur.sign_function = false;
  sign.schur_balanced = sign.schur = false;
  old.schur_balanced = old.sign_function = false;
  const DesignStats st_bal = against_scipy(cases, problems, refs, balanced_schur);
  EXPECT_EQ(st_bal.solved, st_bal.total) << "balanced SB02OD alone: " << summary(st_bal);
  const DesignStats st_sign = against_scipy(cases, problems, refs, sign);
  EXPECT_EQ(st_sign.solved, st_sign.total) << "sign function alone: " << summary(st_sign);
  // the sample is the one that matters: the unbalanced SB02OD refuses designs of it. Which ones
  // is decided by rounding in the reordering, so the count depends on the build: 13 of 40 in the
  // Release build (-O3, the 12 picked for it and one more), 7 under RelWithDebInfo + ASan; the
  // test asks for at least one, so that the chain's fallbacks are exercised in every build.
  const DesignStats st_old = against_scipy(cases, problems, refs, old);
  EXPECT_GE(static_cast<int>(st_old.failures.size()), 1) << "unbalanced SB02OD: " << summary(st_old);
  std::cout << "[ measured ] " << st.total << " designs vs refined scipy: " << summary(st) << "\n"
            << "[ measured ] balanced SB02OD alone: " << st_bal.solved << " of " << st_bal.total
            << ", max S error " << st_bal.worst_s_rel << "; sign function alone: " << st_sign.solved << " of "
            << st_sign.total << ", max S error " << st_sign.worst_s_rel << "; unbalanced SB02OD alone: "
            << st_old.solved << " of " << st_old.total << "\n";
}

// Not stabilisable: an equatorial orbit in the centred axial dipole. The field is then along the
// orbit normal, constant in orbital axes (B_o = k m_z (0, cos i, 0) at i = 0, see
// test_linear_model.cpp), so every torque m x B lies in the orbit plane: no pitch torque, G-bar's
// pitch row (row 5 of 6, the rate of q2) is zero and the pitch mode of F (eq. 5.18: theta2'' =
// 3 w_c^2 sigma2 theta2) is uncontrollable (Bhat, IEEE TAC 50, 1228-1233, 2005, on this loss of
// controllability). sigma2 < 0 (I1 > I3): an undamped libration on the imaginary axis; sigma2 > 0
// (I3 > I1): an unstable real mode. Both must be refused naming (A, B), not returned.
TEST(RiccatiErrors, EquatorialOrbitInAxialDipoleIsNotStabilisable) {
  Models models;
  for (const bool unstable_pitch : {false, true}) {
    DesignCase c = info4_case();
    c.thesis_conventions = false;
    c.axial_dipole = true;
    c.el.i_rad = 0.0;
    c.el.e = 0.0;
    c.inertia_kgm2 = unstable_pitch ? Eigen::Vector3d(0.6, 1.4, 1.0) : Eigen::Vector3d(1.0, 1.4, 0.6);
    const CareProblem p = problem_of(c, models);
    ASSERT_LT(p.B.row(4).norm(), 1e-12 * p.B.norm()) << "G-bar's pitch row is not zero";
    expect_error(p.A, p.B, p.Q, p.R, {"no stabilising solution", "(A, B) is not stabilisable", "uncontrollable"});
    // at i = 30 deg the same spacecraft is controllable on average and solved
    c.el.i_rad = 30.0 * kDeg;
    const CareProblem p30 = problem_of(c, models);
    EXPECT_NO_THROW((void)solve_care(p30.A, p30.B, p30.Q, p30.R)) << unstable_pitch;
  }
}

// The campaign: 1000 random designs of the thesis's scale and 200 of a CubeSat's (random_design),
// all against scipy. About a minute (most of it the 40-digit residuals of the reference); run with
// MAGADCS_CARE_CAMPAIGN=1 build/.../magadcs_tests --gtest_filter='RiccatiCampaign.*' (and
// MAGADCS_CARE_SEED=N for another draw). Tolerance 1e-8 relative in S as in RandomDesigns below.
TEST(RiccatiCampaign, ThousandRandomDesigns) {
  const char* on = std::getenv("MAGADCS_CARE_CAMPAIGN");
  if (on == nullptr || std::string(on) != "1")
    GTEST_SKIP() << "the CARE campaign (1200 designs against scipy, ~1 min) runs with MAGADCS_CARE_CAMPAIGN=1";
  MAGADCS_REQUIRE_SCIPY();
  // MAGADCS_CARE_SEED draws a fresh campaign (the default seed is the one the sample comes from)
  const char* seed_text = std::getenv("MAGADCS_CARE_SEED");
  const std::uint64_t seed = seed_text != nullptr ? std::stoull(seed_text) : kDesignSeed;
  const std::vector<DesignCase> cases = random_designs(seed, 1000, 200);
  const std::vector<CareProblem> problems = problems_of(cases);
  const std::vector<nlohmann::json> refs = scipy_references(cases, problems);
  ASSERT_EQ(refs.size(), cases.size()) << "care_reference.py --solve failed";
  std::cout << "[ measured ] campaign seed " << seed << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  const DesignStats st = against_scipy(cases, problems, refs);
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / st.total;
  EXPECT_EQ(st.solved, st.total) << summary(st);
  // the unbalanced SB02OD alone (the solver before balancing), for comparison
  CareOptions old;
  old.schur_balanced = old.sign_function = false;
  const DesignStats st_old = against_scipy(cases, problems, refs, old);
  CareOptions sign;
  sign.schur_balanced = sign.schur = false;
  const DesignStats st_sign = against_scipy(cases, problems, refs, sign);
  std::cout << "[ measured ] campaign, 1000 thesis-scale + 200 CubeSat-scale designs: " << summary(st) << "; "
            << us << " us per design (solve and comparison)\n"
            << "[ measured ] unbalanced SB02OD alone: " << st_old.solved << " of " << st_old.total
            << "; sign function alone: " << summary(st_sign) << "\n";
}

}  // namespace
}  // namespace magadcs::control
