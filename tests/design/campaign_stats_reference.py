#!/usr/bin/python3
"""campaign_stats_reference.py IN.json: numpy's and scipy's answers for the cases of
tests/design/test_campaign_stats.cpp, printed as JSON on stdout.

IN.json: {"cases": [{"x": [...], "y": [...] or absent, "percentiles": [...], "confidence": c}]},
null for an undefined value. Per case: n, mean, sd (ddof 1), numpy.percentile (linear) of each
percentile, the interval's order statistics by the rule of design/campaign_stats.hpp computed
here from scipy.stats.binom (a separate implementation: every rank tried),
numpy.histogram_bin_edges(x, "auto") and numpy.histogram's counts, and
scipy.stats.spearmanr(x, y) over the pairs where both are defined.
"""

import json
import sys

import numpy as np
from scipy import stats


def interval(n, p, confidence):
    """(l, u, coverage) of the rule: l the largest k >= 1 with F(k - 1) <= alpha/2, u the
    smallest k <= n with P(B >= k) <= alpha/2, B ~ Binomial(n, p/100); None where none is."""
    q = p / 100.0
    half = (1.0 - confidence) / 2.0
    b = stats.binom(n, q)
    k = np.arange(1, n + 1)
    lows = k[b.cdf(k - 1) <= half]
    highs = k[b.sf(k - 1) <= half]
    lo = int(lows.max()) if lows.size else None
    hi = int(highs.min()) if highs.size else None
    below = b.cdf(lo - 1) if lo is not None else 0.0
    above = b.sf(hi - 1) if hi is not None else 0.0
    return lo, hi, 1.0 - below - above


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        doc = json.load(f)
    out = []
    for c in doc["cases"]:
        x = np.array([np.nan if v is None else v for v in c["x"]], dtype=float)
        d = x[~np.isnan(x)]
        r = {"n": int(d.size), "n_missing": int(x.size - d.size)}
        r["mean"] = float(np.mean(d))
        r["sd"] = float(np.std(d, ddof=1)) if d.size >= 2 else None
        r["percentiles"] = []
        for p in c["percentiles"]:
            lo, hi, cov = interval(d.size, p, c["confidence"])
            r["percentiles"].append({"value": float(np.percentile(d, p, method="linear")),
                                     "lower_rank": lo, "upper_rank": hi, "coverage": float(cov)})
        edges = np.histogram_bin_edges(d, bins="auto")
        counts, _ = np.histogram(d, bins=edges)
        r["edges"] = edges.tolist()
        r["counts"] = counts.tolist()
        if "y" in c:
            y = np.array([np.nan if v is None else v for v in c["y"]], dtype=float)
            both = ~np.isnan(x) & ~np.isnan(y)
            s = stats.spearmanr(x[both], y[both])
            r["spearman"] = {"n": int(both.sum()), "rho": float(s.correlation), "p_value": float(s.pvalue)}
        out.append(r)
    json.dump({"numpy": np.__version__, "scipy": __import__("scipy").__version__, "cases": out}, sys.stdout)


if __name__ == "__main__":
    main()
