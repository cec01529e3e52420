// Floquet analysis of the periodic closed loop (thesis sec. 5.2.3, eq. 5.46-5.48).
//
//   x' = A(t) x,  A(t) = F - G(t) K,  A(t + T) = A(t)                                (eq. 5.48)
//
// The monodromy matrix X(T) (columns: the solutions from the unit vectors, eq. 5.46-5.47), its
// eigenvalues (the Floquet multipliers), the spectral radius and a stability verdict. Over N
// orbits as well, since the real field is only nearly periodic (sec. 5.1.5). Liouville's formula
// det X(T) = exp(int_0^T tr A dt) is checked on every evaluation and reported.
//
// Integrators.
//  - rk4: the classical fourth-order Runge-Kutta method with a fixed step h, applied to the
//    matrix equation X' = A(t) X, X(t0) = 1 (eq. 5.47). With step_s = 0 the step is chosen so
//    that the a-priori relative error estimate
//        e = (span a) (h a)^4 / 120,   a = max over the span of ||D^-1 A(t) D||
//    is at most rk4_tolerance (1e-10 by default). (h a)^5 / 120 is the leading local error of
//    RK4 on x' = lambda x relative to the solution, span / h steps add up. D is a constant
//    diagonal scaling (Osborne balancing of the entrywise maximum |A(t)| over the span): RK4 is
//    invariant under constant similarity transformations, and without it the unit block of F
//    (q' = q-dot) would dictate a step a thousand times smaller than the closed loop's rates
//    (~1e-3 rad/s) need. ||.|| is the bound sqrt(||M||_1 ||M||_inf) of the spectral norm on
//    the balanced entrywise maximum M. The maximum over the span is taken over 512 samples per
//    period plus 10 %.
//  - rkf78: Runge-Kutta-Fehlberg 7(8) of Boost.Odeint with step-size control at rtol / atol,
//    the trace integral integrated alongside as a 37th (n*n+1-th) component.
//
// Trace integral: with rk4 Simpson's rule on the step's nodes t, t + h/2, t + h (exact for
// cubic tr A(t) per step); with rkf78 integrated with the solution.
//
// Validity: a periodic A(t) is assumed, not checked; for a nearly periodic one (sec. 5.1.5)
// the multipliers over `periods` orbits describe that span only.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <vector>

namespace magadcs::control {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// The input matrix along the reference motion, G(t) (6 x 3, upper three rows zero, eq. 5.37).
using InputMatrixFn = std::function<Mat63(double t_s)>;

struct FloquetOptions {
  enum class Method { rk4, rkf78 };
  Method method = Method::rk4;
  double step_s = 0.0;  // RK4 step; 0 picks one from the closed loop's fastest rate
  double rtol = 1e-11;  // rkf78
  double atol = 1e-13;  // rkf78
  int periods = 1;      // the span is periods * T
  double rk4_tolerance = 1e-10;  // relative error target of the automatic RK4 step (see above)
};

struct FloquetResult {
  Mat6 monodromy;
  Eigen::Matrix<std::complex<double>, 6, 1> multipliers;   // by magnitude, largest first
  Eigen::Matrix<std::complex<double>, 6, 6> eigenvectors;  // column j belongs to multipliers(j)
  double spectral_radius = 0.0;
  bool stable = false;               // spectral_radius < 1
  double span_s = 0.0;               // periods * T
  double trace_integral = 0.0;       // int tr A dt over the span
  double liouville_rel_error = 0.0;  // |prod(multipliers) - exp(trace_integral)| / exp(trace_integral)
  long steps = 0;
  double step_s = 0.0;          // rk4: the step used; rkf78: the mean step
  double error_estimate = 0.0;  // rk4: the a-priori relative error e above (0 for rkf78)
};

// The same for a system of any size n (tests, other models).
struct FloquetResultN {
  Eigen::MatrixXd monodromy;
  Eigen::VectorXcd multipliers;   // by magnitude, largest first
  Eigen::MatrixXcd eigenvectors;  // column j belongs to multipliers(j), unit 2-norm
  double spectral_radius = 0.0;
  bool stable = false;
  double span_s = 0.0;
  double trace_integral = 0.0;
  double liouville_rel_error = 0.0;
  long steps = 0;
  double step_s = 0.0;
  double error_estimate = 0.0;
};

// G(t) sampled once at the RK4 nodes t0 + k h/2, k = 0 .. 2 N, N h = periods * T, for repeated
// monodromy evaluations with different gains (the field is the expensive part; the Q
// optimisation evaluates hundreds of gains on one G(t)). Immutable after construction.
class SampledInput {
 public:
  // step_s > 0 is the RK4 step h (rounded down so that N steps fill the span exactly).
  // Throws magadcs::Error for a non-positive or non-finite period or step, periods < 1, a
  // non-finite t0, or a G(t) with a non-finite entry (naming the time).
  SampledInput(InputMatrixFn G, double t0_s, double period_s, double step_s, int periods = 1);

  [[nodiscard]] double t0_s() const { return t0_; }
  [[nodiscard]] double period_s() const { return T_; }
  [[nodiscard]] int periods() const { return periods_; }
  [[nodiscard]] double span_s() const { return T_ * periods_; }
  [[nodiscard]] double step_s() const { return h_; }
  [[nodiscard]] long steps() const { return n_; }
  // Node k = 0 .. 2 N: G(t0 + k h / 2).
  [[nodiscard]] const Mat63& node(long k) const { return G_[static_cast<std::size_t>(k)]; }
  // Entrywise maximum of |G| over the nodes.
  [[nodiscard]] const Mat63& max_abs() const { return max_abs_; }
  // The average of G over the span by Simpson's rule on the nodes: G-bar of eq. 5.39.
  [[nodiscard]] Mat63 average() const;
  [[nodiscard]] const InputMatrixFn& function() const { return fn_; }

 private:
  InputMatrixFn fn_;
  double t0_, T_, h_;
  int periods_;
  long n_;
  std::vector<Mat63> G_;
  Mat63 max_abs_;
};

// Monodromy of x' = (F - G(t) K) x over periods * T from t0 (eq. 5.46-5.48).
// Throws magadcs::Error for a non-positive or non-finite period, periods < 1, a negative or
// non-finite step, non-finite t0, F, K or G(t) (naming which), or non-positive tolerances.
FloquetResult floquet(const Mat6& F, const InputMatrixFn& G, const Mat36& K, double t0_s, double period_s,
                      const FloquetOptions& opt = {});

// The same with G precomputed: RK4 with the sample's step (span and t0 from the sample), no
// heap allocation in the steps. error_estimate says whether that step suits this K (see above).
// Throws magadcs::Error for non-finite F or K.
FloquetResult floquet(const Mat6& F, const SampledInput& G, const Mat36& K);

// The RK4 step the automatic rule above picks for F - G K with |G| <= G_max_abs entrywise
// over a span of span_s (a conservative bound: |A| <= |F| + |G| |K| entrywise).
double rk4_step_for(const Mat6& F, const Mat63& G_max_abs, const Mat36& K, double span_s,
                    double tolerance = 1e-10);

// General n: x' = A(t) x, A(t) n x n, periodic with period_s.
// Throws magadcs::Error as floquet, for n < 1, and for A(t) of the wrong size (naming the time).
FloquetResultN floquet_general(const std::function<Eigen::MatrixXd(double t_s)>& A, int n, double t0_s,
                               double period_s, const FloquetOptions& opt = {});

}  // namespace magadcs::control
