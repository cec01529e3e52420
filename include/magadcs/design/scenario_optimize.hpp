// The searches of `magadcs optimize` on a scenario: the LQR weight Q (thesis sec. 5.2.4;
// diagonal, unconstrained by Nelder-Mead or the eigenvector method, or with the peak moment of
// the nonlinear simulation held to a limit by COBYLA, sec. 7.3) or the P-D gains (sec. 7.3), on
// the scenario's own design (its F, G(t) and G-bar), with the Floquet cost over `orbits`
// orbits (optimize.hpp). The command line and the Python module both call this.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "magadcs/design/design.hpp"
#include "magadcs/design/optimize.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::control {

struct ScenarioOptimizeOptions {
  std::string method = "nelder-mead";  // LQR: nelder-mead or eigenvector
  int max_evaluations = 2000;          // 10..1e6
  int orbits = 1;                      // 1..100, orbits in the cost's monodromy
  // LQR only: keep the peak applied |M| of the scenario's nonlinear simulation over the first
  // constraint_orbits orbits at or below this [A m^2] (COBYLA); NaN: unconstrained
  double peak_moment_limit_Am2 = std::nan("");
  int constraint_orbits = 5;  // >= 1
  bool full_gains = true;     // P-D only: all 18 entries of Kp, Kd (false: the 6 diagonal ones)
  QProgressFn progress;       // after every evaluation, as the searches call it
};

struct ScenarioOptimizeResult {
  LawKind kind = LawKind::lqr;        // lqr or pd
  std::optional<QOptimizeResult> lqr;  // kind lqr
  std::optional<PdOptimizeResult> pd;  // kind pd
};

// Throws Error naming the option (method, max_evaluations, orbits, peak_moment_limit_Am2,
// constraint_orbits, gains) or, with `source`, the scenario's controller section, for
// searches that do not apply: a constrained or eigenvector search of P-D gains, gains of an
// LQR, an LQR given by its gains K, a Q that is not diagonal, a law without gains.
ScenarioOptimizeResult optimize_scenario(const sim::Scenario& sc, const DesignSpec& spec, const std::string& source,
                                         const ScenarioOptimizeOptions& opt);

}  // namespace magadcs::control
