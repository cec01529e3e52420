#!/usr/bin/python3
"""make_fixture.py OUT [--cases N] [--days D]: a synthetic output folder of `magadcs reproduce`.

Writes OUT/cases.json and the history CSVs it names, in the layout of docs/report.md and the
column header of write_history_csv (src/io/results.cpp). The four base cases: no control
(undamped libration, multipliers on the unit circle), LQR gravity-gradient stable (damped,
printed gain with entries off by more than 2 %), P-D without gravity-gradient stability (linear
converges, nonlinear diverges: disagrees with the thesis), and an inverted case with only a
nonlinear run, no printed gain, no multipliers and no LTI eigenvalues. --cases N repeats them
to N cases (for timing); the extra long-period moment history spans 12 days.
"""

import argparse
import json
import math
import os

import numpy as np

HEADER = ("t_s,q1_bo,q2_bo,q3_bo,q4_bo,roll_deg,pitch_deg,yaw_deg,"
          "w1_bo_radps,w2_bo_radps,w3_bo_radps,w1_bi_radps,w2_bi_radps,w3_bi_radps,"
          "B1_body_nT,B2_body_nT,B3_body_nT,B1_orbit_nT,B2_orbit_nT,B3_orbit_nT,"
          "M1_cmd_Am2,M2_cmd_Am2,M3_cmd_Am2,M1_Am2,M2_Am2,M3_Am2,"
          "g1_gg_Nm,g2_gg_Nm,g3_gg_Nm,g1_mag_Nm,g2_mag_Nm,g3_mag_Nm,pointing_error_deg").split(",")
PERIOD_S = 5553.0  # a 400 km circular orbit
N_ORBIT = 2 * math.pi / PERIOD_S
STEP_S = 10.0


def history(t, q123, moment, reverse_columns=False):
    """A full history table from small-angle q1..q3(t) (n,3) and M(t) (n,3)."""
    n = t.shape[0]
    q = np.empty((n, 4))
    q[:, :3] = q123
    q[:, 3] = np.sqrt(np.clip(1.0 - np.sum(q123 ** 2, axis=1), 0.0, None))
    euler = np.degrees(2.0 * q123)
    w_bo = np.gradient(2.0 * q123, t, axis=0)
    w_bi = w_bo + np.array([0.0, -N_ORBIT, 0.0])
    phase = N_ORBIT * t
    B_orbit = np.stack([25000 * np.cos(phase), 3000 * np.sin(0.07 * phase), -45000 * np.sin(phase)], axis=1)
    B_body = B_orbit + 2.0 * np.cross(q123, B_orbit)
    gg = 3 * N_ORBIT ** 2 * np.stack([0.9 * q123[:, 0], -0.4 * q123[:, 1], 0.1 * q123[:, 2]], axis=1)
    mag = np.cross(moment, B_body * 1e-9)
    err = np.degrees(2.0 * np.arcsin(np.clip(np.linalg.norm(q123, axis=1), 0.0, 1.0)))
    table = np.column_stack([t, q, euler, w_bo, w_bi, B_body, B_orbit, moment, moment, gg, mag, err])
    names = list(HEADER)
    if reverse_columns:  # the report must read columns by name, not position
        table, names = table[:, ::-1], names[::-1]
    return names, table


def write_csv(path, names, table):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        tcol = names.index("t_s")
        fmt = ["%.9g"] * len(names)
        fmt[tcol] = "%.6f"
        np.savetxt(f, table, fmt=fmt, delimiter=",")


def libration(t, amp, damp, freqs, phase=0.0, growth=0.0):
    cols = []
    for k in range(3):
        env = amp[k] * np.exp((-damp + growth) * t / PERIOD_S)
        cols.append(env * np.cos(freqs[k] * N_ORBIT * t + phase + k))
    return np.stack(cols, axis=1)


def moment_of(q123, t, gain):
    rate = np.gradient(q123, t, axis=0)
    m = -gain * (q123 + 400.0 * rate)
    return np.clip(m, -1.5, 1.5)


def summary(t, q123, m, settle_deg=1.0, wall=0.4):
    err = np.degrees(2.0 * np.linalg.norm(q123, axis=1))
    above = np.nonzero(err > settle_deg)[0]
    settling = None
    if above.size == 0:
        settling = 0.0
    elif above[-1] < len(t) - 1:
        settling = float(t[above[-1] + 1])
    norm = np.linalg.norm(m, axis=1)
    return {"final_error_deg": float(err[-1]), "settling_time_s": settling,
            "peak_moment_Am2": float(norm.max()), "rms_moment_Am2": float(np.sqrt(np.mean(norm ** 2))),
            "wall_time_s": wall}


def mults(rho, angles):
    out = []
    for a in angles:
        for s in (1, -1):
            z = rho * complex(math.cos(a), s * math.sin(a))
            out.append({"re": z.real, "im": z.imag, "abs": abs(z)})
    return out


def base_cases(t):
    K_lqr = [[0.412, 0.0, 0.031, 61.2, 0.0, 4.10], [0.0, 0.873, 0.0, 0.0, 95.7, 0.0],
             [0.027, 0.0, 0.385, 3.92, 0.0, 58.3]]
    K_lqr_printed = [[0.4105, 0.0, 0.03, 61.0, 0.0, 4.3], [0.0, 0.851, 0.0, 0.0, 95.9, 0.0],
                     [0.03, 0.0, 0.386, 3.90, 0.0, 58.1]]
    K_pd = [[0.2, 0, 0, 150.0, 0, 0], [0, 0.2, 0, 0, 150.0, 0], [0, 0, 0.2, 0, 0, 150.0]]
    zero = [[0.0] * 6 for _ in range(3)]
    lti = [{"re": -2.1e-4, "im": 1.9e-3}, {"re": -2.1e-4, "im": -1.9e-3}, {"re": -1.5e-4, "im": 1.1e-3},
           {"re": -1.5e-4, "im": -1.1e-3}, {"re": -3.0e-4, "im": 1.2e-3}, {"re": -3.0e-4, "im": -1.2e-3}]
    q_free = libration(t, (0.06, 0.09, 0.05), 0.0, (2.0, 1.732, 1.0))
    q_free_lin = libration(t, (0.06, 0.09, 0.05), 0.0, (2.0, 1.745, 1.0))
    q_lqr = libration(t, (0.04, 0.05, 0.03), 0.25, (1.9, 1.6, 1.1))
    q_lqr_lin = libration(t, (0.04, 0.05, 0.03), 0.27, (1.9, 1.6, 1.1))
    q_pd_lin = libration(t, (0.03, 0.04, 0.02), 0.2, (1.3, 1.1, 0.9))
    q_pd = np.clip(libration(t, (0.03, 0.04, 0.02), 0.0, (1.3, 1.1, 0.9), growth=0.08), -0.7, 0.7)
    q_inv = libration(t, (0.3, 0.2, 0.25), 0.35, (1.2, 0.8, 1.0))
    cases = [
        {"id": "6.2-none/thesis/w_bo_degps", "title": "No magnetic control, initial angle 14 deg (sec. 6.2)",
         "section": "6.2", "figures": "6.1", "conventions": "thesis", "rate_reading": "w_bo_degps",
         "controller": "none", "Q_diag": None, "K": zero, "K_printed": None, "K_rel_diff": None,
         "multipliers": mults(1.0, (0.9, 1.7, 2.4)), "spectral_radius": 1.0, "floquet_stable": False,
         "lti_eigenvalues": [{"re": 0.0, "im": s * w * N_ORBIT} for w in (2.0, 1.732, 1.0) for s in (1, -1)],
         "thesis_verdict": "linear and nonlinear oscillate, no damping",
         "verdict": {"ltv": "oscillates", "nonlinear": "oscillates"}, "agrees_with_thesis": True, "note": "",
         "_runs": {"nonlinear": (q_free, np.zeros_like(q_free)), "ltv": (q_free_lin, np.zeros_like(q_free)),
                   "lti": (q_free_lin, np.zeros_like(q_free))}},
        {"id": "6.3-lqr-gg/thesis/w_bo_degps", "title": "LQR, gravity-gradient stable (sec. 6.3.2)",
         "section": "6.3.2", "figures": "6.5-6.9", "conventions": "thesis", "rate_reading": "w_bo_degps",
         "controller": "lqr", "Q_diag": [1.0, 1.0, 1.0, 1e4, 1e4, 1e4], "K": K_lqr, "K_printed": K_lqr_printed,
         "K_rel_diff": [[abs(k - p) / abs(p) if abs(p) > 0.05 else None for k, p in zip(kr, pr)]
                        for kr, pr in zip(K_lqr, K_lqr_printed)],
         "multipliers": mults(0.55, (0.4, 1.3, 2.9)), "spectral_radius": 0.55, "floquet_stable": True,
         "lti_eigenvalues": lti, "thesis_verdict": "linear and nonlinear converge",
         "verdict": {"ltv": "converges", "nonlinear": "converges"}, "agrees_with_thesis": True,
         "note": "two gain entries differ from the printed ones by more than 2 %",
         "_runs": {"nonlinear": (q_lqr, moment_of(q_lqr, t, 8.0)), "ltv": (q_lqr_lin, moment_of(q_lqr_lin, t, 8.0)),
                   "lti": (q_lqr_lin * 0.98, moment_of(q_lqr_lin, t, 8.0))}},
        {"id": "6.4-pd-nongg/physical/w_bi_radps", "title": "P-D, not gravity-gradient stable (sec. 6.4.1)",
         "section": "6.4.1", "figures": "6.10-6.11", "conventions": "physical", "rate_reading": "w_bi_radps",
         "controller": "pd", "Q_diag": None, "K": K_pd, "K_printed": K_pd, "K_rel_diff": None,
         "multipliers": mults(0.93, (0.6, 1.1, 2.0)), "spectral_radius": 0.93, "floquet_stable": True,
         "lti_eigenvalues": lti, "thesis_verdict": "linear converges, nonlinear does not stabilise",
         "verdict": {"ltv": "converges", "nonlinear": "diverges"}, "agrees_with_thesis": False,
         "note": "the nonlinear run diverges where the thesis shows a bounded oscillation (fig. 6.11)",
         "_runs": {"nonlinear": (q_pd, moment_of(q_pd, t, 3.0)), "ltv": (q_pd_lin, moment_of(q_pd_lin, t, 3.0))}},
        {"id": "6.6-inverted/physical/w_bo_degps", "title": "Inverted spacecraft (sec. 6.6)",
         "section": "6.6", "figures": "6.26-6.27", "conventions": "physical", "rate_reading": "w_bo_degps",
         "controller": "lqr", "Q_diag": [1, 1, 1, 1e3, 1e3, 1e3], "K": K_lqr, "K_printed": None,
         "K_rel_diff": None, "multipliers": None, "spectral_radius": None, "floquet_stable": None,
         "lti_eigenvalues": None, "thesis_verdict": "nonlinear reaches the inverted attitude",
         "verdict": {"ltv": None, "nonlinear": "converges"}, "agrees_with_thesis": None, "note": None,
         "_runs": {"nonlinear": (q_inv, moment_of(q_inv, t, 5.0))}},
    ]
    return cases


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--cases", type=int, default=4)
    ap.add_argument("--days", type=float, default=0.5, help="length of each case's histories")
    ap.add_argument("--long-days", type=float, default=12.0, help="length of the long-moment history")
    a = ap.parse_args()
    t = np.arange(0.0, a.days * 86400.0 + STEP_S / 2, STEP_S)
    base = base_cases(t)
    cases = []
    for i in range(a.cases):
        c = json.loads(json.dumps({k: v for k, v in base[i % len(base)].items() if k != "_runs"}))
        runs_src = base[i % len(base)]["_runs"]
        if i >= len(base):
            c["id"] += f"#{i // len(base)}"
        slug = c["id"].replace("/", "_").replace("#", "_")
        c["runs"] = {}
        for name, (q123, m) in runs_src.items():
            rel = f"cases/{slug}/{name}.csv"
            names, table = history(t, q123, m, reverse_columns=(name == "lti"))
            write_csv(os.path.join(a.out, rel), names, table)
            c["runs"][name] = {"history": rel, "summary": summary(t, q123, m)}
        cases.append(c)
    # Long-period moment (figure 6.9): orbital oscillation modulated with a ~6 day period.
    tl = np.arange(0.0, a.long_days * 86400.0 + 30.0, 60.0)
    mod = 0.6 + 0.4 * np.cos(2 * math.pi * tl / (6 * 86400.0))
    ml = np.stack([0.05 * mod * np.sin(2 * N_ORBIT * tl), 0.08 * mod * np.cos(N_ORBIT * tl + 0.3),
                   0.04 * mod * np.sin(N_ORBIT * tl + 1.0)], axis=1)
    ql = 0.002 * np.stack([np.sin(N_ORBIT * tl), np.cos(N_ORBIT * tl), np.sin(2 * N_ORBIT * tl)], axis=1)
    names, table = history(tl, ql, ml)
    write_csv(os.path.join(a.out, "cases/long/nonlinear.csv"), names, table)
    doc = {"title": "magadcs: the thesis end to end (synthetic fixture)", "generated": "2026-01-01T12:00:00Z",
           "magadcs_version": "0.1.0", "command": f"magadcs reproduce -o {a.out}", "orbit_period_s": PERIOD_S,
           "cases": cases,
           "extra": {"long_moment": {"history": "cases/long/nonlinear.csv", "from_s": 86400.0,
                                     "title": "Magnetic moment over a long period, LQR gravity-gradient stable "
                                              "(figure 6.9)"}}}
    with open(os.path.join(a.out, "cases.json"), "w") as f:
        json.dump(doc, f, indent=1)
    print(f"make_fixture: {a.out}: {len(cases)} cases, {len(t)} samples each")


if __name__ == "__main__":
    main()
