#!/usr/bin/python3
"""SPHysics2D's Case1 (bench/cases/dambreak_sphysics_case1.toml: its lattice, options and
repulsive walls) against SPHysics2D's own run of it, ../shared/data/sphysics2d_case1_front.csv
(the largest x of a fluid particle every 0.02 s to 0.68 s, single-precision positions).
Asserted: within 0.1 % up to 0.20 s, where the flow is not yet chaotic (SPHysics2D's own
single- and double-precision runs agree to 0.005 % there), and within 2 % at every time of the
file: after 0.3 s the tip's round-off sensitivity moves SPHysics2D's own front by up to 1.42 %
between its two precisions (docs/VALIDATION.md). Usage: test_sphysics2d_front.py SEDSPH SRC_DIR"""
import os
import subprocess
import sys
import tempfile

import numpy as np

SEDSPH, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tools"))
import sedsph_io  # noqa: E402
from checks import check, finish  # noqa: E402

data = os.path.join(SRC, "..", "shared", "data", "sphysics2d_case1_front.csv")
rows = [line for line in open(data) if not line.startswith("#")][1:]
ref = np.array([[float(x) for x in line.split(",")[:2]] for line in rows])

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "case1")
    p = subprocess.run([SEDSPH, "run", os.path.join(SRC, "bench", "cases", "dambreak_sphysics_case1.toml"),
                        "--out", out, "-q", "--set", "run.end_time=0.68"], capture_output=True, text=True,
                       timeout=900)
    check("the case runs", p.returncode == 0, p.stderr)
    if p.returncode == 0:
        early, late = 0.0, 0.0
        for t, path in sedsph_io.frame_list(out)[1:]:
            k = int(np.argmin(np.abs(ref[:, 0] - t)))
            if abs(ref[k, 0] - t) > 0.005:
                continue
            fr = sedsph_io.read_frame(path)
            front = fr["points"][fr["phase"].ravel() >= 0, 0].max()
            err = abs(front / ref[k, 1] - 1)
            print(f"t = {t:.3f} s: front {front:.4f} m, SPHysics2D {ref[k, 1]:.4f} m ({100 * err:.2f} %)")
            if t <= 0.2 + 1e-9:
                early = max(early, err)
            late = max(late, err)
        check(f"front within 0.1 % of SPHysics2D's to 0.20 s ({100 * early:.3f} %)", early <= 1e-3)
        check(f"front within 2 % of SPHysics2D's at every time to 0.68 s ({100 * late:.2f} %)", late <= 0.02)

sys.exit(finish())
