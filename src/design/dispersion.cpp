// Dispersions for campaigns. See dispersion.hpp.
#include "magadcs/design/dispersion.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

// The upper tail Q(x) = P(N(0,1) > x), accurate far into it (erfc, not 1 - erf)
double upper_tail(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

// x with Q(x) = p on [x_lo, x_hi] by bisection (Q decreasing): to the last bit in 200 steps
double inverse_upper_tail(double p, double x_lo, double x_hi) {
  for (int i = 0; i < 200 && x_hi - x_lo > 0.0; ++i) {
    const double m = 0.5 * (x_lo + x_hi);
    if (m == x_lo || m == x_hi) break;
    (upper_tail(m) > p ? x_lo : x_hi) = m;
  }
  return 0.5 * (x_lo + x_hi);
}

// the standard normal restricted to [alpha, beta], by inverting Q where the interval lies in
// the upper half (Q keeps its precision there), by symmetry where it lies in the lower half
double truncated_standard(double alpha, double beta, RandomStream& rng) {
  if (beta <= 0.0) return -truncated_standard(-beta, -alpha, rng);
  constexpr double kFar = 38.0;  // Q(38) ~ 1e-316: nothing beyond in doubles
  const double a = std::max(alpha, -kFar), b = std::min(beta, kFar);
  const double qa = upper_tail(a), qb = upper_tail(b);
  const double u = rng.uniform();
  const double p = qb + u * (qa - qb);  // uniform in (Q(b), Q(a)]
  return std::clamp(inverse_upper_tail(p, a, b), alpha, beta);
}

}  // namespace

void validate(const Distribution& d, const std::string& key) {
  const auto finite = [&](double v, const char* what) {
    if (!std::isfinite(v)) throw Error(key + ": " + what + " " + format_number(v) + " is not finite");
  };
  using K = Distribution::Kind;
  switch (d.kind) {
    case K::normal:
    case K::truncated_normal:
    case K::log_normal: {
      const char* centre = d.kind == K::log_normal ? "mu" : "mean";
      const char* spread = d.kind == K::log_normal ? "sigma" : "standard deviation";
      finite(d.a, centre);
      finite(d.b, spread);
      if (d.b < 0.0) throw Error(key + ": " + spread + " " + format_number(d.b) + " is below zero");
      if (d.kind == K::truncated_normal) {
        if (std::isnan(d.lo) || std::isnan(d.hi) || !(d.lo < d.hi))
          throw Error(key + ": truncation [" + format_number(d.lo) + ", " + format_number(d.hi) + "] is empty");
        if (d.b == 0.0 && !(d.a >= d.lo && d.a <= d.hi))
          throw Error(key + ": the mean " + format_number(d.a) + " of a zero standard deviation lies outside the truncation");
        if (d.b > 0.0 && ((d.lo - d.a) / d.b > 37.0 || (d.hi - d.a) / d.b < -37.0))
          throw Error(key + ": truncation [" + format_number(d.lo) + ", " + format_number(d.hi) +
                      "] is beyond 37 standard deviations of the mean: it holds no probability in doubles");
      }
      return;
    }
    case K::uniform:
      finite(d.a, "lo");
      finite(d.b, "hi");
      if (d.a > d.b) throw Error(key + ": uniform lo " + format_number(d.a) + " is above hi " + format_number(d.b));
      return;
  }
}

double sample(const Distribution& d, RandomStream& rng) {
  using K = Distribution::Kind;
  switch (d.kind) {
    case K::normal: return d.a + d.b * rng.normal();
    case K::uniform: return d.a + (d.b - d.a) * rng.uniform();
    case K::log_normal: return std::exp(d.a + d.b * rng.normal());
    case K::truncated_normal:
      if (d.b == 0.0) return d.a;
      return d.a + d.b * truncated_standard((d.lo - d.a) / d.b, (d.hi - d.a) / d.b, rng);
  }
  return 0.0;
}

Quaternion random_rotation(double angle_rad, RandomStream& rng) {
  if (!std::isfinite(angle_rad)) throw Error("random rotation: angle " + format_number(angle_rad) + " is not finite");
  Eigen::Vector3d axis;
  do {
    for (int i = 0; i < 3; ++i) axis[i] = rng.normal();  // isotropic: the direction is uniform
  } while (axis.squaredNorm() < 1e-30);
  return Quaternion::from_axis_angle(axis, angle_rad);
}

Inertia perturb_inertia(const Inertia& nominal, double moment_sd_rel, double axis_sd_rad, RandomStream& rng) {
  for (auto [v, name] : {std::pair{moment_sd_rel, "moment_sd_rel"}, std::pair{axis_sd_rad, "axis_sd_rad"}})
    if (!std::isfinite(v) || v < 0.0)
      throw Error(std::string("inertia dispersion: ") + name + " " + format_number(v) + " must be >= 0 and finite");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(nominal.matrix());
  const Eigen::Vector3d J = es.eigenvalues();
  const Eigen::Matrix3d V = es.eigenvectors();  // columns: principal axes in body components
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Eigen::Vector3d Jp;
    for (int i = 0; i < 3; ++i) Jp[i] = J[i] * (1.0 + moment_sd_rel * rng.normal());
    const Eigen::Matrix3d R = random_rotation(axis_sd_rad * rng.normal(), rng).matrix();
    const Eigen::Matrix3d Vp = R.transpose() * V;  // the axes turned (R maps body to turned components)
    Eigen::Matrix3d I = Vp * Jp.asDiagonal() * Vp.transpose();
    I = 0.5 * (I + I.transpose());
    const bool positive = (Jp.array() > 0.0).all();
    const bool triangle = Jp[0] + Jp[1] >= Jp[2] && Jp[1] + Jp[2] >= Jp[0] && Jp[0] + Jp[2] >= Jp[1];
    if (positive && triangle) return Inertia(I, "dispersed inertia");
  }
  throw Error("inertia dispersion: 1000 draws in a row were not physical (moments not positive or breaking the "
              "triangle inequality): moment_sd_rel " + format_number(moment_sd_rel) + " is too wide for this body");
}

}  // namespace magadcs::control
