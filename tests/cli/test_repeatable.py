#!/usr/bin/python3
"""A run is a function of its input and its thread count: the same case run three times on two
threads gives the same series (wall time aside) and the same frames, byte for byte.
Usage: test_repeatable.py SEDSPH SRC_DIR

On two threads the per-particle loops and the pair loop hand their blocks to whichever thread is
free (core/stripe_dealer.hpp), so a block is swept by one thread in one run and by the other in
the next. The results must not depend on it: a block's body inlined at two call sites may be
contracted into FMAs differently in each (docs/DECISIONS.md, "one call site"). The case: Spinewine coarse (dx = 0.02 m, 5,158 particles:
two blocks of the short loops, one per thread, the implicit viscous update and the list-mode
force pass), the SPHysics2D dam break (the force pass in SIMD lanes) and the loose Rondon column
with the pore-pressure feedback (5,668 particles: its Darcy pass and update in parallel)."""
import os
import subprocess
import sys
import tempfile

from checks import check, finish  # noqa: E402

SEDSPH, SRC = sys.argv[1], sys.argv[2]
CASES = {
    "Spinewine dx = 0.02": (os.path.join(SRC, "cases", "spinewine_dambreak.toml"),
                            ["--set", "numerics.dx=0.02", "--set", "fluid.0.min=[0.01,0.01]",
                             "--set", "fluid.0.max=[5.99,0.11]", "--set", "fluid.1.min=[0.01,0.11]",
                             "--set", "fluid.1.max=[3.01,0.46]", "--set", "run.end_time=0.05",
                             "--set", "run.output_interval=0.005"]),
    "SPHysics2D dam break": (os.path.join(SRC, "bench", "cases", "dambreak_sphysics_case1.toml"),
                             ["--set", "run.end_time=0.05", "--set", "run.output_interval=0.005"]),
    "Rondon loose, pore pressure": (os.path.join(SRC, "cases", "rondon_loose_pore_pressure.toml"),
                                    ["--set", "run.end_time=0.02", "--set", "run.output_interval=0.002"]),
}
RUNS = 3


def outputs(d):
    series = [line.rsplit(",", 1)[0] for line in open(os.path.join(d, "series.csv"))]  # (wall time last)
    frames = {}
    for f in sorted(os.listdir(os.path.join(d, "frames"))):
        with open(os.path.join(d, "frames", f), "rb") as fh:
            frames[f] = fh.read()
    return series, frames


with tempfile.TemporaryDirectory() as tmp:
    for c, (label, (case, extra)) in enumerate(CASES.items()):
        results = []
        for k in range(RUNS):
            out = os.path.join(tmp, f"{c}_{k}")
            p = subprocess.run([SEDSPH, "run", case, "--out", out, "-q", "--threads", "2", *extra],
                               capture_output=True, text=True, timeout=600)
            if not check(f"{label}: run {k + 1} exits 0", p.returncode == 0, p.stdout + p.stderr):
                break
            results.append(outputs(out))
        if len(results) < RUNS:
            continue
        series0, frames0 = results[0]
        check(f"{label}: writes frames", len(frames0) >= 10, f"{len(frames0)} frames")
        for k, (series, frames) in enumerate(results[1:], start=2):
            check(f"{label}: run {k} has run 1's series", series == series0,
                  next((f"row {i}: {a} vs {b}" for i, (a, b) in enumerate(zip(series0, series)) if a != b),
                       f"{len(series0)} vs {len(series)} rows"))
            differ = [f for f in frames0 if frames.get(f) != frames0[f]]
            check(f"{label}: run {k} has run 1's frames, byte for byte", not differ and frames.keys() == frames0.keys(),
                  f"{len(differ)} of {len(frames0)} differ, the first {differ[:1]}")

sys.exit(finish())
