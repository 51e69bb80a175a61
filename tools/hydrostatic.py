#!/usr/bin/python3
"""Hydrostatic tank (cases/hydrostatic_tank.toml): the pressure of each layer of fluid against
rho0 g (H - z), from the frames of a time window.

A layer is a lattice row (particles binned by round(z/dx)), placed at the mean height of its
particles; only particles more than 0.1 of the tank's width from the side walls count (the walls
disturb their neighbours). H is the mean height of the top layer plus dx/2. Each layer's pressure
and height are averaged over the frames with FROM <= t <= TO (the tank keeps sloshing slightly:
single frames carry its dynamic pressure). Prints every layer and the largest relative error
below the top three layers, and writes RUN_DIR/analysis/hydrostatic.csv.

With --moment it also prints, for the first and last frame of the window, the mean over the
interior particles of the kernel's second moment M_zz = -sum_j V_j z_ij dW/dz_i (cubic spline),
which is 1 for an exact gradient: the SPH pressure gradient of a linear field is M_zz times the
exact one, so a static column needs dP/dz = rho g / M_zz.

usage: tools/hydrostatic.py RUN_DIR [FROM TO] [--moment]   (default: the last second of the run)
"""
import csv
import os
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sedsph_io import frame_list, read_frame  # noqa: E402


def moment_zz(fr, h, mass, inner):
    """Mean M_zz of the particles `inner` (boolean mask) of a frame, cubic-spline kernel."""
    pts, rho = fr["points"], fr["density"].ravel()
    V = (fr["mass"].ravel() if "mass" in fr else mass) / rho  # (frames before the mass field: rho0 dx^2)
    sigma = 10.0 / (7.0 * np.pi * h * h)
    out = []
    for i in np.nonzero(inner)[0]:
        r = pts[i] - pts
        d = np.hypot(r[:, 0], r[:, 1])
        near = (d > 0) & (d < 2 * h)
        q = d[near] / h
        dw = sigma / h * np.where(q < 1, -3 * q + 2.25 * q * q, -0.75 * (2 - q) ** 2)
        out.append(-np.sum(V[near] * r[near, 1] ** 2 * dw / d[near]))
    return float(np.mean(out))


def analyse(run_dir, t_from=None, t_to=None, moment=False):
    with open(os.path.join(run_dir, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    dx = cfg["numerics"]["dx"]
    rho0 = cfg["phase"][0]["rho0"]
    g = -cfg["physics"]["gravity"][1]
    fluid_x = [b["min"][0] for b in cfg["fluid"]] + [b["max"][0] for b in cfg["fluid"]]
    x0, x1 = min(fluid_x), max(fluid_x)
    margin = 0.1 * (x1 - x0)
    frames = frame_list(run_dir)
    t_end = frames[-1][0]
    t_to = t_end if t_to is None else t_to
    t_from = t_to - 1.0 if t_from is None else t_from
    half = 0.5 * cfg["run"]["output_interval"]
    used = [(t, p) for t, p in frames if t_from - half <= t <= t_to + half]
    if not used:
        sys.exit(f"hydrostatic.py: no frame of {run_dir} between t = {t_from} and {t_to} s")
    layers = {}  # row -> [sum of mean pressures, sum of mean heights, frames]
    for _, path in used:
        fr = read_frame(path)
        fluid = fr["phase"].ravel() >= 0  # boundary particles have phase -1
        x, z = fr["points"][fluid, 0], fr["points"][fluid, 1]
        P = fr["pressure"].ravel()[fluid]
        inner = (x > x0 + margin) & (x < x1 - margin)
        rows = np.rint(z / dx).astype(int)
        for k in np.unique(rows[inner]):
            s = inner & (rows == k)
            acc = layers.setdefault(int(k), [0.0, 0.0, 0])
            acc[0] += float(P[s].mean())
            acc[1] += float(z[s].mean())
            acc[2] += 1
    ks = sorted(layers)
    top = ks[-1]
    H = layers[top][1] / layers[top][2] + 0.5 * dx
    rows_out, worst, worst_z = [], 0.0, None
    for k in reversed(ks):
        P = layers[k][0] / layers[k][2]
        z = layers[k][1] / layers[k][2]
        ref = rho0 * g * (H - z)
        err = P / ref - 1.0
        counted = k <= top - 3
        if counted and abs(err) > worst:
            worst, worst_z = abs(err), z
        rows_out.append((z, P, ref, err, counted))
    os.makedirs(os.path.join(run_dir, "analysis"), exist_ok=True)
    tmp = os.path.join(run_dir, "analysis", "hydrostatic.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["z_m", "pressure_pa", "rho0_g_H_minus_z_pa", "relative_error", "below_top_three"])
        w.writerows(rows_out)
    os.replace(tmp, os.path.join(run_dir, "analysis", "hydrostatic.csv"))
    for z, P, ref, err, counted in rows_out:
        print(f"  layer z = {z:.4f} m: P = {P:8.1f} Pa, rho0 g (H - z) = {ref:8.1f} Pa, {100 * err:+6.2f} %"
              f"{'' if counted else '  (top three)'}")
    if moment:
        h = cfg["numerics"]["h_factor"] * dx
        for t, path in (used[0], used[-1]):
            fr = read_frame(path)
            fluid = fr["phase"].ravel() >= 0
            x, z = fr["points"][:, 0], fr["points"][:, 1]
            inner = fluid & (x > x0 + margin) & (x < x1 - margin) & (z > 4 * h) & (z < H - 4 * h)
            print(f"  t = {t:.2f} s: mean M_zz of the interior particles = {moment_zz(fr, h, rho0 * dx * dx, inner):.4f}")
    print(f"hydrostatic tank {run_dir}, {len(used)} frames, t = {used[0][0]:.2f}-{used[-1][0]:.2f} s, H = {H:.4f} m: "
          f"largest error below the top three layers {100 * worst:.2f} % (at z = {worst_z:.4f} m)")
    return worst


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--moment"]
    if len(args) not in (1, 3):
        sys.exit(__doc__)
    analyse(args[0], *(float(a) for a in args[1:]), moment="--moment" in sys.argv)
