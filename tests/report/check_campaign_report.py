#!/usr/bin/python3
"""check_campaign_report.py CAMPAIGN.json OUT: the campaign report (io::write_campaign_report)
of make_campaign_fixture.py's campaign checked: the page and its plots exist and are PNG files
the page names, and every number of OUT/statistics.json is the one numpy and scipy give on the
same runs (tolerances as tests/design/test_campaign_stats.cpp: percentiles and histogram edges
1e-12 of the range, interval ranks and counts equal, coverage 1e-12, mean 1e-14 and sd 1e-12
relative, Spearman rho 1e-12 absolute and its p-value 1e-9 relative); the fixture's relations
found (rho of settling time and residual dipole > 0.9, of settling time and the unrelated key
below 0.2 in size). Prints what it measured; exits 1 naming the first failure.
"""

import json
import os
import sys

import numpy as np
from scipy import stats as sst

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "design"))
from campaign_stats_reference import interval  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def close(a, b, tol, what):
    check(a is not None and b is not None and abs(a - b) <= tol, f"{what}: {a} vs numpy/scipy {b} (tolerance {tol:.3g})")


def main():
    cpath, out = sys.argv[1], sys.argv[2]
    campaign = json.load(open(cpath, encoding="utf-8"))
    st = json.load(open(os.path.join(out, "statistics.json"), encoding="utf-8"))
    page = open(os.path.join(out, "campaign_report.html"), encoding="utf-8").read()
    runs = campaign["runs"]
    done = [r for r in runs if r["failure"] is None]
    conf = st["confidence"]
    check(st["failures"]["count"] == len(runs) - len(done), "failure count")
    check(sorted(r["reason"] for r in st["failures"]["reasons"]) ==
          sorted({r["failure"] for r in runs if r["failure"]}), "failure reasons")
    keys = sorted(st["dispersed_keys"])
    worst_pct = worst_edge = worst_rho = worst_p = 0.0
    plots = 0
    for name, f in st["figures"].items():
        x = np.array([np.nan if r["figures"].get(name) is None else r["figures"][name] for r in done])
        d = np.sort(x[~np.isnan(x)])
        rng = max(d[-1] - d[0], 1.0)
        check(f["n"] == d.size and f["n_missing"] == x.size - d.size, f"{name}: n, n_missing")
        close(f["mean"], float(np.mean(d)), 1e-14 * max(abs(np.mean(d)), rng), f"{name}: mean")
        close(f["sd"], float(np.std(d, ddof=1)), 1e-12 * np.std(d, ddof=1), f"{name}: sd")
        for p in f["percentiles"]:
            v = float(np.percentile(d, p["p"]))
            worst_pct = max(worst_pct, abs(p["value"] - v) / rng)
            close(p["value"], v, 1e-12 * rng, f"{name}: p{p['p']}")
            lo, hi, cov = interval(d.size, p["p"], conf)
            check(p["lower_rank"] == lo and p["upper_rank"] == hi, f"{name}: p{p['p']} ranks {p['lower_rank']}, "
                  f"{p['upper_rank']} vs scipy.stats.binom's {lo}, {hi}")
            check((p["lower"] is None) == (lo is None) and (lo is None or p["lower"] == d[lo - 1]), f"{name}: lower")
            check((p["upper"] is None) == (hi is None) and (hi is None or p["upper"] == d[hi - 1]), f"{name}: upper")
            close(p["coverage"], cov, 1e-12, f"{name}: p{p['p']} coverage")
        edges = np.histogram_bin_edges(d, bins="auto")
        check(len(f["histogram"]["edges"]) == edges.size, f"{name}: {len(f['histogram']['edges'])} edges vs {edges.size}")
        if len(f["histogram"]["edges"]) == edges.size:
            e = float(np.max(np.abs(np.array(f["histogram"]["edges"]) - edges))) / rng
            worst_edge = max(worst_edge, e)
            check(e <= 1e-12, f"{name}: histogram edges differ by {e:.3g} of the range")
            check(f["histogram"]["counts"] == np.histogram(d, bins=edges)[0].tolist(), f"{name}: histogram counts")
        ux, counts = np.unique(d, return_counts=True)
        check(np.allclose(f["ecdf"]["x"], ux, rtol=0, atol=0) and
              np.allclose(f["ecdf"]["p"], np.cumsum(counts) / d.size, rtol=0, atol=1e-15), f"{name}: ECDF")
        # worst runs: the largest values, with their dispersed values and rerun commands
        order = sorted((i for i in range(len(done)) if not np.isnan(x[i])), key=lambda i: (-x[i], i))
        want = [done[i]["index"] for i in order[:len(f["worst"])]]
        check([w["index"] for w in f["worst"]] == want, f"{name}: worst runs {[w['index'] for w in f['worst']]} vs {want}")
        for w in f["worst"]:
            check(w["dispersed"] == runs[w["index"]]["dispersed"], f"{name}: worst run {w['index']}'s dispersed values")
            check(w["rerun"].endswith(f" --run {w['index']}") and w["rerun"] in page,
                  f"{name}: the rerun command of run {w['index']} in the page")
        for k in keys:
            y = np.array([r["dispersed"].get(k, np.nan) for r in done])
            both = ~np.isnan(x) & ~np.isnan(y)
            s = sst.spearmanr(x[both], y[both])
            worst_rho = max(worst_rho, abs(f["spearman"][k]["rho"] - s.correlation))
            close(f["spearman"][k]["rho"], float(s.correlation), 1e-12, f"{name} vs {k}: rho")
            worst_p = max(worst_p, abs(f["spearman"][k]["p_value"] - s.pvalue) / s.pvalue)
            close(f["spearman"][k]["p_value"], float(s.pvalue), 1e-9 * s.pvalue, f"{name} vs {k}: p-value")
        # the page and its plots
        slug = name
        for kind in ("hist", "ecdf", "scatter"):
            rel = f"plots/{slug}_{kind}.png"
            path = os.path.join(out, rel)
            check(os.path.exists(path) and open(path, "rb").read(8) == PNG and os.path.getsize(path) > 5000,
                  f"{rel}: missing or not a PNG")
            check(f'src="{rel}"' in page, f"the page does not show {rel}")
            plots += 1
        check(f"<h2 id=\"fig-{name}\">" in page, f"the page has no section for {name}")
        check(page.count("<tr><td>p") >= len(f["percentiles"]), f"{name}: the percentile table")
    # which dispersion drives the failures: each key against the failed runs' indicator
    failed = np.array([1.0 if r["failure"] else 0.0 for r in runs])
    for k in keys:
        s = sst.spearmanr(failed, np.array([r["dispersed"][k] for r in runs]))
        close(st["failures"]["spearman"][k]["rho"], float(s.correlation), 1e-12, f"failures vs {k}: rho")
    rho_fail = st["failures"]["spearman"]["w0_degps"]["rho"]
    check(rho_fail > 0.2 and abs(st["failures"]["spearman"]["sensor_seed"]["rho"]) < 0.15,
          f"failures vs w0_degps: rho {rho_fail}, want > 0.2 (and |rho| < 0.15 with sensor_seed)")
    check("Which dispersion drives the failures" in page, "the page lacks the failures' drivers")
    rho_drive = st["figures"]["settling_time_s"]["spearman"]["residual_dipole_Am2"]["rho"]
    rho_none = st["figures"]["settling_time_s"]["spearman"]["sensor_seed"]["rho"]
    check(rho_drive > 0.9, f"settling time vs residual dipole: rho {rho_drive}, want > 0.9")
    check(abs(rho_none) < 0.2, f"settling time vs sensor_seed: rho {rho_none}, want |rho| < 0.2")
    check("integration diverged" in page and "open" in page, "the page lacks the failures or an open bound")
    print(f"[ measured ] campaign report of {len(runs)} runs ({len(runs) - len(done)} failed): {plots} plots; "
          f"vs numpy {np.__version__} / scipy {__import__('scipy').__version__}: percentiles {worst_pct:.2g} of the "
          f"range, edges {worst_edge:.2g}, Spearman rho {worst_rho:.2g}, p-value {worst_p:.2g} relative; "
          f"rho(settling, dipole) {rho_drive:.3f}, rho(settling, sensor_seed) {rho_none:.3f}, "
          f"rho(failed, w0) {rho_fail:.3f}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
