// Geodetic and geocentric coordinates, and the frames the field is expressed in.
//
// Geodetic latitude lambda is measured from the equator to the ellipsoid normal; geocentric
// latitude delta = 90 deg - theta (thesis eq. 2.24) to the position vector. Their difference
// epsilon = lambda - delta (eq. 2.23, under 0.2 deg) rotates local geocentric field components
// into the geodetic north/east/down frame (eq. 2.20-2.22).
#pragma once

#include <Eigen/Core>

namespace magadcs::field {

struct Ellipsoid {
  double a_m;  // equatorial radius
  double b_m;  // polar radius

  // WGS84: a = 6378137 m, f = 1/298.257223563 (NIMA TR8350.2).
  static Ellipsoid wgs84();
  // The ellipsoid of the official IGRF Fortran code and of GMT's mgd77magref:
  // a^2 = 40680631.6 km^2, b^2 = 40408296.0 km^2 (b 0.3 m shorter than WGS84's).
  static Ellipsoid igrf_fortran();
};

struct Geodetic {
  double lat_rad;   // geodetic latitude, -pi/2..pi/2
  double lon_rad;   // east longitude
  double height_m;  // height above the ellipsoid
};

struct Geocentric {
  double r_m;        // distance from the Earth's centre
  double colat_rad;  // co-elevation theta, 0..pi (thesis eq. 2.24)
  double lon_rad;    // east longitude phi
};

// Field in local geocentric spherical components [T]: B_r radial outward, B_theta along
// increasing co-elevation (south), B_phi east (thesis eq. 2.30).
struct SphericalField {
  double r_T;
  double theta_T;
  double phi_T;
};

// The geodetic elements of the field (thesis eq. 2.13-2.19): north, east, down [T],
// horizontal intensity and total intensity [T], inclination (positive down) and declination
// (positive east of true north) [rad].
struct MagneticElements {
  double X_T;
  double Y_T;
  double Z_T;
  double H_T;
  double F_T;
  double I_rad;
  double D_rad;
};

Eigen::Vector3d geodetic_to_ecef(const Geodetic& p, const Ellipsoid& e = Ellipsoid::wgs84());
Geocentric ecef_to_geocentric(const Eigen::Vector3d& r_ecef_m);
Eigen::Vector3d geocentric_to_ecef(const Geocentric& p);

// Elements from north/east/down components (eq. 2.13-2.19).
MagneticElements elements_from_ned(double X_T, double Y_T, double Z_T);

// ECEF <-> ECI about the z axis by the Earth rotation angle (Greenwich sidereal time)
// theta_g [rad]: alpha = phi + theta_g (thesis sec. 2.3.1, eq. 2.25-2.27).
Eigen::Vector3d ecef_to_eci(const Eigen::Vector3d& v_ecef, double theta_g_rad);
Eigen::Vector3d eci_to_ecef(const Eigen::Vector3d& v_eci, double theta_g_rad);

}  // namespace magadcs::field
