#!/usr/bin/python3
"""Granular column collapse analysis: analyze_collapse.py RUN_DIR [--l0 0.053 --h0 0.0318]

Writes, in RUN_DIR/analysis/: front.csv (t, x_f), profiles.csv (x, h at t*, 2t*, 3t*, final),
summary.csv (run-out, final height, front stop time, each with the reference range), and the
figures collapse_profiles.png and collapse_front.png. Prints the headline numbers."""
import argparse
import glob
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--l0", type=float, default=0.053, help="initial column length (m)")
    ap.add_argument("--h0", type=float, default=0.0318, help="initial column height (m)")
    ap.add_argument("--dx", type=float, default=None, help="particle spacing (default: from config.toml)")
    ap.add_argument("--friction", type=float, default=22.0, help="friction angle (deg) for Kerswell's curve")
    a = ap.parse_args()
    run = a.run_dir
    out = os.path.join(run, "analysis")
    os.makedirs(out, exist_ok=True)
    dx = a.dx
    if dx is None:
        import tomllib
        with open(os.path.join(run, "config.toml"), "rb") as f:
            dx = tomllib.load(f)["numerics"]["dx"]
    g = 9.81
    tstar = np.sqrt(a.h0 / g)
    aspect = a.h0 / a.l0

    s = sedsph_io.read_series(run)
    t, xf = s["time"], s["front_x"]
    np.savetxt(os.path.join(out, "front.csv"), np.c_[t, xf], delimiter=",", header="t_s,x_front_m", comments="")
    L_inf = xf[-1]
    # the front stops when it last moved by more than dx/2 before reaching its final position
    moving = np.nonzero(np.abs(L_inf - xf) > 0.5 * dx)[0]
    t_stop = t[moving[-1] + 1] if len(moving) and moving[-1] + 1 < len(t) else float("nan")

    profiles = sorted(glob.glob(os.path.join(run, "profiles", "frame_*.csv")))
    prof = [sedsph_io.read_profile(p) for p in profiles]
    times = np.array([p[0] for p in prof])
    key = [k for k in prof[0][1] if k.startswith("top_")][0]
    final_t, final = prof[-1]
    H_inf = np.nanmax(final[key])
    # motionless region at the back wall: fraction of the final deposit's particles slower than 1 mm/s
    frames = sedsph_io.frame_list(run)
    fr = sedsph_io.read_frame(frames[-1][1])
    ph = fr["phase"].ravel()
    speed = np.ravel(fr["speed"])[ph >= 0]
    xs = fr["points"][ph >= 0, 0]
    back = xs < 0.5 * a.l0
    still_back = float(np.mean(speed[back] < 1e-3)) if back.any() else float("nan")

    runout = (L_inf - a.l0) / a.l0
    runout4 = (np.interp(4 * tstar, t, xf) - a.l0) / a.l0  # at the end of the flow in the literature
    rows = [
        ("runout_normalised_at_4tstar", runout4, 1.2 * aspect, 1.8 * aspect, "(x_f(4 t*) - l0)/l0"),
        ("runout_normalised", runout, 1.2 * aspect, 1.8 * aspect, "(L_inf - l0)/l0; Lube 1.2a .. Lajeunesse 1.8a"),
        ("L_inf_m", L_inf, a.l0 * (1 + 1.2 * aspect), a.l0 * (1 + 1.8 * aspect), "final front from the back wall"),
        ("H_inf_over_h0", H_inf / a.h0, 0.95, 1.05, "a < 0.7 keeps its height"),
        ("t_stop_over_tstar", t_stop / tstar, 2.5, 4.0, "front stops 2.5-3 t* after release (+0.7 t* gate)"),
        ("still_fraction_back_half", still_back, float("nan"), float("nan"), "share of the back half slower than 1 mm/s"),
        ("end_time_over_tstar", t[-1] / tstar, float("nan"), float("nan"), "when the run ended"),
    ]
    with open(os.path.join(out, "summary.csv"), "w") as f:
        f.write("quantity,value,reference_low,reference_high,note\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]:.5g},{r[2]:.5g},{r[3]:.5g},{r[4]}\n")

    # profiles at t*, 2t*, 3t* and the final deposit
    fig, ax = plt.subplots(figsize=(8, 3.2))
    cols = []
    for k, lab in [(1, "t*"), (2, "2t*"), (3, "3t*")]:
        j = int(np.argmin(np.abs(times - k * tstar)))
        x = prof[j][1]["x"]
        ax.plot(x / a.l0, prof[j][1][key] / a.h0, label=f"{lab} (t = {times[j]:.3f} s)")
        cols.append(prof[j][1][key])
    ax.plot(final["x"] / a.l0, final[key] / a.h0, "k-", lw=2, label=f"final (t = {final_t:.3f} s)")
    ax.axvline(1 + 1.2 * aspect, color="0.5", ls=":", label="run-out, Lube (1.2a)")
    ax.axvline(1 + 1.8 * aspect, color="0.5", ls="--", label="run-out, Lajeunesse (1.8a)")
    ax.set_xlabel("x / l0"); ax.set_ylabel("h / h0"); ax.set_xlim(0, 3); ax.set_ylim(0, 1.2)
    ax.legend(fontsize=7); ax.set_title(f"Granular column collapse, a = {aspect:.2f}, dx = {dx} m")
    fig.tight_layout(); fig.savefig(os.path.join(out, "collapse_profiles.png"), dpi=120)
    np.savetxt(os.path.join(out, "profiles.csv"), np.c_[final["x"], cols[0], cols[1], cols[2], final[key]],
               delimiter=",", header="x_m,h_tstar,h_2tstar,h_3tstar,h_final", comments="")

    # front position against the reference curves (Kerswell 2005 shape, published run-out band)
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(t / tstar, (xf - a.l0) / a.h0, "b-", label="sedsph")
    mu = np.tan(np.radians(a.friction))
    tk = np.linspace(0, 2 / mu, 100)
    ax.plot(tk + 0.7, 2 * (tk - mu * tk ** 2 / 4), "g--", label="Kerswell (2005), tan 22°, shifted by the gate's 0.7 t*")
    ax.axhspan(1.2 * aspect * a.l0 / a.h0, 1.8 * aspect * a.l0 / a.h0, color="orange", alpha=0.2,
               label="published final run-out (1.2a..1.8a)")
    ax.axvspan(2.5, 4.0, color="0.8", alpha=0.4, label="front stops (2.5..4 t*)")
    ax.set_xlabel("t / t*"); ax.set_ylabel("(x_f - l0) / h0"); ax.legend(fontsize=7)
    fig.tight_layout(); fig.savefig(os.path.join(out, "collapse_front.png"), dpi=120)

    print(f"granular collapse ({run}): run-out (L_inf - l0)/l0 = {runout:.3f} = {runout / aspect:.2f} a "
          f"(published 1.2a..1.8a = {1.2 * aspect:.2f}..{1.8 * aspect:.2f}); at 4 t*: {runout4:.3f} = "
          f"{runout4 / aspect:.2f} a; L_inf = {L_inf * 1000:.1f} mm; "
          f"H_inf/h0 = {H_inf / a.h0:.3f}; front stops at {t_stop / tstar:.2f} t*; run ended at {t[-1] / tstar:.2f} t*; "
          f"still fraction of the back half {still_back:.2f}")
    print(f"figures: {out}/collapse_profiles.png, {out}/collapse_front.png; numbers: {out}/summary.csv")


if __name__ == "__main__":
    main()
