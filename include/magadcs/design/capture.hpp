// The capture law's gains (docs/control.md, "Capture"): the scaled P-D of Lovera & Astolfi
// (JGCD 28(5), 2005; IEEE TAES 42(4), 2006 with gravity gradient), u = -(kp theta + kd w_bo) with
// scalar gains, theta = 2 sign(q4) q of the error to the pointing law's equilibrium, and the
// moment m = B x u / |B|^2 (the projection, control/actuation.hpp), whose torque is
// (I - b b^T) u.
//
// Averaged over an orbit the closed loop is J w' = -G (kp theta + kd w) with G the orbit's mean
// of (I - b b^T), positive definite where the field turns about more than one axis; the
// averaging, and with it the global stability the papers prove, holds while the loop is slow
// against the field's turn (about twice an orbit). The gains put the slowest axis (J_max) at the
// natural frequency w_n = bandwidth * n (n the mean motion) with damping zeta, taking G's mean
// eigenvalue 2/3 (that of an isotropic field direction):
//   kp = J_max w_n^2 / (2/3),   kd = 2 zeta w_n J_max / (2/3).
// The other axes are faster and more damped (w_n sqrt(J_max / J), zeta sqrt(J_max / J)). The
// defaults (bandwidth 2, zeta 1.5) were chosen by measurement on the 3U example (docs/control.md,
// section 7c): every seed captured from 1.5 to 2.5 n at zeta 1.5; at 3 n the averaging broke.
#pragma once

#include <vector>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/sim/scenario.hpp"

namespace magadcs::control {

struct CaptureGains {
  double kp_Nm_per_rad = 0.0;
  double kd_Nms_per_rad = 0.0;
  double natural_frequency_radps = 0.0;  // w_n of the slowest axis
  double J_max_kgm2 = 0.0;
};

inline constexpr double kCaptureBandwidth = 2.0;  // w_n / n
inline constexpr double kCaptureDamping = 1.5;

// Throws Error for a mean motion, bandwidth or damping not positive and finite.
CaptureGains scaled_pd_gains(const Inertia& I, double mean_motion_radps, double bandwidth = kCaptureBandwidth,
                             double damping = kCaptureDamping);
// The same for a scenario's spacecraft at its orbit's mean motion.
CaptureGains scaled_pd_gains(const sim::Scenario& sc, double bandwidth = kCaptureBandwidth,
                             double damping = kCaptureDamping);
// The P-D law of the gains (kp I, kd I, the projection) at the period, for make_controller and design.
DesignSpec scaled_pd_spec(const CaptureGains& g, double sample_period_s);

// The scaled P-D's bandwidth and damping for a scenario: the defaults where the linearised loop
// about the equilibrium (design.hpp, the projection's G(t)) is Floquet-stable with a spectral
// radius of at most kCaptureRadius over an orbit; otherwise the pair of kCaptureBandwidths x
// kCaptureDampings with the smallest radius. The averaging the law rests on fails at different
// bandwidths in different orbits: the 3U example at 97.4 deg keeps the defaults, the 1U
// example's orbit at 51.6 deg is unstable at them (7.5) and gets 0.75 n, zeta 2 (0.25).
inline constexpr double kCaptureRadius = 0.5;
inline const std::vector<double> kCaptureBandwidths = {0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0};
inline const std::vector<double> kCaptureDampings = {1.0, 1.5, 2.0, 3.0};
struct CaptureChoice {
  double bandwidth = kCaptureBandwidth, damping = kCaptureDamping;
  double spectral_radius = 0.0;  // of the loop with the chosen pair
  int evaluated = 0;             // Floquet analyses made
};
// sample_period_s: the law's. Throws Error where the scenario has no linear model (no field).
CaptureChoice choose_scaled_pd(const sim::Scenario& sc, double sample_period_s);

}  // namespace magadcs::control
