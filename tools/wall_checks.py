#!/usr/bin/python3
"""The repulsive walls' two checks on a run (docs/VALIDATION.md, "Repulsive walls against
SPHysics2D"), shared by tools/validate.py and the CTests:

  wall_checks.py front RUN       SPHysics2D's Case1: the front against SPHysics2D's own run
  wall_checks.py rest RUN DX     a column at rest: how far its bottom row moved"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sedsph_io  # noqa: E402

SPH_DATA = os.path.join(HERE, "..", "data", "sphysics2d_case1_front.csv")


def reference_front(path=SPH_DATA):
    """SPHysics2D's front: rows of (t, largest x of a fluid particle)."""
    rows = [line for line in open(path) if not line.startswith("#")][1:]
    return np.array([[float(x) for x in line.split(",")[:2]] for line in rows])


def front_errors(run, until=0.2, path=SPH_DATA):
    """Largest relative difference of the run's front (largest x of a fluid particle, per frame)
    from SPHysics2D's at the frames within 5 ms of its times: up to `until`, and over all; with
    the run's (t, front) curve."""
    ref = reference_front(path)
    early, every, curve = 0.0, 0.0, []
    for t, frame in sedsph_io.frame_list(run)[1:]:
        k = int(np.argmin(np.abs(ref[:, 0] - t)))
        if abs(ref[k, 0] - t) > 0.005:
            continue
        fr = sedsph_io.read_frame(frame)
        front = fr["points"][fr["phase"].ravel() >= 0, 0].max()
        err = abs(front / ref[k, 1] - 1)
        curve.append((t, front, ref[k, 1], err))
        every = max(every, err)
        if t <= until + 1e-9:
            early = max(early, err)
    return early, every, np.array(curve)


def bottom_row_movement(run, dx):
    """Over every frame: the largest |z - z0| of the start's bottom row (dx), the largest of the
    row's mean, and the lowest height of any fluid particle (m)."""
    frames = sedsph_io.frame_list(run)
    f0 = sedsph_io.read_frame(frames[0][1])
    fluid0 = f0["phase"].ravel() >= 0
    z0 = f0["points"][:, 1]
    zmin = z0[fluid0].min()
    bottom = f0["id"].ravel()[fluid0 & (z0 < zmin + 1e-9)]
    worst, mean, lowest = 0.0, 0.0, np.inf
    for _, frame in frames:
        fr = sedsph_io.read_frame(frame)
        dz = np.abs(fr["points"][np.isin(fr["id"].ravel(), bottom), 1] - zmin) / dx
        worst, mean = max(worst, dz.max()), max(mean, dz.mean())
        lowest = min(lowest, fr["points"][fr["phase"].ravel() >= 0, 1].min())
    return worst, mean, lowest


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "front":
        early, every, curve = front_errors(sys.argv[2])
        for t, f, r, e in curve:
            print(f"t = {t:.3f} s: front {f:.4f} m, SPHysics2D {r:.4f} m ({100 * e:.2f} %)")
        print(f"largest difference {100 * early:.3f} % to 0.20 s, {100 * every:.2f} % over all")
    elif len(sys.argv) == 4 and sys.argv[1] == "rest":
        worst, mean, lowest = bottom_row_movement(sys.argv[2], float(sys.argv[3]))
        print(f"bottom row moved at most {worst:.3f} dx (mean {mean:.3f} dx); lowest fluid z {lowest:.4f} m")
    else:
        sys.exit(__doc__)
