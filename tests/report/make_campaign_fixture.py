#!/usr/bin/python3
"""make_campaign_fixture.py OUT.json [RUNS]: a synthetic campaign.json (the format of
`magadcs campaign export`, io/campaign_json.hpp) with known relations, for the campaign report's
test: settling_time_s rises with residual_dipole_Am2 (Spearman near 1) and is undefined (never
settled) where the dipole exceeds 0.046 A m^2; the runs whose initial rate w0_degps exceeds 0.66
fail ("integration diverged") or, above 0.72, fail otherwise; peak_moment_Am2 is log-normal and
depends on w0_degps only; sensor_seed drives nothing. Seeded: the same file every time.
"""

import json
import sys

import numpy as np


def main():
    out = sys.argv[1]
    runs_n = int(sys.argv[2]) if len(sys.argv) > 2 else 300
    rng = np.random.default_rng(20261222)
    runs = []
    for i in range(runs_n):
        dipole = float(rng.uniform(0.0, 0.05))
        w0 = float(rng.normal(0.5, 0.1))
        seed_key = float(rng.integers(0, 1 << 20))
        settle = 1000.0 + 40000.0 * dipole + float(rng.normal(0.0, 60.0))
        peak = float(np.exp(-2.5 + 1.5 * w0 + 0.3 * rng.normal()))
        failure = None
        if w0 > 0.72:
            failure = "torquer saturated for the whole run"
        elif w0 > 0.66:
            failure = "integration diverged"
        figures = {"settling_time_s": None if dipole > 0.046 else settle, "peak_moment_Am2": peak}
        if failure:
            figures = {"settling_time_s": None, "peak_moment_Am2": None}
        runs.append({"index": i, "dispersed": {"residual_dipole_Am2": dipole, "w0_degps": w0, "sensor_seed": seed_key},
                     "figures": figures, "failure": failure})
    with open(out, "w", encoding="utf-8") as f:
        json.dump({"scenario": "cubesat-fixture", "seed": 7, "runs": runs}, f, indent=1)


if __name__ == "__main__":
    main()
