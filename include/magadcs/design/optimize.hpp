// Optimisation of the LQR weight Q for the periodic closed loop (thesis sec. 5.2.4, 6.5, 7.3).
//
// For a diagonal Q = diag(q), the constant-coefficient LQR of the averaged model gives
//   S from  F^T S + S F - S G-bar R^-1 G-bar^T S + Q = 0          (eq. 5.43, steady state)
//   K = R^-1 G-bar^T S                                             (eq. 5.44, sign: thesis-errata item 3)
// and the Floquet multipliers mu_i of the monodromy of x' = (F - G(t) K) x over the span
// (eq. 5.46-5.48, floquet.hpp) judge it in the periodic loop. The thesis's cost is the sum of
// the squared multiplier magnitudes, J(q) = sum_i |mu_i|^2 (sec. 5.2.4).
//
// Methods.
//  - optimize_q_nelder_mead: Nelder-Mead simplex (sec. 5.2.4, ref. 24; NLopt LN_NELDERMEAD) over
//    p = log(q), which keeps Q positive definite. A Q for which the Riccati equation has no
//    stabilising solution (solve_care throws) costs `infeasible_cost`.
//  - optimize_q_eigenvector: the thesis's second method (sec. 5.2.4, 6.5): take the largest
//    multiplier and its eigenvector, and change the Q entry of the eigenvector's largest
//    component by a factor, up and down, keeping what lowers the spectral radius. Where neither
//    direction helps, the next-largest component is tried; where none helps, the factor is
//    reduced (f <- sqrt(f)) until it is below min_factor.
//  - optimize_q_constrained: the constrained variant of sec. 7.3 (future work there): minimise J
//    subject to c(K) <= limit for a user function c (for example the peak magnetic moment of a
//    nonlinear response), by NLopt's COBYLA over p = log(q).
//
// Speed: G(t) is sampled once at the RK4 nodes (SampledInput) with the step the automatic rule
// of floquet.hpp gives for the starting K, divided by `step_margin`; when a trial K needs a finer
// step (the a-priori error estimate above 100 x rk4_tolerance) G is sampled again at that
// step. The search evaluates the monodromy to rk4_tolerance = 1e-6: ample for ranking costs
// (on the thesis's gravity-gradient case the Nelder-Mead path is the same at 1e-6 and 1e-8:
// 364 evaluations to the same cost, 4.66965e-5, measured 2026-12-14) and 2.6 times less work
// than 1e-8; the reported FloquetResults are recomputed from G(t) with the automatic step at
// final_rk4_tolerance = 1e-10.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "magadcs/design/floquet.hpp"

namespace magadcs::control {

struct QProblem {
  Mat6 F = Mat6::Zero();         // eq. 5.34
  Mat63 G_bar = Mat63::Zero();   // the averaged input matrix (eq. 5.39) of the LQR design
  InputMatrixFn G;               // the periodic G(t) of the Floquet check (eq. 5.37)
  // Optional: G already sampled (its step, t0, period and periods are then used; G may be
  // empty, in which case no re-sampling is possible and error_estimate reports the accuracy).
  std::shared_ptr<const SampledInput> G_sampled;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec6 q0_diag = Vec6::Ones();  // the starting diagonal of Q, all > 0
  double t0_s = 0.0;
  double period_s = 0.0;
  int periods = 1;
};

struct QProgress {
  int evaluations = 0;
  double cost = 0.0;             // of this evaluation
  double spectral_radius = 0.0;  // of this evaluation (infinity where infeasible)
  double best_cost = 0.0;
  double constraint = 0.0;       // optimize_q_constrained: c(K) of this evaluation
};
using QProgressFn = std::function<void(const QProgress&)>;

struct QOptimizeOptions {
  int max_evaluations = 2000;
  double xtol_log = 1e-4;          // absolute on p = log(q), i.e. about 1e-4 relative on q
  double ftol_abs = 1e-10;         // on J
  double initial_step = 0.5;       // initial simplex / trust-region size in log(q) (factor e^0.5)
  double infeasible_cost = 1e6;    // J where the Riccati equation has no stabilising solution
  double rk4_tolerance = 1e-6;     // of the search's monodromy evaluations (floquet.hpp)
  double final_rk4_tolerance = 1e-10;  // of the reported FloquetResults
  double step_margin = 1.5;        // sample step = automatic step for K(q0) / step_margin
  QProgressFn progress;            // called after every evaluation (e.g. a stderr progress line)
};

struct EigenvectorOptions {
  double factor = 2.0;        // Q entry multiplied / divided by this
  double min_factor = 1.01;   // stop when the factor has shrunk below this
  int max_iterations = 200;   // accepted changes plus factor reductions
  double rk4_tolerance = 1e-6;
  double final_rk4_tolerance = 1e-10;
  double step_margin = 1.5;
  QProgressFn progress;
};

// c(K) <= limit is the constraint of optimize_q_constrained.
using GainConstraintFn = std::function<double(const Mat36& K)>;

struct QOptimizeResult {
  Vec6 q_diag;             // the optimised diagonal of Q
  Mat36 K;                 // its gain (eq. 5.44)
  FloquetResult floquet;   // its monodromy, automatic RK4 step from G(t)
  double cost = 0.0;       // J of q_diag
  Vec6 q0_diag;            // the start, for comparison
  Mat36 K0;
  FloquetResult floquet0;
  double cost0 = 0.0;
  int evaluations = 0;     // cost evaluations (Riccati + monodromy)
  int iterations = 0;      // optimize_q_eigenvector: accepted changes
  std::string stop_reason;
  double constraint = 0.0;   // optimize_q_constrained: c(K) at the result
  double constraint0 = 0.0;  // and at the start
};

// K = R^-1 G-bar^T S of the diagonal Q (eq. 5.43-5.44) through solve_care. Throws magadcs::Error
// (from solve_care) when no stabilising solution exists, or for a non-positive q entry.
Mat36 lqr_gain(const Mat6& F, const Mat63& G_bar, const Vec6& q_diag, const Eigen::Matrix3d& R);

// The thesis's cost: sum_i |mu_i|^2 (sec. 5.2.4).
double multiplier_cost(const FloquetResult& r);
// The same per orbit for a monodromy over N orbits: sum_i |mu_i|^(2/N) (N = 1: the thesis's).
// Over several orbits the plain sum spans tens of decades (1e44 from the thesis's sec. 6.4 start
// over 15 orbits), which a simplex search cannot rank; the per-orbit form keeps it O(1).
double per_orbit_cost(const FloquetResult& r, int periods);

// All three throw magadcs::Error for a non-finite F, G-bar or R, a non-positive or non-finite
// q0 entry, a bad period / periods / t0 (as floquet), an empty G without G_sampled, a starting
// Q with no stabilising Riccati solution, or bad options (naming the field).
QOptimizeResult optimize_q_nelder_mead(const QProblem& p, const QOptimizeOptions& opt = {});
QOptimizeResult optimize_q_eigenvector(const QProblem& p, const EigenvectorOptions& opt = {});
// Also throws for an empty constraint function or a non-finite limit.
QOptimizeResult optimize_q_constrained(const QProblem& p, const GainConstraintFn& constraint, double limit,
                                       const QOptimizeOptions& opt = {});

// The P-D gains themselves (thesis sec. 7.3, first item of future work: "all 18 elements of
// Kp and Kd"): minimise the thesis's cost J = sum |mu_i|^2 (per_orbit_cost over `periods`
// orbits) of x' = (F - G(t) K) x with
// K = gain_scale [Kp Kd] (eq. 5.40 on [theta; theta-dot]; on the quaternion form's state
// [q; q-dot] theta = 2 q, so gain_scale = 2 there, as control::design does), by Nelder-Mead
// (NLopt LN_NELDERMEAD) over the 18 entries (full) or the 6 diagonal ones, each in units of the
// largest starting diagonal entry of its matrix. The monodromy as for the Q search (sampled G,
// re-sampled when a gain needs a finer step; rk4_tolerance of the options); xtol_log is the
// absolute tolerance on those scaled entries, initial_step the simplex's size in them. The full
// search first runs the diagonal one (max_evaluations), then all 18 entries from its optimum,
// restarted while a run lowers the cost by more than 1e-6 relative (another max_evaluations in
// all): Nelder-Mead in 18 dimensions stalls on its own simplex, and the full result is never
// worse than the diagonal one. Where the
// loop's gains come from a scenario, they act in its equilibrium frame (control/design.hpp).
struct PdGainProblem {
  Mat6 F = Mat6::Zero();
  InputMatrixFn G;
  std::shared_ptr<const SampledInput> G_sampled;
  double t0_s = 0.0;
  double period_s = 0.0;
  int periods = 1;
  Eigen::Matrix3d Kp0 = Eigen::Matrix3d::Zero();  // the start; non-zero diagonals
  Eigen::Matrix3d Kd0 = Eigen::Matrix3d::Zero();
  bool full = true;         // all 18 entries, or the 6 diagonal ones (off-diagonals then 0)
  double gain_scale = 2.0;  // model K = gain_scale [Kp Kd]
};

struct PdOptimizeResult {
  Eigen::Matrix3d Kp, Kd, Kp0, Kd0;
  FloquetResult floquet, floquet0;  // reported at final_rk4_tolerance from G(t)
  double cost = 0.0, cost0 = 0.0;
  int evaluations = 0;
  std::string stop_reason;
};

// Throws magadcs::Error for non-finite starting gains, a zero diagonal in Kp0 or Kd0, a
// non-positive gain_scale, and as the Q searches for the problem's F, G, period and options.
PdOptimizeResult optimize_pd_gains(const PdGainProblem& p, const QOptimizeOptions& opt = {});

}  // namespace magadcs::control
