#include "magadcs/orbit/orbital_frame.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::orbit {
namespace {

struct Plane {
  Eigen::Vector3d h;  // r x v
  double hn;
  double rn;
};

Plane plane(const State& s, const char* where) {
  if (!s.r_eci_m.allFinite() || !s.v_eci_mps.allFinite())
    throw Error(std::string(where) + ": r_eci_m or v_eci_mps is not finite");
  Plane p{s.r_eci_m.cross(s.v_eci_mps), 0.0, s.r_eci_m.norm()};  // eq. 3.13
  p.hn = p.h.norm();
  if (!(p.rn > 0.0)) throw Error(std::string(where) + ": r_eci_m is zero (no nadir direction)");
  if (!(p.hn > kRectilinearTolerance * p.rn * s.v_eci_mps.norm()))
    throw Error(std::string(where) + ": angular momentum r_eci_m x v_eci_mps is zero (no orbit plane)");
  return p;
}

}  // namespace

Eigen::Matrix3d R_oi_from_elements(double i, double O, double u) {
  const double ci = std::cos(i), si = std::sin(i);
  const double cO = std::cos(O), sO = std::sin(O);
  const double cu = std::cos(u), su = std::sin(u);
  Eigen::Matrix3d R;                                               // eq. 3.22
  R << -su * cO - cu * ci * sO, -su * sO + cu * ci * cO, cu * si,  //
      -si * sO, si * cO, -ci,                                      //
      -cu * cO + su * ci * sO, -cu * sO - su * ci * cO, -su * si;
  return R;
}

Eigen::Matrix3d R_oi(const State& s) {
  const Plane p = plane(s, "R_oi");
  const Eigen::Vector3d o3 = -s.r_eci_m / p.rn;
  const Eigen::Vector3d o2 = -p.h / p.hn;
  // o2 and o3 are orthogonal (h is normal to r), so o1 is a unit vector; normalise away rounding.
  const Eigen::Vector3d o1 = o2.cross(o3).normalized();
  Eigen::Matrix3d R;
  R.row(0) = o1.transpose();
  R.row(1) = o2.transpose();
  R.row(2) = o3.transpose();
  return R;
}

Eigen::Vector3d w_oi_o_radps(const State& s) {
  const Plane p = plane(s, "w_oi_o_radps");
  return {0.0, -p.hn / (p.rn * p.rn), 0.0};
}

Eigen::Vector3d w_oi_o_radps(const State& s, const Eigen::Vector3d& a_perturb_eci_mps2) {
  const Plane p = plane(s, "w_oi_o_radps");
  if (!a_perturb_eci_mps2.allFinite()) throw Error("w_oi_o_radps: a_perturb_eci_mps2 is not finite");
  const double a_W = a_perturb_eci_mps2.dot(p.h) / p.hn;  // out of the orbit plane, along h
  return {0.0, -p.hn / (p.rn * p.rn), -p.rn * a_W / p.hn};
}

}  // namespace magadcs::orbit
