#!/usr/bin/python3
"""Time a window of a run from its checkpoint: interleaved restarts of copies of one run directory.

A whole run's 1- and 2-thread times, taken minutes apart, compare badly on a machine whose speed
drifts (docs/PERFORMANCE.md); short windows restarted from the same checkpoint, alternated and
repeated, compare the same state of the flow in the same minutes.

  bench/windows.py CASE RUN_DIR END_TIME BIN[:THREADS] [BIN[:THREADS] ...] [--rounds K] [--pin CPU]

RUN_DIR is a run of CASE whose newest checkpoint starts the window (a run with run.end_time set
to the window's start ends with one). Each round restarts a fresh copy of RUN_DIR with each
binary (THREADS: --threads, default 2) to END_TIME and prints the run's performance.json times;
then the medians, and with two entries the median of the per-round ratios first/second (the
speed-up when the entries are the same binary on 1 and 2 threads). --pin runs under taskset.

  build/sedsph run bench/cases/dambreak_dsph_val2d.toml --out /tmp/ck10 --set run.end_time=1.0
  bench/windows.py bench/cases/dambreak_dsph_val2d.toml /tmp/ck10 1.03 build/sedsph:1 build/sedsph:2 --rounds 3
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

FIELDS = ("wall_s", "neighbour_search_s", "rate_evaluation_s", "integration_s", "output_and_other_s")


def window(binary, threads, case, run_dir, end, tmp, pin):
    copy = os.path.join(tmp, "window")
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(run_dir, copy)
    cmd = [binary, "run", case, "--restart", copy, "-q", "--threads", str(threads), "--set", f"run.end_time={end}"]
    if pin is not None:
        cmd = ["taskset", "-c", str(pin)] + cmd
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    with open(os.path.join(copy, "performance.json")) as f:
        perf = json.load(f)
    return [perf[k] for k in FIELDS]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("run_dir")
    ap.add_argument("end_time", type=float)
    ap.add_argument("entries", nargs="+", metavar="BIN[:THREADS]")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--pin", type=int, default=None, help="run under taskset -c PIN")
    a = ap.parse_args()
    if not os.path.isdir(os.path.join(a.run_dir, "checkpoints")):
        sys.exit(f"{a.run_dir}: no checkpoints/ (a run of {a.case} is needed)")
    entries = []
    for e in a.entries:
        binary, _, threads = e.partition(":")
        entries.append((binary, int(threads) if threads else 2))
    times = {e: [] for e in entries}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.rounds):
            for binary, threads in entries:
                t = window(binary, threads, a.case, a.run_dir, a.end_time, tmp, a.pin)
                times[(binary, threads)].append(t)
                print(f"round {k + 1}: {binary} --threads {threads}: wall {t[0]:.3f} s (neighbours {t[1]:.3f}, "
                      f"rates {t[2]:.3f}, integration {t[3]:.3f}, output and other {t[4]:.3f})", flush=True)
    for (binary, threads), ts in times.items():
        med = [statistics.median(t[i] for t in ts) for i in range(len(FIELDS))]
        print(f"median {binary} --threads {threads}: " + ", ".join(f"{n} {v:.3f}" for n, v in zip(FIELDS, med)))
    if len(entries) == 2:
        a_t, b_t = (times[e] for e in entries)
        ratios = [x[0] / y[0] for x, y in zip(a_t, b_t)]
        print(f"per-round wall ratios first/second: {', '.join(f'{r:.3f}' for r in ratios)}; "
              f"median {statistics.median(ratios):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
