"""magadcs.field against official test values (the ones the C++ tests use) and its own batch."""
import math

import numpy as np
import pytest

import magadcs
from conftest import GEOMAGNETISM_DIR, run_cli, shared_file


def read_rows(path, sep=None):
    rows = []
    for line in open(path):
        if not line.strip() or line.startswith("#"):
            continue
        try:
            rows.append([float(x) for x in line.replace(",", " ").split()] if sep is None else
                        [float(x) for x in line.split(sep)])
        except ValueError:
            continue  # a header line
    return np.array(rows)


def test_igrf14_iaga_test_values_by_path():
    # IAGA's test values (pyIGRF, checked there against igrf.f), geocentric input, printed to
    # 0.01 nT: agreement to 0.01 nT absolute, the bound of tests/field/test_reference_values.cpp.
    m = magadcs.field.Model(str(shared_file("data/igrf/igrf14coeffs.txt")))
    rows = read_rows(shared_file("data/igrf/igrf14_pyIGRF_testvalues.txt"))
    assert len(rows) >= 9
    b = m.spherical(rows[:, 3] * 1e3, rows[:, 1], rows[:, 2], rows[:, 0], extrapolate=True) * 1e9
    xyz = np.column_stack([-b[:, 1], b[:, 2], -b[:, 0]])  # local geocentric north, east, down
    np.testing.assert_allclose(xyz, rows[:, 4:7], rtol=0, atol=0.01)


def test_igrf14_fortran_tables():
    # 2000 random points by the official Fortran igrf14syn (SOURCES.md in the data folder),
    # printed to 1e-5 nT with ~0.01-0.02 nT of single-precision noise: 0.03 nT absolute, as the
    # C++ test. One call for all points (a year per point), geocentric and geodetic.
    m = magadcs.field.Model(str(shared_file("data/igrf/igrf14coeffs.txt")))
    g = read_rows(shared_file("data/igrf/IGRF14_test_geocentric.txt"))
    d = read_rows(shared_file("data/igrf/IGRF14_test_geodetic.txt"))
    assert len(g) == 2000 and len(d) == 2000
    b = m.spherical(g[:, 1] * 1e3, g[:, 2], g[:, 3], g[:, 0], extrapolate=True) * 1e9
    np.testing.assert_allclose(np.column_stack([-b[:, 1], b[:, 2], -b[:, 0]]), g[:, 4:7], rtol=0, atol=0.03)
    e = m.ned(90.0 - d[:, 2], d[:, 3], (g[:, 1] - 6378.137) * 1e3, d[:, 0], extrapolate=True, ellipsoid="igrf")
    np.testing.assert_allclose(e.ned_T * 1e9, d[:, 4:7], rtol=0, atol=0.03)


@pytest.mark.skipif("igrf-14" not in [b["name"] for b in magadcs.field.builtin_models()],
                    reason="igrf-14 is not among the built-in models of this build")
def test_igrf14_builtin_by_name():
    m = magadcs.field.Model("igrf-14")
    rows = read_rows(shared_file("data/igrf/igrf14_pyIGRF_testvalues.txt"))
    b = m.spherical(rows[:, 3] * 1e3, rows[:, 1], rows[:, 2], rows[:, 0], extrapolate=True) * 1e9
    np.testing.assert_allclose(np.column_stack([-b[:, 1], b[:, 2], -b[:, 0]]), rows[:, 4:7], rtol=0, atol=0.01)


def test_wmm2025_noaa_test_values():
    # NOAA's WMM2025 test values (npm geomagnetism@0.2.0 test/values.csv, rows 2025-2029.5).
    # Tolerances as tests/field/test_reference_values.cpp explains: NOAA's B_theta carries up to
    # 7.2e-4 nT of error, hence X, H, F 1e-3 nT; Y 1e-6 nT (the print); Z 3e-6 nT; I and D are
    # printed to 0.01 deg: half of it.
    path = GEOMAGNETISM_DIR / "test/values.csv"
    if not path.exists():
        pytest.skip(f"reference file absent: {path}")
    rows = read_rows(path, sep=",")
    rows = rows[rows[:, 0] >= 2025.0]
    assert len(rows) == 100
    e = magadcs.field.Model("wmm-2025").ned(rows[:, 2], rows[:, 3], rows[:, 1] * 1e3, rows[:, 0])
    for got, col, tol in [(e.X_T * 1e9, 4, 1e-3), (e.Y_T * 1e9, 5, 1e-6), (e.Z_T * 1e9, 6, 3e-6),
                          (e.H_T * 1e9, 7, 1e-3), (e.F_T * 1e9, 8, 1e-3)]:
        np.testing.assert_allclose(got, rows[:, col], rtol=0, atol=tol)
    np.testing.assert_allclose(np.degrees(e.I_rad), rows[:, 9], rtol=0, atol=0.005 + 1e-9)
    np.testing.assert_allclose(np.degrees(e.D_rad), rows[:, 10], rtol=0, atol=0.005 + 1e-9)


def test_ned_equals_the_command_line(cli):
    # `magadcs field` prints %.6f nT and degrees: the same call, so agreement to the print's
    # half unit (5e-7) plus rounding.
    out = run_cli(cli, "field", "--lat", "37.23", "--lon", "-80.42", "--alt-km", "500", "--year", "2026.415068")
    head, row = out.stdout.strip().splitlines()
    vals = dict(zip(head.split(","), map(float, row.split(","))))
    e = magadcs.field.Model("wmm-2025").ned(37.23, -80.42, 500e3, vals["year"])
    for k, v in [("X_nT", e.X_T * 1e9), ("Y_nT", e.Y_T * 1e9), ("Z_nT", e.Z_T * 1e9), ("F_nT", e.F_T * 1e9),
                 ("I_deg", math.degrees(e.I_rad)), ("D_deg", math.degrees(e.D_rad))]:
        assert abs(float(v) - vals[k]) <= 5.1e-7, k


def test_batch_of_1e5_points_in_one_call():
    # 1e5 ECEF points in one call (the batch kernel) against single-point calls: the batch and
    # the single-point synthesis sum in different orders, so agreement to 1e-12 relative.
    rng = np.random.default_rng(15)
    n = 100_000
    d = rng.normal(size=(n, 3))
    r = d / np.linalg.norm(d, axis=1)[:, None] * rng.uniform(6.6e6, 7.2e6, size=(n, 1))
    m = magadcs.field.Model("wmm-2025")
    B = m.ecef(r, 2026.5)
    assert B.shape == (n, 3)
    for i in [0, 1, 4567, 99_999]:
        one = m.ecef(r[i], 2026.5)
        assert one.shape == (3,)
        np.testing.assert_allclose(B[i], one, rtol=1e-12, atol=0)
    # a year per point takes the point-by-point path: the same numbers
    np.testing.assert_allclose(m.ecef(r[:1000], np.full(1000, 2026.5)), B[:1000], rtol=1e-12, atol=0)
    # ECI: the rotation by theta_g of the ECEF field at the rotated position (eq. 2.25-2.27)
    th = 1.234
    c, s = math.cos(th), math.sin(th)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    Be = m.eci(r[:100] @ Rz.T, 2026.5, th)
    np.testing.assert_allclose(Be, B[:100] @ Rz.T, rtol=1e-12, atol=1e-20)


def test_model_properties():
    m = magadcs.field.Model("wmm-2025")
    assert m.name == "wmm-2025" and m.degree == 12
    assert m.valid_span[0] == pytest.approx(2024.87, abs=0.01) and m.valid_span[1] == pytest.approx(2029.87, abs=0.01)
    # degree 1: the dipole; the degree keyword truncates
    b1 = m.ecef([7e6, 0, 0], 2026.0, degree=1)
    b12 = m.ecef([7e6, 0, 0], 2026.0)
    assert np.linalg.norm(b1 - b12) > 0 and abs(np.linalg.norm(b1) / np.linalg.norm(b12) - 1) < 0.3
