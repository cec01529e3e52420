// The Sun and the Earth's shadow in an orbit's stage (parts/stage.hpp), for the parts that need
// them (solar radiation pressure, the Harris-Priester bulge) and the history's eclipse column:
// the Sun's direction from the spacecraft (env::SunTrack, ERFA's ephemeris interpolated), the
// fraction of its disc that the Earth leaves visible (env/shadow.hpp: conical, umbra and
// penumbra, or cylindrical) and the radiation pressure there (1 AU scaled by distance^-2).
#pragma once

#include <Eigen/Core>
#include <span>

#include "magadcs/env/shadow.hpp"
#include "magadcs/env/sun.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/sim/parts/stage.hpp"

namespace magadcs::sim::parts {

enum class Shadow { none, cylindrical, conical };

class Sunlight {
 public:
  Sunlight(const env::SunTrack& track, Shadow shadow) : track_(&track), shadow_(shadow) {}

  // o.sun, o.sun_fraction and o.srp_Pa of the stage (o.t_s, o.r set).
  [[gnu::always_inline]] void stage(OrbitStage& o) const {
    const Eigen::Vector3d r(o.r[0], o.r[1], o.r[2]);
    const Eigen::Vector3d r_sun = track_->r_eci_m(o.t_s);
    const Eigen::Vector3d d = r_sun - r;  // spacecraft -> Sun
    const double dn = d.norm();
    const Eigen::Vector3d s = d * (1.0 / dn);
    o.sun[0] = s.x(), o.sun[1] = s.y(), o.sun[2] = s.z();
    double nu = 1.0;
    // on the Sun's side of the terminator plane through the geocentre no shadow falls
    if (shadow_ != Shadow::none && r.dot(r_sun) < 0.0)
      nu = shadow_ == Shadow::conical ? env::shadow_fraction_conical(r, r_sun) : env::shadow_fraction_cylindrical(r, r_sun);
    o.sun_fraction = nu;
    o.srp_Pa = env::solar_radiation_pressure_Npm2(dn, nu);
  }

 private:
  const env::SunTrack* track_;
  Shadow shadow_;
};

// Solar radiation pressure on the plates that face the Sun (env::Surface::srp_along).
class SolarRadiationPressure {
 public:
  explicit SolarRadiationPressure(std::span<const env::Plate> plates) : surface_(plates) {}

  // Adds the torque [N m, body axes] to g (o.sun, o.srp_Pa set by Sunlight).
  [[gnu::always_inline]] void add_torque(const OrbitStage& o, const BodyStage& b, double* g) const {
    if (o.srp_Pa == 0.0) return;  // in umbra
    double s[3];
    b.to_body(o.sun, s);  // a unit vector: R_bi is a rotation
    const env::ForceTorque ft = surface_.srp_along(Eigen::Vector3d(s[0], s[1], s[2]), o.srp_Pa);
    g[0] += ft.torque_body_Nm.x(), g[1] += ft.torque_body_Nm.y(), g[2] += ft.torque_body_Nm.z();
  }

 private:
  env::Surface surface_;
};

}  // namespace magadcs::sim::parts
