"""Times magadcs's Python calls in-process, for bench/bench_python.cpp (docs/PERFORMANCE.md).

Usage: python_overhead.py field N REPEATS       the batch field call on N ECEF points
       python_overhead.py simulate FILE REPEATS  Scenario.from_file + simulate of FILE
Prints "<case> wall [s]: median X min Y" per call (time.perf_counter), after one untimed call.
The points are those of bench_python.cpp: seeded uniform directions at 6.6e6..7.2e6 m, made
here by the same formula from a shared linear congruential sequence, so both time the same input.
"""
import statistics
import sys
import time

import numpy as np

import magadcs


def lcg_points(n):
    # x_{k+1} = (6364136223846793005 x_k + 1442695040888963407) mod 2^64, top 53 bits / 2^53
    out = np.empty(4 * n)
    x = 15
    for k in range(4 * n):
        x = (6364136223846793005 * x + 1442695040888963407) % (1 << 64)
        out[k] = (x >> 11) / float(1 << 53)
    u = out.reshape(n, 4)
    z = 2.0 * u[:, 0] - 1.0
    phi = 2.0 * np.pi * u[:, 1]
    s = np.sqrt(1.0 - z * z)
    r = 6.6e6 + 0.6e6 * u[:, 2]
    return np.column_stack([r * s * np.cos(phi), r * s * np.sin(phi), r * z])


def timed(f, repeats):
    f()
    w = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        w.append(time.perf_counter() - t0)
    return statistics.median(w), min(w)


def main():
    case, arg, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if case == "field":
        r = lcg_points(int(arg))
        m = magadcs.field.Model("wmm-2025")
        med, lo = timed(lambda: m.ecef(r, 2026.5), repeats)
        B = m.ecef(r, 2026.5)
        print(f"field check: B0 {B[0, 0]!r} {B[0, 1]!r} {B[0, 2]!r}")
    else:
        med, lo = timed(lambda: magadcs.simulate(magadcs.Scenario.from_file(arg)), repeats)
    print(f"{case} wall [s]: median {med!r} min {lo!r}")


main()
