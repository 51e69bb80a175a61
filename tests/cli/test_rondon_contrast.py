#!/usr/bin/python3
"""The submerged collapse of Rondon et al. (2011) with the pore-pressure feedback at a coarse
dx = 0.004 m to 1.5 s, both columns (run side by side): the dense/loose contrast that a rheology
without packing memory cannot give (the paper's model gives the two alike: docs/VALIDATION.md).
Measured at 1.5 s: the loose column has run out about five times as far as the dense one. Checks:
the loose run-out (L - 6 cm) at least twice the dense one; the excess pore pressure at the base
under the column (SedFoam's probes at x = 2 and 3 cm) negative under the dense column and positive
under the loose one at every frame after the start. Usage: test_rondon_contrast.py SEDSPH SRC_DIR"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(sys.argv[2], "tools"))
from checks import check, finish  # noqa: E402
import rondon  # noqa: E402

SEDSPH, SRC = sys.argv[1], sys.argv[2]
DX = 0.004


def sets(height):
    e = DX / 2
    blocks = {"fluid.0.min": [e, e], "fluid.0.max": [0.06 + e, height + e],
              "fluid.1.min": [0.06 + e, e], "fluid.1.max": [0.25 - e, height + e],
              "fluid.2.min": [e, height + e], "fluid.2.max": [0.25 - e, 0.08 + e]}
    out = ["--set", f"numerics.dx={DX}", "--set", "run.end_time=1.5", "--set", "run.output_interval=0.125"]
    for k, v in blocks.items():
        out += ["--set", f"{k}=[{v[0]:.6g},{v[1]:.6g}]"]
    return out


with tempfile.TemporaryDirectory() as tmp:
    runs, procs = {}, {}
    for col, height in (("dense", 0.042), ("loose", 0.048)):
        runs[col] = os.path.join(tmp, col)
        case = os.path.join(SRC, "cases", f"rondon_{col}_pore_pressure.toml")
        procs[col] = subprocess.Popen([SEDSPH, "run", case, "--out", runs[col], "-q", "--threads", "1"] + sets(height),
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    result = {}
    for col, p in procs.items():
        out, _ = p.communicate(timeout=1200)
        check(f"the {col} column runs", p.returncode == 0, out)
        t, L, pe = rondon.computed(runs[col])
        result[col] = (t, L, pe)
        print(f"{col}: length {L[-1]:.1f} cm at {t[-1]:.2f} s; base pore pressure "
              f"{pe[1:].min():+.0f} .. {pe[1:].max():+.0f} Pa")
    dense, loose = result["dense"][1][-1] - rondon.L0_CM, result["loose"][1][-1] - rondon.L0_CM
    check(f"loose run-out {loose:.1f} cm >= 2 x dense {dense:.1f} cm", loose >= 2 * dense)
    check("excess pore pressure at the base < 0 under the dense column", (result["dense"][2][1:] < 0).all())
    check("excess pore pressure at the base > 0 under the loose column", (result["loose"][2][1:] > 0).all())

sys.exit(finish())
