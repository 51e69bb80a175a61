#!/usr/bin/python3
"""Bingham channel (cases/bingham_channel.toml): the velocity profile of the last frame against
the exact plane-Poiseuille solution of a Bingham fluid, driven by a body force F between plates
at z = 0 and H:
  sheared layers |z - H/2| > y0:  u = (rho F / (2 mu)) [ (H/2)^2 - (z - H/2)^2 ] - (tau_y/mu) (H/2 - |z - H/2|)
  plug |z - H/2| <= y0:           u = rho F (H/2 - y0)^2 / (2 mu),   y0 = tau_y / (rho F).
The steady profile is each particle's velocity and height averaged over the frames of the run's
last 0.3 s. Prints and writes to RUN_DIR/analysis/bingham.csv: its L-infinity error over the
particles divided by the peak (plug) speed (and the range over the single frames); the plug
speed; the plug half-width, measured as the half-width of the band moving within 1 % of the peak
of the centre speed, against the same measure of the exact profile, y0 + sqrt(2 mu 0.01 u_p/(rho F));
and the last frame's density spread (an ordered lattice keeps it near 0.02 %). Reads the
parameters from the run's resolved config.toml.

usage: tools/bingham.py RUN_DIR
"""
import csv
import os
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sedsph_io import frame_list, read_frame  # noqa: E402

BAND = 0.01  # the plug: the particles within this fraction of the peak of the centre speed
WINDOW = 0.3  # s: the steady profile is the mean over the frames of the run's last WINDOW seconds


def exact(z, H, rho, F, mu, tau_y):
    y0 = tau_y / (rho * F)
    d = np.abs(z - H / 2)
    sheared = rho * F / (2 * mu) * ((H / 2) ** 2 - d ** 2) - tau_y / mu * (H / 2 - d)
    plug = rho * F * (H / 2 - y0) ** 2 / (2 * mu)
    return np.where(d > y0, sheared, plug), plug


def plug_half_width(d, u, u_centre, peak):
    """Distance from the centre line at which the profile first drops BAND*peak below the centre
    speed, interpolated linearly between the particles (d sorted from the centre outwards)."""
    order = np.argsort(d)
    d, u = d[order], u[order]
    below = np.nonzero(u < u_centre - BAND * peak)[0]
    if len(below) == 0:
        return float(d[-1])
    k = below[0]
    if k == 0:
        return 0.0
    level = u_centre - BAND * peak
    return float(d[k - 1] + (d[k] - d[k - 1]) * (u[k - 1] - level) / (u[k - 1] - u[k]))


def particles(path, zmin):
    """z (from the lower plate), u and density of the fluid particles of a frame, ordered by id."""
    fr = read_frame(path)
    fluid = fr["phase"].ravel() >= 0  # boundary particles have phase -1
    order = np.argsort(fr["id"].ravel()[fluid])
    return (fr["points"][fluid, 1][order] - zmin, fr["velocity"][fluid, 0][order], fr["density"].ravel()[fluid][order])


def analyse(run_dir, window=WINDOW):
    with open(os.path.join(run_dir, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    ph = cfg["phase"][0]
    rho, mu, tau_y = ph["rho0"], ph["mu0"], ph["yield_stress"]
    F = cfg["physics"]["body_force"][0]
    zs = [w["points"][0][1] for w in cfg["wall"]]
    H, zmin = max(zs) - min(zs), min(zs)
    frames = frame_list(run_dir)
    t_end = frames[-1][0]
    # the steady profile: each particle's velocity and height averaged over the frames of the
    # last `window` seconds (the flow fluctuates by a fraction of a per cent of the peak)
    half = 0.5 * cfg["run"]["output_interval"]  # frame times are not exact multiples of it
    used = [(t, path) for t, path in frames if t >= t_end - window - half] or frames[-1:]
    per_frame, centre = [], []
    zsum = usum = None
    for t, path in used:
        z, u, dens = particles(path, zmin)
        ue, peak = exact(z, H, rho, F, mu, tau_y)
        per_frame.append(np.max(np.abs(u - ue)) / peak)
        centre.append(float(np.mean(u[np.abs(z - H / 2) < 0.1 * H])))
        zsum = z.copy() if zsum is None else zsum + z
        usum = u.copy() if usum is None else usum + u
    z, u = zsum / len(used), usum / len(used)
    ue, peak = exact(z, H, rho, F, mu, tau_y)
    err = np.max(np.abs(u - ue)) / peak
    u_c = float(np.mean(u[np.abs(z - H / 2) < 0.1 * H]))
    y0 = tau_y / (rho * F)
    width = plug_half_width(np.abs(z - H / 2), u, u_c, peak)
    width_exact = y0 + np.sqrt(2 * mu * BAND * peak / (rho * F))
    spread = float(np.max(np.abs(dens - np.mean(dens))) / rho)  # last frame: an ordered lattice keeps it tiny
    rows = [("time_from", used[0][0], "s"), ("time_to", t_end, "s"), ("frames_averaged", len(used), "-"),
            ("linf_error_over_peak", err, "-"),
            ("linf_error_over_peak_frames_min", min(per_frame), "-"), ("linf_error_over_peak_frames_max", max(per_frame), "-"),
            ("plug_speed", u_c, "m/s"), ("plug_speed_frames_min", min(centre), "m/s"), ("plug_speed_frames_max", max(centre), "m/s"),
            ("plug_speed_exact", peak, "m/s"), ("plug_half_width", width, "m"),
            ("plug_half_width_exact", width_exact, "m"), ("yield_half_width_y0", y0, "m"), ("dx", cfg["numerics"]["dx"], "m"),
            ("density_spread_last_frame", spread, "-")]
    os.makedirs(os.path.join(run_dir, "analysis"), exist_ok=True)
    tmp = os.path.join(run_dir, "analysis", "bingham.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "value", "unit"])
        w.writerows(rows)
    os.replace(tmp, os.path.join(run_dir, "analysis", "bingham.csv"))
    print(f"bingham channel {run_dir}, profile averaged over {len(used)} frames, t = {used[0][0]:.3f}-{t_end:.3f} s: "
          f"L-inf error / peak = {100 * err:.2f} % (single frames {100 * min(per_frame):.2f}-{100 * max(per_frame):.2f} %), "
          f"plug speed {100 * u_c:.3f} cm/s ({100 * min(centre):.3f}-{100 * max(centre):.3f}; exact {100 * peak:.3f}), "
          f"plug half-width {1e3 * width:.4f} mm (exact profile {1e3 * width_exact:.4f} mm; y0 = {1e3 * y0:.4f} mm), "
          f"density spread {100 * spread:.3f} %")
    return dict((k, v) for k, v, _ in rows)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    analyse(sys.argv[1])
