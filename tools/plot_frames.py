#!/usr/bin/python3
"""Scatter plots of particle frames coloured by a field: plot_frames.py RUN_DIR [--times t1 t2 ...]
[--field speed] [--out FILE.png]. Boundary particles are drawn grey."""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sedsph_io  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("run_dir")
    ap.add_argument("--times", type=float, nargs="*", help="times to show (nearest frame); default: 4 spread")
    ap.add_argument("--field", default="speed")
    ap.add_argument("--out", default=None)
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    a = ap.parse_args()
    frames = sedsph_io.frame_list(a.run_dir)
    times = np.array([t for t, _ in frames])
    want = a.times if a.times else list(np.linspace(times[0], times[-1], 4))
    picks = [frames[int(np.argmin(abs(times - t)))] for t in want]
    # each panel shaped like the domain (as drawn: the limits if given, else the first frame)
    pts0 = sedsph_io.read_frame(picks[0][1])["points"]
    xr = a.xlim or (pts0[:, 0].min(), pts0[:, 0].max())
    zr = a.ylim or (pts0[:, 1].min(), pts0[:, 1].max())
    aspect = max(zr[1] - zr[0], 1e-12) / max(xr[1] - xr[0], 1e-12)
    height = float(np.clip(8.0 * aspect, 2.2, 5.0))
    width = float(np.clip(height / aspect + 2.0, 4.0, 10.0))
    fig, axes = plt.subplots(len(picks), 1, figsize=(width, height * len(picks)), squeeze=False)
    for ax, (t, path) in zip(axes[:, 0], picks):
        f = sedsph_io.read_frame(path)
        pts, ph = f["points"], f["phase"].ravel()
        b = ph < 0
        ax.scatter(pts[b, 0], pts[b, 1], s=1, c="0.6")
        sc = ax.scatter(pts[~b, 0], pts[~b, 1], s=2, c=np.ravel(f[a.field])[~b], cmap="viridis")
        fig.colorbar(sc, ax=ax, label=a.field)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.3f} s")
        if a.xlim: ax.set_xlim(a.xlim)
        if a.ylim: ax.set_ylim(a.ylim)
        ax.set_xlabel("x (m)"); ax.set_ylabel("z (m)")
    fig.tight_layout()
    out = a.out or os.path.join(a.run_dir, "frames.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
