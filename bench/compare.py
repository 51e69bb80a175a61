#!/usr/bin/python3
"""Compare two sedsph binaries: speed as the median ratio of interleaved runs, and results.

On a machine whose speed drifts between runs (this project's VM: up to 1.5x), single timings
compare badly; the ratio of two runs made back to back, repeated and taken at the median, does
better (docs/PERFORMANCE.md).

  bench/compare.py speed OLD NEW CASE [--threads N] [--rounds K] [--pin CPU] [--set KEY=VALUE ...]
                   [--old-case OLD_CASE]
      runs OLD and NEW alternately K times and prints each round's ns per particle per step and
      the median of NEW/OLD.
  bench/compare.py results OLD NEW CASE [--set KEY=VALUE ...]
      runs both once and compares series.csv (all columns but the wall time) and every VTU frame
      byte for byte; exits 1 if they differ.
  bench/compare.py fronts OLD NEW CASE --to T [--set ...]
      runs both once and prints the largest difference of their surge fronts (series.csv's
      front_x) up to time T, and where it is.
  --old-case OLD_CASE: OLD runs this case file instead of CASE (the same case written in the
      keys OLD reads, when a change renamed keys).
  --new-set KEY=VALUE: an override for NEW's runs only (one binary against itself with an option).
"""
import argparse
import bisect
import filecmp
import os
import re
import statistics
import subprocess
import sys
import tempfile


def run(binary, case, out, threads, sets, pin=None):
    cmd = [binary, "run", case, "--out", out, "--force", "-q", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    if pin is not None:
        cmd = ["taskset", "-c", str(pin)] + cmd
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    m = re.search(r"(\d+) ns per particle per step", p.stderr + p.stdout)
    if not m:
        sys.exit(f"{' '.join(cmd)}: no 'ns per particle per step' in its output")
    return float(m.group(1))


def series_without_wall_time(path):
    with open(path) as f:
        return [line.rstrip("\n").rsplit(",", 1)[0] for line in f]


def fronts(old_dir, new_dir, t_end):
    """The largest |front_x difference| up to t_end, on the old run's series times."""
    def load(d):
        with open(os.path.join(d, "series.csv")) as f:
            head = f.readline().strip().split(",")
            rows = [line.split(",") for line in f]
        it, ix = head.index("time"), head.index("front_x")
        return [float(r[it]) for r in rows], [float(r[ix]) for r in rows]
    (ta, xa), (tb, xb) = load(old_dir), load(new_dir)

    def at(ts, xs, t):  # linear between the rows
        k = bisect.bisect_left(ts, t)
        if k == 0:
            return xs[0]
        if k == len(ts):
            return xs[-1]
        w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
        return xs[k - 1] + w * (xs[k] - xs[k - 1])
    worst = max(((abs(at(tb, xb, t) - x), t, x) for t, x in zip(ta, xa) if t <= t_end), default=(0, 0, 0))
    print(f"surge fronts to t = {t_end} s: largest difference {1000 * worst[0]:.3f} mm at t = {worst[1]:.4f} s "
          f"(front at {worst[2]:.4f} m)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["speed", "results", "fronts"])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("case")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--pin", type=int, default=None, help="run under taskset -c PIN (1-thread runs)")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE")
    ap.add_argument("--old-case", default=None, help="the case file OLD runs (default: CASE)")
    ap.add_argument("--new-set", action="append", default=[], dest="new_sets", metavar="KEY=VALUE")
    ap.add_argument("--to", type=float, default=None, help="fronts: compare up to this time (s)")
    a = ap.parse_args()
    old_case = a.old_case or a.case
    with tempfile.TemporaryDirectory() as tmp:
        out_old, out_new = os.path.join(tmp, "old"), os.path.join(tmp, "new")
        if a.mode == "speed":
            ratios = []
            for k in range(a.rounds):
                t_old = run(a.old, old_case, out_old, a.threads, a.sets, a.pin)
                t_new = run(a.new, a.case, out_new, a.threads, a.sets + a.new_sets, a.pin)
                ratios.append(t_new / t_old)
                print(f"round {k + 1}: old {t_old:.0f}  new {t_new:.0f} ns per particle per step  new/old {t_new / t_old:.3f}")
            print(f"median new/old over {a.rounds} rounds: {statistics.median(ratios):.3f} ({a.threads} thread(s))")
            return 0
        run(a.old, old_case, out_old, a.threads, a.sets)
        run(a.new, a.case, out_new, a.threads, a.sets + a.new_sets)
        if a.mode == "fronts":
            fronts(out_old, out_new, a.to if a.to is not None else float("inf"))
            return 0
        same = series_without_wall_time(os.path.join(out_old, "series.csv")) == \
            series_without_wall_time(os.path.join(out_new, "series.csv"))
        frames = sorted(f for f in os.listdir(os.path.join(out_old, "frames")) if f.endswith(".vtu"))
        differ = [f for f in frames if not filecmp.cmp(os.path.join(out_old, "frames", f),
                                                        os.path.join(out_new, "frames", f), shallow=False)]
        print(f"series.csv {'identical' if same else 'DIFFERENT'} (wall time aside); "
              f"{len(frames) - len(differ)} of {len(frames)} frames identical")
        return 0 if same and not differ else 1


if __name__ == "__main__":
    sys.exit(main())
