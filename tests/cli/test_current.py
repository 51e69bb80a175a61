#!/usr/bin/python3
"""A current held by physics.target_velocity: the plane Poiseuille channel of cases/poiseuille.toml
(plates 1 mm apart, periodic x, nu = 1e-6 m^2/s, 40 rows of particles) started from rest
with no force and a target mean velocity of 1e-5 m/s; the controller finds the force. At 3 s (three
viscous times, thirty controller times): the particles' mean x velocity within 1 % of the target;
the profile within 2 % of its peak of the exact one for the controller's force F,
u = F z (H - z)/(2 nu); F within 2 % of the force whose exact profile has that mean over the
particles' rows. A run stopped at 1.5 s and restarted ends bit for bit as the straight one (the
controller's state is checkpointed). The same channel over a fixed bed
(cases/channel_over_fixed_bed.toml: six rows of frozen sand for the bottom plate, the force on the
water only) at 3 s: the profile within 2 % of its peak of the exact one with the bed's top row as
the no-slip plane, and the bed where it started. Usage: test_current.py SEDSPH SRC_DIR"""
import csv
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np
from checks import check, finish  # noqa: E402

SEDSPH, SRC = sys.argv[1], sys.argv[2]
CASE = os.path.join(SRC, "cases", "poiseuille.toml")
TARGET, NU, H = 1e-5, 1e-6, 1e-3
SETS = ["--set", f"physics.target_velocity={TARGET}", "--set", "physics.body_force=[0.0,0.0]",
        "--set", "run.output_interval=0.5", "--set", "run.checkpoint_interval=0.5", "-q", "--threads", "1"]


def run(*args):
    p = subprocess.run([SEDSPH, "run", CASE, *SETS, *args], capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout + p.stderr


with tempfile.TemporaryDirectory() as tmp:
    straight = os.path.join(tmp, "straight")
    code, out = run("--out", straight, "--set", "run.end_time=3")
    check("the run", code == 0, out)
    rows = list(csv.DictReader(open(os.path.join(straight, "series.csv"))))
    F = float(rows[-1]["body_force_x"])
    m = meshio.read(os.path.join(straight, "frames", "frame_00006.vtu"))
    fluid = np.ravel(m.point_data["phase"]) >= 0
    z, u = m.points[fluid, 1], m.point_data["velocity"][fluid, 0]
    mean = float(np.mean(u))  # (equal masses)
    check(f"mean velocity {mean:.5e} within 1 % of the target {TARGET:.1e}", abs(mean / TARGET - 1) < 0.01)
    exact = F * z * (H - z) / (2 * NU)
    err = float(np.max(np.abs(u - exact)) / exact.max())
    check(f"profile within 2 % of the exact one for F = {F:.5e} m/s^2 (L-inf {100 * err:.3f} % of the peak)", err < 0.02)
    zk = np.unique(np.round(z, 9))
    F_star = 2 * NU * TARGET / np.mean(zk * (H - zk))
    check(f"F within 2 % of {F_star:.5e} (the exact force for that mean over the rows)", abs(F / F_star - 1) < 0.02)
    part = os.path.join(tmp, "part")
    run("--out", part, "--set", "run.end_time=1.5")
    code, out = run("--restart", part, "--set", "run.end_time=3")
    same = open(os.path.join(part, "frames", "frame_00006.vtu"), "rb").read() == \
        open(os.path.join(straight, "frames", "frame_00006.vtu"), "rb").read()
    check("restarted at 1.5 s: the frame at 3 s bit for bit the straight run's", code == 0 and same, out)

    bed_run = os.path.join(tmp, "bed")
    p = subprocess.run([SEDSPH, "run", os.path.join(SRC, "cases", "channel_over_fixed_bed.toml"), "--out", bed_run,
                        "--set", "run.end_time=3", "--set", "run.output_interval=3", "-q", "--threads", "1"],
                       capture_output=True, text=True, timeout=900)
    check("the fixed-bed run", p.returncode == 0, p.stdout + p.stderr)
    first = meshio.read(os.path.join(bed_run, "frames", "frame_00000.vtu"))
    last = meshio.read(os.path.join(bed_run, "frames", "frame_00001.vtu"))
    phase = np.ravel(last.point_data["phase"])
    water, sand = phase == 0, phase == 1
    z, u = last.points[water, 1], last.point_data["velocity"][water, 0]
    F_bed = 2.0e-4  # the case's physics.body_force
    exact = F_bed * z * (H - z) / (2 * NU)
    err = float(np.max(np.abs(u - exact)) / exact.max())
    check(f"over the fixed bed: profile within 2 % of the exact one (L-inf {100 * err:.3f} % of the peak)",
          err < 0.02)
    moved = float(np.max(np.abs(last.points[sand] - first.points[sand])))
    check(f"the bed stays where it started (largest displacement {moved:.1e} m)", moved == 0.0)

sys.exit(finish())
