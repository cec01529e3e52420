"""Control design and its checks: ``magadcs design``, ``floquet``, ``optimize``, ``robustness``.

Each function returns a result object whose attributes are the keys of the command's JSON
(matrices as numpy arrays, complex lists as complex numpy arrays) and whose ``to_dict()`` is
that JSON as a dict: the numbers come from the same library calls and the same JSON writer, so
they are the command's to the last digit (``design --json``, ``floquet --json``,
``robustness --json``; ``optimize`` writes a scenario file, its result here is the search's
figures). Units as in the JSON: F [1/s^2, 1/s], G_bar [1/(A m^2 s^2)], K [A m^2 per state
unit], times [s], rates [rad/s], angles in *_deg keys [deg].
"""
from __future__ import annotations

import copy
import json
from typing import Any, Dict, Optional

import numpy as np

from . import _core
from .scenario import _scenario

# JSON keys holding matrices (lists of rows) and lists of {"re", "im", "abs"}.
_MATRIX_KEYS = {"F", "G_bar", "K", "K_quaternion", "K_body", "Q", "R", "S", "Kp", "Kd", "Kp0", "Kd0", "K0",
                "q_diag", "q0_diag", "sigma", "q_bo", "principal_moments_kgm2", "axis", "initial_rates_radps"}
_COMPLEX_KEYS = {"multipliers", "lti_eigenvalues"}


def _convert(key: str, v: Any) -> Any:
    if isinstance(v, dict):
        return Result(v)
    if key in _COMPLEX_KEYS and isinstance(v, list):
        return np.array([c["re"] + 1j * c["im"] for c in v])
    if key in _MATRIX_KEYS and isinstance(v, list):
        return np.array(v, dtype=float)
    if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
        return [Result(x) for x in v]
    return v


class Result:
    """A dataclass-like view of a command's JSON: attributes by key, ``to_dict()`` the JSON itself."""

    def __init__(self, d: Dict[str, Any], extras: Optional[Dict[str, Any]] = None) -> None:
        object.__setattr__(self, "_d", d)
        for k, v in d.items():
            object.__setattr__(self, k, _convert(k, v))
        for k, v in (extras or {}).items():
            if isinstance(v, dict) and isinstance(getattr(self, k, None), Result):
                for kk, vv in v.items():
                    object.__setattr__(getattr(self, k), kk, vv)
            else:
                object.__setattr__(self, k, v)

    def to_dict(self) -> Dict[str, Any]:
        """The command's JSON as a dict (a deep copy)."""
        return copy.deepcopy(self._d)

    def keys(self):
        return self._d.keys()

    def __setattr__(self, k: str, v: Any) -> None:
        raise AttributeError("results are read-only")

    def __repr__(self) -> str:
        head = ", ".join(f"{k}={self._d[k]!r}" for k in list(self._d)[:4] if not isinstance(self._d[k], (list, dict)))
        return f"{type(self).__name__}({head}, ...)"


class DesignResult(Result):
    """``magadcs design``: F, G_bar, K, K_quaternion, K_body, Q, R, riccati.S, equilibrium,
    lti_eigenvalues, floquet (multipliers, spectral_radius, stable, monodromy), floquet_5_orbits,
    verdict, ... Beyond the JSON: A_lti (F - G_bar K), R_be, floquet.monodromy."""


class FloquetResult(Result):
    """``magadcs floquet --json``: span_s, steps, multipliers, spectral_radius, stable, trace_integral,
    liouville_rel_error; beyond the JSON: monodromy (6, 6), step_s, error_estimate."""


class OptimizeResult(Result):
    """``magadcs optimize``: LQR (kind "lqr"): q_diag, K, cost, floquet and their start values
    q0_diag, K0, cost0, floquet0; P-D (kind "pd"): Kp, Kd, Kp0, Kd0, cost, floquet, ..."""


class RobustnessResult(Result):
    """``magadcs robustness --json``: capture_angle_deg, weakest_axis, axes (axis, capture_angle_deg,
    first_failure_deg, simulations), simulations, wall_time_s, ..."""


def design(scenario: Any, *, floquet_orbits: int = 1) -> DesignResult:
    """Design the scenario's controller and check it (``magadcs design --floquet-orbits N``)."""
    text, extras = _core.design(_scenario(scenario), int(floquet_orbits))
    return DesignResult(json.loads(text), extras)


def floquet(scenario: Any, *, orbits: int = 1, method: str = "rk4") -> FloquetResult:
    """Floquet multipliers of the periodic closed loop (``magadcs floquet``); method "rk4" or "rkf78"."""
    text, extras = _core.floquet(_scenario(scenario), int(orbits), method)
    return FloquetResult(json.loads(text), extras)


def optimize(scenario: Any, *, method: str = "nelder-mead", max_evaluations: int = 2000, orbits: int = 1,
             peak_moment_limit_Am2: Optional[float] = None, constraint_orbits: int = 5,
             gains: str = "full") -> OptimizeResult:
    """Optimise the LQR weight Q (sec. 5.2.4; method "nelder-mead" or "eigenvector"; with
    ``peak_moment_limit_Am2`` [A m^2] the constrained search, COBYLA) or the P-D gains (sec. 7.3;
    gains "full" or "diagonal"), as ``magadcs optimize`` does."""
    limit = float("nan") if peak_moment_limit_Am2 is None else float(peak_moment_limit_Am2)
    text = _core.optimize(_scenario(scenario), method, int(max_evaluations), int(orbits), limit, int(constraint_orbits),
                          gains)
    return OptimizeResult(json.loads(text))


def robustness(scenario: Any, *, resolution_deg: float = 2.0, min_angle_deg: float = 5.0, max_angle_deg: float = 180.0,
               threshold_deg: float = 0.0, threads: int = 2, scenario_rate: bool = False) -> RobustnessResult:
    """Nonlinear capture angle per axis (``magadcs robustness``; angles [deg])."""
    text = _core.robustness(_scenario(scenario), float(resolution_deg), float(min_angle_deg), float(max_angle_deg),
                            float(threshold_deg), int(threads), bool(scenario_rate))
    return RobustnessResult(json.loads(text))


__all__ = ["Result", "DesignResult", "FloquetResult", "OptimizeResult", "RobustnessResult", "design", "floquet",
           "optimize", "robustness"]
