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

struct CareResult {
  Eigen::MatrixXd S;                         // n x n, symmetric positive semi-definite
  Eigen::MatrixXd K;                         // m x n, R^-1 B^T S
  Eigen::VectorXcd closed_loop_eigenvalues;  // of A - B K, all with negative real part
  double residual_rel = 0.0;  // ||A^T S + S A - S B R^-1 B^T S + Q||_F / (||A^T S||+||S A||+||S G S||+||Q||)
};

// Throws magadcs::Error naming the cause when A, B, Q, R have inconsistent sizes or non-finite
// entries, Q is not symmetric positive semi-definite, R is not symmetric positive definite, or
// no stabilising solution exists ((A, B) not stabilisable, (A, Q) not detectable).
CareResult solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R);

}  // namespace magadcs::control
