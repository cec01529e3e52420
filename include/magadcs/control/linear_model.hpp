// The linearised attitude equations about orbit pointing (thesis sec. 5.1.2-5.1.6).
//
// Equilibrium: body frame = orbital frame, w_bo = 0, q_bo = [0 0 0 1] (eq. 5.6-5.7). Small
// deviations obey x' = F x + G(t) u (eq. 5.8, 5.20) with
//   Euler form       x = [theta; theta-dot]  (eq. 5.10), F of eq. 5.18
//   quaternion form  x = [q; q-dot]          (eq. 5.21), F of eq. 5.34 (the same matrix)
// and sigma_i of eq. 5.19. The F of eq. 5.18 needs the principal axes along the orbital axes:
// with products of inertia, orbit pointing is not an equilibrium (the gravity-gradient and
// gyroscopic torques do not vanish there), so a non-diagonal inertia is an error here.
//
// Input matrix, u = M~ the mapped moment (MomentLaw::mapping, eq. 5.4 with the sign of eq. 5.5):
//   Euler form       G(t) = [0; -I^-1 B^x B^x / |B|]                              (eq. 5.37)
//   quaternion form  G(t) = [0; -I^-1 B^x B^x / |B|] / 2
// The factor 1/2: q = theta / 2 to first order, so q-ddot = theta-ddot / 2 (thesis-errata item
// 4; eq. 5.37 as printed omits it, the printed gains include it). With MomentLaw::projection, u
// is a desired torque g and M = B x g / |B|^2 (eq. 4.13): G(t) = [0; -I^-1 B^x B^x / |B|^2]
// (halved likewise). B is the field in body axes along the reference motion, i.e. in orbital
// axes along the two-body orbit of the scenario, in tesla, from the scenario's field source.
//
// G-bar (eq. 5.39) is the average of G(t) over `orbits` orbital periods from t0, computed by
// composite Gauss-Legendre quadrature with panel doubling until two successive estimates agree
// to `gbar_rtol` (relative, max norm); the estimate of the error is reported.
//
// The orbital rate w_c in F is the mean motion sqrt(mu / a^3) (eq. 3.44); on an elliptic orbit
// F is the circular-orbit approximation while G(t) follows the true orbit and its frame.
#pragma once

#include <Eigen/Core>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/floquet.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::control {

enum class StateForm {
  quaternion,  // x = [q1 q2 q3 (of q_bo); their rates] (eq. 5.21)
  euler,       // x = [theta (1-2-3 Euler angles of R_bo); their rates] (eq. 5.10)
};

// The geomagnetic field along the reference motion: the body on the orbital frame of the
// scenario's two-body orbit (KeplerOrbit from orbit0), the Earth turning as in the simulator
// (theta_g = theta_g0 + rate t, eq. 3.19).
class ReferenceMotion {
 public:
  // Throws Error if the orbit is not closed (e >= 1) or the scenario has no field source.
  explicit ReferenceMotion(const sim::Scenario& sc);
  // The field in orbital axes [T] at t_s after the epoch.
  [[nodiscard]] Eigen::Vector3d B_orbit_T(double t_s) const;
  [[nodiscard]] double period_s() const { return orbit_.period_s(); }
  [[nodiscard]] double orbital_rate_radps() const { return orbit_.mean_motion_radps(); }
  [[nodiscard]] const orbit::KeplerOrbit& orbit() const { return orbit_; }

 private:
  sim::FieldSource field_;
  orbit::KeplerOrbit orbit_;
  double theta0_rad_;
  double year0_;
};

struct LinearModelOptions {
  StateForm form = StateForm::quaternion;
  MomentLaw law = MomentLaw::mapping;
  int orbits = 1;           // span of the average (eq. 5.39)
  double t0_s = 0.0;        // start of the span, after the epoch
  double gbar_rtol = 1e-10;  // quadrature target for G-bar
};

class LinearModel {
 public:
  // Throws Error for a non-diagonal inertia, orbits < 1, a non-finite t0, a field that
  // vanishes on the reference orbit (eq. 5.4 divides by |B|), or an orbit with no period.
  LinearModel(const sim::Scenario& sc, const LinearModelOptions& opt = {});

  [[nodiscard]] const Mat6& F() const { return F_; }  // eq. 5.18 / 5.34
  [[nodiscard]] Mat63 G(double t_s) const;            // eq. 5.37 (see above for form and law)
  [[nodiscard]] const Mat63& G_bar() const { return G_bar_; }  // eq. 5.39
  [[nodiscard]] double G_bar_error() const { return G_bar_err_; }  // estimate, max norm [same units]
  [[nodiscard]] int G_bar_evaluations() const { return G_bar_evals_; }
  // G(t) as a function for the Floquet analysis (shares this model's reference motion).
  [[nodiscard]] InputMatrixFn input_fn() const;
  // The input matrix for a field in body axes (eq. 5.37): what G(t) evaluates.
  [[nodiscard]] Mat63 G_of_field(const Eigen::Vector3d& B_body_T) const;

  [[nodiscard]] const LinearModelOptions& options() const { return opt_; }
  [[nodiscard]] const ReferenceMotion& reference() const { return ref_; }
  [[nodiscard]] double period_s() const { return ref_.period_s(); }
  [[nodiscard]] double t0_s() const { return opt_.t0_s; }
  [[nodiscard]] double span_s() const { return opt_.orbits * ref_.period_s(); }
  [[nodiscard]] double orbital_rate_radps() const { return wc_; }
  [[nodiscard]] const Eigen::Vector3d& sigma() const { return sigma_; }  // eq. 5.19

  // The state of an attitude (q_bo, w_bo) in this model's form: quaternion form [q; q-dot]
  // with q-dot of eq. 3.42 (q taken with q4 >= 0); Euler form [theta; theta-dot] with theta the
  // 1-2-3 angles and theta-dot = w_bo (eq. 5.14, the small-angle rate).
  [[nodiscard]] Vec6 state_of(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps) const;
  // Back: q_bo (normalised) and w_bo from a linear state (q4 = sqrt(1 - |q|^2), w_bo = 2 q-dot
  // to first order; Euler form through eq. 3.24 of the 1-2-3 angles).
  void attitude_of(const Vec6& x, Quaternion& q_bo, Eigen::Vector3d& w_bo_radps) const;

 private:
  LinearModelOptions opt_;
  ReferenceMotion ref_;
  Eigen::Matrix3d I_inv_;
  double wc_ = 0.0;
  Eigen::Vector3d sigma_;
  Mat6 F_;
  Mat63 G_bar_;
  double G_bar_err_ = 0.0;
  int G_bar_evals_ = 0;
};

// F of eq. 5.18 for principal moments I1, I2, I3 and orbital rate w_c.
Mat6 linear_F(double I1, double I2, double I3, double wc_radps);

}  // namespace magadcs::control
