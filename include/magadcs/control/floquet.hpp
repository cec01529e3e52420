// Floquet analysis of the periodic closed loop (thesis sec. 5.2.3, eq. 5.46-5.48).
//
//   x' = A(t) x,  A(t) = F - G(t) K,  A(t + T) = A(t)
//
// The monodromy matrix X(T) (columns: the solutions from the unit vectors, eq. 5.46-5.47), its
// eigenvalues (the Floquet multipliers), the spectral radius and a stability verdict. Over N
// orbits as well, since the real field is only nearly periodic (sec. 5.1.5). Liouville's formula
// det X(T) = exp(int_0^T tr A dt) is checked on every evaluation and reported.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <functional>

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
};
