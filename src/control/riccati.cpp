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
// Method: SLICOT SB02OD (release 5.0, Debian libslicot-dev), the method of deflating subspaces
// of Van Dooren (SIAM J. Sci. Stat. Comp. 2, 121-135, 1981, doi:10.1137/0902010) with options
//   DICO = 'C' (continuous), JOBB = 'B' (B and R given, R is not inverted: the (2n+m)-order
//   extended pencil [A 0 B; Q A^T 0; 0 B^T R] - s [I 0 0; 0 -I 0; 0 0 0] is compressed to order 2n
//   by an orthogonal transformation), FACT = 'N' (Q, R given), UPLO = 'U', JOBL = 'Z' (no cross
//   term), SORT = 'S' (stable generalized eigenvalues first, ordered QZ by LAPACK DGGES),
//   TOL = 0 (SLICOT's default, machine epsilon, for the singularity test of the compression).
// The stable deflating subspace [U11; U21] gives S = U21 U11^-1, symmetrised here.
//
// Checks after the solve (a solution is returned only if it is the stabilising one):
//   - SB02OD's INFO (1: extended pencil singular, 2: QZ failed, 3: reordering failed,
//     4: reordered eigenvalues no longer stable, 5: stable subspace dimension != n, 6: U11 singular);
//   - every eigenvalue of A - B K has Re(lambda) < -kHurwitzMargin |lambda| (damping ratio above
//     1e-9: an eigenvalue on the imaginary axis computed in floating point lands within a few
//     eps of it relative to its size, so a solution that only "stabilises" to rounding fails);
//   - the relative residual (as defined in the header) is below kResidualMax = 1e-8;
//   - S is positive semi-definite to 1e-8 ||S||_2 (the stabilising solution is, when Q >= 0).
// One Newton (Kleinman) correction refines S when the residual is above kRefineAbove: the
// Lyapunov equation (A - B K)^T D + D (A - B K) = -Res(S) is solved in Kronecker form by LU
// (n^2 unknowns; only when needed, so the usual call costs nothing extra).
//
// When no stabilising solution is found, the cause is diagnosed by PBH tests on the modes of A:
// an uncontrollable mode with Re >= 0 ((A, B) not stabilisable) or an unobservable mode of (A, Q)
// on the imaginary axis ((A, Q) not detectable). Note: an unobservable mode strictly in the right
// half plane does not prevent a stabilising solution (the LQR then mirrors it); it is returned.
//
// Thread safety: no static mutable state; SLICOT, LAPACK (reference) and BLAS keep none either.
#include "magadcs/control/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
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
constexpr double kRefineAbove = 1e-13;   // one Newton step when the residual is above this (~450 eps)
constexpr double kSNegativeTol = 1e-8;   // smallest eigenvalue of S >= -this * ||S||_2
constexpr double kPbhTol = 1e-8;         // PBH rank test: sigma_min relative to ||[A B]||_F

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

// One Newton step in correction form: (A - B K)^T D + D (A - B K) = -Res, S <- S + D.
MatrixXd newton_correction(const MatrixXd& Acl, const MatrixXd& Res) {
  const Index n = Acl.rows();
  // vec(Acl^T D + D Acl) = (I kron Acl^T + Acl^T kron I) vec(D)
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i)
      for (Index k = 0; k < n; ++k) {
        L(j * n + i, j * n + k) += Acl(k, i);  // (Acl^T D)(i, j) = sum_k Acl(k, i) D(k, j)
        L(j * n + i, k * n + i) += Acl(k, j);  // (D Acl)(i, j) = sum_k D(i, k) Acl(k, j)
      }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(Res.data(), n * n);
  const Eigen::VectorXd d = Eigen::PartialPivLU<MatrixXd>(L).solve(rhs);
  const MatrixXd D = Eigen::Map<const MatrixXd>(d.data(), n, n);
  return 0.5 * (D + D.transpose());
}

}  // namespace

CareResult solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  validate(A, B, Q, R);
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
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
  Eigen::Map<MatrixXd>(a, n, n) = A;
  Eigen::Map<MatrixXd>(b, n, m) = B;
  Eigen::Map<MatrixXd>(q, n, n) = Q;
  Eigen::Map<MatrixXd>(r, m, m) = R;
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
    no_stabilising_solution(A, B, Q, info <= 6 ? kInfo[info] : "SB02OD: INFO = " + std::to_string(info));
  }

  CareResult res;
  const Eigen::Map<const MatrixXd> X(x, n, n);
  res.S = 0.5 * (X + X.transpose());
  const Eigen::LLT<MatrixXd> Rllt(R);
  MatrixXd Res;
  evaluate(A, B, Q, Rllt, res.S, res.K, Res, res.residual_rel);
  if (res.residual_rel > kRefineAbove) {
    CareResult ref;
    ref.S = res.S + newton_correction(A - B * res.K, Res);
    MatrixXd Res2;
    evaluate(A, B, Q, Rllt, ref.S, ref.K, Res2, ref.residual_rel);
    if (ref.residual_rel < res.residual_rel) res = std::move(ref);
  }

  const MatrixXd Acl = A - B * res.K;
  res.closed_loop_eigenvalues = Eigen::EigenSolver<MatrixXd>(Acl, false).eigenvalues();
  for (Index k = 0; k < n; ++k) {
    const std::complex<double> l = res.closed_loop_eigenvalues(k);
    if (!(l.real() < -kHurwitzMargin * std::abs(l)))
      no_stabilising_solution(A, B, Q,
                              "A - B K has the eigenvalue " + num(l) + ", not in the open left half plane");
  }
  if (!(res.residual_rel <= kResidualMax))
    no_stabilising_solution(A, B, Q,
                            "relative residual " + num(res.residual_rel) + " > " + num(kResidualMax));
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(res.S, Eigen::EigenvaluesOnly);
  if (es.eigenvalues()(0) < -kSNegativeTol * es.eigenvalues().cwiseAbs().maxCoeff())
    no_stabilising_solution(
        A, B, Q, "S is not positive semi-definite (smallest eigenvalue " + num(es.eigenvalues()(0)) + ")");
  return res;
}

}  // namespace magadcs::control
