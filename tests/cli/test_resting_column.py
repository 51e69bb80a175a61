#!/usr/bin/python3
"""A column at rest on repulsive walls (cases/resting_column.toml, boundary.repulsion =
"sphysics2d"): every particle of the bottom row stays within 0.25 dx of its start height at every
frame to 1 s, and no fluid particle gets below the floor's boundary particles. The guide's form
(boundary.repulsion = "guide") is run too and its lift printed, not asserted (docs/VALIDATION.md).
Usage: test_resting_column.py SEDSPH SRC_DIR"""
import os
import subprocess
import sys
import tempfile

SEDSPH, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tools"))
import wall_checks  # noqa: E402
from checks import check, finish  # noqa: E402

DX = 0.01


with tempfile.TemporaryDirectory() as tmp:
    case = os.path.join(SRC, "cases", "resting_column.toml")
    lifts = {}
    for form in ("sphysics2d", "guide"):
        out = os.path.join(tmp, form)
        p = subprocess.run([SEDSPH, "run", case, "--out", out, "-q", "--set", f'boundary.repulsion="{form}"'],
                           capture_output=True, text=True, timeout=600)
        check(f"{form}: the case runs", p.returncode == 0, p.stderr)
        if p.returncode == 0:
            lifts[form] = wall_checks.bottom_row_movement(out, DX)
            print(f"{form}: bottom row moved at most {lifts[form][0]:.3f} dx (mean {lifts[form][1]:.3f} dx); "
                  f"lowest fluid z {lifts[form][2]:.4f} m")
    if "sphysics2d" in lifts:
        worst, _, lowest = lifts["sphysics2d"]
        check(f"sphysics2d walls keep the bottom row within 0.25 dx ({worst:.3f} dx)", worst <= 0.25)
        check("no fluid particle below the floor's boundary particles", lowest > 0.0, f"{lowest}")

sys.exit(finish())
