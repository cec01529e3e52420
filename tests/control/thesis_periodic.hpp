// A thesis-like periodic attitude model for the Floquet and Q-optimisation tests: F of eq. 5.34
// with I = diag(1, 1.4, 0.6) and w_c = 1.1e-3 rad/s, and G(t) of eq. 5.37 from an analytic,
// exactly periodic dipole-like field in orbital axes (the axial dipole seen along a circular
// orbit of inclination i, argument of latitude u = w_c t):
//   B(t) = B0 [cos(u) sin(i), -cos(i), -2 sin(u) sin(i)]
// Factor of G: 1/2 (quaternion form, thesis-errata item 4), as in LinearModel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <vector>

#include "magadcs/design/floquet.hpp"

namespace magadcs_test {

using magadcs::control::Mat36;
using magadcs::control::Mat6;
using magadcs::control::Mat63;

struct ThesisPeriodic {
  double wc = 1.1e-3;                       // rad/s
  Eigen::Vector3d I{1.0, 1.4, 0.6};         // kg m^2
  double B0 = 3.0e-5;                       // T
  double inc = 51.6 * M_PI / 180.0;         // rad
  [[nodiscard]] double period() const { return 2.0 * M_PI / wc; }

  [[nodiscard]] Mat6 F() const {  // eq. 5.34 with eq. 5.19
    const double s1 = (I(1) - I(2)) / I(0), s2 = (I(2) - I(0)) / I(1), s3 = (I(0) - I(1)) / I(2);
    Mat6 F = Mat6::Zero();
    F.topRightCorner<3, 3>().setIdentity();
    F(3, 0) = -4.0 * wc * wc * s1;
    F(3, 5) = wc - wc * s1;
    F(4, 1) = 3.0 * wc * wc * s2;
    F(5, 2) = wc * wc * s3;
    F(5, 3) = -wc - wc * s3;
    return F;
  }

  [[nodiscard]] Eigen::Vector3d B(double t) const {
    const double u = wc * t;
    return B0 * Eigen::Vector3d(std::cos(u) * std::sin(inc), -std::cos(inc), -2.0 * std::sin(u) * std::sin(inc));
  }

  [[nodiscard]] Mat63 G(double t) const {  // eq. 5.37, halved (errata item 4)
    const Eigen::Vector3d b = B(t);
    Eigen::Matrix3d bx;
    bx << 0, -b(2), b(1), b(2), 0, -b(0), -b(1), b(0), 0;
    Mat63 g = Mat63::Zero();
    g.bottomRows<3>() = -0.5 * I.cwiseInverse().asDiagonal() * (bx * bx) / b.norm();
    return g;
  }
  [[nodiscard]] magadcs::control::InputMatrixFn G_fn() const {
    return [*this](double t) { return G(t); };
  }

  // A gain of the size of the thesis's eq. 6.7 (rate gains 16-33, attitude gains ~1e-2).
  [[nodiscard]] static Mat36 K_thesis() {
    Mat36 K;
    K << 0.0014, 0, -0.0038, 16.1206, -0.1190, -1.1532,  //
        -0.0001, 0.0051, 0, -0.0688, 29.7242, -0.0501,  //
        0.0121, 0, 0.0056, -0.7335, 0.0334, 32.8568;
    return K;
  }
};

// Composite Gauss-Legendre quadrature (5 nodes per panel) of a scalar function: an independent
// reference for trace integrals and averages in the tests.
inline double gauss_legendre(const std::function<double(double)>& f, double a, double b, int panels) {
  static const double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                              0.9061798459386640};
  static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                              0.2369268850561891};
  const double h = (b - a) / panels;
  double s = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double c = a + (p + 0.5) * h;
    for (int k = 0; k < 5; ++k) s += w[k] * f(c + 0.5 * h * x[k]);
  }
  return 0.5 * h * s;
}

}  // namespace magadcs_test
