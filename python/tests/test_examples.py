"""The scripts of examples/python run (a short duration), so that they cannot rot."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("matplotlib")


@pytest.mark.parametrize("script", ["cubesat.py", "hokiesat.py"])
def test_example_script_runs(script, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples/python" / script), str(tmp_path), "--duration-s",
                        "300"], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    assert list(tmp_path.glob("*.png")), r.stdout
