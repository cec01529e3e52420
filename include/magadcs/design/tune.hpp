// Requirement-driven tuning (`magadcs tune`): search the LQR weight Q (type lqr or periodic_lqr)
// or the diagonal P-D gains (type pd) of a scenario under stated requirements, then say which
// requirements hold, with the measured figures.
//
// Requirements (all optional, at least one):
//   - settle within N orbits to X deg: the pointing error (from the equilibrium, sim::Sample)
//     stays below X from t = N T to the end of the run of N + 1 orbits (the nonlinear simulator
//     on the scenario: its field, integrator, limits, residual dipole, sampling);
//   - peak moment: max over the run of |M_i| <= M_i per axis [A m^2] (applied, after limits);
//   - mean coil power: sum_i k_i mean(M_i^2) <= P [W], k_i = R_i / (N_i A_i)^2 [W / (A m^2)^2]
//     per axis (eq. A.1-A.2 with I = M / (N A): P = I^2 R), given with the requirement (e.g.
//     from `magadcs coil`: power_for_moment / moment^2);
//   - a margin on the Floquet radius: rho <= rho_max < 1 (the design's monodromy over its
//     orbits, design_floquet).
// Search: NLopt COBYLA over x in [-6, 6]^6 with Q = diag(q0 e^x) (or Kp_i = Kp0_i e^x_i,
// Kd_i = Kd0_i e^x_(i+3)), each requirement a constraint normalised to its limit ((value -
// limit) / scale), minimising the moment effort int |M|^2 dt relative to the start's: among the
// designs that meet the requirements, the one with the least moment. Infeasible designs (no
// stabilising Riccati solution) count as violating every constraint by 10. The best point is
// the feasible one of least effort seen, else the one of least total violation.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/design/design.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::control {

struct Requirements {
  std::optional<double> settle_orbits;          // N (> 0), or
  std::optional<double> settle_s;               // the same in seconds (N = settle_s / T); not both
  std::optional<double> settle_angle_rad;       // X (> 0); with settle_orbits or settle_s
  std::optional<Eigen::Vector3d> peak_moment_Am2;  // per axis (> 0)
  std::optional<double> mean_power_W;           // P (> 0)
  Eigen::Vector3d power_W_per_Am2sq = Eigen::Vector3d::Zero();  // k_i (> 0) with mean_power_W
  std::optional<double> floquet_radius_max;     // rho_max in (0, 1)
};

// Throws Error naming the requirement for a value out of range, a settle requirement without
// its other half or given both in orbits and in seconds, a mean-power requirement without
// positive k, or no requirement at all.
void validate(const Requirements& r);

struct TuneOptions {
  int max_evaluations = 300;
  double max_time_s = 60.0;
  std::function<void(int evaluations, double best_violation, double best_effort)> progress;
};

struct RequirementCheck {
  std::string name;      // e.g. "settle within 5 orbits to 2 deg"
  double limit = 0.0;    // in the units of `unit`
  double start = 0.0;    // the scenario's own design
  double result = 0.0;   // the tuned design
  std::string unit;
  bool met = false;      // result <= limit
};

struct TuneResult {
  DesignSpec spec;  // the tuned controller (Q, or Kp and Kd)
  std::vector<RequirementCheck> checks;
  bool all_met = false;
  double effort = 0.0, effort0 = 0.0;  // int |M|^2 dt over the run [A^2 m^4 s]
  int evaluations = 0;
  std::string stop_reason;
};

// The figures of one design against the requirements (one run of N + 1 orbits, or of the
// scenario's duration when no settle requirement is given).
struct TuneFigures {
  double settle_time_s = 0.0;   // the time after which the error stays below X (0: always)
  Eigen::Vector3d peak_moment_Am2 = Eigen::Vector3d::Zero();
  double mean_power_W = 0.0;
  double floquet_radius = 0.0;
  double effort = 0.0;
  double period_s = 0.0;
};
TuneFigures measure(const sim::Scenario& sc, const DesignSpec& spec, const Requirements& r);

// Throws Error for a controller that is not lqr, periodic_lqr (with Q) or pd, and for bad
// requirements or options.
TuneResult tune(const sim::Scenario& sc, const DesignSpec& spec, const Requirements& r, const TuneOptions& opt = {});

}  // namespace magadcs::control
