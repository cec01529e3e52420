"""The 3U CubeSat on WMM-2025 (examples/cubesat_wmm2025.yaml): design, simulate, plot, and the
field along its orbit from the field module, all from Python.

Usage: /usr/bin/python3 examples/python/cubesat.py OUT_DIR [--duration-s S]
Writes OUT_DIR/cubesat_*.png.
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
    ap.add_argument("--duration-s", type=float, default=None, help="shorter run than the scenario's 15 orbits")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)

    sc = magadcs.Scenario.from_file(HERE.parent / "cubesat_wmm2025.yaml")
    d = magadcs.design(sc)
    print(f"{sc.name}: equilibrium {d.equilibrium.offset_deg:.4g} deg from the body axes, "
          f"spectral radius {d.floquet.spectral_radius:.6g} ({d.verdict})")
    if a.duration_s:
        sc.duration_s = a.duration_s
    r = magadcs.simulate(sc)
    df = r.history_frame() if _has_pandas() else None
    h = r.history
    print(f"final error {r.summary['final_pointing_error_deg']:.4g} deg from the equilibrium, "
          f"peak moment {np.round(r.summary['peak_moment_Am2'], 6)} A m^2")

    # the field along one orbit, ECI, in one call (Kepler orbit, rotated by GMST)
    el = magadcs.orbit.to_elements(sc.r0_eci_m, sc.v0_eci_mps)
    k = magadcs.orbit.KeplerOrbit(el)
    t = np.linspace(0, k.period_s, 500)
    rr, _ = k.states(t)
    theta = sc.epoch.gmst_rad() + 7.2921158553e-5 * t
    B = magadcs.field.Model("wmm-2025").eci(rr, sc.epoch.decimal_year, theta) * 1e9

    fig, ax = plt.subplots(3, 1, figsize=(8, 8))
    x = h["t_s"] / 3600.0
    ax[0].plot(x, h["pointing_error_deg"], label="from the equilibrium")
    ax[0].plot(x, h["body_axes_error_deg"], label="body axes")
    ax[0].set_ylabel("error [deg]")
    ax[0].set_xlabel("time [h]")
    ax[0].legend()
    for j in range(1, 4):
        ax[1].plot(x, h[f"M{j}_Am2"], label=f"M{j}")
    ax[1].set_ylabel("moment [A m^2]")
    ax[1].set_xlabel("time [h]")
    ax[1].legend(ncol=3)
    for j, c in enumerate("xyz"):
        ax[2].plot(t / 60.0, B[:, j], label=f"B{c} ECI")
    ax[2].set_ylabel("field [nT]")
    ax[2].set_xlabel("time along one orbit [min]")
    ax[2].legend(ncol=3)
    fig.suptitle(sc.name)
    fig.tight_layout()
    fig.savefig(a.out / "cubesat_run.png", dpi=100)
    if df is not None:
        print(df[["t_s", "pointing_error_deg", "M1_Am2", "M2_Am2", "M3_Am2"]].tail(3).to_string(index=False))
    print(f"wrote {a.out}/cubesat_run.png")


def _has_pandas() -> bool:
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


main()
