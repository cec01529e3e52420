// Controller design for a scenario: the linear model, the gain (P-D or LQR), the Floquet check
// of the periodic closed loop, and the linear simulations (thesis ch. 5, fig. 5.2).
//
// Conventions (thesis-errata items 2-6): Conventions::physical is the default: the scenario's
// own field model, R as given (identity unless set), B in tesla, K = +R^-1 G-bar^T S with
// M~ = -K x (item 3), the mapping with the sign of eq. 5.5 (item 2), the factor 1/2 of the
// quaternion form (item 4). Conventions::thesis reproduces the printed gains: the same, but the
// field is the tilted dipole of the scenario's coefficients at the epoch with the east longitude
// taken as atan(h11 / g11) without quadrant correction (item 6: -71.57 deg for 1999.57 instead of
// 108.43 deg), R = identity, one orbit from the epoch. It is applied to the scenario itself
// (apply_thesis_conventions) so that design and simulation see the same field.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "magadcs/control/controller.hpp"
#include "magadcs/design/floquet.hpp"
#include "magadcs/design/linear_model.hpp"
#include "magadcs/control/periodic_lqr.hpp"
#include "magadcs/design/periodic_riccati.hpp"
#include "magadcs/design/riccati.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::control {

enum class Conventions { physical, thesis };
// periodic_lqr: the time-varying LQR on the periodic G(t) (sec. 5.1.5), solve_periodic_riccati
// over `orbits` orbits, run from a gain table (control/periodic_lqr.hpp).
enum class LawKind { none, pd, lqr, periodic_lqr };

struct DesignSpec {
  LawKind kind = LawKind::none;
  MomentLaw law = MomentLaw::mapping;
  Conventions conventions = Conventions::physical;
  StateForm form = StateForm::quaternion;  // the model the LQR is designed on
  int orbits = 1;                          // span of G-bar and of the Floquet analysis
  Eigen::Matrix3d Kp = Eigen::Matrix3d::Zero();  // P-D (eq. 5.40-5.41)
  Eigen::Matrix3d Kd = Eigen::Matrix3d::Zero();
  Mat6 Q = Mat6::Identity();                     // LQR weights (eq. 5.43)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  std::optional<Mat36> K;  // LQR gains given on the quaternion state (no Riccati), e.g. optimised
  double sample_period_s = 0.0;
  double gain_step_s = 10.0;  // periodic LQR: spacing of the gain table K(t)
  FloquetOptions floquet;
  bool floquet_check = true;  // false: the gain only (Design::floquet left empty)
};

struct Design {
  LinearModel model;
  Mat36 K;             // on the model's state (zero for no control)
  Mat36 K_quaternion;  // on [q; q-dot]: what the nonlinear LQR feeds back
  std::optional<CareResult> care;
  FloquetResult floquet;            // of F - G(t) K over `orbits` periods
  Mat6 A_lti;                       // F - G-bar K
  Eigen::Matrix<std::complex<double>, 6, 1> lti_eigenvalues;
  // periodic LQR: K(t) on the model's state and on [q; q-dot] (K and K_quaternion above are
  // their means over the span), and the periodic Riccati solution they come from
  std::shared_ptr<const GainTable> K_table;
  std::shared_ptr<const GainTable> K_table_quaternion;
  std::shared_ptr<const PeriodicRiccatiResult> periodic;
  // The gain on the model's state at t: K_table's K(t), else the constant K.
  [[nodiscard]] Mat36 K_at(double t_s) const { return K_table ? K_table->at(t_s) : K; }
};

// The Floquet analysis of a design's loop x' = (F - G(t) K(t)) x over opt.periods orbits from
// the model's t0 (floquet.hpp; with K(t) of a periodic LQR through floquet_general).
FloquetResult design_floquet(const Design& d, const FloquetOptions& opt);

// The real field is periodic with the orbit only nearly (the Earth turns under it, sec. 5.1.5):
// a loop stable over one orbit can still grow over several (docs/thesis.md, I618-Q2: 0.675 over
// one orbit, 65.7 over five). `magadcs design` therefore also reports the monodromy over
// kCheckOrbits orbits: that of a design made with spec.floquet.periods = 1 and a controller;
// nullopt otherwise (a monodromy over several orbits already, or no law).
inline constexpr int kCheckOrbits = 5;
std::optional<FloquetResult> multi_orbit_check(const Design& d, const DesignSpec& spec);

// The scenario with the thesis's design conventions applied to its field (see above). Throws
// Error if the scenario has no spherical-harmonic coefficients to take the dipole from.
sim::Scenario apply_thesis_conventions(const sim::Scenario& sc);

// Validates the spec (Error naming the field: Q 6x6 symmetric PSD, R 3x3 SPD, gains finite,
// orbits >= 1) and designs. Q and R are also checked by solve_care.
Design design(const sim::Scenario& sc, const DesignSpec& spec);

// The factor from a gain on the model's state to one on [q; q-dot] (Design::K_quaternion = it x
// Design::K): 1 for the quaternion form, 2 for the Euler form, since theta = 2 q and
// theta-dot = 2 q-dot to first order.
double quaternion_gain_factor(StateForm form);

// The nonlinear-loop controller of a design: none, P-D (PdController with the spec's gains) or
// LQR (LqrController with the gain on the quaternion state, Design::K_quaternion), acting in
// the equilibrium frame eq (InEquilibriumFrame unless eq is the identity): gains and weights
// are those of the e axes, roll, pitch and yaw about the orbital axes at equilibrium.
std::unique_ptr<Controller> make_controller(const DesignSpec& spec, const Mat36& K_quaternion,
                                            const Equilibrium& eq);
// The same with the design's gain (or gain table) and equilibrium. The three-argument form
// throws Error for a periodic LQR, which needs its design's table.
std::unique_ptr<Controller> make_controller(const DesignSpec& spec, const Design& d);

// A gain on the e frame's state [q_e; q_e-dot] (moment in e axes) as one on the same state
// expressed in body axes (moment in body axes): R_be K diag(R_eb, R_eb). Small-angle vectors
// turn as vectors, so the body-axes gain is what the loop applies near equilibrium.
Mat36 gain_in_body_axes(const Mat36& K, const Eigen::Matrix3d& R_be);

enum class LinearKind {
  lti,  // x' = (F - G-bar K) x
  ltv,  // x' = (F - G(t) K) x  (eq. 5.48)
};
// The linear simulation of a design on the scenario's initial attitude, duration and output
// rate, with the same outputs as the nonlinear simulator: q_bo and w_bo from the linear state,
// the moment M of eq. 5.50 from M~ = -K x and the reference field; limits are not applied (a
// linear model has none). Integrated by Dormand-Prince at the scenario's tolerances.
sim::Result simulate_linear(const sim::Scenario& sc, const Design& d, LinearKind kind);

}  // namespace magadcs::control
