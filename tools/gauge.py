#!/usr/bin/python3
"""A gauge of a run (gauges/NAME.csv) against a measured time series: the errors and a figure.

  gauge.py compare GAUGE_CSV MEASURED_CSV [--column pressure] [--measured-column NAME]
                   [--from T0] [--to T1] [--figure PNG]

MEASURED_CSV: lines starting with '#' are comments; a header row; time (s) in the first column,
the quantity in --measured-column (default: the same name as --column, else the second column),
in the gauge's SI units. The computed series is interpolated linearly at the measured times that
it covers (dry rows left out); printed: the mean absolute, RMS and largest error, and both
series' peaks, over [T0, T1]."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402


def read(path, column=None):
    head, d = sedsph_io.read_table(path)
    k = head.index(column) if column in head else 1
    ok = np.isfinite(d[:, k])  # (dry rows left out)
    return d[ok, 0], d[ok, k], head[k]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cmd", choices=["compare"])
    ap.add_argument("gauge")
    ap.add_argument("measured")
    ap.add_argument("--column", default="pressure")
    ap.add_argument("--measured-column")
    ap.add_argument("--from", dest="t0", type=float, default=-np.inf)
    ap.add_argument("--to", dest="t1", type=float, default=np.inf)
    ap.add_argument("--figure")
    a = ap.parse_args()
    tc, vc, name = read(a.gauge, a.column)
    if name != a.column:
        sys.exit(f"{a.gauge} has no column {a.column}")
    tm, vm, mname = read(a.measured, a.measured_column or a.column)
    inside = (tm >= max(a.t0, tc.min())) & (tm <= min(a.t1, tc.max()))
    if not inside.any():
        sys.exit("the computed series covers none of the measured times in the range")
    err = np.interp(tm[inside], tc, vc) - vm[inside]
    sel = (tc >= a.t0) & (tc <= a.t1)
    print(f"{a.column} at {inside.sum()} measured times in [{tm[inside].min():.4g}, {tm[inside].max():.4g}] s: "
          f"mean |error| {np.mean(np.abs(err)):.4g}, RMS {np.sqrt(np.mean(err ** 2)):.4g}, largest {np.max(np.abs(err)):.4g}; "
          f"peak computed {vc[sel].max():.4g}, measured {vm[inside].max():.4g}")
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(tm, vm, "k.", ms=3, label=f"measured ({mname})")
        ax.plot(tc, vc, "-", label=f"sedsph ({a.column})")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(a.column)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print(f"figure: {a.figure}")


if __name__ == "__main__":
    main()
