"""magadcs: magnetorquer-only attitude control design and verification, from Python.

The C++ library (field, orbit, attitude, control design, simulation) through pybind11, with
numpy arrays in and out and SI units (docs/python.md):

    >>> import magadcs
    >>> m = magadcs.field.Model("wmm-2025")
    >>> m.ned(37.23, -80.42, 500e3, 2026.415068).X_T * 1e9     # nT, as `magadcs field`

Modules: ``magadcs.field`` (geomagnetic models), ``magadcs.orbit`` (elements, Kepler, SGP4),
``magadcs.attitude`` (the scalar-last quaternion); here: ``Scenario``, ``simulate``, ``design``,
``floquet``, ``optimize``, ``robustness`` and ``Error``, the one exception type, whose message
is the command line's without its "error: " prefix (FILE:LINE: key: cause).
"""
from . import _core
from ._core import Error
from . import attitude, field, orbit
from .design import (DesignResult, FloquetResult, OptimizeResult, Result, RobustnessResult, design, floquet, optimize,
                     robustness)
from .scenario import Scenario, SimulationResult, scenario_text, simulate

Error.__module__ = "magadcs"
Epoch = _core.field.Epoch
__version__: str = _core.__version__

__all__ = ["Error", "Epoch", "Scenario", "SimulationResult", "simulate", "scenario_text", "design", "floquet",
           "optimize", "robustness", "Result", "DesignResult", "FloquetResult", "OptimizeResult", "RobustnessResult",
           "field", "orbit", "attitude", "__version__"]
