#include "magadcs/orbit/elements.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <string>

#include "format.hpp"
#include "magadcs/error.hpp"

namespace magadcs::orbit {
namespace {

using detail::num;

std::string vec(const Eigen::Vector3d& v) {
  return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")";
}

void require_finite(double x, const char* name) {
  if (!std::isfinite(x))
    throw Error(std::string("orbit elements: ") + name + " = " + num(x) + " is not finite");
}

// Finite values, a > 0, 0 <= e < 1: the shape of an ellipse.
void check_shape(const Elements& el) {
  require_finite(el.a_m, "a_m");
  require_finite(el.e, "e");
  require_finite(el.i_rad, "i_rad");
  require_finite(el.raan_rad, "raan_rad");
  require_finite(el.argp_rad, "argp_rad");
  require_finite(el.nu_rad, "nu_rad");
  if (!(el.e >= 0.0 && el.e < 1.0))
    throw Error("orbit elements: e = " + num(el.e) + " is outside 0 <= e < 1 (only elliptic orbits)");
  if (!(el.a_m > 0.0)) throw Error("orbit elements: a_m = " + num(el.a_m) + " m is not positive");
}

void check_mu(double mu) {
  if (!(mu > 0.0) || !std::isfinite(mu))
    throw Error("gravitational parameter mu = " + num(mu) + " is not positive");
}

}  // namespace

double wrap_two_pi(double x) {
  double w = std::fmod(x, 2.0 * M_PI);
  if (w < 0.0) w += 2.0 * M_PI;
  if (w >= 2.0 * M_PI) w = 0.0;  // -tiny + 2pi rounds to 2pi
  return w;
}

void validate(const Elements& el) {
  check_shape(el);
  const double rp = el.a_m * (1.0 - el.e);
  if (rp < kEarthEquatorialRadius_m) {
    throw Error("orbit elements: perigee radius a_m (1 - e) = " + num(rp) + " m (a_m = " + num(el.a_m) +
                " m, e = " + num(el.e) + ") is below the Earth's equatorial radius " +
                num(kEarthEquatorialRadius_m) + " m");
  }
}

void validate(const State& s) {
  if (!s.r_eci_m.allFinite()) throw Error("orbit state: r_eci_m = " + vec(s.r_eci_m) + " m is not finite");
  if (!s.v_eci_mps.allFinite())
    throw Error("orbit state: v_eci_mps = " + vec(s.v_eci_mps) + " m/s is not finite");
  if (s.r_eci_m.squaredNorm() == 0.0) throw Error("orbit state: r_eci_m is zero (at the Earth's centre)");
}

State to_state(const Elements& el, double mu) {
  check_shape(el);
  check_mu(mu);
  const double p = el.a_m * (1.0 - el.e * el.e);
  const double r = p / (1.0 + el.e * std::cos(el.nu_rad));  // eq. 3.15
  const double u = el.argp_rad + el.nu_rad;                 // eq. 3.17
  const double cO = std::cos(el.raan_rad), sO = std::sin(el.raan_rad);
  const double ci = std::cos(el.i_rad), si = std::sin(el.i_rad);
  const Eigen::Vector3d N(cO, sO, 0.0);            // ascending node
  const Eigen::Vector3d Q(-sO * ci, cO * ci, si);  // h^ x N: in plane, 90 deg past the node
  const double cu = std::cos(u), su = std::sin(u);
  const double vp = std::sqrt(mu / p);  // mu / h, h = sqrt(mu p)
  const double cw = std::cos(el.argp_rad), sw = std::sin(el.argp_rad);
  State s;
  s.r_eci_m = r * (cu * N + su * Q);
  s.v_eci_mps = vp * (-(su + el.e * sw) * N + (cu + el.e * cw) * Q);
  return s;
}

Elements to_elements(const State& s, double mu) {
  validate(s);
  check_mu(mu);
  const Eigen::Vector3d& r = s.r_eci_m;
  const Eigen::Vector3d& v = s.v_eci_mps;
  const double rn = r.norm();
  const Eigen::Vector3d h = r.cross(v);  // eq. 3.13
  const double hn = h.norm();
  if (!(hn > kRectilinearTolerance * rn * v.norm())) {
    throw Error(
        "orbit state: angular momentum r_eci_m x v_eci_mps is zero (rectilinear motion, no orbit plane): "
        "r_eci_m = " +
        vec(r) + " m, v_eci_mps = " + vec(v) + " m/s");
  }
  const double energy = 0.5 * v.squaredNorm() - mu / rn;
  if (!(energy < 0.0)) {
    throw Error("orbit state: specific energy " + num(energy) + " m^2/s^2 is not negative: r_eci_m = " +
                vec(r) + " m, v_eci_mps = " + vec(v) + " m/s is not on an elliptic orbit");
  }
  Elements el{};
  el.a_m = -mu / (2.0 * energy);  // vis-viva
  const Eigen::Vector3d e_vec = ((v.squaredNorm() - mu / rn) * r - r.dot(v) * v) / mu;
  el.e = e_vec.norm();
  if (el.e >= 1.0) throw Error("orbit state: eccentricity " + num(el.e) + " is not below 1");
  const Eigen::Vector3d w_hat = h / hn;
  const double hxy = std::hypot(h.x(), h.y());  // |z x h|
  el.i_rad = std::atan2(hxy, h.z());
  // Node line N (or +x when equatorial) and Q = h^ x N span the orbit plane.
  Eigen::Vector3d N(1.0, 0.0, 0.0);
  el.raan_rad = 0.0;
  if (hxy > kEquatorialTolerance * hn) {
    N = Eigen::Vector3d(-h.y(), h.x(), 0.0) / hxy;  // z x h
    el.raan_rad = wrap_two_pi(std::atan2(N.y(), N.x()));
  } else {
    // Project +x into the plane, so that N is exactly perpendicular to h^ even for i ~ 1e-12.
    N = (N - N.dot(w_hat) * w_hat).normalized();
  }
  const Eigen::Vector3d Q = w_hat.cross(N);
  const double u = std::atan2(r.dot(Q), r.dot(N));  // argument of latitude (true longitude)
  if (el.e < kCircularTolerance) {
    el.argp_rad = 0.0;
    el.nu_rad = wrap_two_pi(u);
  } else {
    el.argp_rad = wrap_two_pi(std::atan2(e_vec.dot(Q), e_vec.dot(N)));
    const Eigen::Vector3d e_hat = e_vec / el.e;
    el.nu_rad = wrap_two_pi(std::atan2(r.dot(w_hat.cross(e_hat)), r.dot(e_hat)));
  }
  return el;
}

double period_s(double a_m, double mu) {
  check_mu(mu);
  if (!(a_m > 0.0) || !std::isfinite(a_m)) throw Error("period: a_m = " + num(a_m) + " m is not positive");
  return 2.0 * M_PI / std::sqrt(mu) * std::pow(a_m, 1.5);  // eq. 3.16
}

double period_s(const State& s, double mu) { return period_s(to_elements(s, mu).a_m, mu); }

double mean_motion_radps(double a_m, double mu) {
  check_mu(mu);
  if (!(a_m > 0.0) || !std::isfinite(a_m))
    throw Error("mean motion: a_m = " + num(a_m) + " m is not positive");
  return std::sqrt(mu / (a_m * a_m * a_m));  // eq. 3.44
}

double two_body_energy_m2ps2(const State& s, double mu) {
  return 0.5 * s.v_eci_mps.squaredNorm() - mu / s.r_eci_m.norm();
}

Eigen::Vector3d angular_momentum_m2ps(const State& s) { return s.r_eci_m.cross(s.v_eci_mps); }

}  // namespace magadcs::orbit
