// Aerodynamic drag as a part of the simulator's right-hand side (parts/stage.hpp). The orbit's
// half: the density at the spacecraft (env/atmosphere.hpp: exponential or Harris-Priester, the
// latter with the Sun's direction for its diurnal bulge) and the flow, the velocity relative to
// the co-rotating atmosphere v_rel = v - w_E x r. The attitude's half: the flow in body axes and
// the torque of the plates facing it (env::Surface::drag_along, env/surface.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "magadcs/env/atmosphere.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/error.hpp"
#include "magadcs/sim/parts/stage.hpp"

namespace magadcs::sim::parts {

class Drag {
 public:
  // plates: the spacecraft's surface (env::Surface validates it); hp: the Harris-Priester model
  // (its bulge follows o.sun, which the Sunlight part sets), or empty for the exponential one.
  Drag(std::span<const env::Plate> plates, std::optional<env::HarrisPriester> hp, env::AtmosphereOptions exp_options)
      : surface_(plates), hp_(std::move(hp)), exp_options_(exp_options) {}

  // The density at the stage (o.t_s, o.r set; o.sun set where hp).
  void density(OrbitStage& o) const {
    const Eigen::Vector3d r(o.r[0], o.r[1], o.r[2]);
    try {
      o.rho = hp_ ? hp_->density_kgpm3(r, Eigen::Vector3d(o.sun[0], o.sun[1], o.sun[2]))
                  : env::exponential_density_kgpm3(r, exp_options_);
    } catch (const Error& e) {
      throw Error("drag at t = " + std::to_string(o.t_s) + " s: " + e.what());
    }
  }
  // The flow at the stage (o.r, o.v, o.rho set): its direction and dynamic pressure. Zero
  // pressure (and no torque) where the spacecraft moves with the air.
  [[gnu::always_inline]] static void flow(OrbitStage& o) {
    const Eigen::Vector3d f = env::velocity_relative_to_atmosphere_mps(Eigen::Vector3d(o.r[0], o.r[1], o.r[2]),
                                                                       Eigen::Vector3d(o.v[0], o.v[1], o.v[2]));
    const double v2 = f.squaredNorm();
    const double inv_v = v2 > 0.0 ? 1.0 / std::sqrt(v2) : 0.0;
    o.flow[0] = f.x() * inv_v, o.flow[1] = f.y() * inv_v, o.flow[2] = f.z() * inv_v;
    o.q_dyn = 0.5 * o.rho * v2;
  }

  // Adds the drag torque [N m, body axes] to g.
  [[gnu::always_inline]] void add_torque(const OrbitStage& o, const BodyStage& b, double* g) const {
    double f[3];
    b.to_body(o.flow, f);  // a unit vector: R_bi is a rotation
    const env::ForceTorque ft = surface_.drag_along(Eigen::Vector3d(f[0], f[1], f[2]), o.q_dyn);
    g[0] += ft.torque_body_Nm.x(), g[1] += ft.torque_body_Nm.y(), g[2] += ft.torque_body_Nm.z();
  }

  [[nodiscard]] bool needs_sun() const { return hp_.has_value(); }

 private:
  env::Surface surface_;
  std::optional<env::HarrisPriester> hp_;
  env::AtmosphereOptions exp_options_;
};

}  // namespace magadcs::sim::parts
