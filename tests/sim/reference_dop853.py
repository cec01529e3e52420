#!/usr/bin/env python3
"""Independent reference for the nonlinear simulator: the same physics written separately
with numpy/scipy (Debian python3-scipy), integrated by solve_ivp's DOP853 at tight tolerance.

Model (SI): Hamilton quaternion q_ib (scalar first, body -> inertial, as scipy's Rotation),
body rate w relative to inertial in body axes, orbit r, v in ECI:
  dq/dt = 1/2 q (x) [0, w];  I dw/dt = tau - w x I w;  dr/dt = v;  dv/dt = -mu r / |r|^3
  tau = 3 mu/|r|^3 o3 x I o3 with o3 = C_bi (-r/|r|)  (gravity gradient; no magnetic torque)
Orbital frame rows: o3 = -r/|r|, o2 = -h/|h|, o1 = o2 x o3.
The initial attitude is given as the thesis's q_bo = [q1 q2 q3 q4] (scalar last), whose matrix
(reference -> body) is (q4^2 - q.q) 1 + 2 q q^T - 2 q4 [q]x; C_bi = C_bo C_oi.

stdin: JSON {inertia: 3x3, mu, r0, v0, q_bo0, w_bi0, times}
stdout: JSON {R_bo: [[9 numbers] per time], w_bi: [[3] per time]}
"""
import json
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation


def orbital_rows(r, v):
    o3 = -r / np.linalg.norm(r)
    h = np.cross(r, v)
    o2 = -h / np.linalg.norm(h)
    return np.array([np.cross(o2, o3), o2, o3])


def thesis_matrix(q):
    v = np.array(q[:3]); s = q[3]
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return (s * s - v @ v) * np.eye(3) + 2 * np.outer(v, v) - 2 * s * vx


def main():
    d = json.load(sys.stdin)
    I = np.array(d["inertia"]); Iinv = np.linalg.inv(I); mu = d["mu"]
    r0 = np.array(d["r0"]); v0 = np.array(d["v0"])
    q = np.array(d["q_bo0"]); q = q / np.linalg.norm(q)
    C_bi = thesis_matrix(q) @ orbital_rows(r0, v0)
    x, y, z, w = Rotation.from_matrix(C_bi.T).as_quat()  # scipy: scalar last, body -> inertial
    s0 = np.concatenate([[w, x, y, z], d["w_bi0"], r0, v0])

    def rhs(t, s):
        qh = s[0:4] / np.linalg.norm(s[0:4]); om = s[4:7]; r = s[7:10]; v = s[10:13]
        C_ib = Rotation.from_quat([qh[1], qh[2], qh[3], qh[0]]).as_matrix()
        rn = np.linalg.norm(r)
        o3b = C_ib.T @ (-r / rn)
        tau = 3 * mu / rn**3 * np.cross(o3b, I @ o3b)
        wd = Iinv @ (tau - np.cross(om, I @ om))
        a, b, c, e = qh
        qd = 0.5 * np.array([-b * om[0] - c * om[1] - e * om[2],
                             a * om[0] + c * om[2] - e * om[1],
                             a * om[1] + e * om[0] - b * om[2],
                             a * om[2] + b * om[1] - c * om[0]])
        return np.concatenate([qd, wd, v, -mu * r / rn**3])

    times = d["times"]
    sol = solve_ivp(rhs, (0.0, times[-1]), s0, method="DOP853", t_eval=times, rtol=1e-12, atol=1e-14)
    out = {"R_bo": [], "w_bi": []}
    for k in range(len(times)):
        s = sol.y[:, k]
        qh = s[0:4] / np.linalg.norm(s[0:4])
        C_bi = Rotation.from_quat([qh[1], qh[2], qh[3], qh[0]]).as_matrix().T
        R_bo = C_bi @ orbital_rows(s[7:10], s[10:13]).T
        out["R_bo"].append(R_bo.flatten().tolist())
        out["w_bi"].append(s[4:7].tolist())
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
