#include "magadcs/field/dipole.hpp"

#include <algorithm>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::field {
namespace {

DipoleParameters from_vector(const Eigen::Vector3d& g_nT) {
  const double H0 = g_nT.norm();  // eq. 2.40
  if (!(H0 > 0.0) || !std::isfinite(H0))
    throw Error("dipole coefficients g10, g11, h11 are all zero or not finite");
  DipoleParameters p{};
  p.H0_T = H0 * 1e-9;
  p.m_hat_ecef = g_nT / H0;
  p.coelevation_rad = std::acos(std::clamp(p.m_hat_ecef.z(), -1.0, 1.0));  // eq. 2.41
  p.east_longitude_rad = std::atan2(p.m_hat_ecef.y(), p.m_hat_ecef.x());   // eq. 2.42
  const Eigen::Vector3d north = p.m_hat_ecef.z() < 0.0 ? Eigen::Vector3d(-p.m_hat_ecef) : p.m_hat_ecef;
  p.north_pole_lat_rad = std::asin(std::clamp(north.z(), -1.0, 1.0));
  double lon = std::atan2(north.y(), north.x());
  if (lon < 0.0) lon += 2.0 * M_PI;
  p.north_pole_lon_rad = lon;
  return p;
}

}  // namespace

DipoleParameters dipole_parameters(const CoefficientSet& c) {
  if (c.degree < 1) throw Error("dipole parameters need degree-1 coefficients");
  return from_vector({c.g_nm(1, 1), c.h_nm(1, 1), c.g_nm(1, 0)});
}

DipoleField DipoleField::tilted(const CoefficientSet& c, double a) { return {dipole_parameters(c), a}; }

DipoleField DipoleField::axial(const CoefficientSet& c, double a) {
  if (c.degree < 1) throw Error("an axial dipole needs g10");
  return {from_vector({0.0, 0.0, c.g_nm(1, 0)}), a};
}

DipoleField DipoleField::tilted(const FieldModel& model, double year, const EvalOptions& opt) {
  return tilted(model.coefficients_at(year, opt), model.reference_radius_m());
}

DipoleField DipoleField::axial(const FieldModel& model, double year, const EvalOptions& opt) {
  return axial(model.coefficients_at(year, opt), model.reference_radius_m());
}

DipoleField DipoleField::from_parameters(double H0_T, double coelevation_rad, double east_longitude_rad,
                                         double a) {
  if (!std::isfinite(H0_T) || !std::isfinite(coelevation_rad) || !std::isfinite(east_longitude_rad) ||
      !std::isfinite(a)) {
    throw Error("dipole parameters are not finite");
  }
  if (!(H0_T > 0.0)) throw Error("dipole strength H0 must be positive");
  if (!(a > 0.0)) throw Error("dipole reference radius must be positive");
  const double st = std::sin(coelevation_rad);
  const Eigen::Vector3d m(st * std::cos(east_longitude_rad), st * std::sin(east_longitude_rad),
                          std::cos(coelevation_rad));  // eq. 2.47 at theta_g = 0
  return {from_vector(m * H0_T * 1e9), a};
}

Eigen::Vector3d DipoleField::ecef(const Eigen::Vector3d& r) const {
  const double R2 = r.squaredNorm();
  if (!std::isfinite(R2)) throw Error("dipole field: position is not finite");
  if (R2 < kCoreRadius_m * kCoreRadius_m) throw Error("dipole field: radius is inside the Earth's core (3485 km)");
  const double inv_R = 1.0 / std::sqrt(R2);
  const double k = k_ * inv_R * inv_R * inv_R;
  // eq. 2.46: (a^3 H0 / R^3) [3 (m . R^) R^ - m], with R^ = R / |R|
  return k * ((3.0 * p_.m_hat_ecef.dot(r) * inv_R * inv_R) * r - p_.m_hat_ecef);
}

Eigen::Vector3d DipoleField::eci(const Eigen::Vector3d& r_eci, double theta_g) const {
  const double R = r_eci.norm();
  if (!std::isfinite(R) || !std::isfinite(theta_g)) throw Error("dipole field: input is not finite");
  if (R < kCoreRadius_m) throw Error("dipole field: radius is inside the Earth's core (3485 km)");
  return eci_unchecked(r_eci, 1.0 / R, std::cos(theta_g), std::sin(theta_g));
}

}  // namespace magadcs::field
