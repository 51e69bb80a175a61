#!/usr/bin/python3
"""Columns of a run's CSV file against time: series.csv, forces.csv or a gauge's file.

  plot_csv.py FILE COLUMN [COLUMN ...] [--out PNG] [--from T0] [--to T1]

Prints each column's mean and range over [T0, T1] ("dry" rows left out); --out draws them."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("columns", nargs="+")
    ap.add_argument("--out")
    ap.add_argument("--from", dest="t0", type=float, default=-np.inf)
    ap.add_argument("--to", dest="t1", type=float, default=np.inf)
    a = ap.parse_args()
    head, d = sedsph_io.read_table(a.file)
    missing = [c for c in a.columns if c not in head]
    if missing:
        sys.exit(f"{a.file} has no column {', '.join(missing)} (it has: {', '.join(head)})")
    t = d[:, 0]
    sel = (t >= a.t0) & (t <= a.t1)
    for c in a.columns:
        v = d[sel, head.index(c)]
        v = v[np.isfinite(v)]
        print(f"{c}: mean {v.mean():.6g}, min {v.min():.6g}, max {v.max():.6g} over {sel.sum()} rows")
    if a.out:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 3.2))
        for c in a.columns:
            ax.plot(t[sel], d[sel, head.index(c)], lw=0.8, label=c)
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.out, dpi=110)
        print(f"figure: {a.out}")


if __name__ == "__main__":
    main()
