"""Scenarios, simulate and design from Python against the command line's own files.

The acceptance test of issue 15: a design and a simulation equal to the CLI's JSON to the last
digit. Both sides run the same library calls on the same scenario file; the JSON numbers are
compared as doubles with ==, no tolerance. wall_time_s is the one figure that differs between
two runs (it measures the machine), so it is compared for presence only.
"""
import csv
import json

import numpy as np
import pytest

import magadcs
from conftest import SOURCE_DIR, run_cli, short_scenario


def without_wall_time(d):
    assert "wall_time_s" in d
    return {k: v for k, v in d.items() if k != "wall_time_s"}


def test_simulate_equals_the_command_line(cli, tmp_path):
    # the CubeSat example (products of inertia, sampled LQR, J2) for 600 s instead of 15 orbits
    path = short_scenario(tmp_path, "cubesat_wmm2025.yaml", 600)
    run_cli(cli, "simulate", str(path), "-o", str(tmp_path / "out"))
    summary = json.loads((tmp_path / "out/summary.json").read_text())
    r = magadcs.simulate(magadcs.Scenario.from_file(path))
    assert without_wall_time(r.summary) == without_wall_time(summary)
    assert list(r.summary) == list(summary)  # the same keys in the same order
    # history.csv holds the shortest round-trip text of every double: equal, column by column
    with open(tmp_path / "out/history.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == r.columns and len(r.columns) == 56
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (len(r.history["t_s"]), 56)
    for j, c in enumerate(r.columns):
        np.testing.assert_array_equal(r.history[c], data[:, j], err_msg=c)
    assert r.history["mode"].dtype.kind == "i"


def test_linear_models_equal_the_command_line(cli, tmp_path):
    path = short_scenario(tmp_path, "thesis/6_3_gg_lqr.yaml", 1200)
    run_cli(cli, "simulate", str(path), "--model", "ltv", "-o", str(tmp_path / "ltv"))
    summary = json.loads((tmp_path / "ltv/summary.json").read_text())
    r = magadcs.simulate(str(path), model="ltv")
    assert without_wall_time(r.summary) == without_wall_time(summary)


def test_design_equals_the_command_line(cli, tmp_path):
    # HokieSat's LQR of thesis sec. 6.3.2, with the five-orbit check the command adds
    path = SOURCE_DIR / "examples/thesis/6_3_gg_lqr.yaml"
    run_cli(cli, "design", str(path), "--json", str(tmp_path / "d.json"))
    want = json.loads((tmp_path / "d.json").read_text())
    d = magadcs.design(magadcs.Scenario.from_file(path))
    assert d.to_dict() == want
    assert isinstance(d.K, np.ndarray) and d.K.shape == (3, 6)
    np.testing.assert_array_equal(d.K, np.array(want["K"]))
    assert d.floquet.spectral_radius == want["floquet"]["spectral_radius"]
    assert d.floquet.monodromy.shape == (6, 6)
    # the multipliers are the eigenvalues of the monodromy (independent numpy eigensolver):
    # 1e-9 absolute on |mu| <= 1, the spread of two eigensolvers on a 6x6 matrix
    mu = np.sort(np.abs(np.linalg.eigvals(d.floquet.monodromy)))
    np.testing.assert_allclose(mu, np.sort(np.abs(d.floquet.multipliers)), atol=1e-9)


@pytest.mark.parametrize("kind,orbits", [("pd", 1), ("periodic_lqr", 2)])
def test_other_designs_equal_the_command_line(cli, tmp_path, kind, orbits):
    # P-D (thesis sec. 6.3.1) and the periodic LQR (sec. 5.1.5: gain table, periodic Riccati)
    src = SOURCE_DIR / ("examples/thesis/6_3_gg_pd.yaml" if kind == "pd" else "examples/thesis/6_3_gg_lqr.yaml")
    path = tmp_path / "s.yaml"
    path.write_text(src.read_text().replace("  type: lqr", "  type: periodic_lqr"))
    run_cli(cli, "design", str(path), "--json", str(tmp_path / "d.json"), "--floquet-orbits", str(orbits))
    d = magadcs.design(str(path), floquet_orbits=orbits)
    assert d.to_dict() == json.loads((tmp_path / "d.json").read_text())
    assert d.controller == kind and ("floquet_5_orbits" in d.keys()) == (orbits == 1)


def test_floquet_equals_the_command_line(cli, tmp_path):
    path = SOURCE_DIR / "examples/thesis/6_3_gg_pd.yaml"
    out = run_cli(cli, "floquet", str(path), "--orbits", "2", "--json")
    f = magadcs.floquet(str(path), orbits=2)
    assert f.to_dict() == json.loads(out.stdout)


def test_robustness_equals_the_command_line(cli, tmp_path):
    # a coarse search on a short run: a few simulations
    path = short_scenario(tmp_path, "thesis/6_3_gg_pd.yaml", 2000)
    args = ["--resolution-deg", "60", "--min-angle-deg", "30", "--max-angle-deg", "90", "--threads", "1"]
    out = run_cli(cli, "robustness", str(path), *args, "--json")
    r = magadcs.robustness(str(path), resolution_deg=60, min_angle_deg=30, max_angle_deg=90, threads=1)
    assert without_wall_time(r.to_dict()) == without_wall_time(json.loads(out.stdout))
    assert isinstance(r.axes[0].axis, np.ndarray)


def test_optimize_equals_the_command_line(cli, tmp_path):
    # `magadcs optimize` writes the optimised Q into a scenario file with 10 significant digits:
    # the same search from Python agrees to that print, 1e-9 relative
    yaml = pytest.importorskip("yaml")
    path = SOURCE_DIR / "examples/thesis/6_3_gg_lqr.yaml"
    run_cli(cli, "optimize", str(path), "-o", str(tmp_path / "opt.yaml"), "--max-evaluations", "10")
    q_cli = np.array(yaml.safe_load((tmp_path / "opt.yaml").read_text())["controller"]["Q"], dtype=float)
    o = magadcs.optimize(str(path), max_evaluations=10)
    assert o.q_diag.shape == (6,) and o.K.shape == (3, 6)
    np.testing.assert_allclose(o.q_diag, q_cli, rtol=1e-9, atol=0)
    assert o.cost <= o.cost0 and o.evaluations == 10


def test_scenario_from_text_dict_and_copy():
    text = (SOURCE_DIR / "examples/thesis/6_3_gg_lqr.yaml").read_text()
    s = magadcs.Scenario.from_yaml(text, source="hokie.yaml")
    assert s.name == "thesis-6.3-gg-lqr" and s.source == "hokie.yaml" and s.controller
    yaml = pytest.importorskip("yaml")
    d = yaml.safe_load(text)
    d["duration_s"] = 300
    del d["duration_orbits"]
    s2 = magadcs.Scenario.from_dict(d)
    assert s2.duration_s == 300
    c = s2.copy()
    c.duration_s = 100
    assert s2.duration_s == 300
    r = magadcs.simulate(c)
    assert r.history["t_s"][-1] == pytest.approx(100)
    frame = pytest.importorskip("pandas") and r.history_frame()
    assert list(frame.columns) == r.columns


def test_from_dict_without_pyyaml(monkeypatch):
    # without PyYAML the dict goes through JSON (valid YAML): the same scenario, and the
    # messages' line numbers are those of that text
    import sys
    yaml = pytest.importorskip("yaml")
    d = yaml.safe_load((SOURCE_DIR / "examples/thesis/6_3_gg_lqr.yaml").read_text())
    monkeypatch.setitem(sys.modules, "yaml", None)
    text = magadcs.scenario_text(d)
    assert text.lstrip().startswith("{")
    assert magadcs.Scenario.from_dict(d).name == "thesis-6.3-gg-lqr"
    d["colour"] = "red"
    line = next(i + 1 for i, ln in enumerate(magadcs.scenario_text(d).splitlines()) if "colour" in ln)
    with pytest.raises(magadcs.Error, match=f"^<dict>:{line}: colour: unknown key"):
        magadcs.Scenario.from_dict(d)
