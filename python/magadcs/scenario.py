"""Scenarios (YAML, docs/scenario.md) and the simulation (``magadcs simulate``).

A bad scenario raises magadcs.Error with the loader's message, "SOURCE:LINE: key.path: cause",
SOURCE being the file, the ``source`` given to ``from_yaml``, or "<dict>".
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping

import numpy as np

from . import _core


class Scenario:
    """A loaded scenario: spacecraft, orbit, field, initial attitude, controller, run.

    Build it with ``from_yaml``, ``from_file`` or ``from_dict``. ``duration_s`` [s] and
    ``output_step_s`` [s] may be changed afterwards (e.g. a short run); the rest is as loaded.
    """

    def __init__(self, core: "_core.LoadedScenario") -> None:
        self._s = core

    @classmethod
    def from_yaml(cls, text: str, source: str = "<string>", base_dir: str = ".") -> "Scenario":
        """From YAML text; ``source`` names it in messages, ``base_dir`` resolves relative model paths."""
        return cls(_core.LoadedScenario.from_yaml(text, source, str(base_dir)))

    @classmethod
    def from_file(cls, path: "str | os.PathLike[str]") -> "Scenario":
        """From a scenario file (relative model paths are relative to its folder)."""
        return cls(_core.LoadedScenario.from_file(os.fspath(path)))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], source: str = "<dict>", base_dir: str = ".") -> "Scenario":
        """From a dict of the file's keys, dumped to YAML (PyYAML where installed, else JSON, which is YAML).

        Line numbers in messages are those of that dump (``scenario_text(d)`` shows it).
        """
        return cls.from_yaml(scenario_text(d), source, base_dir)

    @property
    def name(self) -> str:
        return self._s.name

    @property
    def source(self) -> str:
        return self._s.source

    @property
    def epoch(self) -> "_core.field.Epoch":
        return self._s.epoch

    @property
    def controller(self) -> str:
        """The nonlinear loop's controller name, as summary.json's "controller"."""
        return self._s.controller

    @property
    def duration_s(self) -> float:
        return self._s.duration_s

    @duration_s.setter
    def duration_s(self, v: float) -> None:
        self._s.duration_s = float(v)

    @property
    def output_step_s(self) -> float:
        return self._s.output_step_s

    @output_step_s.setter
    def output_step_s(self, v: float) -> None:
        self._s.output_step_s = float(v)

    @property
    def r0_eci_m(self) -> np.ndarray:
        """Initial position, ECI [m]."""
        return self._s.r0_eci_m

    @property
    def v0_eci_mps(self) -> np.ndarray:
        """Initial velocity, ECI [m/s]."""
        return self._s.v0_eci_mps

    @property
    def q_bo0(self) -> np.ndarray:
        """Initial attitude of the body in the orbital frame, [q1 q2 q3 q4] (scalar last)."""
        return self._s.q_bo0

    @property
    def inertia_kgm2(self) -> np.ndarray:
        return self._s.inertia_kgm2

    def copy(self) -> "Scenario":
        """An independent copy (change its duration without touching this one)."""
        return Scenario(self._s.copy())

    def __repr__(self) -> str:
        return f"Scenario({self.name!r}, controller {self.controller}, {self.duration_s:g} s, from {self.source})"


def scenario_text(d: Mapping[str, Any]) -> str:
    """The YAML text ``Scenario.from_dict`` parses."""
    try:
        import yaml  # PyYAML (Debian python3-yaml), optional
    except ImportError:  # pragma: no cover - depends on the machine
        return json.dumps(d, indent=2, default=_json_value) + "\n"
    return yaml.safe_dump(dict(d), sort_keys=False, default_flow_style=None)


def _json_value(v: Any) -> Any:
    # dates and times (what a YAML reader makes of an epoch) as ISO 8601 text
    if hasattr(v, "isoformat"):
        return v.isoformat()
    raise TypeError(f"a scenario value of type {type(v).__name__} has no YAML form")


@dataclass
class SimulationResult:
    """One run of ``simulate``.

    history: column name -> 1-D numpy array, the columns and units of history.csv (t_s,
    q1_bo..q4_bo, roll_deg.., w1_bo_radps.., B1_body_nT.., M1_Am2.., pointing_error_deg, ...;
    "mode" as integers). summary: summary.json as a dict (the same doubles the command writes).
    """

    history: Dict[str, np.ndarray]
    summary: Dict[str, Any]
    columns: List[str] = field(default_factory=list)

    def history_frame(self):
        """The history as a pandas DataFrame (needs pandas, Debian python3-pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("history_frame() needs pandas (Debian: apt-get install python3-pandas)") from e
        return pd.DataFrame({c: self.history[c] for c in self.columns})

    def history_array(self) -> np.ndarray:
        """(N, 56) array of the history in the order of ``columns`` (floats)."""
        return np.column_stack([self.history[c].astype(float) for c in self.columns])


def _scenario(s: Any) -> "_core.LoadedScenario":
    if isinstance(s, Scenario):
        return s._s
    if isinstance(s, (str, os.PathLike)):
        return _core.LoadedScenario.from_file(os.fspath(s))
    if isinstance(s, Mapping):
        return Scenario.from_dict(s)._s
    raise TypeError(f"expected a magadcs.Scenario, a scenario file path or a dict, got {type(s).__name__}")


def simulate(scenario: Any, *, model: str = "nonlinear") -> SimulationResult:
    """Run the scenario as ``magadcs simulate --model MODEL`` does (without writing files).

    model: "nonlinear" (eq. 5.1-5.5), "ltv" (periodic linear, eq. 5.48) or "linear" (averaged).
    ``scenario``: a Scenario, a file path or a dict.
    """
    text, names, h = _core.simulate(_scenario(scenario), model)
    hist: Dict[str, np.ndarray] = {}
    for i, n in enumerate(names):
        hist[n] = h[i].astype(np.int64) if n == "mode" else h[i]
    return SimulationResult(history=hist, summary=json.loads(text), columns=list(names))


__all__ = ["Scenario", "SimulationResult", "simulate", "scenario_text"]
