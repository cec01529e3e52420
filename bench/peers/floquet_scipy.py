#!/usr/bin/python3
"""The Floquet check and the Nelder-Mead optimisation of Q in numpy/scipy: the peer of
bench/bench_control.cpp (docs/PERFORMANCE.md, section "Floquet analysis and Q optimisation").

Input (written by bench_control): PREFIX.txt holds, whitespace-separated,
  N h  F (36, row-major)  G_bar (18, row-major)  R (9)  q0 (6)
and PREFIX.bin the 2N+1 samples of G(t) at the RK4 nodes t0 + k h/2 (each 6 x 3, row-major,
float64), the same samples magadcs's SampledInput holds.

Monodromy (thesis eq. 5.46-5.48): classical RK4 with the same step on X' = (F - G(t) K) X. For a
linear system one RK4 step is X <- P_j X with P_j = I + h/6 (K1 + 2 K2 + 2 K3 + K4) evaluated at
X = I, so the N step matrices are formed at once with batched matmul and multiplied in a
balanced tree (log2 N batched levels): the same method as a step loop, written the way numpy is
fast. The plain loop is timed once too ("rk4loop").
Optimisation (sec. 5.2.4): K = R^-1 G_bar^T S from scipy.linalg.solve_continuous_are, cost
sum |mu_i|^2, scipy.optimize.minimize(method='Nelder-Mead') over log(q) from log(q0) with the
initial simplex log(q0) + 0.5 e_i, xatol 1e-4, fatol 1e-10, maxfev 2000 (magadcs's options);
an infeasible Q costs 1e6.

Output lines: "<label> wall [s]: runs n median t" and "<label> value: ..." for the checks.
"""
import sys
import time

import numpy as np
import scipy.linalg as sla
import scipy.optimize as so


def load(prefix):
    with open(prefix + ".txt") as f:
        head = np.array(f.read().split(), dtype=float)
    N = int(head[0])
    h = head[1]
    o = 2
    F = head[o:o + 36].reshape(6, 6); o += 36
    Gbar = head[o:o + 18].reshape(6, 3); o += 18
    R = head[o:o + 9].reshape(3, 3); o += 9
    q0 = head[o:o + 6]
    G = np.fromfile(prefix + ".bin", dtype=np.float64).reshape(2 * N + 1, 6, 3)
    return N, h, F, Gbar, R, q0, G


def step_matrices(F, G, K, h):
    A = F[None, :, :] - G @ K            # A at every node
    A0, Ah, A1 = A[0:-1:2], A[1::2], A[2::2]
    k1 = A0
    k2 = Ah + 0.5 * h * (Ah @ k1)
    k3 = Ah + 0.5 * h * (Ah @ k2)
    k4 = A1 + h * (A1 @ k3)
    return np.eye(6)[None] + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def tree_product(P):
    # P[N-1] @ ... @ P[1] @ P[0]
    while P.shape[0] > 1:
        if P.shape[0] % 2:
            last = P[-1:]
            P = np.concatenate([P[1:-1:2] @ P[0:-1:2], last], axis=0)
        else:
            P = P[1::2] @ P[0::2]
    return P[0]


def monodromy(F, G, K, h):
    return tree_product(step_matrices(F, G, K, h))


def monodromy_loop(F, G, K, h):
    N = (G.shape[0] - 1) // 2
    X = np.eye(6)
    for j in range(N):
        A0 = F - G[2 * j] @ K
        Ah = F - G[2 * j + 1] @ K
        A1 = F - G[2 * j + 2] @ K
        k1 = A0 @ X
        k2 = Ah @ (X + 0.5 * h * k1)
        k3 = Ah @ (X + 0.5 * h * k2)
        k4 = A1 @ (X + h * k3)
        X = X + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return X


def lqr(F, Gbar, q, R):
    S = sla.solve_continuous_are(F, Gbar, np.diag(q), R)
    return np.linalg.solve(R, Gbar.T @ S)


def timed(label, fn, runs):
    ts = []
    out = None
    for _ in range(runs):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    print("%s wall [s]: runs %d median %.9g" % (label, runs, float(np.median(ts))), flush=True)
    return out


def main():
    prefix = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    N, h, F, Gbar, R, q0, G = load(prefix)
    K0 = lqr(F, Gbar, q0, R)
    X = timed("monodromy", lambda: monodromy(F, G, K0, h), runs)
    rho0 = max(abs(np.linalg.eigvals(X)))
    print("monodromy value: rho0 %.17g steps %d" % (rho0, N))
    Xl = timed("rk4loop", lambda: monodromy_loop(F, G, K0, h), 1)
    print("rk4loop value: rel diff to tree %.3e" % (np.linalg.norm(Xl - X) / np.linalg.norm(X)))

    count = [0]

    def cost(p):
        count[0] += 1
        try:
            K = lqr(F, Gbar, np.exp(p), R)
        except (np.linalg.LinAlgError, ValueError):
            return 1e6
        mu = np.linalg.eigvals(monodromy(F, G, K, h))
        return float(np.sum(np.abs(mu) ** 2))

    p0 = np.log(q0)
    simplex = np.vstack([p0] + [p0 + 0.5 * np.eye(6)[i] for i in range(6)])

    def optimise():
        count[0] = 0
        return so.minimize(cost, p0, method="Nelder-Mead",
                           options=dict(xatol=1e-4, fatol=1e-10, maxfev=2000, initial_simplex=simplex))

    res = timed("neldermead", optimise, 1)
    evaluations = count[0]
    print("neldermead value: cost0 %.12g cost %.12g evaluations %d q %s" %
          (cost(p0), res.fun, evaluations, " ".join("%.6g" % v for v in np.exp(res.x))))


if __name__ == "__main__":
    main()
