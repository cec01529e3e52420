// The continuous algebraic Riccati equation of the constant-coefficient LQR (thesis eq. 5.43-5.45).
//
//   A^T S + S A - S B R^-1 B^T S + Q = 0,   K = R^-1 B^T S,   u = -K x
//
// solved for the stabilising solution (A - B K Hurwitz). Sign convention: thesis-errata item 3
// (the printed gains are K = +R^-1 G-bar^T S with M~ = -K x; eq. 5.44's minus taken literally
// anti-damps).
#pragma once

#include <Eigen/Core>

namespace magadcs::control {

// The method that produced a solution, in the order solve_care tries them (src/control/riccati.cpp).
enum class CareMethod {
  schur_balanced,  // SLICOT SB02OD on the symplectically balanced, time- and input-scaled problem
  schur,           // SB02OD on the problem as given
  sign_function,   // Newton's iteration for the sign of the balanced Hamiltonian (determinant scaled)
};
const char* to_string(CareMethod m);  // "schur_balanced", "schur", "sign_function"

struct CareResult {
  Eigen::MatrixXd S;                         // n x n, symmetric positive semi-definite
  Eigen::MatrixXd K;                         // m x n, R^-1 B^T S
  Eigen::VectorXcd closed_loop_eigenvalues;  // of A - B K, all with negative real part
  double residual_rel = 0.0;  // ||A^T S + S A - S B R^-1 B^T S + Q||_F / (||A^T S||+||S A||+||S G S||+||Q||)
  // First-order relative condition number of the balanced CARE (an estimate, within a factor n of
  // the Frobenius-norm figure): condition * eps bounds the relative change of the balanced S from
  // rounding the data; see src/control/riccati.cpp.
  double condition = 0.0;
  CareMethod method = CareMethod::schur_balanced;
  int newton_steps = 0;  // Newton (Kleinman) refinement steps taken after the method
};

// Balances the problem (a diagonal symplectic scaling of the Hamiltonian by powers of two, with
// time and input scaling), solves by SLICOT SB02OD (generalized Schur method on the extended
// pencil, R not inverted), then, if that fails or its solution fails the checks below, by SB02OD
// on the problem as given, then by the matrix sign function of the balanced Hamiltonian; each
// candidate is refined by Newton (Kleinman) steps while its residual is above ~450 eps and
// halving. See src/control/riccati.cpp.
// A: n x n (1/s), B: n x m, Q: n x n, R: m x m in any consistent units (S then has those of
// Q / (1/s)); n, m >= 1.
//
// Throws magadcs::Error naming the cause when A, B, Q, R have inconsistent sizes or non-finite
// entries, Q is not symmetric positive semi-definite, R is not symmetric positive definite, or
// no stabilising solution exists ((A, B) not stabilisable, (A, Q) not detectable).
//   - symmetric: max |M - M^T| <= 1e-12 max |M|; Q PSD: smallest eigenvalue >= -1e-12 ||Q||_2;
//     R PD: smallest eigenvalue > m eps times the largest;
//   - a candidate is returned only if every eigenvalue of A - B K has Re < -1e-9 |lambda|, the
//     relative residual is <= 1e-8 and S is PSD to 1e-8 ||S||_2; when no method gives one, the
//     error lists each method's failure and says which of
//     (A, B) not stabilisable (an uncontrollable mode with Re >= 0) or (A, Q) not detectable (an
//     unobserved mode on the imaginary axis) is the cause, by PBH tests. An unobserved mode strictly
//     in the right half plane does not prevent a stabilising solution: it is returned (the LQR
//     mirrors that mode), as scipy's solve_continuous_are and MATLAB's care do.
// Thread-safe (no shared mutable state). About 70-85 us of CPU per 6 x 6 solve (Release build).
CareResult solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R);

// Which methods solve_care tries (in the order of CareMethod); all by default. For tests and
// studies of one method: the four-argument solve_care is the call to use. With none enabled the
// call refuses with the PBH diagnosis (there is no candidate).
struct CareOptions {
  bool schur_balanced = true;
  bool schur = true;
  bool sign_function = true;
};
CareResult solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R, const CareOptions& options);

}  // namespace magadcs::control
