"""magadcs.orbit: Kepler against an independent integration (scipy), the orbital frame, TLEs."""
import math

import numpy as np
import pytest

import magadcs
from magadcs import orbit


def test_kepler_against_scipy_integration():
    # Two-body motion integrated by scipy's DOP853 at rtol 1e-12 is independent of magadcs's
    # closed form: agreement over one orbit to 1e-3 m (the integrator's error is ~1e-5 m).
    solve_ivp = pytest.importorskip("scipy.integrate").solve_ivp
    el = orbit.Elements(a_m=6878.137e3, e=0.01, i_rad=math.radians(97.4), raan_rad=0.8, argp_rad=0.3, nu_rad=0.1)
    k = orbit.KeplerOrbit(el)
    r0, v0 = orbit.to_state(el)
    mu = orbit.MU_EARTH_M3PS2
    t = np.linspace(0.0, k.period_s, 7)
    sol = solve_ivp(lambda _t, y: np.r_[y[3:], -mu * y[:3] / np.linalg.norm(y[:3]) ** 3], (0, t[-1]),
                    np.r_[r0, v0], method="DOP853", t_eval=t, rtol=1e-12, atol=1e-6)
    r, v = k.states(t)
    np.testing.assert_allclose(r, sol.y[:3].T, rtol=0, atol=1e-3)
    np.testing.assert_allclose(v, sol.y[3:].T, rtol=0, atol=1e-6)
    assert k.period_s == pytest.approx(2 * math.pi * math.sqrt(el.a_m ** 3 / mu), rel=1e-15)
    # numerical propagation of the library: the same to 1e-3 m
    rp, _ = orbit.propagate(r0, v0, t)
    np.testing.assert_allclose(rp, r, rtol=0, atol=1e-3)
    back = orbit.to_elements(r0, v0)
    assert back.e == pytest.approx(0.01, abs=1e-12) and back.a_m == pytest.approx(el.a_m, rel=1e-12)


def test_orbital_frame():
    el = orbit.Elements(a_m=7000e3, e=0.0, i_rad=0.9)
    r, v = orbit.KeplerOrbit(el).states(np.linspace(0, 3000, 5))
    R = orbit.R_oi(r, v)
    # rows o1 o2 o3 in ECI: orthonormal, o3 = -r/|r|, o2 = -h/|h| (sec. 3.2.1): rounding, 1e-15
    np.testing.assert_allclose(R @ np.transpose(R, (0, 2, 1)), np.broadcast_to(np.eye(3), R.shape), atol=1e-15)
    np.testing.assert_allclose(R[:, 2], -r / np.linalg.norm(r, axis=1)[:, None], atol=1e-15)
    h = np.cross(r, v)
    np.testing.assert_allclose(R[:, 1], -h / np.linalg.norm(h, axis=1)[:, None], atol=1e-15)
    w = orbit.w_oi_o_radps(r, v)
    np.testing.assert_allclose(w[:, 1], -orbit.mean_motion_radps(7000e3), rtol=1e-12)


ISS = ("1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
       "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537")


def test_tle_and_sgp4():
    t = orbit.parse_tle(*ISS)
    assert t.catalog_number == 25544 and t.inclination_rad == pytest.approx(math.radians(51.6416), rel=1e-15)
    s = orbit.Sgp4(t)
    r, v, err = s.propagate(np.array([0.0, 1440.0]))
    assert (err == 0).all()
    # ISS at epoch: |r| between 6700 and 6800 km, |v| about 7.7 km/s (a sanity bound, not a truth)
    assert 6.70e6 < np.linalg.norm(r[0]) < 6.80e6 and 7.6e3 < np.linalg.norm(v[0]) < 7.8e3
    bad = ISS[0][:-1] + "0"
    with pytest.raises(magadcs.Error, match="checksum"):
        orbit.parse_tle(bad, ISS[1])


def test_sgp4_against_vallados_python_sgp4():
    # python3-sgp4 (Rhodes's port of Vallado's code, independent of magadcs's C++), WGS-72,
    # 'i' mode, the defaults of both: agreement to 1e-3 m in position and 1e-6 m/s in velocity
    # over a day (the two ports round differently; 1 mm is far below SGP4's own accuracy).
    api = pytest.importorskip("sgp4.api")
    sat = api.Satrec.twoline2rv(*ISS)
    t = np.linspace(0.0, 1440.0, 13)
    r, v, err = orbit.Sgp4(orbit.parse_tle(*ISS)).propagate(t)
    for k, tk in enumerate(t):
        e, rr, vv = sat.sgp4_tsince(tk)
        assert e == 0 and err[k] == 0
        np.testing.assert_allclose(r[k], np.array(rr) * 1e3, rtol=0, atol=1e-3)
        np.testing.assert_allclose(v[k], np.array(vv) * 1e3, rtol=0, atol=1e-6)
