#!/usr/bin/python3
"""Reference values for tests/control/test_periodic_riccati.cpp, computed by scipy, independently
of magadcs's solver (multiple shooting and doubling, src/control/periodic_riccati.cpp).

Usage:
  periodic_riccati_reference.py --care      reads {"A", "B", "Q", "R"} (JSON, stdin), writes
                                            {"P": the stabilising CARE solution} by
                                            scipy.linalg.solve_continuous_are
  periodic_riccati_reference.py --periodic  reads {"times": [...]} (JSON, stdin), writes
                                            {"P": [P(t) for t in times], ...} for the system below

The periodic system (period T = 2 pi s, A constant and unstable, B time-varying):
    A = [[0.1, 1], [-1, 0.05]],  B(t) = [[0.3 cos t], [1 + 0.5 sin 2t]],  Q = diag(1, 0.1),  R = 0.5
The periodic Riccati ODE  -P' = A^T P + P A - P B R^-1 B^T P + Q  is integrated backward in time
(forward in tau = t_end - t) from P = 0 by scipy.integrate.solve_ivp (DOP853, rtol 1e-12,
atol 1e-14 times the scale of P), one period at a time, until the value at the period's start
repeats to 1e-14 relative (the finite-horizon solution converges to the periodic stabilising one
at the rate of the closed-loop multipliers squared per period); one more period is then
integrated with dense output at the requested times, t in [0, T] (t taken modulo T).
"""
import json
import sys

import numpy as np
import scipy
import scipy.integrate as si
import scipy.linalg as sla

T = 2.0 * np.pi
A = np.array([[0.1, 1.0], [-1.0, 0.05]])
Q = np.diag([1.0, 0.1])
R = np.array([[0.5]])


def B(t):
    return np.array([[0.3 * np.cos(t)], [1.0 + 0.5 * np.sin(2.0 * t)]])


def rhs(tau, p):
    t = -tau  # only t modulo T matters
    P = p.reshape(2, 2)
    Bt = B(t)
    S = Bt @ np.linalg.solve(R, Bt.T)
    dP = A.T @ P + P @ A - P @ S @ P + Q  # dP/dtau = -dP/dt
    return (0.5 * (dP + dP.T)).ravel()


def period(P0, dense=False):
    sol = si.solve_ivp(rhs, (0.0, T), P0.ravel(), method="DOP853", rtol=1e-12, atol=1e-14 * max(1.0, np.abs(P0).max()),
                       dense_output=dense)
    if not sol.success:
        sys.exit("periodic_riccati_reference.py: solve_ivp failed: " + sol.message)
    return sol


def periodic(times):
    P = np.zeros((2, 2))
    change = np.inf
    periods = 0
    while change > 1e-14 and periods < 200:
        Pn = period(P).y[:, -1].reshape(2, 2)
        change = np.linalg.norm(Pn - P) / np.linalg.norm(Pn)
        P = Pn
        periods += 1
    sol = period(P, dense=True)
    out = []
    for t in times:
        tm = np.mod(t, T)
        tau = T - tm  # the period integrated starts at t = T (tau = 0) and ends at t = 0
        out.append(sol.sol(tau).reshape(2, 2).tolist())
    return {"P": out, "periods": periods, "last_change": change, "scipy": scipy.__version__}


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in ("--care", "--periodic"):
        sys.exit(__doc__)
    data = json.load(sys.stdin)
    if sys.argv[1] == "--care":
        S = sla.solve_continuous_are(*(np.array(data[k], dtype=float) for k in ("A", "B", "Q", "R")))
        json.dump({"P": (0.5 * (S + S.T)).tolist(), "scipy": scipy.__version__}, sys.stdout)
    else:
        json.dump(periodic(data["times"]), sys.stdout)


if __name__ == "__main__":
    main()
