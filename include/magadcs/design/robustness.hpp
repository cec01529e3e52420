// How stable a design is for the NONLINEAR equations: the nonlinear capture angle (the future
// work of thesis sec. 7.3, "a method to quantify how stable a set of gains is for the nonlinear
// equations").
//
// The Floquet check (sec. 5.1.5, 5.2.5) judges the linearised periodic loop, which says nothing
// about how large an initial error the nonlinear loop (eq. 5.1-5.5: quaternion kinematics, full
// gravity gradient, M x B, actuator limits) still recovers from. capture_angle measures that:
// for each axis a of a fixed set and each initial rate w of a list, the scenario is simulated
// (sim::simulate, the scenario's duration, field, integrator and limits) from
//   q_bo(0) = [a sin(phi/2); cos(phi/2)]   (eq. 3.36),  w_bo(0) = w,
// about the scenario's equilibrium (sim::equilibrium: q_bo(0) = q_be q(a, phi), a and w in its
// frame e; the identity for a diagonal inertia), and the run "converges" when the pointing
// error (the rotation angle from the equilibrium) stays below the
// threshold at every output sample of the last quarter of the run. Per axis, the angle phi is
// searched on [min_angle, max_angle]:
//   - not converging at min_angle: the axis's capture angle is 0;
//   - converging at max_angle: it is max_angle;
//   - otherwise bisection between the largest converging and the smallest non-converging angle
//     found so far, until they are within `resolution`; the converging end is reported.
// The axis's figure is the minimum over the initial rates; the design's capture angle is the
// minimum over the axes. Bisection assumes one boundary along each axis; a region of
// attraction with holes along an axis is not mapped (the bracket's ends are exact simulations,
// what lies between is not).
//
// The runs are independent (a run is a pure function of its inputs, simulator.hpp) and go on
// `threads` std::threads, one (axis, rate) search per task; the result does not depend on the
// thread count. The scenario's settling event is kept but never stops a run (the last quarter
// must be simulated).
#pragma once

#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "magadcs/control/controller.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::control {

// The default axes: the body axes x, y, z and the diagonals (1,1,0), (1,0,1), (0,1,1), (1,1,1),
// normalised, in this order.
std::vector<Eigen::Vector3d> default_robustness_axes();

struct RobustnessOptions {
  std::vector<Eigen::Vector3d> axes = default_robustness_axes();  // need not be normalised
  std::vector<Eigen::Vector3d> initial_rates_radps = {Eigen::Vector3d::Zero()};  // w_bo(0), body axes
  double min_angle_rad = 5.0 * std::numbers::pi / 180.0;
  double max_angle_rad = std::numbers::pi;
  double resolution_rad = 2.0 * std::numbers::pi / 180.0;
  // Convergence threshold on the pointing error; 0 takes the scenario's settling angle, or 1 deg
  // where the scenario has none.
  double threshold_rad = 0.0;
  int threads = 2;
};

struct AxisCapture {
  Eigen::Vector3d axis;             // normalised
  Eigen::Vector3d initial_rate_radps;  // the rate that gave the smallest angle on this axis
  double capture_angle_rad = 0.0;   // largest angle found converging (0: not even min_angle)
  // Smallest angle found not converging (infinity when max_angle converged).
  double first_failure_rad = 0.0;
  int simulations = 0;
};

struct RobustnessResult {
  std::vector<AxisCapture> axes;     // in the order of RobustnessOptions::axes
  double capture_angle_rad = 0.0;    // minimum over the axes: the design's nonlinear capture angle
  int weakest_axis = 0;              // index of that minimum (the first one on ties)
  double threshold_rad = 0.0;        // the threshold used
  int simulations = 0;
  double wall_time_s = 0.0;
};

// True when the pointing error of every sample with t >= 3/4 of the run's final time is below
// threshold_rad (and finite). Throws Error for an empty history or a bad threshold.
bool converged(const sim::Result& r, double threshold_rad);

// Throws magadcs::Error naming the field for: an empty axis or rate list, a zero or non-finite
// axis, a non-finite rate, min/max angle outside (0, pi] or min above max, a non-positive or
// non-finite resolution, a negative or non-finite threshold, threads < 1; and whatever
// sim::simulate throws for the scenario (the first such error of any run, rethrown after the
// threads have joined).
RobustnessResult capture_angle(const sim::Scenario& sc, const Controller& controller,
                               const RobustnessOptions& opt = {});

}  // namespace magadcs::control
