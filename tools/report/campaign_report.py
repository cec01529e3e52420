#!/usr/bin/python3
"""campaign_report.py CAMPAIGN STATISTICS OUT [--title T]: the plots and page of a campaign.

CAMPAIGN is the campaign.json of `magadcs campaign export DIR` (each run's dispersed values,
summary figures and failure), STATISTICS the statistics of its figures as magadcs computed them
(io::campaign_statistics_json, docs/campaign.md "Statistics"). This script computes no
statistic of its own: every number it shows is read from STATISTICS, the scatter plots' points
from CAMPAIGN. Writes into OUT:
  plots/FIGURE_hist.png     histogram with the percentile lines
  plots/FIGURE_ecdf.png     empirical CDF with the percentiles and their confidence intervals
  plots/FIGURE_scatter.png  the figure against each dispersed value (the largest |Spearman rho|
                            first; runs that failed or left the figure undefined marked on top)
  campaign_report.html      the plots, a table of percentiles with their intervals, the worst
                            runs with their dispersed values and the command that reruns each,
                            the failures and their reasons
Compiled into the magadcs library (cmake/embed_text.cmake) and run by io::write_campaign_report,
so that an installed magadcs needs no source tree.

Exit status: 0 on success, 2 on a missing or malformed input (the message names the file),
1 on any other failure.
"""

import argparse
import html
import json
import math
import os
import re
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIG_SIZE_IN = (6.4, 3.4)
FIG_DPI = 90
MAX_SCATTER_KEYS = 12  # dispersed keys plotted per figure (the most correlated)
SCATTER_COLS = 3
PCT_COLORS = ("#2ca02c", "#ff7f0e", "#d62728", "#9467bd", "#8c564b", "#e377c2")
MISSING = "\u2014"


class InputError(Exception):
    """A missing or malformed input file; the message names the file."""


def load_json(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: not found ({what})")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: malformed JSON: {e}")
    if not isinstance(doc, dict):
        raise InputError(f"{path}: the top level must be an object")
    return doc


def check_inputs(cpath, campaign, spath, stats):
    runs = campaign.get("runs")
    if not isinstance(runs, list):
        raise InputError(f"{cpath}: 'runs' must be a list")
    for i, r in enumerate(runs):
        if not isinstance(r, dict) or not isinstance(r.get("index"), int):
            raise InputError(f"{cpath}: runs[{i}] must be an object with an integer 'index'")
    figures = stats.get("figures")
    if not isinstance(figures, dict):
        raise InputError(f"{spath}: 'figures' must be an object")
    for name, f in figures.items():
        for key in ("n", "percentiles", "histogram", "ecdf", "worst", "spearman"):
            if not isinstance(f, dict) or key not in f:
                raise InputError(f"{spath}: figures.{name} lacks '{key}'")


def slug(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def fmt(x, digits=6):
    if x is None:
        return MISSING
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return MISSING
    return f"{x:.{digits}g}"


def save(fig, path):
    fig.savefig(path, dpi=FIG_DPI)
    plt.close(fig)


def percentile_lines(ax, f):
    for k, p in enumerate(f["percentiles"]):
        ax.axvline(p["value"], color=PCT_COLORS[k % len(PCT_COLORS)], lw=1.2, label=f"p{p['p']:g} = {fmt(p['value'], 4)}")


def plot_histogram(name, f, path):
    fig, ax = plt.subplots(figsize=FIG_SIZE_IN)
    h = f["histogram"]
    ax.stairs(h["counts"], h["edges"], fill=True, color="#9ecae1", edgecolor="#3182bd")
    percentile_lines(ax, f)
    ax.set_xlabel(name)
    ax.set_ylabel("runs")
    ax.set_title(f"{name}: {f['n']} runs ({len(h['counts'])} bins, numpy 'auto')")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    save(fig, path)


def plot_ecdf(name, f, path):
    fig, ax = plt.subplots(figsize=FIG_SIZE_IN)
    e = f["ecdf"]
    ax.step(e["x"], e["p"], where="post", color="#3182bd", lw=1.2)
    for k, p in enumerate(f["percentiles"]):
        c = PCT_COLORS[k % len(PCT_COLORS)]
        q = p["p"] / 100.0
        lo = p["lower"] if p["lower"] is not None else e["x"][0]
        hi = p["upper"] if p["upper"] is not None else e["x"][-1]
        ax.plot([lo, hi], [q, q], color=c, lw=3, alpha=0.5)  # the interval
        ax.plot([p["value"]], [q], "o", color=c, ms=4, label=f"p{p['p']:g} and its interval")
    ax.set_xlabel(name)
    ax.set_ylabel("fraction of runs <= x")
    ax.set_ylim(0.0, 1.02)
    ax.set_title(f"{name}: empirical CDF")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save(fig, path)


def plot_scatter(name, f, runs, keys, path):
    """The figure against each key; a run without the figure (undefined, or failed) is drawn at
    the top of its panel."""
    n = len(keys)
    cols = min(SCATTER_COLS, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False)
    for k, key in enumerate(keys):
        ax = axes[k // cols][k % cols]
        ok_x, ok_y, und_x, fail_x = [], [], [], []
        for r in runs:
            v = (r.get("dispersed") or {}).get(key)
            if not isinstance(v, (int, float)):
                continue
            y = (r.get("figures") or {}).get(name)
            if r.get("failure"):
                fail_x.append(v)
            elif isinstance(y, (int, float)):
                ok_x.append(v)
                ok_y.append(y)
            else:
                und_x.append(v)
        ax.plot(ok_x, ok_y, ".", ms=3, color="#3182bd")
        top = max(ok_y) if ok_y else 1.0
        if und_x:
            ax.plot(und_x, [top] * len(und_x), "^", ms=5, color="#ff7f0e", label=f"undefined ({len(und_x)})")
        if fail_x:
            ax.plot(fail_x, [top] * len(fail_x), "x", ms=5, color="#d62728", label=f"failed ({len(fail_x)})")
        rho = f["spearman"].get(key, {}).get("rho")
        ax.set_title(f"rho = {fmt(rho, 3)}", fontsize=8)
        ax.set_xlabel(key, fontsize=8)
        ax.set_ylabel(name, fontsize=8)
        ax.tick_params(labelsize=7)
        if und_x or fail_x:
            ax.legend(fontsize=6, loc="best")
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout()
    save(fig, path)


CSS = """
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 90%; }
td, th { border: 1px solid #bbb; padding: 2px 6px; }
td.num { text-align: right; font-family: monospace; }
code { font-size: 90%; }
img { max-width: 100%; }
.open { color: #a00; }
"""


def esc(s):
    return html.escape(str(s))


def page(title, campaign, stats, sections):
    failures = stats.get("failures", {"count": 0, "reasons": []})
    head = [f"<h1>{esc(title)}</h1>",
            f"<p>Scenario <b>{esc(stats.get('scenario', ''))}</b>, seed {esc(stats.get('seed', ''))}, "
            f"{esc(stats.get('runs', len(campaign['runs'])))} runs, {esc(failures['count'])} failed. "
            f"Percentiles: {esc(stats.get('estimators', {}).get('percentile', ''))}; intervals at confidence "
            f"{esc(stats.get('confidence', ''))}: {esc(stats.get('estimators', {}).get('interval', ''))}; "
            "an open bound means the campaign has too few runs to give one.</p>"]
    if failures["reasons"]:
        rows = "".join(f"<tr><td>{esc(r['reason'])}</td><td class=\"num\">{r['count']}</td>"
                       f"<td>{esc(', '.join(str(i) for i in r['runs'][:30]))}"
                       f"{' ...' if len(r['runs']) > 30 else ''}</td></tr>" for r in failures["reasons"])
        head.append("<h2>Failures</h2><table class=\"failures\"><tr><th>reason</th><th>runs</th>"
                    f"<th>indices</th></tr>{rows}</table>")
        drivers = sorted(failures.get("spearman", {}).items(), key=lambda kv: -abs(kv[1].get("rho") or 0.0))
        if drivers:
            rows = "".join(f"<tr><td>{esc(k)}</td><td class=\"num\">{fmt(c.get('rho'), 3)}</td>"
                           f"<td class=\"num\">{fmt(c.get('p_value'), 3)}</td></tr>" for k, c in drivers)
            head.append("<p>Which dispersion drives the failures: Spearman's rho of each dispersed value with "
                        "failing (1) or not (0), the largest first.</p><table class=\"drivers\"><tr><th>dispersed"
                        f"</th><th>rho</th><th>p-value</th></tr>{rows}</table>")
    return ("<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{CSS}</style></head><body>\n"
            + "\n".join(head + sections) + "\n</body></html>\n")


def figure_section(name, f, plots, keys):
    s = [f"<h2 id=\"fig-{esc(slug(name))}\">{esc(name)}</h2>",
         f"<p>{f['n']} runs with a value, {f['n_missing']} undefined, {f.get('n_failed', 0)} failed. "
         f"Mean {fmt(f['mean'])}, sd {fmt(f['sd'])}, min {fmt(f['min'])}, max {fmt(f['max'])}.</p>"]
    rows = []
    for p in f["percentiles"]:
        lo = fmt(p["lower"]) if p["lower"] is not None else "<span class=\"open\">open</span>"
        hi = fmt(p["upper"]) if p["upper"] is not None else "<span class=\"open\">open</span>"
        ranks = f"{p['lower_rank'] if p['lower_rank'] is not None else MISSING}, " \
                f"{p['upper_rank'] if p['upper_rank'] is not None else MISSING}"
        rows.append(f"<tr><td>p{p['p']:g}</td><td class=\"num\">{fmt(p['value'])}</td><td class=\"num\">{lo}</td>"
                    f"<td class=\"num\">{hi}</td><td class=\"num\">{ranks}</td>"
                    f"<td class=\"num\">{fmt(p['coverage'], 4)}</td></tr>")
    if rows:
        s.append("<table class=\"percentiles\"><tr><th>percentile</th><th>value</th><th>lower</th><th>upper</th>"
                 "<th>order statistics</th><th>coverage</th></tr>" + "".join(rows) + "</table>")
    for alt, rel in plots:
        s.append(f"<p><img src=\"{esc(rel)}\" alt=\"{esc(alt)}\"></p>")
    if f["worst"]:
        shown_keys = keys[:MAX_SCATTER_KEYS]
        hdr = "".join(f"<th>{esc(k)}</th>" for k in shown_keys)
        rows = []
        for w in f["worst"]:
            d = w.get("dispersed", {})
            cells = "".join(f"<td class=\"num\">{fmt(d.get(k))}</td>" for k in shown_keys)
            rows.append(f"<tr><td class=\"num\">{w['index']}</td><td class=\"num\">{fmt(w['value'])}</td>{cells}"
                        f"<td><code>{esc(w['rerun'])}</code></td></tr>")
        s.append("<h3>Worst runs</h3><table class=\"worst\"><tr><th>run</th><th>value</th>" + hdr +
                 "<th>rerun</th></tr>" + "".join(rows) + "</table>")
    missing = f.get("missing_runs") or []
    if missing:
        s.append(f"<p>Undefined in runs {esc(', '.join(str(i) for i in missing[:50]))}"
                 f"{' ...' if len(missing) > 50 else ''}.</p>")
    return "\n".join(s)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("campaign")
    ap.add_argument("statistics")
    ap.add_argument("out")
    ap.add_argument("--title", default=None)
    a = ap.parse_args(argv)
    try:
        campaign = load_json(a.campaign, "the campaign's table, `magadcs campaign export`")
        stats = load_json(a.statistics, "the campaign's statistics")
        check_inputs(a.campaign, campaign, a.statistics, stats)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    title = a.title or f"Campaign {stats.get('scenario', '')}"
    plots_dir = os.path.join(a.out, "plots")
    os.makedirs(plots_dir, exist_ok=True)
    keys = list(stats.get("dispersed_keys", []))
    sections, count = [], 0
    for name, f in stats["figures"].items():
        plots = []
        if f["n"] > 0:
            for kind, fn in (("hist", plot_histogram), ("ecdf", plot_ecdf)):
                rel = f"plots/{slug(name)}_{kind}.png"
                fn(name, f, os.path.join(a.out, rel))
                plots.append((f"{name} {'histogram' if kind == 'hist' else 'empirical CDF'}", rel))
            by_rho = sorted(keys, key=lambda k: -abs(f["spearman"].get(k, {}).get("rho") or 0.0))
            if by_rho:
                rel = f"plots/{slug(name)}_scatter.png"
                plot_scatter(name, f, campaign["runs"], by_rho[:MAX_SCATTER_KEYS], os.path.join(a.out, rel))
                plots.append((f"{name} against the dispersed values", rel))
        count += len(plots)
        sections.append(figure_section(name, f, plots, keys))
    text = page(title, campaign, stats, sections)
    fd, tmp = tempfile.mkstemp(prefix=".campaign_report.html.", suffix=".tmp", dir=a.out)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 would hide the page from the others
        os.replace(tmp, os.path.join(a.out, "campaign_report.html"))
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    print(f"wrote {os.path.join(a.out, 'campaign_report.html')}: {count} plots, {len(stats['figures'])} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
