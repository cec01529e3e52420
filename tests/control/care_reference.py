#!/usr/bin/python3
"""Reference solutions of the continuous algebraic Riccati equation for tests/control/test_riccati.cpp.

    A^T S + S A - S B R^-1 B^T S + Q = 0   (thesis eq. 5.43 in steady state)

solved by scipy.linalg.solve_continuous_are (ordered QZ on the balanced Hamiltonian pencil),
an implementation independent of SLICOT's SB02OD that magadcs calls.

Usage:
  care_reference.py --random      writes the random test systems with their solutions (JSON, stdout)
  care_reference.py --solve       reads {"systems": [{"name", "A", "B", "Q", "R"}, ...]} from stdin,
                                  writes the same list with "S" added (JSON, stdout)

In --solve mode "S" is scipy's solution refined by Newton's method with the residual in extended
precision (refine_extended below): scipy's ordered QZ on the unbalanced thesis-scale F (a unit
block beside 1e-6 entries) can leave a relative residual of 1e-10 or more, i.e. an S good to
rather less than the C++ tests' 1e-8 could resolve. Also written: "S_scipy" (unrefined),
"scipy_residual_rel" (its residual, float64), "residual_rel" (the refined S's, 40 digits),
"scipy_vs_refined" (||S_scipy - S||_F / ||S||_F), "refine_steps", "condition" (of S).

The random systems are generated deterministically (numpy's PCG64, fixed seed), so every run
writes the same set. Each is checked to be stabilisable and detectable (PBH test on the modes of
A with Re >= 0) and well enough conditioned that two backward-stable solvers must agree far
inside the C++ test's 1e-8 relative tolerance (estimated CARE condition number times machine
epsilon below 1e-11); a draw that fails is replaced by the next one.
"""
import json
import sys

import mpmath
import numpy as np
import scipy
import scipy.linalg as sla

EPS = np.finfo(float).eps


def pbh_margin(A, M, rows):
    """Smallest sigma_min of [A - lambda I, M] (rows=False) or [A - lambda I; M] (rows=True)
    over the eigenvalues lambda of A with Re >= 0, relative to the size of the blocks."""
    n = A.shape[0]
    scale = np.linalg.norm(A) + np.linalg.norm(M)
    worst = np.inf
    for lam in np.linalg.eigvals(A):
        if lam.real < 0.0:
            continue
        blk = np.vstack([A - lam * np.eye(n), M]) if rows else np.hstack([A - lam * np.eye(n), M])
        worst = min(worst, np.linalg.svd(blk, compute_uv=False)[-1] / scale)
    return worst


def care_condition(A, B, Q, R, S):
    """First-order relative condition number of the CARE (the Lyapunov operator of the closed
    loop, Kronecker form): || L^-1 || (||Q|| + ||A|| ||S|| * 2 + ||S G S||) / ||S||."""
    n = A.shape[0]
    G = B @ np.linalg.solve(R, B.T)
    Acl = A - G @ S
    L = np.kron(np.eye(n), Acl.T) + np.kron(Acl.T, np.eye(n))
    sep = np.linalg.svd(L, compute_uv=False)[-1]
    num = np.linalg.norm(Q) + 2 * np.linalg.norm(A) * np.linalg.norm(S) + np.linalg.norm(S @ G @ S)
    return num / (sep * np.linalg.norm(S))


def residual_rel(A, B, Q, R, S):
    G = B @ np.linalg.solve(R, B.T)
    res = A.T @ S + S @ A - S @ G @ S + Q
    den = np.linalg.norm(A.T @ S) + np.linalg.norm(S @ A) + np.linalg.norm(S @ G @ S) + np.linalg.norm(Q)
    return np.linalg.norm(res) / den


def solve(A, B, Q, R):
    S = sla.solve_continuous_are(A, B, Q, R)
    return 0.5 * (S + S.T)


def refine_extended(A, B, Q, R, S, dps=40, max_steps=6):
    """Newton (Kleinman) refinement of S in correction form: the residual
    Res = A^T S + S A - S G S + Q is computed with mpmath at `dps` digits from the float64 data
    taken exactly (and S kept at that precision), the correction D of (A - G S)^T D + D (A - G S)
    = -Res is solved in float64 (scipy's Bartels-Stewart), S <- S + D. Mixed-precision iterative
    refinement: each step multiplies the error by about cond(Lyapunov) eps < 1, down to the
    precision of the residual, so S ends correct to its float64 rounding (the final round-off,
    1.1e-16 relative) unless the CARE is so ill-conditioned that no float64 method could do better.
    Returns S (float64, symmetrised), the relative residual of that float64 S at `dps` digits,
    and the steps taken."""
    mpmath.mp.dps = dps
    n = A.shape[0]
    mA, mB, mQ, mR = (mpmath.matrix(M.tolist()) for M in (A, B, Q, R))
    mG = mB * mpmath.inverse(mR) * mB.T
    mS = mpmath.matrix(S.tolist())

    def residual(mS):
        AtS = mA.T * mS
        SGS = mS * mG * mS
        res = AtS + AtS.T - SGS + mQ
        den = 2 * mpmath.mnorm(AtS, "f") + mpmath.mnorm(SGS, "f") + mpmath.mnorm(mQ, "f")
        return res, mpmath.mnorm(res, "f") / den

    res, rel = residual(mS)
    G = np.array((mG).tolist(), dtype=float)
    steps = 0
    while steps < max_steps and rel > mpmath.mpf(10) ** (-(dps - 5)):
        Sf = np.array(mS.tolist(), dtype=float)
        Acl = A - G @ Sf
        D = sla.solve_continuous_lyapunov(Acl.T, -np.array(res.tolist(), dtype=float))
        D = 0.5 * (D + D.T)
        mS_new = mS + mpmath.matrix(D.tolist())
        res_new, rel_new = residual(mS_new)
        if not rel_new < rel:
            break
        mS, res, rel = mS_new, res_new, rel_new
        steps += 1
        if np.linalg.norm(D) <= 1e-3 * EPS * np.linalg.norm(Sf):
            break  # the correction no longer shows in float64
    Sf = np.array(mS.tolist(), dtype=float)
    Sf = 0.5 * (Sf + Sf.T)
    return Sf, float(residual(mpmath.matrix(Sf.tolist()))[1]), steps


def random_system(rng, n, m, p):
    """A with some unstable modes, B generic (controllable), Q = C^T C with C p x n (rank p,
    rank-deficient when p < n, observable for a generic C), R symmetric positive definite."""
    A = rng.standard_normal((n, n)) + rng.uniform(-0.5, 0.5) * np.eye(n)
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    D = rng.standard_normal((m, m))
    R = D.T @ D + 0.5 * np.eye(m)
    return A, B, C, 0.5 * (R + R.T)


def ill_scale(rng, A, B, C, R, ill):
    """The same system in badly scaled coordinates: x = T x', T = diag(10^[-ill, ill]) (A -> T^-1 A T,
    B -> T^-1 B, C -> C T) and R scaled by 10^[-ill, ill]; stabilisability and detectability are
    unchanged, the conditioning of the numbers is not."""
    t = 10.0 ** rng.uniform(-ill, ill, A.shape[0])
    return (A * t[None, :]) / t[:, None], B / t[:, None], C * t[None, :], R * 10.0 ** rng.uniform(-ill, ill)


def random_set():
    rng = np.random.default_rng(20010504)  # fixed seed: the same set on every run
    out = []
    rejected = {"pbh": 0, "cond": 0}
    while len(out) < 60:
        i = len(out)
        n = 2 + i % 11  # sizes 2..12
        kind = i % 4  # 0: m < n, Q full rank; 1: m < n, Q rank-deficient; 2: m = n; 3: ill-scaled
        m = n if kind == 2 else max(1, (n * (1 + i % 3)) // 4)
        p = max(1, n // 3) if kind == 1 else n
        A, B, C, R = random_system(rng, n, m, p)
        if pbh_margin(A, B, rows=False) < 1e-6 or pbh_margin(A, C, rows=True) < 1e-6:
            rejected["pbh"] += 1
            continue
        if kind == 3:
            A, B, C, R = ill_scale(rng, A, B, C, R, 2.0)
        Q = C.T @ C
        Q = 0.5 * (Q + Q.T)
        S = solve(A, B, Q, R)
        cl = np.linalg.eigvals(A - B @ np.linalg.solve(R, B.T @ S))
        cond = care_condition(A, B, Q, R, S)
        if cl.real.max() >= 0 or cond * EPS > 1e-10:
            rejected["cond"] += 1
            continue
        out.append({"name": f"random_{i:02d}_n{n}_m{m}_{['full', 'rankQ', 'square', 'illscaled'][kind]}",
                    "A": A.tolist(), "B": B.tolist(), "Q": Q.tolist(), "R": R.tolist(), "S": S.tolist(),
                    "scipy_residual_rel": residual_rel(A, B, Q, R, S), "condition": cond})
    print(f"care_reference.py: {len(out)} systems, rejected draws: {rejected}", file=sys.stderr)
    return out


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in ("--random", "--solve"):
        sys.exit(__doc__)
    if sys.argv[1] == "--random":
        systems = random_set()
    else:
        systems = json.load(sys.stdin)["systems"]
        for s in systems:
            A, B, Q, R = (np.array(s[k], dtype=float) for k in ("A", "B", "Q", "R"))
            S0 = solve(A, B, Q, R)
            S, rel, steps = refine_extended(A, B, Q, R, S0)
            s["S"] = S.tolist()
            s["S_scipy"] = S0.tolist()
            s["scipy_residual_rel"] = residual_rel(A, B, Q, R, S0)
            s["residual_rel"] = rel
            s["scipy_vs_refined"] = float(np.linalg.norm(S0 - S) / np.linalg.norm(S))
            s["refine_steps"] = steps
            s["condition"] = care_condition(A, B, Q, R, S)
    json.dump({"scipy": scipy.__version__, "systems": systems}, sys.stdout)


if __name__ == "__main__":
    main()
