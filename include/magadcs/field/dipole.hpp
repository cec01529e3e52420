// The dipole family of the main field (thesis sec. 2.3.2).
//
// Tilted dipole: the degree-1 part of the expansion (eq. 2.38), written as a vector dipole
//   B(R) = (a^3 H0 / R^3) [3 (m.R^) R^ - m]                                     (eq. 2.46)
// with H0 = sqrt(g10^2 + g11^2 + h11^2) (eq. 2.40) and m = (g11, h11, g10) / H0 in ECEF, i.e.
// co-elevation acos(g10 / H0) (eq. 2.41) and east longitude atan2(h11, g11) (eq. 2.42, taken
// quadrant-correct: thesis-errata item 1). In ECI the dipole turns with the Earth:
// alpha_m = theta_g + phi_m (eq. 2.47-2.49). It equals FieldModel evaluation at degree 1.
// Centred axial dipole: g10 alone (m along the spin axis). The quadrupole truncation is
// FieldModel evaluation with EvalOptions::degree = 2.
#pragma once

#include <Eigen/Core>

#include "magadcs/field/coefficients.hpp"
#include "magadcs/field/model.hpp"

namespace magadcs::field {

struct DipoleParameters {
  double H0_T;                 // dipole strength at the reference radius (eq. 2.40)
  double coelevation_rad;      // theta'_m of m (eq. 2.41), 0..pi
  double east_longitude_rad;   // phi'_m of m (eq. 2.42), -pi..pi
  Eigen::Vector3d m_hat_ecef;  // unit dipole direction (g11, h11, g10) / H0
  // Where the dipole axis meets the sphere in the northern hemisphere (the geomagnetic north
  // pole, geocentric latitude and east longitude 0..2pi).
  double north_pole_lat_rad;
  double north_pole_lon_rad;
};

// From g10, g11, h11 [nT] of a coefficient set.
DipoleParameters dipole_parameters(const CoefficientSet& c);

class DipoleField {
 public:
  // The tilted dipole of a coefficient set (eq. 2.46-2.49).
  static DipoleField tilted(const CoefficientSet& c, double reference_radius_m = 6371.2e3);
  // The centred axial dipole: g10 only.
  static DipoleField axial(const CoefficientSet& c, double reference_radius_m = 6371.2e3);
  // Of a model at a time (coefficients interpolated as FieldModel::coefficients_at).
  static DipoleField tilted(const FieldModel& model, double year, const EvalOptions& opt = {});
  static DipoleField axial(const FieldModel& model, double year, const EvalOptions& opt = {});

  // A dipole given by its strength [T at the reference radius], co-elevation and east
  // longitude of m (eq. 2.40-2.42), e.g. the thesis's 30115 nT, 169.54 deg, 108.43 deg.
  static DipoleField from_parameters(double H0_T, double coelevation_rad, double east_longitude_rad,
                                     double reference_radius_m = 6371.2e3);

  [[nodiscard]] const DipoleParameters& parameters() const { return p_; }
  // Field [T] in ECEF at an ECEF position [m]; throws Error inside the core radius.
  [[nodiscard]] Eigen::Vector3d ecef(const Eigen::Vector3d& r_ecef_m) const;
  // Field [T] in ECI at an ECI position [m], the Earth turned by theta_g (eq. 2.47-2.49).
  [[nodiscard]] Eigen::Vector3d eci(const Eigen::Vector3d& r_eci_m, double theta_g_rad) const;
  // eci() for a caller that already has 1/|r| and cos, sin of theta_g (the simulator's
  // right-hand side, which has both from the orbital frame and its cached Earth angle). No
  // checks: the caller keeps |r| above the core radius and the inputs finite.
  [[nodiscard]] Eigen::Vector3d eci_unchecked(const Eigen::Vector3d& r_eci_m, double inv_r, double cos_theta_g,
                                              double sin_theta_g) const {
    const Eigen::Vector3d& m0 = p_.m_hat_ecef;
    const Eigen::Vector3d m(cos_theta_g * m0.x() - sin_theta_g * m0.y(), sin_theta_g * m0.x() + cos_theta_g * m0.y(),
                            m0.z());  // eq. 2.47-2.48
    const double k = k_ * inv_r * inv_r * inv_r;
    const double f = 3.0 * m.dot(r_eci_m) * inv_r * inv_r;
    return k * (f * r_eci_m - m);  // eq. 2.49
  }

 private:
  DipoleField(const DipoleParameters& p, double a) : p_(p), k_(a * a * a * p.H0_T) {}
  DipoleParameters p_;
  double k_;  // a^3 H0 [T m^3]
};

}  // namespace magadcs::field
