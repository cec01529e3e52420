// The spacecraft's surface as flat plates, and the aerodynamic drag and solar radiation pressure
// (SRP) forces and torques on it, in body axes.
//
// Drag (free-molecular flat plate, the usual Cd form; Vallado, Fundamentals of Astrodynamics,
// sec. 8.6.2; Wertz (ed.), Spacecraft Attitude Determination and Control (1978), sec. 17.2.3):
// with the spacecraft's velocity relative to the co-rotating air v_rel = v - w_E x r (body
// axes; env::velocity_relative_to_atmosphere_mps in ECI) and v_hat = v_rel / |v_rel|, each plate
// that faces the flow, cos = n . v_hat > 0, feels
//     F_i = -1/2 rho cd_i A_i |v_rel|^2 cos_i v_hat,        T_i = cp_i x F_i,
// summed over the plates. Self-shadowing of plates by other plates is not modelled.
//
// SRP (Montenbruck & Gill, Satellite Orbits (2000), sec. 3.4.1, which gives the absorbing and
// specular parts; the diffuse (Lambertian) term 2/3 as in Wertz (1978) sec. 17.2.2, or Woske et
// al., Adv. Space Res. 63(3) 1318-1335 (2019), doi:10.1016/j.asr.2018.10.025): with s the unit
// vector to the Sun (body axes) and each plate facing the Sun, cos = n . s > 0,
//     F_i = -P A_i cos_i [ (1 - specular_i) s + 2 (specular_i cos_i + diffuse_i / 3) n_i ],
//     T_i = cp_i x F_i,
// absorption = 1 - specular - diffuse. P is the solar radiation pressure at the satellite:
//     P = P_1AU (1 AU / |r_sun - r_sat|)^2 nu,   P_1AU = 4.56e-6 N/m^2 (M&G sec. 3.4.1),
// nu the shadow fraction (env/shadow.hpp); solar_radiation_pressure_Npm2 computes it.
//
// Hot path: Surface holds the plates in the form the sums want and its force functions allocate
// nothing (its constructor validates the plates: Error naming the plate index and the field).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <span>
#include <vector>

#include "magadcs/env/sun.hpp"

namespace magadcs::env {

struct Plate {
  double area_m2 = 0.0;
  Eigen::Vector3d normal_body = Eigen::Vector3d::UnitX();  // unit, outward
  Eigen::Vector3d cp_body_m = Eigen::Vector3d::Zero();     // centre of pressure relative to the CoM
  double cd = 2.2;                                         // drag coefficient
  double specular = 0.0;                                   // specular reflection coefficient, 0..1
  double diffuse = 0.0;                                    // diffuse reflection coefficient, 0..1
};

// Throws Error naming the plate (its index) and the field: area not finite or <= 0; normal not
// finite or | |n| - 1 | > 1e-9; cp not finite; cd not finite or < 0; specular or diffuse
// outside [0, 1] or not finite; specular + diffuse > 1 (+1e-12 for rounding).
void validate_plates(std::span<const Plate> plates);

// Force [N] and torque about the centre of mass [N m], body axes.
struct ForceTorque {
  Eigen::Vector3d force_body_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_body_Nm = Eigen::Vector3d::Zero();
};

// Solar radiation pressure at 1 AU [N/m^2] (M&G sec. 3.4.1).
inline constexpr double kSolarPressure1AU_Npm2 = 4.56e-6;

// P = P_1AU (1 AU / sun_distance_m)^2 shadow_fraction [N/m^2]; sun_distance_m = |r_sun - r_sat|.
inline double solar_radiation_pressure_Npm2(double sun_distance_m, double shadow_fraction = 1.0) {
  const double q = kAstronomicalUnit_m / sun_distance_m;
  return kSolarPressure1AU_Npm2 * q * q * shadow_fraction;
}

// The plates as the force functions read them: structure of arrays in lanes of four, with each
// plate's products that do not change in flight precomputed, so that the sums over the plates
// run as vector operations without branches (a plate turned away has cos clamped to 0 and adds
// exactly 0). Built once; drag and srp allocate nothing. Padding lanes have n = 0 and add 0.
class Surface {
 public:
  Surface() = default;
  // Error (validate_plates) for a bad plate.
  explicit Surface(std::span<const Plate> plates);

  [[nodiscard]] std::size_t size() const { return n_; }

  // Drag on the plates facing the flow (above). v_rel_body_mps: the spacecraft's velocity
  // relative to the air in body axes [m/s]; rho_kgpm3 the density. Zero for |v_rel| = 0.
  [[nodiscard]] ForceTorque drag(const Eigen::Vector3d& v_rel_body_mps, double rho_kgpm3) const {
    const double v2 = v_rel_body_mps.squaredNorm();
    if (!(v2 > 0.0)) return {};
    return drag_along(v_rel_body_mps * (1.0 / std::sqrt(v2)), 0.5 * rho_kgpm3 * v2);
  }
  // The same from the flow's unit direction v_hat_body and the dynamic pressure q = rho |v|^2 / 2
  // [Pa], for a caller that has them (the simulator: |v_rel| does not depend on the attitude,
  // so neither square root nor quotient sits on the attitude's chain of operations).
  [[nodiscard, gnu::always_inline]] ForceTorque drag_along(const Eigen::Vector3d& v_hat_body,
                                                           double q_dyn_Pa) const {
    // Every plate's force is along v_hat, F_p = -q cd A cos v_hat: the sums are F = (sum k_p)
    // v_hat and, about the mass centre, (sum k_p cp_p) x v_hat, with k_p = cd A max(cos, 0).
    Lane k = Lane::Zero(), mx = Lane::Zero(), my = Lane::Zero(), mz = Lane::Zero();
    for (const Lanes& l : lanes_) {
      const Lane c = (l.nx * v_hat_body.x() + l.ny * v_hat_body.y() + l.nz * v_hat_body.z()).max(0.0);
      const Lane kp = c * l.cd_A;
      k += kp, mx += kp * l.cx, my += kp * l.cy, mz += kp * l.cz;
    }
    const Eigen::Vector3d m(mx.sum(), my.sum(), mz.sum());
    ForceTorque out;
    out.force_body_N = (-q_dyn_Pa * k.sum()) * v_hat_body;
    out.torque_body_Nm = (-q_dyn_Pa) * m.cross(v_hat_body);
    return out;
  }

  // SRP on the plates facing the Sun (above). sun_dir_body: the direction from the spacecraft
  // to the Sun, body axes (normalised here); pressure_Npm2: P at the spacecraft, shadow included.
  [[nodiscard]] ForceTorque srp(const Eigen::Vector3d& sun_dir_body, double pressure_Npm2) const {
    const double sn = sun_dir_body.norm();
    if (!(sn > 0.0) || pressure_Npm2 == 0.0) return {};
    return srp_along(sun_dir_body * (1.0 / sn), pressure_Npm2);
  }
  // The same from the unit vector s_hat_body to the Sun.
  [[nodiscard, gnu::always_inline]] ForceTorque srp_along(const Eigen::Vector3d& s_hat_body,
                                                          double pressure_Npm2) const {
    const Eigen::Vector3d& s = s_hat_body;
    // F_p = -P (a_p s + b_p n_p), a_p = A (1 - specular) cos, b_p = 2 A cos (specular cos +
    // diffuse / 3), cos = max(n_p . s, 0): the sums are F = -P ((sum a_p) s + sum b_p n_p) and,
    // about the mass centre, -P ((sum a_p cp_p) x s + sum b_p (cp_p x n_p)).
    Lane a = Lane::Zero(), ax = Lane::Zero(), ay = Lane::Zero(), az = Lane::Zero();
    Lane bnx = Lane::Zero(), bny = Lane::Zero(), bnz = Lane::Zero();
    Lane btx = Lane::Zero(), bty = Lane::Zero(), btz = Lane::Zero();
    for (const Lanes& l : lanes_) {
      const Lane c = (l.nx * s.x() + l.ny * s.y() + l.nz * s.z()).max(0.0);
      const Lane ap = c * l.absorbed_A;
      const Lane bp = c * (c * l.specular_2A + l.diffuse_2A3);
      a += ap, ax += ap * l.cx, ay += ap * l.cy, az += ap * l.cz;
      bnx += bp * l.nx, bny += bp * l.ny, bnz += bp * l.nz;
      btx += bp * l.tx, bty += bp * l.ty, btz += bp * l.tz;
    }
    const Eigen::Vector3d as(ax.sum(), ay.sum(), az.sum());
    const Eigen::Vector3d bn(bnx.sum(), bny.sum(), bnz.sum()), bt(btx.sum(), bty.sum(), btz.sum());
    ForceTorque out;
    out.force_body_N = (-pressure_Npm2) * (a.sum() * s + bn);
    out.torque_body_Nm = (-pressure_Npm2) * (as.cross(s) + bt);
    return out;
  }

 private:
  using Lane = Eigen::Array4d;
  struct Lanes {
    Lane nx, ny, nz;        // the unit normals
    Lane cx, cy, cz;        // the centres of pressure [m]
    Lane tx, ty, tz;        // cp x n [m]
    Lane cd_A;              // cd A [m^2]
    Lane absorbed_A;        // (1 - specular) A [m^2]: the part along s of absorbed and diffuse light
    Lane specular_2A;       // 2 specular A [m^2]
    Lane diffuse_2A3;       // 2 diffuse A / 3 [m^2]
  };
  std::vector<Lanes> lanes_;
  std::size_t n_ = 0;
};

// Drag and SRP on a list of plates (validated, then as Surface::drag and Surface::srp). They
// build a Surface at each call: for a few evaluations; a simulation holds one Surface.
inline ForceTorque drag_force_torque(std::span<const Plate> plates, const Eigen::Vector3d& v_rel_body_mps,
                                     double rho_kgpm3) {
  return Surface(plates).drag(v_rel_body_mps, rho_kgpm3);
}
inline ForceTorque srp_force_torque(std::span<const Plate> plates, const Eigen::Vector3d& sun_dir_body,
                                    double pressure_Npm2) {
  return Surface(plates).srp(sun_dir_body, pressure_Npm2);
}

// A rectangular box lx x ly x lz [m] centred on the geometric centre, as six plates with outward
// normals +-x, +-y, +-z, areas ly lz, lx lz, lx ly, and centres of pressure at the face centres
// relative to the centre of mass, which sits at com_offset_body_m from the geometric centre
// (cp = face centre - com_offset). cd, specular, diffuse applied to all faces. Error for a
// non-positive or non-finite dimension or a bad coefficient (validate_plates).
std::vector<Plate> box_plates(double lx_m, double ly_m, double lz_m,
                              const Eigen::Vector3d& com_offset_body_m = Eigen::Vector3d::Zero(),
                              double cd = 2.2, double specular = 0.0, double diffuse = 0.0);

}  // namespace magadcs::env
