"""Shared fixtures of the pytest suite of the Python module (run by ctest, label python).

Environment (set by python/CMakeLists.txt): PYTHONPATH = the build tree's python folder,
MAGADCS_CLI = the command line `magadcs`, MAGADCS_SHARED_DIR = the reference data (tests that
need it skip with a message where it is absent), MAGADCS_GEOMAGNETISM_DIR = npm geomagnetism,
MAGADCS_SOURCE_DIR = the source tree (examples/).
"""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MAGADCS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED_DIR = pathlib.Path(os.environ.get("MAGADCS_SHARED_DIR", SOURCE_DIR.parent / "shared"))
GEOMAGNETISM_DIR = pathlib.Path(os.environ.get("MAGADCS_GEOMAGNETISM_DIR",
                                               SOURCE_DIR / ".deps/npm/node_modules/geomagnetism"))


def shared_file(rel: str) -> pathlib.Path:
    p = SHARED_DIR / rel
    if not p.exists():
        pytest.skip(f"reference file absent: {p} (set MAGADCS_SHARED_DIR)")
    return p


@pytest.fixture(scope="session")
def cli() -> str:
    path = os.environ.get("MAGADCS_CLI")
    if not path or not os.path.exists(path):
        pytest.skip(f"the command line is not built (MAGADCS_CLI={path!r})")
    return path


def run_cli(cli: str, *args: str, cwd=None, check=True) -> subprocess.CompletedProcess:
    r = subprocess.run([cli, *args], cwd=cwd, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"magadcs {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    return r


def short_scenario(tmp_path: pathlib.Path, example: str, duration_s: float, name: str = "short.yaml") -> pathlib.Path:
    """An example scenario with its duration replaced, written beside its model files' folder."""
    src = SOURCE_DIR / "examples" / example
    text = src.read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith(("duration_orbits:", "duration_s:"))]
    lines.append(f"duration_s: {duration_s}")
    out = tmp_path / name
    out.write_text("\n".join(lines) + "\n")
    return out
