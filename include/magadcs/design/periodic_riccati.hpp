// The periodic Riccati differential equation: the time-varying LQR that thesis sec. 5.1.5 names
// and leaves out (the thesis designs on the orbit-averaged G-bar instead, eq. 5.39-5.45).
//
// For the T-periodic system x' = A(t) x + B(t) u and the cost int x^T Q x + u^T R u dt (Q, R
// constant, Q symmetric positive semi-definite, R symmetric positive definite), the periodic
// stabilising solution P(t) = P(t + T) of
//
//   -P' = A(t)^T P + P A(t) - P S(t) P + Q,   S(t) = B(t) R^-1 B(t)^T                     (1)
//
// and the gain K(t) = R^-1 B(t)^T P(t), u = -K(t) x, such that x' = (A - B K)(t) x has all
// Floquet multipliers inside the unit circle (Bittanti, Colaneri & De Nicolao, "The periodic
// Riccati equation", in Bittanti, Laub & Willems (eds.), The Riccati Equation, Springer 1991:
// it exists and is unique when (A, B) is stabilisable and (A, Q) detectable in the periodic
// sense).
//
// Method (src/control/periodic_riccati.cpp derives it): multiple shooting (Varga, "On solving
// periodic Riccati equations", Numer. Linear Algebra Appl. 15 (2008) 809-835,
// doi:10.1002/nla.604) with a structure-preserving doubling on the period map.
//  1. [t0, t0 + T] is split into N equal intervals. Over each, the transition matrix Phi_k of
//     the Hamiltonian system z' = [A, -S; -Q, -A^T] z (2n x 2n) is integrated by classical RK4
//     with a fixed step (A and B are evaluated at the step's ends and midpoints only, once
//     each). Intervals are short (||H|| dt <= ~0.015), so each Phi_k is well conditioned.
//  2. Each Phi_k is turned into the "scattering" triple (E_k, W_k, Y_k) of the interval's
//     backward Riccati map P(t_k) = Y_k + E_k^T P(t_k+1) (I + W_k P(t_k+1))^-1 E_k, where Y_k
//     >= 0 is the interval's cost-to-go with zero terminal cost and W_k >= 0 its control Gramian
//     (the Redheffer star product form of the interval's two-point boundary problem; Davison &
//     Maki, IEEE Trans. Autom. Control 18 (1973) 71-73, for the Riccati differential equation).
//  3. The triples are composed into the period map; the doubling Y_{j+1} = Y_j + E_j^T Y_j
//     (I + W_j Y_j)^-1 E_j, ... (the structure-preserving doubling algorithm; Chu, Fan, Lin &
//     Wang, "Structure-preserving algorithms for periodic discrete-time algebraic Riccati
//     equations", Int. J. Control 77 (2004) 767-788; reviewed by Poloni, arXiv:2005.08903) converges
//     quadratically, at the rate of the closed-loop multipliers to the power 2^(j+1), to P(t0).
//     Every matrix stays bounded: the product of the transition matrices, whose condition grows
//     like exp(2 |lambda| T) (50 and more for a CubeSat), is never formed.
//  4. One backward sweep of the interval maps from P(t0 + T) = P(t0) gives P at every node; the
//     closed-loop transitions of the sweep give the Floquet multipliers.
//  5. Interpolation check: at each interval's midpoint the cubic Hermite interpolant (values and
//     P' of eq. (1) at the ends) is compared with P(mid) from the map of the interval's second
//     half. Where they differ by more than 10 x tolerance (relative, Frobenius) the interval is
//     bisected, the midpoint becoming a node (A and B evaluated afresh there), recursively (at
//     most 20 levels). P can vary much faster than H: where P is large along a direction that
//     B(t) starts to actuate, P relaxes at the rate ||S P||, not at H's rates; the real field,
//     not periodic with the orbit, closed into a loop makes such a layer at t0 + T.
// Requires (A, Q) detectable: the doubling converges from the zero terminal cost to the
// smallest periodic PSD solution, which is the stabilising one when (A, Q) is detectable. An
// unobserved multiplier strictly outside the unit circle (which solve_care handles by mirroring)
// is reported as an error here.
//
// Automatic sizes (options.nodes = 0, options.substeps = 0): a is the bound
// sqrt(||M||_1 ||M||_inf) on the norm of the Osborne-balanced entrywise maximum M of |H(t)|
// over 128 samples (10 % added), or the rate of change of H relative to its size if larger
// (as floquet.hpp's rule). The RK4 step h satisfies T a (h a)^4 / 120 <= tolerance (the
// leading RK4 error, relative, summed over a period); the interval length dt satisfies
// (dt a)^4 / 384 <= tolerance (the cubic Hermite interpolation error bound, relative) and
// dt a <= 0.5; N >= 8; substeps per interval even (the midpoint is a grid point for the
// interpolation check). The a-priori interval rule does not bound P's own rate (step 5 does).
//
// Validity: A and B are assumed T-periodic, not checked. For a nearly periodic B (the real
// geomagnetic field, sec. 5.1.5) the solution is that of the system on [t0, t0 + T] closed
// into a loop; K at the last node uses B(t0 + T).
//
// Thread safety: solve_periodic_riccati keeps no shared state and calls A and B from the
// calling thread only. A result is not modified by its methods; P_at is thread-safe,
// K_at(t) calls the result's copy of B and is as thread-safe as B is.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace magadcs::control {

struct PeriodicRiccatiOptions {
  int nodes = 0;     // shooting intervals N (the result has N + 1 nodes plus bisection points); 0: automatic
  int substeps = 0;  // RK4 steps per interval (rounded up to even); 0: automatic
  double tolerance = 1e-10;  // relative a-priori error target of the integration and of the interpolation
  int max_doublings = 64;    // doubling iterations before giving up (40 suffice for |mu| = 1 - 1e-10)
};

struct PeriodicRiccatiResult {
  double t0_s = 0.0, period_s = 0.0;
  std::vector<double> t_s;  // the nodes, increasing, t0 .. t0 + T [s]: t0 + k T / N and bisection points
  std::vector<Eigen::MatrixXd> P;      // n x n at the nodes, symmetric PSD; P.back() == P.front()
  std::vector<Eigen::MatrixXd> K;      // m x n, R^-1 B(t_k)^T P(t_k)
  std::vector<Eigen::MatrixXd> P_dot;  // n x n, from eq. (1) at the nodes [units of P / s]
  Eigen::VectorXcd multipliers;        // closed-loop Floquet multipliers of A - B K, largest |mu| first
  double spectral_radius = 0.0;        // max |mu| < 1
  // ||P(t0) from the backward sweep - P(t0) from the doubling||_F / ||P(t0)||_F: how well the
  // computed nodes close into a period (rounding and convergence, not the integration error).
  double residual = 0.0;
  // max over the final intervals of ||P_at(mid) - P(mid)||_F / ||P(mid)||_F, P(mid) from the
  // Riccati map of the interval's second half: the cubic Hermite interpolation error, measured.
  double interpolation_error = 0.0;
  double integration_error_estimate = 0.0;  // the a-priori RK4 figure T a (h a)^4 / 120
  double min_eigenvalue_rel = 0.0;          // min over nodes of lambda_min(P) / ||P||_2 (Error below -1e-8)
  double rate_bound = 0.0;                  // a [1/s] (see above)
  int intervals = 0, substeps = 0;          // N (shooting intervals) and the RK4 steps per interval
  int bisections = 0;                       // nodes added by the interpolation check (see above)
  double step_s = 0.0;                      // the RK4 step [s]
  int doublings = 0;                        // doubling iterations used
  long evaluations = 0;                     // calls of A (and of B) made by the solver
  std::string method = "multiple shooting (RK4 on the Hamiltonian) + structure-preserving doubling";

  // Cubic Hermite interpolation of P on the nodes with P_dot, t [s] taken modulo the period
  // (from t0). Accurate to about interpolation_error (relative). Throws Error for a non-finite t
  // or an empty result.
  [[nodiscard]] Eigen::MatrixXd P_at(double t_s) const;
  // R^-1 B(t)^T P_at(t) with B evaluated at t itself (not reduced modulo the period: for a nearly
  // periodic B the gain follows the actual B), by the copy of B this result holds (whatever B
  // captures by reference must outlive the result). Throws Error as P_at.
  [[nodiscard]] Eigen::MatrixXd K_at(double t_s) const;
  // The same with B(t) given by the caller (n x m); no call to the stored B.
  [[nodiscard]] Eigen::MatrixXd K_at(double t_s, const Eigen::MatrixXd& B_t) const;

  Eigen::MatrixXd R_inv;                            // m x m
  std::function<Eigen::MatrixXd(double t_s)> B_fn;  // the solver's copy of B
};

// Solves eq. (1) for the periodic stabilising solution on [t0, t0 + period).
//   A(t): n x n [1/s]; B(t): n x m [state units / (input units s)]; Q: n x n; R: m x m (any
//   consistent weights; P then has the units of Q times seconds); t0_s, period_s [s].
// Throws magadcs::Error naming the argument when: A or B is empty; Q is not square, not finite,
// not symmetric (max |Q - Q^T| > 1e-12 max |Q|) or not PSD (lambda_min < -1e-12 ||Q||_2); R is
// not square, not finite, not symmetric or not positive definite (lambda_min <= m eps
// lambda_max); A(t) or B(t) has the wrong size or a non-finite entry (naming t); t0_s is not
// finite; period_s is not positive and finite; an option is out of range (nodes < 0,
// substeps < 0, tolerance not in (0, 1e-3], max_doublings < 1); the automatic sizes would need
// more than 1e8 RK4 steps.
// Throws magadcs::Error saying why when there is no periodic stabilising solution (or it is not
// found): an open-loop Floquet multiplier on or outside the unit circle that is uncontrollable
// ((A, B) not stabilisable) or unobserved ((A, Q) not detectable), found from the open-loop
// monodromy and the reachability and observability Gramians over one period; or, with no cause
// identified, the doubling not converging or the closed loop not stable (spectral radius
// >= 1 - 1e-9). Throws if the P found is not PSD to 1e-8 ||P||_2 (integration too coarse).
// Cost: 2 N s + 130 calls of A and B (plus about s + 2 per bisection) and about 8 N s (2n)^3
// flops of RK4; see tests/control/test_periodic_riccati.cpp for measured figures.
PeriodicRiccatiResult solve_periodic_riccati(const std::function<Eigen::MatrixXd(double t_s)>& A,
                                             const std::function<Eigen::MatrixXd(double t_s)>& B,
                                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, double t0_s,
                                             double period_s, const PeriodicRiccatiOptions& opt = {});

}  // namespace magadcs::control
