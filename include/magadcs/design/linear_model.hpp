// The linearised attitude equations about orbit pointing (thesis sec. 5.1.2-5.1.6).
//
// Equilibrium: the principal frame e on the orbital frame, w_bo = 0 (eq. 5.6-5.7 for a diagonal
// inertia, where e is the body frame; attitude/equilibrium.hpp for a full inertia tensor: the
// orbit-pointing equilibrium nearest the body axes, or the scenario's commanded one). The model
// is that of the principal moments in e and its state is the attitude of e relative to the
// orbital frame (q_eo = q_eb q_bo, rates in e axes). Small deviations obey x' = F x + G(t) u
// (eq. 5.8, 5.20) with
//   Euler form       x = [theta; theta-dot]  (eq. 5.10), F of eq. 5.18
//   quaternion form  x = [q; q-dot]          (eq. 5.21), F of eq. 5.34 (the same matrix)
// and sigma_i of eq. 5.19 from the principal moments. Gains on this state act in e axes; in
// the loop they run through control::InEquilibriumFrame (gain_in_body_axes for body axes).
//
// Input matrix, u = M~ the mapped moment (MomentLaw::mapping, eq. 5.4 with the sign of eq. 5.5):
//   Euler form       G(t) = [0; -I^-1 B^x B^x / |B|]                              (eq. 5.37)
//   quaternion form  G(t) = [0; -I^-1 B^x B^x / |B|] / 2
// The factor 1/2: q = theta / 2 to first order, so q-ddot = theta-ddot / 2 (thesis-errata item
// 4; eq. 5.37 as printed omits it, the printed gains include it). With MomentLaw::projection, u
// is a desired torque g and M = B x g / |B|^2 (eq. 4.13): G(t) = [0; -I^-1 B^x B^x / |B|^2]
// (halved likewise). B is the field in e axes along the reference motion, i.e. in orbital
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

#include "magadcs/attitude/equilibrium.hpp"
#include "magadcs/control/actuation.hpp"
#include "magadcs/design/floquet.hpp"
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
  // Throws Error for orbits < 1, a non-finite t0, a field that vanishes on the reference orbit
  // (eq. 5.4 divides by |B|), an orbit with no period, or a commanded attitude that is not an
  // equilibrium (sim::equilibrium).
  LinearModel(const sim::Scenario& sc, const LinearModelOptions& opt = {});

  [[nodiscard]] const Mat6& F() const { return F_; }  // eq. 5.18 / 5.34
  [[nodiscard]] Mat63 G(double t_s) const;            // eq. 5.37 (see above for form and law)
  [[nodiscard]] const Mat63& G_bar() const { return G_bar_; }  // eq. 5.39
  [[nodiscard]] double G_bar_error() const { return G_bar_err_; }  // estimate, max norm [same units]
  [[nodiscard]] int G_bar_evaluations() const { return G_bar_evals_; }
  // G(t) as a function for the Floquet analysis (shares this model's reference motion).
  [[nodiscard]] InputMatrixFn input_fn() const;
  // The input matrix for a field in e axes (eq. 5.37): what G(t) evaluates.
  [[nodiscard]] Mat63 G_of_field(const Eigen::Vector3d& B_e_T) const;
  // The equilibrium the model is linearised about (e relative to the body axes).
  [[nodiscard]] const Equilibrium& equilibrium() const { return eq_; }

  [[nodiscard]] const LinearModelOptions& options() const { return opt_; }
  [[nodiscard]] const ReferenceMotion& reference() const { return ref_; }
  [[nodiscard]] double period_s() const { return ref_.period_s(); }
  [[nodiscard]] double t0_s() const { return opt_.t0_s; }
  [[nodiscard]] double span_s() const { return opt_.orbits * ref_.period_s(); }
  [[nodiscard]] double orbital_rate_radps() const { return wc_; }
  [[nodiscard]] const Eigen::Vector3d& sigma() const { return sigma_; }  // eq. 5.19

  // The state of a body attitude (q_bo, w_bo in body axes) in this model's form, of the e
  // frame (q_eo = q_eb q_bo, w_eo = R_eb w_bo): quaternion form [q; q-dot] with q-dot of eq.
  // 3.42 (q taken with q4 >= 0); Euler form [theta; theta-dot] with theta the 1-2-3 angles and
  // theta-dot = w_eo (eq. 5.14, the small-angle rate).
  [[nodiscard]] Vec6 state_of(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps) const;
  // Back: the body's q_bo (normalised) and w_bo (body axes) from a linear state (q4 = sqrt(1 -
  // |q|^2), w = 2 q-dot to first order; Euler form through eq. 3.24 of the 1-2-3 angles).
  void attitude_of(const Vec6& x, Quaternion& q_bo, Eigen::Vector3d& w_bo_radps) const;

 private:
  LinearModelOptions opt_;
  ReferenceMotion ref_;
  Equilibrium eq_;
  Quaternion q_eb_;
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
