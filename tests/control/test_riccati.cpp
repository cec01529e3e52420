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
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "magadcs/control/riccati.hpp"
#include "magadcs/error.hpp"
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

// Runs a shell command and returns its standard output; empty on failure.
std::string run(const std::string& cmd, int* status) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (f == nullptr) {
    *status = -1;
    return out;
  }
  char buf[65536];
  std::size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
  *status = pclose(f);
  return out;
}

std::string script() {
  return "/usr/bin/python3 '" + test::source_path("tests/control/care_reference.py") + "'";
}

MatrixXd to_matrix(const nlohmann::json& j) {
  MatrixXd M(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j.at(0).size()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k)
      M(i, k) = j.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(k)).get<double>();
  return M;
}

nlohmann::json to_json(const MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    std::vector<double> row(static_cast<std::size_t>(M.cols()));
    for (Eigen::Index k = 0; k < M.cols(); ++k) row[static_cast<std::size_t>(k)] = M(i, k);
    j.push_back(row);
  }
  return j;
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
  const std::string out = run(script() + " --random", &status);
  ASSERT_EQ(status, 0) << "care_reference.py --random failed";
  const nlohmann::json j = nlohmann::json::parse(out);
  const auto& systems = j.at("systems");
  ASSERT_GE(systems.size(), 50u);
  Agreement worst;
  std::string worst_name;
  int rank_deficient = 0, fewer_inputs = 0, ill = 0;
  for (const auto& s : systems) {
    const std::string name = s.at("name").get<std::string>();
    const MatrixXd A = to_matrix(s.at("A")), B = to_matrix(s.at("B")), Q = to_matrix(s.at("Q")),
                   R = to_matrix(s.at("R")), S_ref = to_matrix(s.at("S"));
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
// system, which the solver's Newton step takes to rounding (measured agreement with scipy ~1e-14).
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
                    {"A", to_json(t.A)},
                    {"B", to_json(t.B)},
                    {"Q", to_json(t.Q)},
                    {"R", to_json(t.R)}}};
  const std::string fin = testing::TempDir() + "/magadcs_care_thesis6.json";
  std::ofstream(fin) << in.dump();
  int status = 0;
  const std::string out = run(script() + " --solve < '" + fin + "'", &status);
  ASSERT_EQ(status, 0) << "care_reference.py --solve failed";
  const nlohmann::json s = nlohmann::json::parse(out).at("systems").at(0);
  const double cond = s.at("condition").get<double>();
  const Agreement a = compare("thesis6", t.A, t.B, t.Q, t.R, to_matrix(s.at("S")));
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
            << ", slowest closed-loop Re " << slowest << " 1/s; " << us << " us per solve\n";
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
  try {
    (void)solve_care(A, B, Q, R);
    ADD_FAILURE() << "no error; expected one mentioning '" << words.front() << "'";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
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

}  // namespace
}  // namespace magadcs::control
