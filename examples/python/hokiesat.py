"""HokieSat (thesis sec. 6.3.2): design the LQR, check it, simulate it and plot, from Python.

Usage: /usr/bin/python3 examples/python/hokiesat.py OUT_DIR [--duration-s S]
(with the build tree's module: PYTHONPATH=build/python). Writes OUT_DIR/hokiesat_*.png.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import magadcs  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=pathlib.Path, help="folder for the PNG files")
    ap.add_argument("--duration-s", type=float, default=None, help="shorter run than the scenario's 20 orbits")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)

    sc = magadcs.Scenario.from_file(HERE.parent / "thesis/6_3_gg_lqr.yaml")
    d = magadcs.design(sc)
    print(f"{sc.name}: K (eq. 5.42) =\n{np.array2string(d.K, precision=5)}")
    print(f"Floquet spectral radius {d.floquet.spectral_radius:.6g} ({d.verdict}); "
          f"over 5 orbits {d.floquet_5_orbits.spectral_radius:.6g}")

    if a.duration_s:
        sc.duration_s = a.duration_s
    r = magadcs.simulate(sc)
    h = r.history
    print(f"final pointing error {r.summary['final_pointing_error_deg']:.4g} deg, "
          f"settled at {r.summary['settling_time_s']} s, peak |M| {r.summary['peak_moment_norm_Am2']:.4g} A m^2")

    t_orb = h["t_s"] / d.period_s
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for k in range(1, 5):
        ax[0].plot(t_orb, h[f"q{k}_bo"], label=f"q{k}")
    ax[0].set_ylabel("q_bo")
    ax[0].legend(ncol=4)
    for k in range(1, 4):
        ax[1].plot(t_orb, h[f"M{k}_Am2"], label=f"M{k}")
    ax[1].set_ylabel("moment [A m^2]")
    ax[1].legend(ncol=3)
    ax[2].semilogy(t_orb, np.maximum(h["pointing_error_deg"], 1e-6))
    ax[2].set_ylabel("pointing error [deg]")
    ax[2].set_xlabel("time [orbits]")
    fig.suptitle(f"{sc.name}: nonlinear run")
    fig.tight_layout()
    fig.savefig(a.out / "hokiesat_history.png", dpi=100)

    fig, ax = plt.subplots(figsize=(5, 5))
    th = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(th), np.sin(th), "k--", lw=0.8)
    mu = d.floquet.multipliers
    ax.plot(mu.real, mu.imag, "o", label="1 orbit")
    ax.set_aspect("equal")
    ax.set_title("Floquet multipliers")
    ax.legend()
    fig.savefig(a.out / "hokiesat_floquet.png", dpi=100)
    print(f"wrote {a.out}/hokiesat_history.png, hokiesat_floquet.png")


main()
