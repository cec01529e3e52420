"""The geomagnetic main field: IGRF, WMM and any coefficient file (C++ magadcs/field/).

Units: positions in metres (ECEF or ECI, or geodetic latitude and east longitude in
**degrees** with the height in metres, as ``magadcs field`` takes them at its edge, the names
ending in ``_deg``), field in **tesla**, the decimal year as in ``magadcs/time/epoch.hpp``,
every other angle in radians. The numbers are those of ``magadcs field`` (which prints nT and
degrees): the same library calls.

Every evaluation broadcasts over numpy arrays and runs in C++ without a Python loop: ``ecef``
and ``eci`` with one year use the vectorised batch kernel (``FieldModel::ecef_batch``); with a
year per point the points are evaluated one by one in C++.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Tuple, Union

import numpy as np

from . import _core

ArrayLike = Union[float, np.ndarray, "list[float]"]

_f = _core.field


def builtin_models() -> List[Dict[str, Any]]:
    """The built-in models: dicts with name, description, valid_from_year, valid_to_year."""
    return _f.builtin_models()


def default_model_name(year: float) -> str:
    """The built-in model magadcs uses for ``year`` when none is named (magadcs.Error if none)."""
    return _f.default_model_name(float(year))


@dataclass(frozen=True)
class MagneticElements:
    """Geodetic north/east/down components and H F I D (thesis eq. 2.13-2.23), arrays of one shape.

    X_T, Y_T, Z_T: north, east, down [T]; H_T horizontal and F_T total intensity [T]; I_rad
    inclination (positive down) and D_rad declination (positive east of true north) [rad].
    """

    X_T: np.ndarray
    Y_T: np.ndarray
    Z_T: np.ndarray
    H_T: np.ndarray
    F_T: np.ndarray
    I_rad: np.ndarray
    D_rad: np.ndarray

    @property
    def ned_T(self) -> np.ndarray:
        """(..., 3) north, east, down [T]."""
        return np.stack([self.X_T, self.Y_T, self.Z_T], axis=-1)


def _broadcast(names: str, *values: Any) -> List[np.ndarray]:
    try:
        return np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))
    except ValueError:
        shapes = ", ".join(str(np.shape(v)) for v in values)
        raise _core.Error(f"{names}: shapes {shapes} do not broadcast together") from None


def _points(a: Any, name: str) -> Tuple[np.ndarray, Tuple[int, ...]]:
    arr = np.ascontiguousarray(a, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise _core.Error(f"{name}: expected an array of shape (..., 3), got shape {arr.shape}")
    return arr.reshape(-1, 3), arr.shape


class Model:
    """A loaded field model (C++ ``field::FieldModel``): immutable, shared, thread-safe.

    ``Model(name_or_path)``: a built-in name ("wmm-2025", "thesis-b1", and "igrf-14" where the
    build has it; see builtin_models()) or the path of an IGRF table, SHC or WMM .COF file, read
    by ``field::load_model``. A bad file raises magadcs.Error "FILE:LINE: cause".

    Keyword options of every evaluation: ``degree`` (truncate at this degree; 0 = the model's
    full degree) and ``extrapolate`` (allow years and radii outside the model's stated span,
    which are otherwise magadcs.Error naming the span).
    """

    def __init__(self, name_or_path: str) -> None:
        self._m = _f.FieldModel(str(name_or_path))

    @property
    def name(self) -> str:
        return self._m.name

    @property
    def source(self) -> str:
        """Where the coefficients came from (built-in or the file)."""
        return self._m.source

    @property
    def degree(self) -> int:
        return self._m.degree

    @property
    def valid_from_year(self) -> float:
        return self._m.valid_from_year

    @property
    def valid_to_year(self) -> float:
        return self._m.valid_to_year

    @property
    def valid_span(self) -> Tuple[float, float]:
        """(first, last) decimal year of the model's stated validity."""
        return (self._m.valid_from_year, self._m.valid_to_year)

    @property
    def reference_radius_m(self) -> float:
        return self._m.reference_radius_m

    @property
    def max_radius_m(self) -> float:
        """Radius beyond which evaluation needs ``extrapolate=True`` [m]."""
        return self._m.max_radius_m

    def covers_year(self, year: float) -> bool:
        return self._m.covers_year(float(year))

    def __repr__(self) -> str:
        return f"Model({self.name!r}, degree {self.degree}, {self.valid_from_year:g}-{self.valid_to_year:g})"

    def ecef(self, r_ecef_m: ArrayLike, year: ArrayLike, *, degree: int = 0, extrapolate: bool = False) -> np.ndarray:
        """Field in ECEF components [T] at ECEF positions ``r_ecef_m`` [m], shape (..., 3).

        ``year``: one decimal year (the batch kernel) or one per point.
        """
        r, shape = _points(r_ecef_m, "r_ecef_m")
        y = np.ascontiguousarray(year, dtype=float).reshape(-1)
        return self._m.ecef(r, y, degree, extrapolate).reshape(shape)

    def eci(self, r_eci_m: ArrayLike, year: ArrayLike, theta_g_rad: ArrayLike, *, degree: int = 0,
            extrapolate: bool = False) -> np.ndarray:
        """Field in ECI components [T] at ECI positions ``r_eci_m`` [m], shape (..., 3).

        ``theta_g_rad``: the Earth rotation angle (Greenwich sidereal time, e.g.
        ``Epoch.parse(...).gmst_rad()``) [rad], one value or one per point; ECI = Rz(theta_g) ECEF
        (thesis eq. 2.25-2.27).
        """
        r, shape = _points(r_eci_m, "r_eci_m")
        y = np.ascontiguousarray(year, dtype=float).reshape(-1)
        th = np.ascontiguousarray(theta_g_rad, dtype=float).reshape(-1)
        return self._m.eci(r, y, th, degree, extrapolate).reshape(shape)

    def ned(self, lat_deg: ArrayLike, lon_deg: ArrayLike, alt_m: ArrayLike, year: ArrayLike, *, degree: int = 0,
            extrapolate: bool = False, ellipsoid: str = "wgs84") -> MagneticElements:
        """Geodetic north/east/down and H F I D at geodetic points, broadcast together.

        lat_deg: geodetic latitude [deg, -90..90]; lon_deg: east longitude [deg]; alt_m: height
        above the ellipsoid [m] (``magadcs field --alt-km`` times 1000); year: decimal year.
        ellipsoid: "wgs84" (default) or "igrf" (the official IGRF Fortran code's). The same call
        as ``magadcs field --frame ned`` on a geodetic point (FieldModel::geodetic).
        """
        lat, lon, alt, yr = _broadcast("lat_deg, lon_deg, alt_m, year", lat_deg, lon_deg, alt_m, year)
        shape = lat.shape
        flat = [np.ascontiguousarray(v).reshape(-1) for v in (lat, lon, alt)]
        y = np.ascontiguousarray(yr).reshape(-1)
        if y.size and np.all(y == y[0]):
            y = y[:1]
        out = self._m.ned(flat[0], flat[1], flat[2], y, degree, extrapolate, ellipsoid)
        cols = [out[:, k].reshape(shape) for k in range(7)]
        return MagneticElements(*cols)

    def spherical(self, r_m: ArrayLike, colat_deg: ArrayLike, lon_deg: ArrayLike, year: ArrayLike, *, degree: int = 0,
                  extrapolate: bool = False) -> np.ndarray:
        """Local geocentric spherical components (B_r, B_theta, B_phi) [T], shape (..., 3).

        r_m: geocentric radius [m]; colat_deg: geocentric co-latitude [deg, 0..180]; lon_deg: east
        longitude [deg]. B_r outward, B_theta south, B_phi east (thesis eq. 2.30); the local
        geocentric north/east/down of the official IGRF software is (-B_theta, B_phi, -B_r).
        """
        r, co, lon, yr = _broadcast("r_m, colat_deg, lon_deg, year", r_m, colat_deg, lon_deg, year)
        shape = r.shape
        flat = [np.ascontiguousarray(v).reshape(-1) for v in (r, co, lon, yr)]
        out = self._m.spherical(flat[0], flat[1], flat[2], flat[3], degree, extrapolate)
        return out.reshape(shape + (3,))


def geodetic_to_ecef(lat_deg: ArrayLike, lon_deg: ArrayLike, alt_m: ArrayLike, *, ellipsoid: str = "wgs84") -> np.ndarray:
    """ECEF position [m], shape (..., 3), of geodetic points (degrees, metres)."""
    lat, lon, alt = _broadcast("lat_deg, lon_deg, alt_m", lat_deg, lon_deg, alt_m)
    shape = lat.shape
    flat = [np.ascontiguousarray(v).reshape(-1) for v in (lat, lon, alt)]
    return _f.geodetic_to_ecef(flat[0], flat[1], flat[2], ellipsoid).reshape(shape + (3,))


def ecef_to_eci(v_ecef: ArrayLike, theta_g_rad: ArrayLike) -> np.ndarray:
    """Rz(theta_g) v: ECEF components to ECI by the Earth rotation angle [rad], shape (..., 3)."""
    v, shape = _points(v_ecef, "v_ecef")
    return _f.ecef_to_eci(v, np.ascontiguousarray(theta_g_rad, dtype=float).reshape(-1)).reshape(shape)


def eci_to_ecef(v_eci: ArrayLike, theta_g_rad: ArrayLike) -> np.ndarray:
    """Rz(-theta_g) v: ECI components to ECEF [rad], shape (..., 3)."""
    v, shape = _points(v_eci, "v_eci")
    return _f.eci_to_ecef(v, np.ascontiguousarray(theta_g_rad, dtype=float).reshape(-1)).reshape(shape)


__all__ = ["Model", "MagneticElements", "builtin_models", "default_model_name", "geodetic_to_ecef", "ecef_to_eci",
           "eci_to_ecef"]
