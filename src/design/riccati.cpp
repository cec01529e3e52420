// The continuous algebraic Riccati equation of the constant-coefficient LQR.
//
// In steady state (S-dot = 0) the Riccati differential equation of thesis eq. 5.43 becomes
//
//   A^T S + S A - S B R^-1 B^T S + Q = 0                                   (eq. 5.43, S-dot = 0)
//
// with A = F (eq. 5.34), B = G-bar (the orbit-averaged input matrix) and the thesis's control
// weight written R here (the thesis calls it B). The gain is K = R^-1 B^T S and u = -K x
// (eq. 5.44-5.45 with the sign of thesis-errata item 3).
//
// Balancing (every method works on the balanced problem). With x = D x~ (D diagonal, powers
// of two), time t = tau t~ and input u = e u~ (tau, e powers of two):
//   A~ = tau D^-1 A D,  B~ = tau e D^-1 B,  R~ = tau e^2 R,  Q~ = tau D Q D,  S = D^-1 S~ D^-1
// (the CARE of A~, B~, Q~, R~ is tau D (CARE of A, B, Q, R) D, so S~ = D S D exactly: powers of
// two scale without rounding). On the Hamiltonian H = [A -G; -Q -A^T], G = B R^-1 B^T, the state
// scaling is the symplectic similarity diag(D^-1, D) (Benner, SIAM J. Sci. Comput. 22, 1885-1904,
// 2001, doi:10.1137/S1064827500367993): D is chosen by sweeps of the Osborne/Parlett-Reinsch
// iteration of LAPACK DGEBAL made symplectic, equalising for each state i the norm of row i of H
// (row i of A off the diagonal, row i of G: they scale by 1/d_i) with that of column i (column i
// of A off the diagonal, column i of Q: they scale by d_i). F of eq. 5.34 has a unit identity block
// beside w_c^2 ~ 1e-6 gravity-gradient terms and G-bar ~ 1e-10 beside Q ~ 1: unbalanced, the
// Hamiltonian's eigenvalues (the closed-loop poles, ~1e-3 1/s) are ~1e-4 of ||H||, and rounding in
// the QZ reordering can push one across the imaginary axis (SB02OD INFO = 4, about 1 design in 60
// of the thesis's scale); balanced, every block is O(1) in units of the orbital rate. tau brings
// ||A~||, ||Q~||, ||G~|| to about 1 and e brings ||R~||_1 to about 1: SB02OD (release 5.0 has no
// SCAL option) always scales Q and R together so that ||Q||_1 + ||R||_1 = 1, which then changes the
// balance of Q~ and G~ by at most a factor 4.
//
// Methods, tried in order; the first solution passing the checks below is returned:
//   1. schur_balanced: SLICOT SB02OD (release 5.0, Debian libslicot-dev) on the balanced problem,
//      the method of deflating subspaces of Van Dooren (SIAM J. Sci. Stat. Comp. 2, 121-135, 1981,
//      doi:10.1137/0902010) with options DICO = 'C' (continuous), JOBB = 'B' (B and R given, R is
//      not inverted: the (2n+m)-order extended pencil [A 0 B; Q A^T 0; 0 B^T R] - s [I 0 0; 0 -I 0;
//      0 0 0] is compressed to order 2n by an orthogonal transformation), FACT = 'N' (Q, R given),
//      UPLO = 'U', JOBL = 'Z' (no cross term), SORT = 'S' (stable generalized eigenvalues first,
//      ordered QZ by LAPACK DGGES), TOL = 0 (SLICOT's default, machine epsilon, for the
//      singularity test of the compression). The stable deflating subspace [U11; U21] gives
//      S~ = U21 U11^-1, symmetrised here.
//   2. schur: the same on the problem as given (the method before balancing existed), in case the
//      balancing itself is what hurts a problem.
//   3. sign_function: the matrix sign function of the balanced Hamiltonian by Newton's iteration
//      Z <- (Z / c + c Z^-1) / 2 with determinant scaling c = |det Z|^(1/2n) (Byers, Linear Algebra
//      Appl. 85, 267-279, 1987): W = sign(H~) has W [I; S~] = -[I; S~] on the stable
//      invariant subspace, so [W12; W22 + I] S~ = -[W11 + I; W21], solved by least squares (QR).
//      It needs no eigenvalue ordering, so it cannot fail the way INFO = 4 does; it fails (does
//      not converge) only with Hamiltonian eigenvalues on or very near the imaginary axis.
// Each candidate is refined by Newton's method (Kleinman, IEEE TAC 13, 114-115, 1968,
// doi:10.1109/TAC.1968.1098829) in correction form on the balanced problem: the Lyapunov equation
// (A~ - B~ K~)^T D + D (A~ - B~ K~) = -Res(S~) is solved in Kronecker form by LU (n^2 unknowns),
// S~ <- S~ + D, repeated while the residual is above kRefineAbove and at least halves (quadratic
// convergence from a stabilising S~; at most kMaxNewton steps). On the usual call SB02OD's
// balanced solution is already at rounding and no step is taken.
//
// Checks of each candidate (a solution is returned only if it is the stabilising one):
//   - every eigenvalue of A - B K has Re(lambda) < -kHurwitzMargin |lambda| (damping ratio above
//     1e-9: an eigenvalue on the imaginary axis computed in floating point lands within a few
//     eps of it relative to its size, so a solution that only "stabilises" to rounding fails);
//   - the relative residual (as defined in the header, in the given coordinates) is below
//     kResidualMax = 1e-8;
//   - S is positive semi-definite to 1e-8 ||S||_2 (the stabilising solution is, when Q >= 0).
// SB02OD's INFO (1: extended pencil singular, 2: QZ failed, 3: reordering failed, 4: reordered
// eigenvalues no longer stable, 5: stable subspace dimension != n, 6: U11 singular) or a failed
// check sends the solver to the next method; the reasons are kept for the error message.
//
// Condition: the first-order relative condition number of the balanced CARE,
//   kappa = ||L^-1|| (||Q~|| + 2 ||A~|| ||S~|| + ||S~ G~ S~||) / ||S~||,
//   L(X) = (A~ - G~ S~)^T X + X (A~ - G~ S~)
// (Frobenius norms; ||L^-1|| as 1 / sigma_min of the Kronecker form, estimated here by LAPACK
// DGECON in the 1-norm, within a factor n of it), the first-order bound of Sun (SIAM J. Matrix Anal. Appl. 19,
// 39-65, 1998) in the simplified form of tests/control/care_reference.py. Balanced,
// because rounding the given entries is an entrywise relative perturbation, which the power-of-two
// scaling carries unchanged to the balanced problem: kappa eps bounds the effect of representing
// the data, where the norm-wise figure of the unbalanced F (a unit block beside 1e-6 entries) is
// larger by orders of magnitude and says little.
//
// When every method fails, the cause is diagnosed by PBH tests on the modes of A: an
// uncontrollable mode with Re >= 0 ((A, B) not stabilisable) or an unobservable mode of (A, Q)
// on the imaginary axis ((A, Q) not detectable). Note: an unobservable mode strictly in the right
// half plane does not prevent a stabilising solution (the LQR then mirrors it); it is returned.
//
// Thread safety: no static mutable state; SLICOT, LAPACK (reference) and BLAS keep none either.
#include "magadcs/design/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "magadcs/error.hpp"

extern "C" {
// SLICOT SB02OD (Fortran 77): all arguments by reference, the lengths of the six CHARACTER
// arguments appended by value (gfortran passes them as size_t).
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo, const char* jobl,
             const char* sort, const int* n, const int* m, const int* p, double* a, const int* lda, double* b,
             const int* ldb, double* q, const int* ldq, double* r, const int* ldr, double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai, double* beta, double* s,
             const int* lds, double* t, const int* ldt, double* u, const int* ldu, const double* tol,
             int* iwork, double* dwork, const int* ldwork, int* bwork, int* info, std::size_t dico_len,
             std::size_t jobb_len, std::size_t fact_len, std::size_t uplo_len, std::size_t jobl_len,
             std::size_t sort_len);
// LAPACK: LU factorisation and the reciprocal condition number in the 1-norm from it.
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm, double* rcond,
             double* work, int* iwork, int* info, std::size_t norm_len);
}

namespace magadcs::control {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSymmetryTol = 1e-12;   // relative to max |entry|
constexpr double kQNegativeTol = 1e-12;  // smallest eigenvalue of Q >= -this * ||Q||_2
constexpr double kHurwitzMargin = 1e-9;  // Re(lambda) < -this * |lambda| for every closed-loop lambda
constexpr double kResidualMax = 1e-8;    // beyond this the returned S would not be a solution
// Newton steps while the residual is above this: ~450 eps, the level a backward-stable solution
// reaches on these problems (1e-16..1e-14 measured); below it a step only moves rounding
constexpr double kRefineAbove = 1e-13;
// Newton's method converges quadratically from a stabilising S: one step takes the unbalanced
// SB02OD's 5e-10 on the thesis-like test system to rounding, and the 1200-design campaign never
// needed more than one; 8 bounds the work when a step stalls without the halving test catching it
constexpr int kMaxNewton = 8;
constexpr double kSNegativeTol = 1e-8;   // smallest eigenvalue of S >= -this * ||S||_2
constexpr double kPbhTol = 1e-8;         // PBH rank test: sigma_min relative to ||[A B]||_F
// Balancing sweeps: DGEBAL's test, a state is rescaled only when that lowers the sum of its row
// and column norms (squared) below 0.95 of their value (a power of two at a time, so the sweeps
// end); a handful of sweeps for n = 6, 40 is a bound, not a target.
constexpr int kBalanceSweeps = 40;
constexpr double kBalanceGain = 0.95;
// |log2 d_i| at most this: a scale of 2^60 ~ 1e18 already means a state the problem does not
// couple; beyond it the balanced blocks would under- or overflow in products
constexpr int kBalanceMaxExp = 60;
// Sign iteration: stop when ||Z_k+1 - Z_k||_1 <= kSignStep ||Z_k+1||_1. The iteration converges
// quadratically, so the step then taken is the error of Z_k and that of Z_k+1 is ~its square,
// rounding level; Newton refinement follows anyway. 1e-8: well above the rounding floor of a
// 2n x 2n inverse (n eps cond), which the iteration could never get below.
constexpr double kSignStep = 1e-8;
// Iterations allowed: determinant scaling makes the iteration converge in a few tens at most for
// any eigenvalue spread (every campaign design converged within it); 100 means it is not
// converging (Hamiltonian eigenvalues on or at rounding from the imaginary axis)
constexpr int kSignMaxIter = 100;

std::string num(double v) { return format_number(v, 4); }

std::string num(std::complex<double> v) {
  std::ostringstream o;
  o.precision(4);
  o << v.real() << (v.imag() < 0 ? " - " : " + ") << std::abs(v.imag()) << "i";
  return o.str();
}

std::string dims(const MatrixXd& M) { return std::to_string(M.rows()) + " x " + std::to_string(M.cols()); }

[[noreturn]] void fail(const std::string& what) { throw Error("solve_care: " + what); }

void require_finite(const MatrixXd& M, const char* name) {
  for (Index j = 0; j < M.cols(); ++j)
    for (Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j)))
        fail(std::string(name) + " has a non-finite entry at (" + std::to_string(i) + ", " +
             std::to_string(j) + ")");
}

void require_symmetric(const MatrixXd& M, const char* name) {
  const double scale = M.cwiseAbs().maxCoeff();
  const double asym = (M - M.transpose()).cwiseAbs().maxCoeff();
  if (asym > kSymmetryTol * scale)
    fail(std::string(name) + " is not symmetric (max |" + name + " - " + name + "^T| = " + num(asym) +
         ", more than " + num(kSymmetryTol) + " of max |" + name + "| = " + num(scale) + ")");
}

void validate(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  if (A.rows() != A.cols()) fail("A is " + dims(A) + ", it must be square (n x n)");
  const Index n = A.rows();
  if (n == 0) fail("A is empty (n = 0)");
  if (B.rows() != n)
    fail("B is " + dims(B) + ", it must have n = " + std::to_string(n) + " rows (those of A)");
  const Index m = B.cols();
  if (m == 0) fail("B has no columns (no inputs)");
  if (Q.rows() != n || Q.cols() != n) fail("Q is " + dims(Q) + ", it must be n x n = " + dims(A));
  if (R.rows() != m || R.cols() != m)
    fail("R is " + dims(R) + ", it must be m x m with m = " + std::to_string(m) + " (the columns of B)");
  require_finite(A, "A");
  require_finite(B, "B");
  require_finite(Q, "Q");
  require_finite(R, "R");
  require_symmetric(Q, "Q");
  require_symmetric(R, "R");
  {
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(Q, Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues()(0), hi = es.eigenvalues().cwiseAbs().maxCoeff();
    if (lo < -kQNegativeTol * hi)
      fail("Q is not positive semi-definite (smallest eigenvalue " + num(lo) + " < -" + num(kQNegativeTol) +
           " ||Q||_2 = " + num(-kQNegativeTol * hi) + ")");
  }
  {
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(R, Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues()(0), hi = es.eigenvalues()(m - 1);
    // numerically nonsingular: R^-1 must mean something in double precision
    if (!(lo > static_cast<double>(m) * kEps * std::abs(hi)) || !(hi > 0.0))
      fail("R is not positive definite (smallest eigenvalue " + num(lo) + ", largest " + num(hi) +
           "; it needs smallest > m eps largest)");
  }
}

// Smallest PBH margin sigma_min([A - lambda I, M]) (or the stacked [A - lambda I; M] when
// rows) over the eigenvalues of A selected by pick, relative to ||A||_F + ||M||_F; the worst
// eigenvalue in *where.
template <class Pick>
double pbh(const MatrixXd& A, const MatrixXd& M, bool rows, const Eigen::VectorXcd& eig, Pick pick,
           std::complex<double>* where) {
  const Index n = A.rows();
  const double scale = A.norm() + M.norm() + std::numeric_limits<double>::min();
  double worst = std::numeric_limits<double>::infinity();
  for (Index k = 0; k < eig.size(); ++k) {
    if (!pick(eig(k))) continue;
    Eigen::MatrixXcd P = rows ? Eigen::MatrixXcd(n + M.rows(), n) : Eigen::MatrixXcd(n, n + M.cols());
    const Eigen::MatrixXcd Ash = A.cast<std::complex<double>>() - eig(k) * Eigen::MatrixXcd::Identity(n, n);
    P << Ash, M.cast<std::complex<double>>();  // beside Ash, or below it when rows
    const double s = Eigen::JacobiSVD<Eigen::MatrixXcd>(P).singularValues().minCoeff() / scale;
    if (s < worst) {
      worst = s;
      *where = eig(k);
    }
  }
  return worst;
}

// Called when no stabilising solution was obtained: says why.
[[noreturn]] void no_stabilising_solution(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                          const std::string& symptom) {
  const Eigen::VectorXcd eig = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
  const double a_scale = A.norm() + std::numeric_limits<double>::min();
  // "on or right of the imaginary axis", to the accuracy of computed eigenvalues (defective
  // ones, e.g. a double integrator's, are only good to ~sqrt(eps))
  const double axis = 1e-6 * a_scale;
  std::complex<double> where_b, where_q;
  const double mb = pbh(
      A, B, false, eig, [&](std::complex<double> l) { return l.real() >= -axis; }, &where_b);
  const double mq = pbh(
      A, Q, true, eig, [&](std::complex<double> l) { return std::abs(l.real()) <= axis; }, &where_q);
  std::string cause;
  if (mb < kPbhTol)
    cause = "(A, B) is not stabilisable: the mode of A at " + num(where_b) +
            " is uncontrollable (PBH: sigma_min([A - lambda I, B]) = " + num(mb) + " relative)";
  if (mq < kPbhTol)
    cause += std::string(cause.empty() ? "" : "; ") + "(A, Q) is not detectable: the mode of A at " +
             num(where_q) +
             " on the imaginary axis is unobserved by Q (PBH: sigma_min([A - lambda I; Q]) = " + num(mq) +
             " relative)";
  if (cause.empty())
    cause = "the problem is too close to one without (Hamiltonian eigenvalues near the imaginary axis)";
  fail("no stabilising solution: " + cause + " [" + symptom + "]");
}

// K = R^-1 B^T S and the residual of eq. 5.43 (S-dot = 0) as defined in the header.
void evaluate(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const Eigen::LLT<MatrixXd>& Rllt,
              const MatrixXd& S, MatrixXd& K, MatrixXd& Res, double& residual_rel) {
  const MatrixXd BtS = B.transpose() * S;
  K = Rllt.solve(BtS);
  const MatrixXd AtS = A.transpose() * S;
  const MatrixXd SGS = BtS.transpose() * K;
  Res = AtS + AtS.transpose() - SGS + Q;
  const double den = 2.0 * AtS.norm() + SGS.norm() + Q.norm();
  residual_rel = den > 0.0 ? Res.norm() / den : Res.norm();
}

// The Kronecker form of X -> Acl^T X + X Acl: vec(Acl^T X + X Acl) = (I kron Acl^T + Acl^T kron I) vec(X).
MatrixXd lyapunov_operator(const MatrixXd& Acl) {
  const Index n = Acl.rows();
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i)
      for (Index k = 0; k < n; ++k) {
        L(j * n + i, j * n + k) += Acl(k, i);  // (Acl^T X)(i, j) = sum_k Acl(k, i) X(k, j)
        L(j * n + i, k * n + i) += Acl(k, j);  // (X Acl)(i, j) = sum_k X(i, k) Acl(k, j)
      }
  return L;
}

// One Newton step in correction form: (A - B K)^T D + D (A - B K) = -Res, S <- S + D.
MatrixXd newton_correction(const MatrixXd& Acl, const MatrixXd& Res) {
  const Index n = Acl.rows();
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(Res.data(), n * n);
  const Eigen::VectorXd d = Eigen::PartialPivLU<MatrixXd>(lyapunov_operator(Acl)).solve(rhs);
  const MatrixXd D = Eigen::Map<const MatrixXd>(d.data(), n, n);
  return 0.5 * (D + D.transpose());
}

// The balanced problem of the header comment: x = D x~ (D = diag(d)), t = tau t~, u = e u~.
struct Balanced {
  Eigen::VectorXd d;
  double tau = 1.0, e = 1.0;
  MatrixXd A, B, Q, R, G;  // A~, B~, Q~, R~ and G~ = B~ R~^-1 B~^T
  Eigen::LLT<MatrixXd> Rllt;
};

Balanced make_balanced(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                       const Eigen::VectorXd& d, double tau, double e) {
  Balanced p;
  p.d = d;
  p.tau = tau;
  p.e = e;
  const Eigen::ArrayXd inv = d.array().inverse();
  p.A = tau * (inv.matrix().asDiagonal() * A * d.asDiagonal());
  p.B = (tau * e) * (inv.matrix().asDiagonal() * B);
  p.Q = tau * (d.asDiagonal() * Q * d.asDiagonal());
  p.R = (tau * e * e) * R;
  p.Rllt.compute(p.R);
  p.G = p.B * p.Rllt.solve(p.B.transpose());
  p.G = 0.5 * (p.G + p.G.transpose());
  return p;
}

double pow2_nearest(double x) { return std::ldexp(1.0, static_cast<int>(std::lround(std::log2(x)))); }

// The symplectic balancing of H = [A -G; -Q -A^T] by D (header comment), then tau and e.
Balanced balance(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                 const Eigen::LLT<MatrixXd>& Rllt) {
  const Index n = A.rows();
  const MatrixXd G = B * Rllt.solve(B.transpose());
  Eigen::VectorXi ex = Eigen::VectorXi::Zero(n);  // d_i = 2^ex_i
  for (int sweep = 0; sweep < kBalanceSweeps; ++sweep) {
    bool changed = false;
    for (Index i = 0; i < n; ++i) {
      double r = 0.0, c = 0.0;  // squared norms of row i of [A G] and column i of [A; Q], scaled
      for (Index j = 0; j < n; ++j) {
        const int dij = ex(j) - ex(i), sij = ex(i) + ex(j);
        if (j != i) {
          r += std::pow(std::ldexp(A(i, j), dij), 2);   // A~(i, j) = A(i, j) d_j / d_i
          c += std::pow(std::ldexp(A(j, i), -dij), 2);  // A~(j, i) = A(j, i) d_i / d_j
        }
        r += std::pow(std::ldexp(G(i, j), -sij), 2);  // G~(i, j) = G(i, j) / (d_i d_j)
        c += std::pow(std::ldexp(Q(j, i), sij), 2);   // Q~(j, i) = Q(j, i) d_i d_j
      }
      if (!(r > 0.0) || !(c > 0.0) || !std::isfinite(r + c)) continue;  // nothing to balance against
      // d_i -> f d_i scales r by 1/f^2 and c by f^2 (the diagonal of G and Q by f^-4, f^4: the
      // next sweep corrects for them); f^4 = r / c minimises r / f^2 + c f^2
      int k = static_cast<int>(std::lround(std::log2(r / c) / 4.0));
      k = std::clamp(ex(i) + k, -kBalanceMaxExp, kBalanceMaxExp) - ex(i);
      if (k == 0) continue;
      const double f2 = std::ldexp(1.0, 2 * k);
      if (r / f2 + c * f2 >= kBalanceGain * (r + c)) continue;
      ex(i) += k;
      changed = true;
    }
    if (!changed) break;
  }
  Eigen::VectorXd d(n);
  for (Index i = 0; i < n; ++i) d(i) = std::ldexp(1.0, ex(i));
  // tau: the largest of ||A~||_1, ||Q~||_1, ||G~||_1 to about 1; e: ||R~||_1 to about 1
  const Balanced unit = make_balanced(A, B, Q, R, d, 1.0, 1.0);
  const double big = std::max({unit.A.cwiseAbs().colwise().sum().maxCoeff(),
                               unit.Q.cwiseAbs().colwise().sum().maxCoeff(),
                               unit.G.cwiseAbs().colwise().sum().maxCoeff()});
  const double tau = big > 0.0 && std::isfinite(big) ? pow2_nearest(1.0 / big) : 1.0;
  const double rn = tau * R.cwiseAbs().colwise().sum().maxCoeff();
  const double e = std::sqrt(pow2_nearest(1.0 / rn));  // e^2 a power of two
  return make_balanced(A, B, Q, R, d, tau, std::isfinite(e) && e > 0.0 ? e : 1.0);
}

// The problem as given, in the same form (method 2).
Balanced unbalanced(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  return make_balanced(A, B, Q, R, Eigen::VectorXd::Ones(A.rows()), 1.0, 1.0);
}

// SB02OD on p; the symmetrised solution or false with the reason in *why.
bool schur_solve(const Balanced& pr, MatrixXd& X_out, std::string* why) {
  const int n = static_cast<int>(pr.A.rows());
  const int m = static_cast<int>(pr.B.cols());
  const int nn = 2 * n, nnm = 2 * n + m;

  // One block for SB02OD's arrays. A, B, Q and R are copied: SB02OD scales Q and R in place
  // (and restores them only to rounding), so the caller's matrices are never handed to it.
  const int ldwork = std::max({14 * n + 23, 16 * n, nnm, 3 * m, 64 * nnm});  // minimum 5.0, room for blocking
  const std::size_t sz_a = static_cast<std::size_t>(n) * n, sz_b = static_cast<std::size_t>(n) * m,
                    sz_r = static_cast<std::size_t>(m) * m, sz_s = static_cast<std::size_t>(nnm) * nnm,
                    sz_t = static_cast<std::size_t>(nnm) * nn, sz_u = static_cast<std::size_t>(nn) * nn;
  std::vector<double> work(3 * sz_a + sz_b + sz_r + 3 * static_cast<std::size_t>(nn) + sz_s + sz_t + sz_u +
                           static_cast<std::size_t>(ldwork));
  double* p = work.data();
  auto take = [&p](std::size_t k) {
    double* q = p;
    p += k;
    return q;
  };
  double* a = take(sz_a);
  double* b = take(sz_b);
  double* q = take(sz_a);
  double* r = take(sz_r);
  double* x = take(sz_a);
  double* alfar = take(nn);
  double* alfai = take(nn);
  double* beta = take(nn);
  double* s = take(sz_s);
  double* t = take(sz_t);
  double* u = take(sz_u);
  double* dwork = take(static_cast<std::size_t>(ldwork));
  Eigen::Map<MatrixXd>(a, n, n) = pr.A;
  Eigen::Map<MatrixXd>(b, n, m) = pr.B;
  Eigen::Map<MatrixXd>(q, n, n) = pr.Q;
  Eigen::Map<MatrixXd>(r, m, m) = pr.R;
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, m, nn}) + nn));  // then BWORK (LOGICAL = int)
  int* bwork = iwork.data() + std::max({1, m, nn});

  const int p_unused = 0, ldl = 1;
  double l_unused = 0.0, rcond = 0.0;
  const double tol = 0.0;
  int info = 0;
  sb02od_("C", "B", "N", "U", "Z", "S", &n, &m, &p_unused, a, &n, b, &n, q, &n, r, &m, &l_unused, &ldl,
          &rcond, x, &n, alfar, alfai, beta, s, &nnm, t, &nnm, u, &nn, &tol, iwork.data(), dwork, &ldwork,
          bwork, &info, 1, 1, 1, 1, 1, 1);
  if (info < 0) fail("internal error: SB02OD rejected argument " + std::to_string(-info));
  if (info > 0) {
    static constexpr const char* kInfo[] = {
        "",
        "SB02OD: the extended matrix pencil is singular",
        "SB02OD: the QZ algorithm failed",
        "SB02OD: reordering the generalized eigenvalues failed",
        "SB02OD: after reordering, rounding moved eigenvalues out of the stable set",
        "SB02OD: the stable deflating subspace does not have dimension n",
        "SB02OD: U11 of the stable deflating subspace is singular",
    };
    *why = info <= 6 ? kInfo[info] : "SB02OD: INFO = " + std::to_string(info);
    return false;
  }
  const Eigen::Map<const MatrixXd> X(x, n, n);
  X_out = 0.5 * (X + X.transpose());
  return true;
}

// The sign function of H~ = [A~ -G~; -Q~ -A~^T] and S~ from it (method 3).
bool sign_solve(const Balanced& pr, MatrixXd& X_out, std::string* why) {
  const Index n = pr.A.rows(), nn = 2 * n;
  MatrixXd Z(nn, nn);
  Z << pr.A, -pr.G, -pr.Q, -pr.A.transpose();
  bool converged = false;
  for (int it = 0; it < kSignMaxIter && !converged; ++it) {
    const Eigen::PartialPivLU<MatrixXd> lu(Z);
    // |det Z| from the diagonal of U, in logarithms (the product over- or underflows easily)
    double log_det = 0.0;
    for (Index k = 0; k < nn; ++k) log_det += std::log(std::abs(lu.matrixLU()(k, k)));
    if (!std::isfinite(log_det)) {
      *why = "sign function: the iterate became singular (a Hamiltonian eigenvalue at zero)";
      return false;
    }
    const double c = std::exp(log_det / static_cast<double>(nn));
    MatrixXd Znext = 0.5 * (Z / c + c * lu.inverse());
    const double step = (Znext - Z).cwiseAbs().colwise().sum().maxCoeff();
    converged = step <= kSignStep * Znext.cwiseAbs().colwise().sum().maxCoeff();
    Z = std::move(Znext);
    if (!Z.allFinite()) break;
  }
  if (!converged || !Z.allFinite()) {
    *why = "sign function: no convergence in " + std::to_string(kSignMaxIter) +
           " iterations (Hamiltonian eigenvalues on or near the imaginary axis)";
    return false;
  }
  // [W12; W22 + I] X = -[W11 + I; W21]
  MatrixXd lhs(nn, n), rhs(nn, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << Z.topLeftCorner(n, n) + MatrixXd::Identity(n, n), Z.bottomLeftCorner(n, n);
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(lhs);
  if (qr.rank() < n) {
    *why = "sign function: the stable invariant subspace is not a graph [I; S] (rank-deficient)";
    return false;
  }
  const MatrixXd X = -qr.solve(rhs);
  if (!X.allFinite()) {
    *why = "sign function: non-finite solution";
    return false;
  }
  X_out = 0.5 * (X + X.transpose());
  return true;
}

// Newton (Kleinman) refinement of S~ on the balanced problem; returns the steps taken.
int refine(const Balanced& pr, MatrixXd& X) {
  MatrixXd K, Res;
  double rel = 0.0;
  evaluate(pr.A, pr.B, pr.Q, pr.Rllt, X, K, Res, rel);
  int steps = 0;
  while (rel > kRefineAbove && steps < kMaxNewton) {
    MatrixXd Xn = X + newton_correction(pr.A - pr.B * K, Res);
    MatrixXd Kn, Resn;
    double rel_n = 0.0;
    evaluate(pr.A, pr.B, pr.Q, pr.Rllt, Xn, Kn, Resn, rel_n);
    if (!(rel_n < 0.5 * rel)) {  // stalled at rounding (or diverging): keep the better one
      if (rel_n < rel) {
        X = std::move(Xn);
        ++steps;
      }
      break;
    }
    X = std::move(Xn);
    K = std::move(Kn);
    Res = std::move(Resn);
    rel = rel_n;
    ++steps;
  }
  return steps;
}

// The condition estimate of the header comment for the balanced solution X.
double condition_estimate(const Balanced& pr, const MatrixXd& X) {
  const int nsq = static_cast<int>(X.rows() * X.rows());
  MatrixXd L = lyapunov_operator(pr.A - pr.G * X);
  const double anorm = L.cwiseAbs().colwise().sum().maxCoeff();
  std::vector<int> ipiv(static_cast<std::size_t>(nsq)), iwork(static_cast<std::size_t>(nsq));
  std::vector<double> work(4 * static_cast<std::size_t>(nsq));
  int info = 0;
  dgetrf_(&nsq, &nsq, L.data(), &nsq, ipiv.data(), &info);
  if (info != 0) return std::numeric_limits<double>::infinity();  // singular: no first-order bound
  double rcond = 0.0;
  dgecon_("1", &nsq, L.data(), &nsq, &anorm, &rcond, work.data(), iwork.data(), &info, 1);
  if (info != 0 || !(rcond > 0.0)) return std::numeric_limits<double>::infinity();
  const double inv_norm = 1.0 / (rcond * anorm);  // ||L^-1||_1
  const double xn = X.norm();
  if (!(xn > 0.0)) return 1.0;  // S = 0 (Q = 0, A stable): exact, nothing relative to measure
  return inv_norm * (pr.Q.norm() + 2.0 * pr.A.norm() * xn + (X * pr.G * X).norm()) / xn;
}

}  // namespace

const char* to_string(CareMethod m) {
  switch (m) {
    case CareMethod::schur_balanced:
      return "schur_balanced";
    case CareMethod::schur:
      return "schur";
    case CareMethod::sign_function:
      return "sign_function";
  }
  return "?";
}

CareResult solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  return solve_care(A, B, Q, R, CareOptions{});
}

CareResult solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                      const CareOptions& options) {
  validate(A, B, Q, R);
  const Index n = A.rows();
  const Eigen::LLT<MatrixXd> Rllt(R);
  const Balanced bal = balance(A, B, Q, R, Rllt);
  std::string symptoms;
  auto note = [&symptoms](CareMethod m, const std::string& why) {
    symptoms += std::string(symptoms.empty() ? "" : "; ") + to_string(m) + ": " + why;
  };

  for (const CareMethod method : {CareMethod::schur_balanced, CareMethod::schur, CareMethod::sign_function}) {
    if (!(method == CareMethod::schur_balanced   ? options.schur_balanced
          : method == CareMethod::schur ? options.schur
                                        : options.sign_function))
      continue;
    const Balanced unb = method == CareMethod::schur ? unbalanced(A, B, Q, R) : Balanced{};
    const Balanced& pr = method == CareMethod::schur ? unb : bal;
    MatrixXd X;
    std::string why;
    if (!(method == CareMethod::sign_function ? sign_solve(pr, X, &why) : schur_solve(pr, X, &why))) {
      note(method, why);
      continue;
    }
    CareResult res;
    res.method = method;
    res.newton_steps = refine(pr, X);
    const Eigen::ArrayXd inv = pr.d.array().inverse();
    res.S = inv.matrix().asDiagonal() * X * inv.matrix().asDiagonal();  // S = D^-1 S~ D^-1, exact
    MatrixXd Res;
    evaluate(A, B, Q, Rllt, res.S, res.K, Res, res.residual_rel);

    const MatrixXd Acl = A - B * res.K;
    res.closed_loop_eigenvalues = Eigen::EigenSolver<MatrixXd>(Acl, false).eigenvalues();
    bool stable = true;
    for (Index k = 0; k < n && stable; ++k) {
      const std::complex<double> l = res.closed_loop_eigenvalues(k);
      if (!(l.real() < -kHurwitzMargin * std::abs(l))) {
        note(method, "A - B K has the eigenvalue " + num(l) + ", not in the open left half plane");
        stable = false;
      }
    }
    if (!stable) continue;
    if (!(res.residual_rel <= kResidualMax)) {
      note(method, "relative residual " + num(res.residual_rel) + " > " + num(kResidualMax));
      continue;
    }
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(res.S, Eigen::EigenvaluesOnly);
    if (es.eigenvalues()(0) < -kSNegativeTol * es.eigenvalues().cwiseAbs().maxCoeff()) {
      note(method, "S is not positive semi-definite (smallest eigenvalue " + num(es.eigenvalues()(0)) + ")");
      continue;
    }
    res.condition = condition_estimate(pr, X);
    return res;
  }
  no_stabilising_solution(A, B, Q, symptoms.empty() ? "no method enabled" : symptoms);
}

}  // namespace magadcs::control
