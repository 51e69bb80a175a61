#!/usr/bin/python3
"""The dam break of Lobovsky et al. (2014), H = 300 mm: the pressure at the gauges P1, P3, P4 on
the downstream wall, computed against measured, in the paper's units t sqrt(g/H) and p/(rho g H).

  lobovsky.py run --sedsph BIN [--dx 0.01 0.005 0.0025] [--out DIR] [--threads N]
  lobovsky.py compare RUN [RUN ...] [--figure PNG] [--json OUT]

run: cases/lobovsky_dambreak.toml at each dx into DIR/dx_<dx> (the wall's particle line moved to
dx/2 behind the tank's faces, which stay at x = 0, 1.61 m and z = 0). compare, for each run
(finest last): the impact time at P1, the first sample at which p reaches 0.2 rho g H (the same
rule on the measured record, 2.43), against the issue's 3 %; at each gauge the mean absolute error
over t sqrt(g/H) in [2.6, 6] (the computed record interpolated linearly at the measured times;
dry rows read as p = 0), against 0.15, the mean error (the bias, without the noise), the noise
(the RMS of p less its 10 ms running mean over the same window); the peaks of both records up to
t sqrt(g/H) = 6."""
import os
import sys
import tomllib

import numpy as np

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(SRC, "tools"))
import sedsph_io  # noqa: E402

CASE = os.path.join(SRC, "cases", "lobovsky_dambreak.toml")
DATA = os.path.join(SRC, "data", "lobovsky2014_H300_{}.csv")
GAUGES = ("P1", "P3", "P4")
H, G, RHO = 0.3, 9.81, 1000.0
IMPACT = 0.2         # p / (rho g H) that marks the impact
WINDOW = (2.6, 6.0)  # t sqrt(g/H) of the mean error
ARRIVAL_TOL, MAE_TOL = 0.03, 0.15


def measured(name):
    d = sedsph_io.read_table(DATA.format(name))[1]
    return d[:, 0], d[:, 1]


def computed(run, name):
    """(t sqrt(g/H), p / (rho g H)) of a gauge; dry rows as 0 (no water on the sensor)."""
    d = sedsph_io.read_table(os.path.join(run, "gauges", name + ".csv"))[1]
    return d[:, 0] * np.sqrt(G / H), np.nan_to_num(d[:, 1], nan=0.0) / (RHO * G * H)


def noise(t, P, t0, t1):
    """RMS of p less its 10 ms running mean over t sqrt(g/H) in [t0, t1] (the acoustic ringing)."""
    ts = t / np.sqrt(G / H)  # s
    step = float(np.median(np.diff(ts)))
    n = max(1, int(round(0.010 / step)))
    mean = np.convolve(P, np.ones(n) / n, mode="same")
    inside = (t >= t0) & (t <= t1)
    return float(np.sqrt(np.mean((P[inside] - mean[inside]) ** 2)))


def impact_time(T, P):
    k = int(np.argmax(P >= IMPACT))
    return float(T[k]) if P[k] >= IMPACT else float("nan")


def run_cases(a):
    for dx in a.dx:
        e = dx / 2
        sedsph_io.run_at_dx(a, CASE, dx, [f"wall.0.points=[[{-e},0.6],[{-e},{-e}],[{1.61 + e},{-e}],[{1.61 + e},0.6]]"])


def compare(a):
    results, curves = [], []
    for run in a.runs:
        dx = tomllib.load(open(os.path.join(run, "config.toml"), "rb"))["numerics"]["dx"]
        r = {"run": run, "dx": dx, "gauges": {}}
        for name in GAUGES:
            tm, pm = measured(name)
            tc, pc = computed(run, name)
            inside = (tm >= WINDOW[0]) & (tm <= WINDOW[1])
            if tc[-1] < WINDOW[1]:
                sys.exit(f"{run}: the run ends at t sqrt(g/H) = {tc[-1]:.2f}, before {WINDOW[1]}")
            err = np.interp(tm[inside], tc, pc) - pm[inside]
            cut, mcut = tc <= WINDOW[1], tm <= WINDOW[1]  # (the peaks up to the window's end)
            g = {"mae": float(np.mean(np.abs(err))), "mae_ok": bool(np.mean(np.abs(err)) <= MAE_TOL),
                 "bias": float(np.mean(err)), "noise": noise(tc, pc, *WINDOW),
                 "peak": float(pc[cut].max()), "peak_at": float(tc[cut][np.argmax(pc[cut])]),
                 "measured_peak": float(pm[mcut].max()), "measured_peak_at": float(tm[mcut][np.argmax(pm[mcut])])}
            if name == "P1":
                g["impact"], g["measured_impact"] = impact_time(tc, pc), impact_time(tm, pm)
                g["impact_err"] = g["impact"] / g["measured_impact"] - 1
                g["impact_ok"] = bool(abs(g["impact_err"]) <= ARRIVAL_TOL)
            r["gauges"][name] = g
            curves.append((dx, name, tc, pc))
        p1 = r["gauges"]["P1"]
        print(f"dx = {dx:g} m: impact at P1 at {p1['impact']:.3f} against {p1['measured_impact']:.3f} "
              f"({100 * p1['impact_err']:+.1f} %, criterion 3 %: {'met' if p1['impact_ok'] else 'not met'})")
        for name, g in r["gauges"].items():
            print(f"  {name}: mean |error| over {WINDOW[0]}-{WINDOW[1]}: {g['mae']:.3f} rho g H (criterion "
                  f"{MAE_TOL}: {'met' if g['mae_ok'] else 'not met'}), mean error {g['bias']:+.3f}, noise {g['noise']:.3f}; peak {g['peak']:.2f} at {g['peak_at']:.2f}, "
                  f"measured {g['measured_peak']:.2f} at {g['measured_peak_at']:.2f}")
        results.append(r)
    if a.json:
        sedsph_io.write_results(a.json, impact_threshold=IMPACT, window=WINDOW, results=results)
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(len(GAUGES), 1, figsize=(8, 8.5), sharex=True)
        for ax, name in zip(axes, GAUGES):
            tm, pm = measured(name)
            ax.plot(tm, pm, "k.-", ms=3, lw=0.6, label="measured (Lobovsky et al. 2014)")
            for dx, n, tc, pc in curves:
                if n == name:
                    ax.plot(tc, pc, "-", lw=0.8, label=f"sedsph, dx = {1000 * dx:g} mm")
            ax.axvspan(*WINDOW, color="0.93", zorder=0)
            ax.set_ylabel(f"{name}: p / (ρ g H)")
            ax.set_ylim(-0.2, 3.0 if name != "P4" else 1.5)
        axes[0].legend(fontsize=7, ncol=2)
        axes[-1].set_xlabel("t √(g/H)")
        axes[-1].set_xlim(0, 6.5)
        fig.suptitle("Dam break on the downstream wall, H = 300 mm (shaded: the error's window)")
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print(f"figure: {a.figure}")


def main():
    ap, c = sedsph_io.resolution_cli(__doc__, [0.01, 0.005, 0.0025], "lobovsky")
    a = ap.parse_args()
    run_cases(a) if a.cmd == "run" else compare(a)


if __name__ == "__main__":
    main()
