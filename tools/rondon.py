#!/usr/bin/python3
"""The submerged granular collapse of Rondon, Pouliquen & Aussillous (2011): the deposit's length
from the back wall against time, computed against measured.

  rondon.py compare [--dense RUN] [--loose RUN] [--data CSV] [--figure PNG] [--json OUT]
                    [--label TEXT] [--converge DX:DENSE_RUN:LOOSE_RUN ...]

The computed length at a time is the largest x of a profile bin (width dx, isolated particles
left out: the run's profiles/) that holds beads. The errors are taken at the measured times
within the run: mean and largest |computed - measured| in cm, and relative to the measured
run-out (the last measured length minus the initial 6 cm). Also, against the pore-pressure issue's
criteria: the final run-out (the length at the run's end minus 6 cm) within 20 % of the
measured one; the time at which the front first reaches 90 % of its final run-out within 30 %
of the measured time (the data interpolated); the loose/dense run-out ratio within 20 %; and,
with the pore-pressure feedback (profile column pe_base_*), the excess pore pressure at the base
under the column (the lowest particle of the bins at x = 2 and 3 cm, SedFoam's probes) up to
that time: its extreme, negative for the dense column, positive for the loose one. --converge
adds, for other resolutions, each column's final run-out, its 90 % time and the ratio."""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(SRC, "data", "rondon2011_submerged_collapse_front.csv")
L0_CM = 6.0
SERIES = {"dense": "dense_L6H4.2", "loose": "loose_L6H4.8"}


def measured(path, name):
    t, L = [], []
    for line in open(path):
        if line.startswith("#") or line.startswith("case"):
            continue
        case, ts, ls = line.strip().split(",")
        if case == name:
            t.append(float(ts))
            L.append(float(ls))
    return np.array(t), np.array(L)


PROBES_M = (0.02, 0.03)


def computed(run):
    """(t, deposit length in cm, excess pore pressure at the base at the probes in Pa or None)
    from the run's profiles."""
    out, pe = [], []
    for f in sorted(glob.glob(os.path.join(run, "profiles", "frame_*.csv"))):
        t, cols = sedsph_io.read_profile(f)
        top = next(k for k in cols if k.startswith("top_") and ("bed_" + k[4:]) in cols)
        x = cols["x"][np.isfinite(cols[top])]
        out.append((t, 100.0 * x.max() if len(x) else np.nan))
        col = "pe_base_" + top[4:]
        if col in cols:
            pe.append([cols[col][np.argmin(np.abs(cols["x"] - xp))] for xp in PROBES_M])
    return (np.array([o[0] for o in out]), np.array([o[1] for o in out]),
            np.array(pe) if pe else None)


def time_to_fraction(t, L, frac):
    """The first time at which L - L0 reaches frac of its last value (linear between samples)."""
    target = L0_CM + frac * (L[-1] - L0_CM)
    k = int(np.argmax(L >= target))
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (target - L[k - 1]) * (t[k] - t[k - 1]) / (L[k] - L[k - 1]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cmd", choices=["compare"])
    ap.add_argument("--dense")
    ap.add_argument("--loose")
    ap.add_argument("--data", default=DATA)
    ap.add_argument("--figure")
    ap.add_argument("--json")
    ap.add_argument("--label", default="sedsph", help="the model's name in the figure's legend")
    ap.add_argument("--converge", nargs="*", default=[], help="DX:DENSE_RUN:LOOSE_RUN")
    a = ap.parse_args()
    rows, curves = [], {}
    for col, run in (("dense", a.dense), ("loose", a.loose)):
        if not run:
            continue
        tm, Lm = measured(a.data, SERIES[col])
        tc, Lc, pe = computed(run)
        inside = tm <= tc[-1] + 1e-9
        err = np.interp(tm[inside], tc, Lc) - Lm[inside]
        runout = Lm[-1] - L0_CM
        r = {"column": col, "run": run, "until_s": float(tc[-1]), "points": int(inside.sum()),
             "mean_abs_cm": float(np.mean(np.abs(err))), "max_abs_cm": float(np.max(np.abs(err))),
             "measured_runout_cm": float(runout), "computed_length_end_cm": float(Lc[-1]),
             "measured_length_at_end_cm": float(np.interp(tc[-1], tm, Lm))}
        r["mean_rel"] = r["mean_abs_cm"] / runout
        r["max_rel"] = r["max_abs_cm"] / runout
        r["computed_runout_cm"] = float(Lc[-1] - L0_CM)
        r["runout_rel_err"] = r["computed_runout_cm"] / runout - 1
        r["t90_s"] = time_to_fraction(tc, Lc, 0.9)
        r["measured_t90_s"] = time_to_fraction(tm, Lm, 0.9)
        r["t90_rel_err"] = r["t90_s"] / r["measured_t90_s"] - 1
        if pe is not None:
            during = tc <= r["t90_s"] + 1e-9
            ext = pe[during].min() if col == "dense" else pe[during].max()
            r["pe_base_extreme_pa"] = float(ext)
            r["pe_sign_ok"] = bool(ext < 0 if col == "dense" else ext > 0)
        rows.append(r)
        curves[col] = (tm, Lm, tc, Lc, pe)
        print(f"{col}: to {r['until_s']:.2f} s at {r['points']} measured times: mean |error| {r['mean_abs_cm']:.2f} cm "
              f"({100 * r['mean_rel']:.0f} % of the measured run-out {runout:.1f} cm), largest {r['max_abs_cm']:.2f} cm "
              f"({100 * r['max_rel']:.0f} %); length at the run's end {r['computed_length_end_cm']:.1f} cm "
              f"(measured {r['measured_length_at_end_cm']:.1f} cm)")
        print(f"  final run-out {r['computed_runout_cm']:.1f} cm against {runout:.1f} cm ({100 * r['runout_rel_err']:+.0f} %, "
              f"criterion 20 %); 90 % of it at {r['t90_s']:.2f} s against {r['measured_t90_s']:.2f} s "
              f"({100 * r['t90_rel_err']:+.0f} %, criterion 30 %)"
              + (f"; excess pore pressure at the base up to then: {r['pe_base_extreme_pa']:+.0f} Pa "
                 f"({'the expected sign' if r['pe_sign_ok'] else 'the wrong sign'})" if pe is not None else ""))
    if len(rows) == 2:
        ratio = rows[1]["computed_runout_cm"] / rows[0]["computed_runout_cm"]
        mratio = rows[1]["measured_runout_cm"] / rows[0]["measured_runout_cm"]
        for r in rows:
            r["ratio_loose_dense"] = ratio
            r["measured_ratio_loose_dense"] = mratio
        print(f"loose/dense run-out ratio {ratio:.2f} against {mratio:.2f} ({100 * (ratio / mratio - 1):+.0f} %, "
              "criterion 20 %)")
    conv = []
    for spec in a.converge:
        dx, dense, loose = spec.split(":")
        c = {"dx": float(dx)}
        for col, run in (("dense", dense), ("loose", loose)):
            tc, Lc, _ = computed(run)
            c[col + "_runout_cm"] = float(Lc[-1] - L0_CM)
            c[col + "_t90_s"] = time_to_fraction(tc, Lc, 0.9)
            c[col + "_until_s"] = float(tc[-1])
        c["ratio_loose_dense"] = c["loose_runout_cm"] / c["dense_runout_cm"]
        conv.append(c)
        print(f"dx = {dx} m: run-out dense {c['dense_runout_cm']:.1f} cm (90 % at {c['dense_t90_s']:.2f} s), "
              f"loose {c['loose_runout_cm']:.1f} cm (90 % at {c['loose_t90_s']:.2f} s), ratio {c['ratio_loose_dense']:.2f}")
    if a.json:
        sedsph_io.write_results(a.json, results=rows, convergence=conv)
    if a.figure and curves:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        with_pe = any(c[4] is not None for c in curves.values())
        fig, axes = plt.subplots(1, 3 if with_pe else 2, figsize=(16 if with_pe else 11, 4.8))
        ax, bx = axes[0], axes[1]
        for col, c in (("dense", "tab:blue"), ("loose", "tab:red")):
            if col not in curves:
                continue
            tm, Lm, tc, Lc, pe = curves[col]
            ax.plot(tm, Lm, "o", color=c, label=f"{col}, measured (Rondon et al. 2011)")
            ax.plot(tc, Lc, "-", color=c, label=f"{col}, {a.label}")
            if pe is not None:
                for k, (xp, ls) in enumerate(zip(PROBES_M, ("-", "--"))):
                    axes[2].plot(tc, pe[:, k], ls, color=c, label=f"{col}, x = {100 * xp:.0f} cm")
            run = a.dense if col == "dense" else a.loose
            files = sorted(glob.glob(os.path.join(run, "profiles", "frame_*.csv")))
            for f, ls in ((files[0], ":"), (files[-1], "-")):
                t, cols = sedsph_io.read_profile(f)
                top = next(k for k in cols if k.startswith("top_") and ("bed_" + k[4:]) in cols)
                bx.plot(100 * cols["x"], 100 * cols[top], ls, color=c, label=f"{col}, t = {t:.2f} s")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("deposit length from the back wall (cm)")
        ax.set_title("Front")
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
        bx.set_xlabel("x (cm)")
        bx.set_ylabel("top of the beads (cm)")
        bx.set_title("Profiles: start and the run's end")
        bx.set_xlim(0, 25)
        bx.legend(fontsize=7)
        if with_pe:
            axes[2].axhline(0, color="k", lw=0.5)
            axes[2].set_xlabel("t (s)")
            axes[2].set_ylabel("excess pore pressure at the base (Pa)")
            axes[2].set_title("Pore pressure under the column")
            axes[2].legend(fontsize=7)
        fig.suptitle("Submerged granular collapse (Rondon et al. 2011)")
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print(f"figure: {a.figure}")


if __name__ == "__main__":
    main()
