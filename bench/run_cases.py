#!/usr/bin/python3
"""Whole-case benchmark: runs named cases with sedsph and prints, per case: particles, steps,
simulated time, wall time, ns per particle per step, ns per pair interaction, threads, peak
memory (bytes per particle) and the share of time in neighbour search, rate evaluation
(the force loops), integration and output (from the run's performance.json). Results also go to
a JSON file.

Usage: run_cases.py --sedsph BIN --json OUT [--threads 1 2] [--full] [--only NAME...]
Without --full the long comparison runs are cut short (their per-step figures are what is
compared); --full runs them to the issue's end times (DualSPHysics case: about 15 min)."""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CASES_DIR = os.path.join(HERE, "..", "cases")
BENCH = os.path.join(HERE, "cases")
# The Koshizuka-Oka case at L/40 with the repulsive walls and no density diffusion: a fixed
# set-up (the shipped case has pressure-extrapolated walls and Fourtakas diffusion).
L40 = ["numerics.dx=0.00365", "fluid.0.min=[0.001825,0.001825]", "fluid.0.max=[0.147825,0.293825]",
       'boundary.method="repulsive"', 'numerics.density_diffusion="none"']
SW10 = ["numerics.dx=0.01", "fluid.0.min=[0.005,0.005]", "fluid.0.max=[5.995,0.105]",
        "fluid.1.min=[0.005,0.105]", "fluid.1.max=[3.005,0.455]"]

# (name, case file, overrides, overrides when not --full)
CASES = [
    ("sphysics_case1", os.path.join(BENCH, "dambreak_sphysics_case1.toml"), [], []),
    ("dsph_val2d", os.path.join(BENCH, "dambreak_dsph_val2d.toml"), [], ["run.end_time=0.1"]),
    ("dambreak_koshizuka_L40", os.path.join(CASES_DIR, "dambreak_koshizuka.toml"), L40 + ["run.end_time=0.1"], []),
    ("granular_collapse", os.path.join(CASES_DIR, "granular_collapse.toml"), [], []),
    ("spinewine_dx0.01", os.path.join(CASES_DIR, "spinewine_dambreak.toml"), SW10, ["run.end_time=0.1"]),
    ("cost_water", os.path.join(BENCH, "cost_water.toml"), [], []),
    ("cost_sediment", os.path.join(BENCH, "cost_sediment.toml"), [], []),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sedsph", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--only", nargs="*", default=None)
    a = ap.parse_args()
    results = []
    hdr = (f"{'case':24} {'thr':>3} {'particles':>9} {'steps':>7} {'sim s':>6} {'wall s':>8} {'ns/p/step':>9} "
           f"{'ns/pair':>7} {'B/part':>6}  neighbours/rates/integration/output %")
    print(hdr)
    for name, case, sets, short in CASES:
        if a.only and name not in a.only:
            continue
        for th in a.threads:
            with tempfile.TemporaryDirectory() as tmp:
                cmd = [a.sedsph, "run", case, "--out", tmp + "/out", "-q", "--threads", str(th)]
                for s in sets + ([] if a.full else short):
                    cmd += ["--set", s]
                t0 = time.time()
                p = subprocess.run(cmd, capture_output=True, text=True)
                wall = time.time() - t0
                if p.returncode != 0:
                    print(p.stderr, file=sys.stderr)
                    sys.exit(1)
                perf = json.load(open(tmp + "/out/performance.json"))
                with open(tmp + "/out/series.csv") as f:
                    t_end = float(f.readlines()[-1].split(",")[0])
                n, steps = perf["particles"], perf["steps"]
                w = perf["wall_s"]
                shares = [round(100 * perf[k] / w, 1) for k in
                          ("neighbour_search_s", "rate_evaluation_s", "integration_s", "output_and_other_s")]
                r = {"case": name, "threads": th, "particles": n, "steps": steps, "simulated_s": round(t_end, 4),
                     "wall_s": round(wall, 2), "ns_per_particle_step": round(1e9 * w / (n * steps), 1),
                     "particle_steps_per_s": round(n * steps / w), "ns_per_pair": round(perf["ns_per_pair"], 2),
                     "pairs_per_evaluation": round(perf["pairs_per_evaluation"]),
                     "peak_rss_bytes_per_particle": round(perf["peak_rss_bytes_per_particle"]),
                     "time_share_percent": dict(zip(("neighbours", "rates", "integration", "output"), shares)),
                     "full": a.full}
                results.append(r)
                print(f"{name:24} {th:3d} {n:9d} {steps:7d} {t_end:6.3f} {wall:8.1f} {r['ns_per_particle_step']:9.0f} "
                      f"{r['ns_per_pair']:7.1f} {r['peak_rss_bytes_per_particle']:6d}  {shares}", flush=True)
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "?")
    commit = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    doc = {"measured_on": datetime.date.today().isoformat(), "commit": commit,
           "machine": f"{os.cpu_count()} vCPUs, {cpu}", "results": results}
    with open(a.json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    main()
