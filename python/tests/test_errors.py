"""Bad input raises magadcs.Error with the C++ message: a sample of each class the C++ tests cover
(tests/io/test_scenario.cpp, tests/field/test_loaders.cpp, tests/field/test_model.cpp)."""
import math

import numpy as np
import pytest

import magadcs
from conftest import SOURCE_DIR, run_cli

BASE = (SOURCE_DIR / "examples/thesis/6_3_gg_pd.yaml").read_text()


def edit(old, new):
    assert old in BASE
    return BASE.replace(old, new, 1)


def line_of(text, needle):
    return next(i + 1 for i, ln in enumerate(text.splitlines()) if needle in ln)


@pytest.mark.parametrize("old,new,key,cause", [
    ("name: thesis-6.3-gg-pd", "name: thesis-6.3-gg-pd\ncolour: red", "colour", "unknown key"),
    ("duration_orbits: 20", "duration_s: long", "duration_s", "'long' is not a number"),
    ("  type: pd", "  type: lqg", "controller.type", "'lqg' is not one of"),
    ("  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]", "  q_bo: [0, 0, 1]", "attitude.q_bo", "list of 4 numbers"),
])
def test_scenario_key_errors(old, new, key, cause):
    text = edit(old, new)
    line = line_of(text, new.splitlines()[-1])
    with pytest.raises(magadcs.Error) as e:
        magadcs.Scenario.from_yaml(text, source="s.yaml")
    msg = str(e.value)
    assert msg.startswith(f"s.yaml:{line}: {key}"), msg
    assert cause in msg


def test_scenario_error_is_the_command_lines(cli, tmp_path):
    # the same message as `magadcs simulate`, without its "error: " prefix
    p = tmp_path / "s.yaml"
    p.write_text(edit("  type: pd", "  type: lqg"))
    r = run_cli(cli, "simulate", str(p), "-o", str(tmp_path / "o"), check=False)
    assert r.returncode != 0
    with pytest.raises(magadcs.Error) as e:
        magadcs.Scenario.from_file(p)
    assert f"error: {e.value}" in r.stderr


def test_missing_and_invalid_yaml():
    with pytest.raises(magadcs.Error, match="^/nonexistent/s.yaml: cannot open the scenario file$"):
        magadcs.Scenario.from_file("/nonexistent/s.yaml")
    with pytest.raises(magadcs.Error, match="is a folder, not a scenario file"):
        magadcs.Scenario.from_file(SOURCE_DIR / "examples")
    with pytest.raises(magadcs.Error, match="^s.yaml:1: not valid YAML"):
        magadcs.Scenario.from_yaml("a: [1, 2", source="s.yaml")
    with pytest.raises(magadcs.Error, match="^<dict>:"):
        magadcs.Scenario.from_dict({"name": "x"})


def test_coefficient_file_errors(tmp_path):
    head = "# test\ng/h n m 2020.0 2025.0 2025-30\n"
    p = tmp_path / "nonnum.txt"
    p.write_text(head + "g 1 0 -29619.4 abc 12\n")
    with pytest.raises(magadcs.Error) as e:
        magadcs.field.Model(str(p))
    assert str(e.value).startswith(f"{p}:3:") and "'abc' is not a finite number" in str(e.value)
    with pytest.raises(magadcs.Error, match="no-such-model"):
        magadcs.field.Model("no-such-model")


def test_field_input_errors():
    m = magadcs.field.Model("thesis-b1")
    with pytest.raises(magadcs.Error, match="year 1899.9000 is outside its valid span 1900.0000 to 2005.0000"):
        m.ecef([5e6, 2e6, 4e6], 1899.9)
    with pytest.raises(magadcs.Error, match="thesis-b1: time is not finite"):
        m.ecef([5e6, 2e6, 4e6], math.nan)
    w = magadcs.field.Model("wmm-2025")
    with pytest.raises(magadcs.Error, match="^point 1: .*wmm-2025: position is not finite"):
        w.ecef([[7e6, 0, 0], [math.nan, 0, 7e6]], 2026.0)
    with pytest.raises(magadcs.Error, match="inside the Earth's core"):
        w.ecef([3000e3, 0, 0], 2026.0, extrapolate=True)
    with pytest.raises(magadcs.Error, match="beyond the model's range"):
        w.ned(0.0, 0.0, 900e3, 2026.0)
    with pytest.raises(magadcs.Error, match="lat_deg 95 is outside -90..90"):
        w.ned(95.0, 0.0, 0.0, 2026.0)
    with pytest.raises(magadcs.Error, match="geodetic position is not finite"):
        w.ned(math.nan, 0.0, 0.0, 2026.0)
    with pytest.raises(magadcs.Error, match="degree 13 exceeds the degree 12 of model wmm-2025"):
        w.ecef([7e6, 0, 0], 2026.0, degree=13)
    with pytest.raises(magadcs.Error, match=r"r_ecef_m: expected an array of shape \(\.\.\., 3\)"):
        w.ecef(np.zeros((4, 2)), 2026.0)
    with pytest.raises(magadcs.Error, match="year: expected one value or one per point"):
        w.ecef(np.full((4, 3), 7e6), [2026.0, 2026.1])


def test_run_and_argument_errors():
    s = magadcs.Scenario.from_yaml(BASE, source="s.yaml")
    with pytest.raises(magadcs.Error, match="model 'quantum': must be nonlinear, ltv or linear"):
        magadcs.simulate(s, model="quantum")
    with pytest.raises(magadcs.Error, match="duration_s -1: must be positive"):
        s.duration_s = -1
    with pytest.raises(magadcs.Error, match="floquet_orbits 0"):
        magadcs.design(s, floquet_orbits=0)
    with pytest.raises(magadcs.Error, match="quaternion is zero"):
        magadcs.attitude.normalized([0, 0, 0, 0])
    with pytest.raises(TypeError):
        magadcs.simulate(42)


def test_array_shape_errors():
    m = magadcs.field.Model("wmm-2025")
    with pytest.raises(magadcs.Error, match=r"lat_deg, lon_deg, alt_m, year: shapes \(2,\), \(3,\), \(\), \(\) do not"):
        m.ned([1, 2], [1, 2, 3], 0, 2026.0)
    with pytest.raises(magadcs.Error, match=r"theta_g_rad: expected one value or one per point \(3\)"):
        m.eci(np.full((3, 3), 7e6), 2026.0, [1.0, 2.0])
    with pytest.raises(magadcs.Error, match=r"r_teme_m: expected shape \(3,\), got shape \(2,\)"):
        magadcs.orbit.teme_to_eci([1, 2], [1, 2, 3], magadcs.Epoch())
    with pytest.raises(magadcs.Error, match="a and b: different numbers of quaternions"):
        magadcs.attitude.multiply(np.ones((2, 4)), np.ones((3, 4)))
    assert m.ecef(np.zeros((0, 3)), 2026.0).shape == (0, 3)


def test_orbit_errors():
    with pytest.raises(magadcs.Error, match="a_m = -1 m is not positive"):
        magadcs.orbit.KeplerOrbit(magadcs.orbit.Elements(a_m=-1, e=0, i_rad=0))
    with pytest.raises(magadcs.Error, match="solve_kepler: e = 2 is outside 0 <= e < 1"):
        magadcs.orbit.solve_kepler(1.0, 2.0)
    with pytest.raises(magadcs.Error, match="^TLE:1: line length"):
        magadcs.orbit.parse_tle("x", "y")
    with pytest.raises(magadcs.Error, match="invalid UTC date 'garbage'"):
        magadcs.Epoch.parse("garbage")
