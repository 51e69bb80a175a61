#!/usr/bin/python3
"""Whole-case benchmark: runs named cases with sedsph and prints, per case, particles, steps,
simulated time, wall time, ns per particle per step, threads and peak memory (bytes per
particle). Results also go to a JSON file. Usage: run_cases.py --sedsph BIN --json OUT [--threads 1 2]"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = [
    ("dambreak_koshizuka (L/40)", os.path.join(HERE, "..", "cases", "dambreak_koshizuka.toml"),
     ["numerics.dx=0.00365", "fluid.0.min=[0.001825,0.001825]", "fluid.0.max=[0.147825,0.293825]", "run.end_time=0.1"]),
    ("granular_collapse (dx 0.002, to 2 t*)", os.path.join(HERE, "..", "cases", "granular_collapse.toml"),
     ["run.end_time=0.1138"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sedsph", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    a = ap.parse_args()
    results = []
    for name, case, sets in CASES:
        for th in a.threads:
            with tempfile.TemporaryDirectory() as tmp:
                cmd = [a.sedsph, "run", case, "--out", tmp + "/out", "-q", "--threads", str(th)]
                for s in sets:
                    cmd += ["--set", s]
                t0 = time.time()
                p = subprocess.run(cmd, capture_output=True, text=True)
                wall = time.time() - t0
                peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
                if p.returncode != 0:
                    print(p.stderr, file=sys.stderr)
                    sys.exit(1)
                with open(tmp + "/out/series.csv") as f:
                    last = f.readlines()[-1].split(",")
                t_end, steps = float(last[0]), int(last[1])
                n = int(last[-5]) + int(last[-4])
                r = {"case": name, "threads": th, "particles": n, "steps": steps, "simulated_s": t_end,
                     "wall_s": round(wall, 2), "ns_per_particle_step": round(1e9 * wall / (n * steps), 1),
                     "particle_steps_per_s": round(n * steps / wall), "peak_rss_bytes_per_particle_upper_bound":
                     round(peak_kb * 1024 / n)}
                results.append(r)
                print(json.dumps(r))
    with open(a.json, "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
