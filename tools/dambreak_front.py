#!/usr/bin/python3
"""Dam-break surge front against Koshizuka & Oka (1996): dambreak_front.py RUN_DIR [--L 0.146]
[--x0 X] [--data EXPERIMENT.csv] [--mps MPS.csv]

Reads front_x from RUN_DIR/series.csv and measures the front from the column's back face x0
(the wall's surface: by default the first fluid block's min x in RUN_DIR/config.toml, which
the walls' boundary particles hold at dx/2 from them), so z/L = (front_x - x0)/L is 1 at t = 0.
Interpolates it at the data's T = t sqrt(2g/L) and prints, against the experiment (the
criterion: mean absolute error <= 0.1) and against the authors' own MPS computation of the same
flow (data/koshizuka_oka_1996_mps_front.csv), the table and the mean absolute error. Writes
RUN_DIR/analysis/front_ko.csv and front_ko.png."""
import argparse
import math
import os
import sys
import tomllib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def read_data(path):
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    try:
        float(rows[0].split(",")[0])
    except ValueError:
        rows = rows[1:]
    return np.array([[float(v) for v in r.split(",")[:2]] for r in rows])


def compare(data, T, Z):
    inside = data[:, 0] <= T.max()
    model = np.interp(data[inside, 0], T, Z)
    err = model - data[inside, 1]
    return data[inside], model, float(np.mean(np.abs(err))), float(np.max(np.abs(err)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--L", type=float, default=0.146, help="column width (m)")
    ap.add_argument("--x0", type=float, default=None,
                    help="back face of the column (m); default: fluid block 0's min x in RUN_DIR/config.toml")
    ap.add_argument("--data", default=os.path.join(HERE, "..", "data", "koshizuka_oka_1996_dambreak_front.csv"))
    ap.add_argument("--mps", default=os.path.join(HERE, "..", "data", "koshizuka_oka_1996_mps_front.csv"))
    a = ap.parse_args()
    x0 = a.x0
    if x0 is None:
        with open(os.path.join(a.run_dir, "config.toml"), "rb") as f:
            x0 = float(tomllib.load(f)["fluid"][0]["min"][0])
    s = sedsph_io.read_series(a.run_dir)
    T = s["time"] * math.sqrt(2 * 9.81 / a.L)
    Z = (s["front_x"] - x0) / a.L
    exp_pts, exp_model, exp_mae, _ = compare(read_data(a.data), T, Z)
    mps_pts, mps_model, mps_mae, mps_max = compare(read_data(a.mps), T, Z)
    out = os.path.join(a.run_dir, "analysis")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "front_ko.csv"), "w") as f:
        f.write("reference,T,z_over_L_reference,z_over_L_sedsph\n")
        for name, pts, model in (("experiment", exp_pts, exp_model), ("mps", mps_pts, mps_model)):
            for (t, z), m in zip(pts, model):
                f.write(f"{name},{t:.4f},{z:.4f},{m:.4f}\n")
    print(f"front measured from x0 = {x0:.6g} m, L = {a.L} m")
    print("   T    experiment   sedsph")
    for (t, z), m in zip(exp_pts, exp_model):
        print(f"{t:5.2f}   {z:8.3f}   {m:8.3f}")
    print(f"mean absolute error in z/L against the experiment: {exp_mae:.3f} over {len(exp_pts)} points "
          "(criterion <= 0.1)")
    print(f"mean absolute error in z/L against the authors' MPS computation: {mps_mae:.3f} "
          f"(largest {mps_max:.3f}) over {len(mps_pts)} points")
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(T, Z, label="sedsph")
    ax.plot(mps_pts[:, 0], mps_pts[:, 1], "s", mfc="none", color="tab:gray", ms=4,
            label="Koshizuka & Oka, MPS computation")
    ax.plot(exp_pts[:, 0], exp_pts[:, 1], "ko", ms=4, label="Koshizuka & Oka, experiment")
    ax.set_xlabel("T = t sqrt(2g/L)")
    ax.set_ylabel("z/L (from the back wall)")
    ax.set_xlim(0, max(exp_pts[:, 0].max(), mps_pts[:, 0].max()) * 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "front_ko.png"), dpi=130)


if __name__ == "__main__":
    main()
