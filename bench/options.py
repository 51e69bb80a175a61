#!/usr/bin/python3
"""What each option costs: the same binary on a base case with and without one option, run
alternately (interleaved rounds, the median ratio: this VM's speed drifts between runs, and a
ratio of back-to-back runs drifts far less). Writes a JSON results file that
tools/doc_tables.py turns into the options table of docs/PERFORMANCE.md.

  options.py --sedsph BIN --json OUT [--rounds 3] [--only LABEL ...]

Per option: the ratio of ns per particle per step (the cost of a step) and of wall time to the
same simulated time (the cost of a result: an option that changes the time step shows here)."""
import argparse
import datetime
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
WATER = os.path.join(HERE, "cases", "cost_water.toml")
SEDIMENT = os.path.join(HERE, "cases", "cost_sediment.toml")
COLLAPSE = os.path.join(HERE, "..", "cases", "granular_collapse.toml")
SPINEWINE = os.path.join(HERE, "..", "cases", "spinewine_dambreak.toml")

# (label, base case, base --set, variant case, variant --set, threads)
OPTIONS = [
    ("sediment (HBP, Mohr–Coulomb) instead of water", WATER, [], SEDIMENT, [], 1),
    ("SPS stress off (`numerics.sps=false`)", WATER, [], WATER, ["numerics.sps=false"], 1),
    ("SPS stress from the previous evaluation's gradient, no gradient pass (`numerics.velocity_gradient=\"lagged\"`)",
     WATER, [], WATER, ['numerics.velocity_gradient="lagged"'], 1),
    ("Wendland C2 kernel", WATER, [], WATER, ['numerics.kernel="wendland_c2"'], 1),
    ("dynamic walls", WATER, [], WATER, ['boundary.method="dynamic"'], 1),
    ("pressure-extrapolated walls", WATER, [], WATER, ['boundary.method="extrapolated"'], 1),
    ("Fourtakas density diffusion", WATER, [], WATER, ['numerics.density_diffusion="fourtakas"'], 1),
    ("Molteni density diffusion", WATER, [], WATER, ['numerics.density_diffusion="molteni"'], 1),
    ("artificial viscosity α = 0.1", WATER, [], WATER, ["numerics.artificial_viscosity=0.1"], 1),
    ("XSPH ε = 0.5", WATER, [], WATER, ["numerics.xsph=0.5"], 1),
    ("2 threads instead of 1 (water block)", WATER, [], WATER, [], 2),
    ("leapfrog instead of the symplectic step (`numerics.integrator`)", WATER, [], WATER,
     ['numerics.integrator="leapfrog"'], 1),
    # (at the cap 3000 Pa s: at the case's 3e5 the explicit step is 7 ns and the run impractical)
    ("explicit instead of implicit viscosity (granular collapse to 0.05 s, η_max = 3000 Pa·s)", COLLAPSE,
     ["run.end_time=0.05", "phase.0.eta_max=3000", "implicit.viscous_factor=16"],
     COLLAPSE, ["run.end_time=0.05", "phase.0.eta_max=3000", 'numerics.viscous_update="explicit"'], 1),
    ("Picard 1 and the current gradient instead of the case's speed options (Spinewine dx = 0.02 to 0.1 s)",
     SPINEWINE, ["numerics.dx=0.02", "fluid.0.min=[0.01,0.01]", "fluid.0.max=[5.99,0.11]", "fluid.1.min=[0.01,0.11]",
                 "fluid.1.max=[3.01,0.46]", "run.end_time=0.1"],
     SPINEWINE, ["numerics.dx=0.02", "fluid.0.min=[0.01,0.01]", "fluid.0.max=[5.99,0.11]", "fluid.1.min=[0.01,0.11]",
                 "fluid.1.max=[3.01,0.46]", "run.end_time=0.1", "implicit.picard=1",
                 'numerics.velocity_gradient="current"'], 1),
]


def run(binary, case, sets, threads, out):
    cmd = [binary, "run", case, "--out", out, "--force", "-q", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    ns = float(re.search(r"(\d+) ns per particle per step", p.stderr).group(1))
    wall = float(re.search(r"steps, ([0-9.]+) s wall", p.stderr).group(1))
    return ns, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sedsph", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--only", nargs="*")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, base, bsets, var, vsets, threads in OPTIONS:
            if a.only and label not in a.only:
                continue
            per_step, per_result = [], []
            for _ in range(a.rounds):
                ns0, w0 = run(a.sedsph, base, bsets, 1, os.path.join(tmp, "base"))
                ns1, w1 = run(a.sedsph, var, vsets, threads, os.path.join(tmp, "variant"))
                per_step.append(ns1 / ns0)
                per_result.append(w1 / w0)
            r = {"option": label, "per_step": round(statistics.median(per_step), 3),
                 "wall": round(statistics.median(per_result), 3), "rounds": a.rounds}
            rows.append(r)
            print(f"{label}: {r['per_step']:.3f}x per step, {r['wall']:.3f}x wall", flush=True)
    commit = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    doc = {"measured_on": datetime.date.today().isoformat(), "commit": commit, "results": rows}
    with open(a.json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, ensure_ascii=False)
        f.write("\n")
    os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
