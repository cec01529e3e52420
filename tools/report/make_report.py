#!/usr/bin/python3
"""make_report.py OUT [--title T]: the self-contained HTML report of a magadcs run.

Reads OUT/cases.json and the history CSV files it names (written by `magadcs run` /
`magadcs reproduce`) and writes OUT/report.html: one page, no external resource, plots as
base64 PNG data: URIs, inline CSS, no JavaScript. See docs/report.md.

Exit status: 0 on success, 2 on a missing or malformed input (the message names the file),
1 on any other failure.
"""

import argparse
import base64
import html
import io
import json
import math
import os
import re
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.lines  # noqa: E402
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIG_SIZE_IN = (7.0, 3.2)
MULT_FIG_SIZE_IN = (3.6, 3.2)  # the complex plane, square axes
FIG_DPI = 90
MAX_PLOT_BUCKETS = 1500  # per series: min/max of each bucket are kept (2 points a bucket)
REL_DIFF_LIMIT = 0.02  # relative gain differences above this are highlighted
SECONDS_PER_HOUR = 3600.0
SECONDS_PER_DAY = 86400.0
Q_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd")
M_COLORS = ("#1f77b4", "#d62728", "#2ca02c")
LINEAR_STYLES = {"ltv": (0, (5, 3)), "lti": (0, (1.5, 2))}
MISSING = "\u2014"  # what an absent value shows as (a table cell is never empty)
OPS_FIG_SIZE_IN = (7.0, 4.6)  # two panels over one time axis (duty and power, field and its error)
MODE_FIG_SIZE_IN = (7.0, 1.9)  # the mode timeline, a strip
ERR_FLOOR_DEG = 1e-4  # the pointing error's log axis: smaller values (and zeros) are drawn here
MAX_CHANGE_LINES = 40  # mode changes marked on the pointing and rate plots (none beyond: chatter)
MAX_CHANGE_ROWS = 20  # mode changes listed in the table


class InputError(Exception):
    """A missing or malformed input file; the message names the file."""


# ---------------------------------------------------------------- input


def load_cases(out_dir):
    path = os.path.join(out_dir, "cases.json")
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: not found (is {out_dir} the output folder of `magadcs run`?)")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: malformed JSON: {e}")
    if not isinstance(doc, dict):
        raise InputError(f"{path}: the top level must be an object")
    cases = doc.get("cases")
    if not isinstance(cases, list):
        raise InputError(f"{path}: 'cases' must be a list")
    for i, c in enumerate(cases):
        if not isinstance(c, dict):
            raise InputError(f"{path}: cases[{i}] must be an object")
        if not isinstance(c.get("id"), str) or not c["id"]:
            raise InputError(f"{path}: cases[{i}] lacks an 'id' string")
        runs = c.get("runs")
        if runs is not None and not isinstance(runs, dict):
            raise InputError(f"{path}: cases[{i}] ({c['id']}): 'runs' must be an object")
        for name, run in (runs or {}).items():
            if run is None:
                continue
            if not isinstance(run, dict) or not isinstance(run.get("history") or "", str):
                raise InputError(f"{path}: case {c['id']}: runs.{name} must be an object with a 'history' path")
    extra = doc.get("extra")
    if extra is not None and not isinstance(extra, dict):
        raise InputError(f"{path}: 'extra' must be an object")
    return path, doc


# Column names of write_history_csv (src/io/results.cpp); parsed by name, never by position.
TIME_COL = "t_s"
Q_COLS = ("q1_bo", "q2_bo", "q3_bo", "q4_bo")
M_COLS = ("M1_Am2", "M2_Am2", "M3_Am2")
# the torques' column groups (g1_<name>_Nm, g2_..., g3_...), plotted as magnitudes side by side
# when the run had the environment's torques on (drag or SRP)
TORQUES = (("gg", "gravity gradient"), ("mag", "magnetic"), ("residual", "residual dipole"),
           ("drag", "drag"), ("srp", "SRP"))
TORQUE_COLORS = ("#1f77b4", "#d62728", "#9467bd", "#2ca02c", "#ff7f0e")


# The operator's view of a case's nonlinear run (docs/report.md): optional column groups, each
# used only when all its columns are present (histories written before a group existed lack it).
# `mode` indexes the run summary's `modes` list; Bm*_body_nT is the magnetometer reading the flight
# software used, B*_body_nT the true field, dBm*_nT the reading's error at its own instant (where
# present the error panel shows it: Bm - B also holds the body's turn since the reading); duty* is
# each torquer's signed PWM duty (-1..1).
OPS_GROUPS = (("err", ("pointing_error_deg",)),
              ("w_bo", ("w1_bo_radps", "w2_bo_radps", "w3_bo_radps")),
              ("w_bi", ("w1_bi_radps", "w2_bi_radps", "w3_bi_radps")),
              ("mode", ("mode",)),
              ("B", ("B1_body_nT", "B2_body_nT", "B3_body_nT")),
              ("Bm", ("Bm1_body_nT", "Bm2_body_nT", "Bm3_body_nT")),
              ("dBm", ("dBm1_nT", "dBm2_nT", "dBm3_nT")),
              ("duty", ("duty1", "duty2", "duty3")),
              ("power", ("coil_power_W",)),
              ("sun", ("sun_fraction",)),
              ("att_err", ("att_err1_deg", "att_err2_deg", "att_err3_deg")),
              ("att_3sig", ("att_3sig1_deg", "att_3sig2_deg", "att_3sig3_deg")),
              ("bias_err", ("bias_err1_degph", "bias_err2_degph", "bias_err3_degph")),
              ("bias_3sig", ("bias_3sig1_degph", "bias_3sig2_degph", "bias_3sig3_degph")))
MODE_COL = "mode"


def load_history(path, ops=False):
    """Return {'t': array, 'q': (n,4) array, 'M': (n,3) array or None, 'g': {torque: |g|},
    'ops': {group: (n,k) array}}; 'ops' holds the OPS_GROUPS present, read only when ops is true."""
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline()
            if not header.strip():
                raise InputError(f"{path}: empty file, no CSV header")
            names = [h.strip() for h in header.strip().split(",")]
            index = {n: i for i, n in enumerate(names)}
            if TIME_COL not in index:
                raise InputError(f"{path}: the CSV header has no '{TIME_COL}' column")
            missing_q = [c for c in Q_COLS if c not in index]
            if missing_q:
                raise InputError(f"{path}: the CSV header lacks the column(s) {', '.join(missing_q)}")
            have_m = all(c in index for c in M_COLS)
            cols = [index[TIME_COL]] + [index[c] for c in Q_COLS]
            if have_m:
                cols += [index[c] for c in M_COLS]
            torques = [name for name, _ in TORQUES if all(f"g{k}_{name}_Nm" in index for k in (1, 2, 3))]
            g_start = len(cols)
            for name in torques:
                cols += [index[f"g{k}_{name}_Nm"] for k in (1, 2, 3)]
            groups = {}  # group -> (first column in data, width)
            for group, gcols in (OPS_GROUPS if ops else ()):
                if all(c in index for c in gcols):
                    groups[group] = (len(cols), len(gcols))
                    cols += [index[c] for c in gcols]
            try:
                data = np.loadtxt(f, delimiter=",", usecols=cols, ndmin=2, dtype=np.float64)
            except ValueError as e:
                raise InputError(f"{path}: malformed CSV data: {e}")
    except FileNotFoundError:
        raise InputError(f"{path}: history file not found")
    except UnicodeDecodeError as e:
        raise InputError(f"{path}: not a text CSV file: {e}")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    if data.shape[0] == 0:
        raise InputError(f"{path}: the CSV has a header but no rows")
    t = data[:, 0]
    if np.any(np.diff(t) < 0):
        raise InputError(f"{path}: the time column '{TIME_COL}' is not increasing")
    g = {name: np.linalg.norm(data[:, g_start + 3 * j:g_start + 3 * j + 3], axis=1) for j, name in enumerate(torques)}
    extra = {group: data[:, a:a + w] for group, (a, w) in groups.items()}
    if "mode" in extra:
        m = extra["mode"][:, 0]
        bad = np.nonzero(~np.isfinite(m) | (m < 0) | (m != np.round(m)))[0]
        if bad.size:
            raise InputError(f"{path}: the column '{MODE_COL}' must hold non-negative integers "
                             f"(data row {bad[0] + 1}: {m[bad[0]]!r})")
    return {"t": t, "q": data[:, 1:5], "M": data[:, 5:8] if have_m else None, "g": g, "ops": extra}


# ---------------------------------------------------------------- plotting


def downsample(t, y, buckets=MAX_PLOT_BUCKETS):
    """Min/max decimation: keeps each bucket's extremes in time order, so envelopes survive."""
    n = t.shape[0]
    if n <= 2 * buckets:
        return t, np.where(np.isfinite(y), y, np.nan)
    size = n // buckets
    m = size * buckets
    tb = t[:m].reshape(buckets, size)
    yb = y[:m].reshape(buckets, size)
    imin = np.nanargmin(np.where(np.isfinite(yb), yb, np.inf), axis=1)
    imax = np.nanargmax(np.where(np.isfinite(yb), yb, -np.inf), axis=1)
    lo = np.minimum(imin, imax)
    hi = np.maximum(imin, imax)
    rows = np.arange(buckets)
    t2 = np.empty(2 * buckets + (n - m))
    y2 = np.empty_like(t2)
    t2[0:2 * buckets:2], t2[1:2 * buckets:2] = tb[rows, lo], tb[rows, hi]
    y2[0:2 * buckets:2], y2[1:2 * buckets:2] = yb[rows, lo], yb[rows, hi]
    t2[2 * buckets:], y2[2 * buckets:] = t[m:], y[m:]
    y2[~np.isfinite(y2)] = np.nan  # a gap, not an infinite axis
    return t2, y2


def step_points(t, y):
    """The samples of a piecewise-constant series where its value changes, plus the last one.
    Drawn as steps (value held until the next point) they show exactly the step plot of every
    sample; downsample() then keeps only points of these (never a value the series did not take),
    and the steps draw no slope through values in between as a line would."""
    n = t.shape[0]
    if n <= 2:
        return t, y
    keep = np.empty(n, dtype=bool)
    keep[0] = keep[-1] = True
    keep[1:-1] = y[1:-1] != y[:-2]  # NaN != NaN: a gap is kept
    return t[keep], y[keep]


def step_downsample(t, y, buckets=MAX_PLOT_BUCKETS):
    return downsample(*step_points(t, y), buckets=buckets)


def mode_changes_t(h):
    """Times at which the history's mode column changes value (empty without the column)."""
    m = h["ops"].get("mode")
    if m is None:
        return np.zeros(0)
    m = m[:, 0]
    return h["t"][1:][m[1:] != m[:-1]]


def time_axis(span_s, orbit_period_s):
    """(divisor, label) for a time axis, like the thesis: orbits where the period is known."""
    if orbit_period_s and orbit_period_s > 0 and span_s <= 60 * orbit_period_s:
        return orbit_period_s, "time [orbits]"
    if span_s > 3 * SECONDS_PER_DAY:
        return SECONDS_PER_DAY, "time [days]"
    return SECONDS_PER_HOUR, "time [hours]"


class Plotter:
    """Three Agg figures made once and reused (new axes per plot would cost most of the run):
    each plot updates the lines' data, limits and legend, and is returned as a data: URI."""

    # fixed margins (tight_layout per plot is slow); the legend sits right of the axes
    WIDE_MARGINS = dict(left=0.085, right=0.80, bottom=0.14, top=0.90)
    SQUARE_MARGINS = dict(left=0.19, right=0.97, bottom=0.14, top=0.90)

    def __init__(self):
        self.count = 0
        self.bytes = 0
        self.q_fig, self.q_ax = self._figure(FIG_SIZE_IN, self.WIDE_MARGINS)
        self.q_lines = {}
        self.m_fig, self.m_ax = self._figure(FIG_SIZE_IN, self.WIDE_MARGINS)
        self.m_lines = [self.m_ax.plot([], [], linewidth=0.8, color=M_COLORS[k], label=f"M{k + 1}")[0]
                        for k in range(3)]
        self.g_fig, self.g_ax = self._figure(FIG_SIZE_IN, self.WIDE_MARGINS)
        self.g_ax.set_yscale("log")
        self.g_lines = {name: self.g_ax.plot([], [], linewidth=0.8, color=TORQUE_COLORS[k], label=label)[0]
                        for k, (name, label) in enumerate(TORQUES)}
        self.f_fig, self.f_ax = self._figure(MULT_FIG_SIZE_IN, self.SQUARE_MARGINS)
        th = np.linspace(0.0, 2.0 * math.pi, 361)
        self.f_ax.plot(np.cos(th), np.sin(th), color="0.4", linewidth=0.8, label="unit circle")
        self.f_in = self.f_ax.plot([], [], "x", color="#1f77b4", markersize=7, mew=1.5, label="|z| \u2264 1")[0]
        self.f_out = self.f_ax.plot([], [], "x", color="#d62728", markersize=7, mew=1.5, label="|z| > 1")[0]
        self.f_ax.set_aspect("equal", adjustable="box")
        self.f_ax.set_xlabel("real", fontsize=8)
        self.f_ax.set_ylabel("imaginary", fontsize=8)
        self.ops_figs = {}  # the operator's plots: key -> (fig, [axes]), made at first use

    @staticmethod
    def _figure(size, margins):
        fig = plt.figure(figsize=size, dpi=FIG_DPI)
        fig.subplots_adjust(**margins)
        ax = fig.add_subplot(1, 1, 1)
        ax.tick_params(labelsize=8)
        ax.grid(True, linewidth=0.4, alpha=0.5)
        return fig, ax

    def _png(self, fig, ax, title):
        ax.set_title(title, fontsize=9 if fig is not self.f_fig else 8)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=FIG_DPI)
        png = buf.getvalue()
        self.count += 1
        self.bytes += len(png)
        return "data:image/png;base64," + base64.b64encode(png).decode("ascii")

    @staticmethod
    def _rescale(ax):
        ax.relim(visible_only=True)
        ax.autoscale_view()

    def _q_line(self, name, k):
        key = (name, k)
        if key not in self.q_lines:
            style = "-" if name == "nonlinear" else LINEAR_STYLES.get(name, (0, (3, 1, 1, 1)))
            self.q_lines[key] = self.q_ax.plot([], [], linestyle=style, color=Q_COLORS[k],
                                               linewidth=1.0 if name == "nonlinear" else 1.2)[0]
        return self.q_lines[key]

    def quaternions(self, histories, title, orbit_period_s):
        """histories: [(run name, history)]; nonlinear solid, linear dashed (ltv) or dotted (lti)."""
        ax = self.q_ax
        span = max(h["t"][-1] - h["t"][0] for _, h in histories)
        div, label = time_axis(span, orbit_period_s)
        for line in self.q_lines.values():
            line.set_visible(False)
        shown = []
        for name, h in histories:
            for k in range(4):
                tt, yy = downsample(h["t"], h["q"][:, k])
                line = self._q_line(name, k)
                line.set_data(tt / div, yy)
                line.set_visible(True)
                line.set_label(f"q{k + 1} {name}")
                shown.append(line)
        self._rescale(ax)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel("q (body w.r.t. orbit)", fontsize=8)
        ax.legend(handles=shown, fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png(self.q_fig, ax, title)

    def moments(self, name, h, title, orbit_period_s):
        ax = self.m_ax
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        for k, line in enumerate(self.m_lines):
            tt, yy = downsample(h["t"], h["M"][:, k])
            line.set_data(tt / div, yy)
        self._rescale(ax)
        # small moments (1e-4 A m^2) as a scale factor over the axis, not six-digit tick labels
        # that the fixed margin would clip
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel(f"magnetic moment [A m\u00b2] ({name})", fontsize=8)
        ax.legend(handles=self.m_lines, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png(self.m_fig, ax, title)

    def torques(self, name, h, title, orbit_period_s):
        """The torques' magnitudes on a log scale, side by side (zero samples left out)."""
        ax = self.g_ax
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        shown = []
        for key, line in self.g_lines.items():
            y = h["g"].get(key)
            if y is None or not np.any(y > 0):
                line.set_visible(False)
                continue
            tt, yy = downsample(h["t"], np.where(y > 0, y, np.nan))
            line.set_data(tt / div, yy)
            line.set_visible(True)
            shown.append(line)
        self._rescale(ax)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel(f"|torque| [N m] ({name})", fontsize=8)
        ax.legend(handles=shown, fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png(self.g_fig, ax, title)

    def multipliers(self, mults, title):
        ax = self.f_ax
        re = np.array([m["re"] for m in mults], dtype=float)
        im = np.array([m["im"] for m in mults], dtype=float)
        outside = np.hypot(re, im) > 1.0
        self.f_in.set_data(re[~outside], im[~outside])
        self.f_out.set_data(re[outside], im[outside])
        lim = max(1.1, 1.1 * float(np.max(np.abs(np.concatenate([re, im])))))
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        # no legend (it would hide multipliers): blue x inside or on the unit circle, red x outside
        ax.set_xlabel("real" + ("  (red: outside the unit circle)" if outside.any() else ""), fontsize=8)
        return self._png(self.f_fig, ax, title)

    # ---- the operator's view of one run (figures made at first use, then reused)

    # a wider left margin than the others' for the symlog tick labels; the same for all of them and
    # the same time limits (the run's span, no padding), so their time axes line up on the page
    OPS_WIDE_MARGINS = dict(left=0.11, right=0.80, bottom=0.14, top=0.90)
    OPS_MARGINS = dict(left=0.11, right=0.80, bottom=0.09, top=0.93, hspace=0.22)
    MODE_MARGINS = dict(left=0.11, right=0.80, bottom=0.24, top=0.85)

    def _ops(self, key, size, margins, panels=1):
        """(fig, [axes]) of one of the operator's plots; the panels share the time axis."""
        figs = self.ops_figs
        if key not in figs:
            fig = plt.figure(figsize=size, dpi=FIG_DPI)
            fig.subplots_adjust(**margins)
            axes = []
            for k in range(panels):
                ax = fig.add_subplot(panels, 1, k + 1, sharex=axes[0] if axes else None)
                ax.tick_params(labelsize=8)
                ax.grid(True, linewidth=0.4, alpha=0.5)
                axes.append(ax)
            for ax in axes[:-1]:
                ax.tick_params(labelbottom=False)
            figs[key] = (fig, axes)
        return figs[key]

    @staticmethod
    def _span(ax, h, div):
        """The time limits of the operator's plots: the run's span, no padding."""
        t0, t1 = h["t"][0] / div, h["t"][-1] / div
        ax.set_xlim(t0, t1) if t1 > t0 else ax.set_xlim(t0 - 0.5, t0 + 0.5)

    @staticmethod
    def _changes(ax, changes, div):
        """Mark the mode changes (at most MAX_CHANGE_LINES); returns the lines (removed after the
        PNG) and a legend handle or None."""
        if changes.size == 0 or changes.size > MAX_CHANGE_LINES:
            return [], None
        lines = [ax.axvline(tc / div, color="0.35", linestyle=(0, (2, 2)), linewidth=0.8) for tc in changes]
        return lines, matplotlib.lines.Line2D([], [], color="0.35", linestyle=(0, (2, 2)), linewidth=0.8,
                                              label="mode change")

    def _png_and_clear(self, fig, ax, title, temporary):
        try:
            return self._png(fig, ax, title)
        finally:
            for artist in temporary:
                artist.remove()

    def pointing_error(self, name, h, title, orbit_period_s):
        """The pointing error on a log axis; values below ERR_FLOOR_DEG (zeros) drawn at it."""
        fig, (ax,) = self._ops("err", FIG_SIZE_IN, self.OPS_WIDE_MARGINS)
        if not ax.lines:
            ax.set_yscale("log")
            ax.set_autoscale_on(False)  # limits by hand (an autoscale with only the floor line warns)
            ax.plot([], [], linewidth=0.9, color="#1f77b4", label="pointing error")
            ax.axhline(ERR_FLOOR_DEG, color="0.6", linewidth=0.8, linestyle=(0, (1, 2)),
                       label=f"floor {ERR_FLOOR_DEG:g} deg")
        line, floor = ax.lines[0], ax.lines[1]
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        err = h["ops"]["err"][:, 0]
        tt, yy = downsample(h["t"], np.maximum(err, ERR_FLOOR_DEG))
        line.set_data(tt / div, yy)
        floor.set_visible(bool(np.any(err < ERR_FLOOR_DEG)))
        # the limits by hand: autoscaling a constant series (all at the floor) warns
        finite = yy[np.isfinite(yy)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (ERR_FLOOR_DEG, 1.0)
        ax.set_ylim(max(lo / 2, ERR_FLOOR_DEG / 2), max(hi * 2, 10 * ERR_FLOOR_DEG))
        self._span(ax, h, div)
        temp, handle = self._changes(ax, mode_changes_t(h), div)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel(f"pointing error [deg] ({name})", fontsize=8)
        handles = [line] + ([floor] if floor.get_visible() else []) + ([handle] if handle else [])
        ax.legend(handles=handles, fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png_and_clear(fig, ax, title, temp)

    @staticmethod
    def rate_linthresh(peak_degps):
        """The symlog axis's linear band: four decades below the peak, within [1e-5, 1e-2] deg/s."""
        if not (peak_degps > 0 and math.isfinite(peak_degps)):
            return 1e-3
        return min(1e-2, max(1e-5, 10.0 ** math.floor(math.log10(peak_degps) - 4)))

    def body_rates(self, name, h, title, orbit_period_s):
        """w_bo per axis and |w_bi| in deg/s on a symmetric log axis; returns (uri, linthresh)."""
        fig, (ax,) = self._ops("rates", FIG_SIZE_IN, self.OPS_WIDE_MARGINS)
        if not ax.lines:
            for k in range(3):
                ax.plot([], [], linewidth=0.8, color=M_COLORS[k], label=f"\u03c9{k + 1} body/orbit")
            ax.plot([], [], linewidth=1.2, color="black", label="|\u03c9| body/inertial")
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        w_bo = h["ops"].get("w_bo")
        w_bi = h["ops"].get("w_bi")
        series = [np.degrees(w_bo[:, k]) if w_bo is not None else None for k in range(3)]
        series.append(np.degrees(np.linalg.norm(w_bi, axis=1)) if w_bi is not None else None)
        shown, peak = [], 0.0
        for line, y in zip(ax.lines[:4], series):
            if y is None:
                line.set_visible(False)
                continue
            tt, yy = downsample(h["t"], y)
            line.set_data(tt / div, yy)
            line.set_visible(True)
            shown.append(line)
            if np.any(np.isfinite(y)):
                peak = max(peak, float(np.nanmax(np.abs(y))))
        lin = self.rate_linthresh(peak)
        ax.set_yscale("symlog", linthresh=lin, linscale=0.6)
        # ticks at 0 and the decades above the linear band (the band's own edges, half a decade from
        # 0, would crowd the zero label); every other decade when there are many
        top = max(math.ceil(math.log10(peak)) if peak > 0 and math.isfinite(peak) else 0, round(math.log10(lin)) + 1)
        decades = list(range(round(math.log10(lin)) + 1, top + 1))
        decades = decades[::-2][::-1] if len(decades) > 5 else decades
        ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(
            [-10.0 ** k for k in reversed(decades)] + [0.0] + [10.0 ** k for k in decades]))
        ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
        self._rescale(ax)
        self._span(ax, h, div)
        temp, handle = self._changes(ax, mode_changes_t(h), div)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel(f"body rate [deg/s] ({name})", fontsize=8)
        ax.legend(handles=shown + ([handle] if handle else []), fontsize=6.5, loc="upper left",
                  bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png_and_clear(fig, ax, title, temp), lin

    def mode_timeline(self, name, h, names, title, orbit_period_s):
        """The mode column as steps, the mode names on the y axis (right, beside the legend area)."""
        fig, (ax,) = self._ops("mode", MODE_FIG_SIZE_IN, self.MODE_MARGINS)
        if not ax.lines:
            ax.plot([], [], linewidth=1.6, color="#1f77b4", drawstyle="steps-post")
            ax.yaxis.tick_right()
            ax.grid(False, axis="y")
        line = ax.lines[0]
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        m = h["ops"]["mode"][:, 0]
        tt, yy = step_downsample(h["t"], m)
        line.set_data(tt / div, yy)
        # a tick for each named mode and each index the column takes (beyond 30 of them: plain numbers)
        ticks = sorted(set(range(len(names))) | {int(v) for v in np.unique(m)[:31]})
        if len(ticks) <= 30:
            ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
            ax.yaxis.set_major_formatter(matplotlib.ticker.FixedFormatter(
                [names[k] if k < len(names) else f"mode {k}" for k in ticks]))
        else:
            ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
            ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.set_ylim(min(ticks[0], float(np.min(m))) - 0.5, max(ticks[-1], float(np.max(m))) + 0.5)
        self._span(ax, h, div)
        ax.set_xlabel(label, fontsize=8)
        ax.set_ylabel("mode", fontsize=8)
        return self._png(fig, ax, title)

    def duty_power(self, name, h, title, orbit_period_s):
        """Duty cycles (top) and coil power (bottom) as steps; a panel without its columns is empty."""
        fig, (ax_d, ax_p) = self._ops("duty", OPS_FIG_SIZE_IN, self.OPS_MARGINS, panels=2)
        if not ax_d.lines:
            for k in range(3):
                ax_d.plot([], [], linewidth=0.8, color=M_COLORS[k], drawstyle="steps-post", label=f"duty{k + 1}")
            ax_p.plot([], [], linewidth=0.9, color="#ff7f0e", drawstyle="steps-post", label="coil power")
            for ax in (ax_d, ax_p):  # said in a panel whose columns the history lacks
                ax.text(0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center", fontsize=8, color="0.4")
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        duty, power = h["ops"].get("duty"), h["ops"].get("power")
        for k, line in enumerate(ax_d.lines):
            line.set_visible(duty is not None)
            if duty is not None:
                tt, yy = step_downsample(h["t"], duty[:, k])
                line.set_data(tt / div, yy)
        ax_p.lines[0].set_visible(power is not None)
        if power is not None:
            tt, yy = step_downsample(h["t"], power[:, 0])
            ax_p.lines[0].set_data(tt / div, yy)
        ax_d.texts[0].set_text("" if duty is not None else "no duty1..duty3 columns")
        ax_p.texts[0].set_text("" if power is not None else "no coil_power_W column")
        self._rescale(ax_d)
        self._rescale(ax_p)
        big = float(np.nanmax(np.abs(duty))) if duty is not None and np.any(np.isfinite(duty)) else 0.0
        ax_d.set_ylim(-max(1.08, 1.05 * big), max(1.08, 1.05 * big))
        self._span(ax_d, h, div)
        ax_d.set_ylabel("PWM duty [-1..1]", fontsize=8)
        ax_p.set_ylabel("coil power [W]", fontsize=8)
        ax_p.set_xlabel(label, fontsize=8)
        for ax in (ax_d, ax_p):
            shown = [ln for ln in ax.lines if ln.get_visible()]
            if shown:
                ax.legend(handles=shown, fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
            elif ax.get_legend():
                ax.get_legend().remove()
        return self._png(fig, ax_d, title)

    def field(self, name, h, title, orbit_period_s):
        """True field solid, measured dotted (same colour per axis), and measured minus true."""
        fig, (ax_b, ax_e) = self._ops("field", OPS_FIG_SIZE_IN, self.OPS_MARGINS, panels=2)
        if not ax_b.lines:
            for k in range(3):  # the truth over the measurement's dots
                ax_b.plot([], [], linewidth=0.9, color=M_COLORS[k], label=f"B{k + 1} true", zorder=3)
            for k in range(3):
                ax_b.plot([], [], linestyle="none", marker=".", markersize=1.6, color=M_COLORS[k], alpha=0.45,
                          label=f"B{k + 1} measured", zorder=2)
            for k in range(3):
                ax_e.plot([], [], linewidth=0.7, color=M_COLORS[k], label=f"axis {k + 1}")
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        B, Bm = h["ops"]["B"], h["ops"]["Bm"]
        dBm = h["ops"].get("dBm")
        err = dBm if dBm is not None else Bm - B
        for k in range(3):
            for line, y in ((ax_b.lines[k], B[:, k]), (ax_b.lines[3 + k], Bm[:, k]),
                            (ax_e.lines[k], err[:, k])):
                tt, yy = downsample(h["t"], y)
                line.set_data(tt / div, yy)
        self._rescale(ax_b)
        self._rescale(ax_e)
        self._span(ax_b, h, div)
        ax_b.set_ylabel("body-axes field [nT]", fontsize=8)
        at_reading = h["ops"].get("dBm") is not None
        ax_e.set_ylabel("reading \u2212 true at the reading [nT]" if at_reading else "measured \u2212 true [nT]",
                        fontsize=8)
        ax_e.set_xlabel(label, fontsize=8)
        ax_b.legend(handles=ax_b.lines[:6], fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                    framealpha=0.8, markerscale=5)
        ax_e.legend(handles=ax_e.lines[:3], fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png(fig, ax_b, title)

    def estimate(self, name, h, title, orbit_period_s):
        """The attitude filter's error per axis (solid) inside its ±3 sigma (dashed), umbra shaded;
        below, the gyro bias's error and its ±3 sigma (the rate's where the filter is gyro-less)."""
        fig, (ax_a, ax_b) = self._ops("estimate", OPS_FIG_SIZE_IN, self.OPS_MARGINS, panels=2)
        for artist in list(ax_a.lines) + list(ax_a.collections) + list(ax_b.lines) + list(ax_b.collections):
            artist.remove()
        div, label = time_axis(h["t"][-1] - h["t"][0], orbit_period_s)
        ops = h["ops"]
        sun = ops.get("sun")
        for ax, err, sig, unit in ((ax_a, ops["att_err"], ops["att_3sig"], "deg"),
                                   (ax_b, ops.get("bias_err"), ops.get("bias_3sig"), "deg/h")):
            if err is None or sig is None:
                continue
            for k in range(3):
                tt, yy = downsample(h["t"], err[:, k])
                ax.plot(tt / div, yy, linewidth=0.7, color=M_COLORS[k], label=f"axis {k + 1}")
                ts, ss = downsample(h["t"], sig[:, k])
                ax.plot(ts / div, ss, linewidth=0.6, linestyle=(0, (3, 2)), color=M_COLORS[k])
                ax.plot(ts / div, -ss, linewidth=0.6, linestyle=(0, (3, 2)), color=M_COLORS[k])
            if sun is not None and np.any(sun[:, 0] == 0.0):
                ax.fill_between(h["t"] / div, 0, 1, where=sun[:, 0] == 0.0, transform=ax.get_xaxis_transform(),
                                color="0.85", linewidth=0, zorder=0, label="umbra")
            self._rescale(ax)
            # the bounds set the scale, not the first moments' large errors
            late = sig[sig.shape[0] // 10:] if sig.shape[0] > 10 else sig
            top = float(np.nanmax(late)) if late.size and np.isfinite(np.nanmax(late)) else 0.0
            if top > 0:
                ax.set_ylim(-2.0 * top, 2.0 * top)
            ax.set_ylabel(f"estimate error [{unit}]", fontsize=8)
        self._span(ax_a, h, div)
        ax_b.set_ylabel("bias error [deg/h]" if ops.get("bias_err") is not None and has_nonzero(ops.get("bias_err"))
                        else "rate 3σ [deg/h]", fontsize=8)
        ax_b.set_xlabel(label, fontsize=8)
        handles = [line for line in ax_a.lines if line.get_label().startswith("axis")][:3]
        ax_a.legend(handles=handles + [matplotlib.lines.Line2D([], [], color="0.3", linestyle=(0, (3, 2)),
                                                               linewidth=0.6, label="±3σ")],
                    fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.8)
        return self._png(fig, ax_a, title)

    def close(self):
        for fig in (self.q_fig, self.m_fig, self.g_fig, self.f_fig):
            plt.close(fig)
        for fig, _ in self.ops_figs.values():
            plt.close(fig)


# ---------------------------------------------------------------- HTML helpers


def esc(v):
    return html.escape(str(v), quote=True)


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def fmt_num(v, digits=4):
    if v is None:
        return MISSING
    if isinstance(v, bool):
        return "yes" if v else "no"
    if not isinstance(v, (int, float)):
        return str(v) if str(v).strip() else MISSING
    if not math.isfinite(v):
        return str(v)
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e5:
        return f"{v:.{digits}g}"
    return f"{v:.{max(digits - 1, 1)}e}"


def fmt_time(s):
    if not is_num(s):
        return MISSING
    if abs(s) >= SECONDS_PER_HOUR:
        return f"{s:.0f} s ({s / SECONDS_PER_HOUR:.2f} h)"
    return f"{s:.0f} s"


def settling_text(summary):
    """A run summary's settling time; 'not settled' where it is present and null."""
    if "settling_time_s" not in summary:
        return MISSING
    st = summary["settling_time_s"]
    return "not settled" if st is None else fmt_time(st)


def cell(text, cls=None, tag="td", title=None):
    text = MISSING if text is None or str(text).strip() == "" else str(text)
    attrs = f' class="{cls}"' if cls else ""
    if title:
        attrs += f' title="{esc(title)}"'
    return f"<{tag}{attrs}>{esc(text)}</{tag}>"


def verdict_cls(v):
    return {"converges": "ok", "oscillates": "warn", "diverges": "bad"}.get(v)


def slug(case_id):
    return "case-" + re.sub(r"[^A-Za-z0-9_-]+", "-", case_id).strip("-")


def nonlinear_summary(case):
    run = (case.get("runs") or {}).get("nonlinear")
    return (run or {}).get("summary") or {}


def floquet_text(case):
    fs = case.get("floquet_stable")
    if fs is None:
        return MISSING, None
    return ("stable", "ok") if fs else ("unstable", "bad")


def matrix3x6(m):
    """A 3x6 list of lists, else None."""
    if not isinstance(m, list) or len(m) != 3:
        return None
    if not all(isinstance(r, list) and len(r) == 6 for r in m):
        return None
    return m


CSS = """
body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;font-size:13px;margin:18px 24px;color:#222;max-width:1320px}
h1{font-size:20px;margin:0 0 6px}h2{font-size:16px;margin:28px 0 6px;border-top:2px solid #bbb;padding-top:10px}
h3{font-size:13px;margin:12px 0 4px}
table{border-collapse:collapse;margin:4px 0 10px}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}
th{background:#eee}td.num{text-align:right;font-family:DejaVu Sans Mono,monospace}
.ok{background:#dff0d8}.warn{background:#fcf8e3}.bad{background:#f2dede}.hl{background:#f2dede;font-weight:bold}
.meta td{border:none;padding:1px 8px 1px 0}.note{color:#555;font-style:italic}
img{display:block;margin:4px 0 10px;border:1px solid #ddd}
figure{margin:0 0 6px}figure img{margin-bottom:2px}figcaption{font-size:11px;color:#555;margin-bottom:8px}
.plots{display:flex;flex-wrap:wrap;gap:0 12px;align-items:flex-start}.small{font-size:11px;color:#555}
"""


# ---------------------------------------------------------------- page parts


def header_html(doc, title):
    rows = [("command", doc.get("command")), ("magadcs version", doc.get("magadcs_version")),
            ("generated", doc.get("generated")), ("cases", len(doc["cases"]))]
    out = [f"<h1>{esc(title)}</h1>", '<table class="meta">']
    for k, v in rows:
        out.append(f"<tr><td>{esc(k)}</td><td>{esc(MISSING if v is None else v)}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def summary_table_html(cases):
    head = ["id", "conventions", "rate reading", "controller", "spectral radius", "Floquet",
            "LTV", "nonlinear", "thesis verdict", "agrees?", "settling time (nonlinear)",
            "peak |M| (nonlinear) [A m\u00b2]"]
    out = ['<h2 id="summary">Summary of the cases</h2>', '<table class="case-table summary">',
           "<tr>" + "".join(cell(h, tag="th") for h in head) + "</tr>"]
    for c in cases:
        v = c.get("verdict") or {}
        s = nonlinear_summary(c)
        ftxt, fcls = floquet_text(c)
        agrees = c.get("agrees_with_thesis")
        acls = None if agrees is None else ("ok" if agrees else "bad")
        row = [f'<td><a href="#{slug(c["id"])}">{esc(c["id"])}</a></td>',
               cell(c.get("conventions")), cell(c.get("rate_reading")), cell(c.get("controller")),
               cell(fmt_num(c.get("spectral_radius")), "num"), cell(ftxt, fcls),
               cell(v.get("ltv"), verdict_cls(v.get("ltv"))),
               cell(v.get("nonlinear"), verdict_cls(v.get("nonlinear"))),
               cell(c.get("thesis_verdict")),
               cell(fmt_num(agrees), acls, title=c.get("note") or None),
               cell(settling_text(s), "num"),
               cell(fmt_num(s.get("peak_moment_Am2")), "num")]
        out.append("<tr>" + "".join(row) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def facts_table_html(c):
    v = c.get("verdict") or {}
    ftxt, fcls = floquet_text(c)
    agrees = c.get("agrees_with_thesis")
    q = c.get("Q_diag")
    lti = c.get("lti_eigenvalues")
    lti_txt = None
    if isinstance(lti, list) and lti:
        lti_txt = ", ".join(f"{e['re']:.3g}{e['im']:+.3g}i" for e in lti
                            if isinstance(e, dict) and is_num(e.get("re")) and is_num(e.get("im")))
    rows = [("section", c.get("section"), None), ("thesis figures", c.get("figures"), None),
            ("conventions", c.get("conventions"), None), ("rate reading", c.get("rate_reading"), None),
            ("controller", c.get("controller"), None),
            ("Q diagonal", ", ".join(fmt_num(x) for x in q) if isinstance(q, list) and q else None, None),
            ("spectral radius", fmt_num(c.get("spectral_radius")), None),
            ("Floquet", ftxt, fcls), ("LTI eigenvalues", lti_txt, None),
            ("LTV verdict", v.get("ltv"), verdict_cls(v.get("ltv"))),
            ("nonlinear verdict", v.get("nonlinear"), verdict_cls(v.get("nonlinear"))),
            ("thesis verdict", c.get("thesis_verdict"), None),
            ("agrees with the thesis", fmt_num(agrees), None if agrees is None else ("ok" if agrees else "bad")),
            ("note", c.get("note"), None)]
    out = ['<table class="case-table facts">']
    for k, val, cls in rows:
        out.append("<tr>" + cell(k, tag="th") + cell(val, cls) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def rel_diff_matrix(K, P):
    """The case's K_rel_diff when given; else |K-P|/|P| where |P| > 0.05."""
    R = [[None] * 6 for _ in range(3)]
    for i in range(3):
        for j in range(6):
            p, k = P[i][j], K[i][j] if K else None
            if is_num(p) and is_num(k) and abs(p) > 0.05:
                R[i][j] = abs(k - p) / abs(p)
    return R


def gain_table_html(c):
    K = matrix3x6(c.get("K"))
    P = matrix3x6(c.get("K_printed"))
    R = matrix3x6(c.get("K_rel_diff"))
    if K is None and P is None:
        return '<p class="note">no gain matrix for this case</p>'
    if R is None and P is not None and K is not None:
        R = rel_diff_matrix(K, P)
    head = ["row", "gain"] + [f"x{j + 1}" for j in range(6)]
    out = ["<h3>Gain K (rows: moment axes; columns x1..x6: the state [q1 q2 q3, then the rates])</h3>",
           '<table class="case-table gains">', "<tr>" + "".join(cell(h, tag="th") for h in head) + "</tr>"]
    n_hl = 0
    for i in range(3):
        out.append("<tr>" + cell(f"M{i + 1}", tag="th") + cell("magadcs") +
                   "".join(cell(fmt_num(K[i][j]) if K else MISSING, "num") for j in range(6)) + "</tr>")
        if P is None:
            out.append("<tr>" + cell(f"M{i + 1}", tag="th") + cell("printed") +
                       cell("the thesis prints no gain for this case", None).replace("<td", '<td colspan="6"', 1) +
                       "</tr>")
            continue
        out.append("<tr>" + cell(f"M{i + 1}", tag="th") + cell("printed (thesis)") +
                   "".join(cell(fmt_num(P[i][j]), "num") for j in range(6)) + "</tr>")
        diffs = []
        for j in range(6):
            r = R[i][j] if R else None
            if is_num(r):
                hl = r > REL_DIFF_LIMIT
                n_hl += hl
                diffs.append(cell(f"{100 * r:.2f} %", "num hl" if hl else "num"))
            else:
                diffs.append(cell(MISSING, "num", title="|printed| <= 0.05: not compared"))
        out.append("<tr>" + cell(f"M{i + 1}", tag="th") + cell("rel. difference") + "".join(diffs) + "</tr>")
    out.append("</table>")
    if P is not None:
        out.append(f'<p class="small">{n_hl} entr{"y" if n_hl == 1 else "ies"} differ by more than '
                   f'{100 * REL_DIFF_LIMIT:.0f} % (highlighted); {MISSING}: |printed| &le; 0.05, not compared.</p>')
    return "\n".join(out)


def runs_table_html(c):
    runs = {k: v for k, v in (c.get("runs") or {}).items() if v}
    if not runs:
        return '<p class="note">no simulation runs for this case</p>'
    head = ["run", "final error [deg]", "settling time", "peak |M| [A m\u00b2]", "rms |M| [A m\u00b2]", "wall time [s]"]
    out = ['<table class="case-table runs">', "<tr>" + "".join(cell(h, tag="th") for h in head) + "</tr>"]
    for name in sorted(runs, key=run_order):
        s = runs[name].get("summary") or {}
        out.append("<tr>" + cell(name, tag="th") + cell(fmt_num(s.get("final_error_deg")), "num") +
                   cell(settling_text(s), "num") +
                   cell(fmt_num(s.get("peak_moment_Am2")), "num") + cell(fmt_num(s.get("rms_moment_Am2")), "num") +
                   cell(fmt_num(s.get("wall_time_s"), 3), "num") + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def run_order(name):
    return {"nonlinear": 0, "ltv": 1, "lti": 2}.get(name, 3), name


def ops_run_name(c):
    """The run of the operator's view: the case's nonlinear run, else the first run present."""
    runs = [k for k, v in (c.get("runs") or {}).items() if v]
    return min(runs, key=run_order) if runs else None


def summary_modes(s, where):
    """The run summary's list of mode names ([] when absent or null)."""
    modes = s.get("modes")
    if modes is None:
        return []
    if not isinstance(modes, list) or not all(isinstance(m, str) for m in modes):
        raise ValueError(f"{where}.modes must be a list of mode names")
    return modes


def ops_tables_html(name, s, where):
    """The run's mode, detumbling and coil figures (key / value), and its mode changes."""
    modes = summary_modes(s, where)
    rows = [("modes", ", ".join(modes) if modes else None)]
    tim = s.get("time_in_mode_s")
    if tim is None:
        rows.append(("time in mode", None))
    else:
        if not isinstance(tim, dict):
            raise ValueError(f"{where}.time_in_mode_s must be an object {{mode name: seconds}}")
        total = sum(v for v in tim.values() if is_num(v) and v > 0)
        for k in [m for m in modes if m in tim] + [m for m in tim if m not in modes]:
            v = tim[k]
            share = f", {100 * v / total:.1f} %" if is_num(v) and total > 0 else ""
            rows.append((f"time in {k}", fmt_time(v) + share if is_num(v) else fmt_num(v)))
    rows.append(("detumble time", fmt_time(s.get("detumble_time_s"))))
    changes = s.get("mode_changes")
    if changes is not None and not (isinstance(changes, list) and all(
            isinstance(ch, dict) and is_num(ch.get("t_s")) for ch in changes)):
        raise ValueError(f"{where}.mode_changes must be a list of {{t_s, from, to}}")
    rows.append(("mode changes", None if changes is None else len(changes)))
    rows += [("mean coil power [W]", fmt_num(s.get("mean_coil_power_W"))),
             ("peak coil power [W]", fmt_num(s.get("peak_coil_power_W"))),
             ("coil energy [J]", fmt_num(s.get("coil_energy_J")))]
    out = [f"<h3>Operations: the {esc(name)} run</h3>", '<div class="plots">', '<table class="case-table ops">']
    for k, val in rows:
        out.append("<tr>" + cell(k, tag="th") + cell(val, "num" if k != "modes" else None) + "</tr>")
    out.append("</table>")
    if changes:
        out.append('<table class="case-table mode-changes">' +
                   "<tr>" + "".join(cell(h, tag="th") for h in ("#", "time", "from", "to")) + "</tr>")
        for i, ch in enumerate(changes[:MAX_CHANGE_ROWS]):
            out.append("<tr>" + cell(i + 1, "num") + cell(fmt_time(ch["t_s"]), "num") +
                       cell(fmt_num(ch.get("from"))) + cell(fmt_num(ch.get("to"))) + "</tr>")
        if len(changes) > MAX_CHANGE_ROWS:
            out.append(f'<tr><td colspan="4" class="note">and {len(changes) - MAX_CHANGE_ROWS} more '
                       f"({len(changes)} in all)</td></tr>")
        out.append("</table>")
    out.append("</div>")
    return "\n".join(out)


def has_nonzero(*arrays):
    return any(a is not None and bool(np.any(np.isfinite(a) & (a != 0))) for a in arrays)


def fields_differ(B, Bm):
    return B is not None and Bm is not None and bool(np.any((Bm != B) & ~(np.isnan(Bm) & np.isnan(B))))


def ops_plots_html(cid, name, h, modes, plotter, period):
    """The operator's plots of one run, each only when its columns are present (and say something)."""
    ops, plots = h["ops"], []
    n_changes = mode_changes_t(h).size
    if "err" in ops:
        uri = plotter.pointing_error(name, h, f"{cid}: pointing error, {name}", period)
        clipped = bool(np.any(ops["err"] < ERR_FLOOR_DEG))
        plots.append(fig_html(uri, f"pointing error {cid}",
                              f"Pointing error of the {name} run on a log axis; values below "
                              f"{ERR_FLOOR_DEG:g} deg, zeros included, are drawn at {ERR_FLOOR_DEG:g} deg"
                              + (" (dotted line)." if clipped else " (none here).")))
    if "w_bo" in ops or "w_bi" in ops:
        uri, lin = plotter.body_rates(name, h, f"{cid}: body rates, {name}", period)
        plots.append(fig_html(uri, f"body rates {cid}",
                              "\u03c91..\u03c93 of the body w.r.t. the orbit frame and |\u03c9| w.r.t. inertial "
                              f"space, in deg/s, on a symmetric log axis (linear within \u00b1{lin:g} deg/s)."))
    m = ops.get("mode")
    if m is not None and (len(modes) > 1 or np.unique(m).size > 1):
        uri = plotter.mode_timeline(name, h, modes, f"{cid}: mode, {name}", period)
        plots.append(fig_html(uri, f"mode timeline {cid}",
                              "The flight software's mode (the column mode, an index into the run's modes), "
                              "drawn as steps; " +
                              ("it does not change." if n_changes == 0 else
                               "the dashed lines on the plots above mark its changes." if n_changes <= MAX_CHANGE_LINES
                               else f"its {n_changes} changes are too many to mark on the plots above."),
                              MODE_FIG_SIZE_IN))
    if has_nonzero(ops.get("duty"), ops.get("power")):
        uri = plotter.duty_power(name, h, f"{cid}: torquer duty cycles and coil power, {name}", period)
        plots.append(fig_html(uri, f"duty cycles and coil power {cid}",
                              "Signed PWM duty of each torquer axis and the coils' electrical power, drawn as "
                              "steps (every value drawn is one the history holds).", OPS_FIG_SIZE_IN))
    if fields_differ(ops.get("B"), ops.get("Bm")):
        uri = plotter.field(name, h, f"{cid}: measured and true field, {name}", period)
        plots.append(fig_html(uri, f"measured and true field {cid}",
                              "The magnetometer reading the flight software used (dots) against the true field "
                              "(solid), body axes, one colour per axis; below, measured minus true.",
                              OPS_FIG_SIZE_IN))
    if "att_err" in ops and "att_3sig" in ops:
        uri = plotter.estimate(name, h, f"{cid}: attitude estimate, {name}", period)
        plots.append(fig_html(uri, f"attitude estimate {cid}",
                              "The attitude filter's error (estimate against the truth, body axes, one colour "
                              "per axis) inside its ±3σ bounds (dashed), umbra shaded; below, the gyro "
                              "bias's error and its bounds.", OPS_FIG_SIZE_IN))
    return plots


def img_html(uri, alt, size=FIG_SIZE_IN):
    return f'<img src="{uri}" alt="{esc(alt)}" width="{round(size[0] * FIG_DPI)}" height="{round(size[1] * FIG_DPI)}">'


def fig_html(uri, alt, caption, size=FIG_SIZE_IN):
    return (f'<figure style="width:{round(size[0] * FIG_DPI) + 2}px">{img_html(uri, alt, size)}'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def case_html(c, out_dir, plotter, orbit_period_s):
    cid = c["id"]
    parts = [f'<h2 id="{slug(cid)}">{esc(cid)}</h2>']
    if c.get("title"):
        parts.append(f"<p><b>{esc(c['title'])}</b></p>")
    parts.append(facts_table_html(c))
    parts.append(gain_table_html(c))
    parts.append(runs_table_html(c))
    period = c.get("orbit_period_s", orbit_period_s)
    ops_name = ops_run_name(c)
    histories = []
    for name in sorted((c.get("runs") or {}), key=run_order):
        run = c["runs"][name]
        if run and run.get("history"):
            histories.append((name, load_history(os.path.join(out_dir, run["history"]), ops=name == ops_name)))
    fig_ref = f" (thesis figures {c['figures']})" if c.get("figures") else ""
    plots = []
    if histories:
        kinds = " vs ".join(n for n, _ in histories)
        plots.append(img_html(plotter.quaternions(histories, f"{cid}: quaternion, {kinds}{fig_ref}", period),
                              f"quaternion {cid}"))
        mom = next(((n, h) for n, h in histories if n == "nonlinear" and h["M"] is not None), None) or \
            next(((n, h) for n, h in histories if h["M"] is not None), None)
        if mom:
            plots.append(img_html(plotter.moments(mom[0], mom[1], f"{cid}: magnetic moment, {mom[0]}", period),
                                  f"magnetic moment {cid}"))
        dist = next(((n, h) for n, h in histories
                     if any(np.any(h["g"].get(k, np.zeros(1)) > 0) for k in ("drag", "srp"))), None)
        if dist:
            plots.append(img_html(plotter.torques(dist[0], dist[1], f"{cid}: torques, {dist[0]}", period),
                                  f"torques {cid}"))
    else:
        parts.append('<p class="note">no history to plot</p>')
    mults = c.get("multipliers")
    if isinstance(mults, list) and mults and all(isinstance(m, dict) and is_num(m.get("re")) and is_num(m.get("im"))
                                                 for m in mults):
        rho = c.get("spectral_radius")
        plots.append(img_html(plotter.multipliers(
            mults, "Floquet multipliers" + (f", spectral radius {fmt_num(rho)}" if is_num(rho) else "")),
            f"Floquet multipliers {cid}", MULT_FIG_SIZE_IN))
    parts.append('<div class="plots">' + "\n".join(plots) + "</div>")
    if ops_name:
        where = f"runs.{ops_name}.summary"
        s = c["runs"][ops_name].get("summary") or {}
        if not isinstance(s, dict):
            raise ValueError(f"{where} must be an object")
        parts.append(ops_tables_html(ops_name, s, where))
        h = next((h for n, h in histories if n == ops_name), None)
        if h is not None:
            ops_plots = ops_plots_html(cid, ops_name, h, summary_modes(s, where), plotter, period)
            parts.append('<div class="plots">' + "\n".join(ops_plots) + "</div>")
    return "\n".join(parts)


def extra_html(doc, out_dir, plotter, orbit_period_s):
    extra = doc.get("extra") or {}
    parts = []
    for key, item in extra.items():
        if not isinstance(item, dict) or not item.get("history"):
            continue
        h = load_history(os.path.join(out_dir, item["history"]))
        from_s = item.get("from_s")
        if from_s is not None:  # e.g. after the initial transient
            if not is_num(from_s):
                raise InputError(f"extra {key}: 'from_s' must be a finite number")
            keep = h["t"] >= from_s
            if not keep.any():
                raise InputError(f"extra {key}: no samples after from_s = {from_s} s")
            h = {k: (None if v is None else {n: g[keep] for n, g in v.items()} if isinstance(v, dict) else v[keep])
                 for k, v in h.items()}
        title = item.get("title") or key
        parts.append(f'<h2 id="extra-{esc(slug(key))}">{esc(title)}</h2>')
        if h["M"] is None:
            parts.append(f'<p class="note">{esc(item["history"])} has no moment columns</p>')
            continue
        parts.append(img_html(plotter.moments("nonlinear", h, title, item.get("orbit_period_s", orbit_period_s)),
                              f"extra {key}"))
    return "\n".join(parts)


def make_report(out_dir, title=None):
    cases_path, doc = load_cases(out_dir)
    title = title or doc.get("title") or "magadcs report"
    period = doc.get("orbit_period_s")
    plotter = Plotter()
    try:
        body = [header_html(doc, title), summary_table_html(doc["cases"])]
    except (TypeError, KeyError, AttributeError, IndexError, ValueError) as e:
        raise InputError(f"{cases_path}: malformed field in a case ({type(e).__name__}: {e})")
    for c in doc["cases"]:
        try:
            body.append(case_html(c, out_dir, plotter, period))
        except InputError:
            raise
        except (TypeError, KeyError, AttributeError, IndexError, ValueError) as e:
            raise InputError(f"{cases_path}: case {c['id']}: malformed field ({type(e).__name__}: {e})")
    try:
        body.append(extra_html(doc, out_dir, plotter, period))
    except InputError:
        raise
    except (TypeError, KeyError, AttributeError, IndexError, ValueError) as e:
        raise InputError(f"{cases_path}: malformed 'extra' ({type(e).__name__}: {e})")
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{CSS}</style></head><body>\n" + "\n".join(body) +
            f'\n<p class="small">made by tools/report/make_report.py from {esc(os.path.basename(cases_path))}; '
            f"{plotter.count} plots</p>\n</body></html>\n")
    target = os.path.join(out_dir, "report.html")
    fd, tmp = tempfile.mkstemp(prefix=".report.html.", suffix=".tmp", dir=out_dir)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(page)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it 0600
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    plotter.close()
    return target, plotter.count, len(page.encode("utf-8"))


def main(argv):
    ap = argparse.ArgumentParser(description="Write OUT/report.html from OUT/cases.json (see docs/report.md).")
    ap.add_argument("out", help="the output folder of `magadcs run` / `magadcs reproduce`")
    ap.add_argument("--title", help="page title (default: the title in cases.json)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.out):
        print(f"make_report: {a.out}: not a folder", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    try:
        target, n_plots, size = make_report(a.out, a.title)
    except InputError as e:
        print(f"make_report: {e}", file=sys.stderr)
        return 2
    print(f"make_report: wrote {target}: {n_plots} plots, {size / 1e6:.2f} MB, {time.monotonic() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
