#!/usr/bin/python3
"""SPHysics2D's Case1 (bench/cases/dambreak_sphysics_case1.toml: its lattice, options and
repulsive walls) against SPHysics2D's own run of it, data/sphysics2d_case1_front.csv
(the largest x of a fluid particle every 0.02 s to 0.68 s, single-precision positions).
Asserted: within 0.1 % up to 0.20 s, where the front does not yet depend on round-off
(SPHysics2D's own single- and double-precision runs agree to 0.005 % there; the guide's walls
are 5 % off at 0.02 s). Later the surge's tip is sensitive to round-off (SPHysics2D's two
precisions differ by up to 1.42 %, and so does a change of the order of sums in sedsph): those
times are printed, not asserted (docs/VALIDATION.md). Usage: test_sphysics2d_front.py SEDSPH SRC_DIR"""
import os
import subprocess
import sys
import tempfile

SEDSPH, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tools"))
import wall_checks  # noqa: E402
from checks import check, finish  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "case1")
    p = subprocess.run([SEDSPH, "run", os.path.join(SRC, "bench", "cases", "dambreak_sphysics_case1.toml"),
                        "--out", out, "-q", "--set", "run.end_time=0.68"], capture_output=True, text=True,
                       timeout=900)
    check("the case runs", p.returncode == 0, p.stderr)
    if p.returncode == 0:
        early, late, curve = wall_checks.front_errors(out)
        for t, front, ref, err in curve:
            print(f"t = {t:.3f} s: front {front:.4f} m, SPHysics2D {ref:.4f} m ({100 * err:.2f} %)")
        check(f"front within 0.1 % of SPHysics2D's to 0.20 s ({100 * early:.3f} %)", early <= 1e-3)
        print(f"largest difference to 0.68 s: {100 * late:.2f} % (printed, not asserted)")

sys.exit(finish())
