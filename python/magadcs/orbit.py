"""Orbits (C++ magadcs/orbit/): Keplerian elements, Kepler propagation, numerical two-body/J2
propagation, the orbital frame, two-line element sets and SGP4.

SI units: metres, metres per second, seconds, radians. ECI is the frame of thesis sec. 3.1.2
(x to the vernal equinox, z along the Earth's spin axis); SGP4 states are in TEME until
``teme_to_eci``. Arrays of states are (N, 3) positions and velocities.
"""
from __future__ import annotations

from typing import List, Tuple, Union

import numpy as np

from . import _core

_o = _core.orbit

ArrayLike = Union[float, np.ndarray, "list[float]"]

MU_EARTH_M3PS2: float = _o.MU_EARTH_M3PS2  #: GM of the Earth, WGS84/EGM96 [m^3/s^2]
EARTH_EQUATORIAL_RADIUS_M: float = _o.EARTH_EQUATORIAL_RADIUS_M  #: WGS84 a [m]
J2: float = _o.J2  #: EGM96 second zonal harmonic

#: Classical elements: a_m [m], e, i_rad, raan_rad, argp_rad, nu_rad [rad] (thesis sec. 3.1.1).
Elements = _o.Elements
#: Two-body motion in closed form from elements at t = 0: ``.states(t_s) -> (r (N,3), v (N,3))``.
KeplerOrbit = _o.KeplerOrbit
#: A two-line element set (fields in SI: mean_motion_radps, inclination_rad, ...).
Tle = _o.Tle
#: SGP4/SDP4 of a Tle: ``.propagate(tsince_min) -> (r_teme_m, v_teme_mps, error codes)``.
Sgp4 = _o.Sgp4


def _vec3(a: ArrayLike) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float).reshape(-1)


def _rows3(a: ArrayLike) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float).reshape(-1, 3)


def to_state(elements: "Elements", mu: float = MU_EARTH_M3PS2) -> Tuple[np.ndarray, np.ndarray]:
    """(r_eci_m (3,), v_eci_mps (3,)) of the elements (eq. 3.15)."""
    return _o.to_state(elements, mu)


def to_elements(r_eci_m: ArrayLike, v_eci_mps: ArrayLike, mu: float = MU_EARTH_M3PS2) -> "Elements":
    """The elements of an elliptic state (conventions of orbit/elements.hpp for i = 0 or e = 0)."""
    return _o.to_elements(_vec3(r_eci_m), _vec3(v_eci_mps), mu)


def period_s(a_m: float, mu: float = MU_EARTH_M3PS2) -> float:
    """T = 2 pi sqrt(a^3 / mu) [s] (eq. 3.16)."""
    return _o.period_s(a_m, mu)


def mean_motion_radps(a_m: float, mu: float = MU_EARTH_M3PS2) -> float:
    """n = sqrt(mu / a^3) [rad/s] (eq. 3.44)."""
    return _o.mean_motion_radps(a_m, mu)


def solve_kepler(mean_anomaly_rad: ArrayLike, e: ArrayLike) -> np.ndarray:
    """Eccentric anomaly E [rad] with E - e sin E = M, elementwise over arrays."""
    return _o.solve_kepler(mean_anomaly_rad, e)


def true_from_mean(M_rad: ArrayLike, e: ArrayLike) -> np.ndarray:
    """True anomaly [rad] from the mean anomaly, keeping the revolution count."""
    return _o.true_from_mean(M_rad, e)


def mean_from_true(nu_rad: ArrayLike, e: ArrayLike) -> np.ndarray:
    """Mean anomaly [rad] from the true anomaly."""
    return _o.mean_from_true(nu_rad, e)


def propagate(r_eci_m: ArrayLike, v_eci_mps: ArrayLike, times_s: ArrayLike, *, j2: bool = False, rtol: float = 1e-12,
              atol_m: float = 1e-6, integrator: str = "rkf78",
              mu: float = MU_EARTH_M3PS2) -> Tuple[np.ndarray, np.ndarray]:
    """Numerical point-mass (optionally J2) propagation to the times ``times_s`` [s after the state].

    Returns (r (N, 3) [m], v (N, 3) [m/s]) in ECI. integrator: "rkf78" or "dopri5".
    """
    t = np.ascontiguousarray(times_s, dtype=float).reshape(-1)
    return _o.propagate(_vec3(r_eci_m), _vec3(v_eci_mps), t, j2, rtol, atol_m, integrator, mu)


def R_oi(r_eci_m: ArrayLike, v_eci_mps: ArrayLike) -> np.ndarray:
    """Rotation ECI -> orbital frame (v_o = R_oi v_i; rows o1 o2 o3 in ECI), (N, 3, 3) or (3, 3).

    o3 = -r/|r| (nadir), o2 = -h/|h|, o1 = o2 x o3 (thesis sec. 3.2.1, eq. 3.22).
    """
    r = np.asarray(r_eci_m, dtype=float)
    out = _o.R_oi(_rows3(r), _rows3(v_eci_mps))
    return out[0] if r.ndim == 1 else out


def R_oi_from_elements(i_rad: float, raan_rad: float, u_rad: float) -> np.ndarray:
    """Eq. 3.22 with u = argp + nu, (3, 3)."""
    return _o.R_oi_from_elements(i_rad, raan_rad, u_rad)


def w_oi_o_radps(r_eci_m: ArrayLike, v_eci_mps: ArrayLike) -> np.ndarray:
    """Two-body rate of the orbital frame relative to ECI in orbital axes (0, -|h|/r^2, 0) [rad/s]."""
    r = np.asarray(r_eci_m, dtype=float)
    out = _o.w_oi_o_radps(_rows3(r), _rows3(v_eci_mps))
    return out[0] if r.ndim == 1 else out


def parse_tle(line1: str, line2: str, source: str = "TLE", *, verify_checksum: bool = True) -> "Tle":
    """One element set from its two lines (magadcs.Error "SOURCE:LINE: column ...: cause")."""
    return _o.parse_tle(line1, line2, source, verify_checksum)


def parse_tle_text(text: str, source: str = "TLE") -> List["Tle"]:
    """Every element set of a 2-line or 3-line text."""
    return _o.parse_tle_text(text, source)


def parse_tle_file(path: str) -> List["Tle"]:
    return _o.parse_tle_file(str(path))


def teme_to_eci(r_teme_m: ArrayLike, v_teme_mps: ArrayLike, t_utc: "_core.field.Epoch",
                dut1_s: float = 0.0) -> Tuple[np.ndarray, np.ndarray]:
    """A TEME state at t_utc in magadcs's ECI (orbit/teme.hpp)."""
    return _o.teme_to_eci(_vec3(r_teme_m), _vec3(v_teme_mps), t_utc, dut1_s)


def sgp4_error_message(code: int) -> str:
    return _o.sgp4_error_message(int(code))


__all__ = ["MU_EARTH_M3PS2", "EARTH_EQUATORIAL_RADIUS_M", "J2", "Elements", "KeplerOrbit", "Tle", "Sgp4", "to_state",
           "to_elements", "period_s", "mean_motion_radps", "solve_kepler", "true_from_mean", "mean_from_true",
           "propagate", "R_oi", "R_oi_from_elements", "w_oi_o_radps", "parse_tle", "parse_tle_text", "parse_tle_file",
           "teme_to_eci", "sgp4_error_message"]
