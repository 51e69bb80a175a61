#!/usr/bin/python3
"""The standing wave of cases/standing_wave.toml at dx = 0.02 m to 4 s (3.4 periods; H/dx =
4.6, the coarse end of docs/VALIDATION.md's resolutions). Linear theory on free-slip walls (Lamb
§348) gives the period, w^2 = g k tanh(k d), and the amplitude's decay rate 2 nu_eff k^2, with
nu_eff = nu + alpha h c0 / 8 (the artificial viscosity's equivalent in 2-D). Checked: the period
within 5 % and the decay rate within 30 % of the theory's (the scheme dissipates what its stated
viscosity says, and no more).
Usage: test_standing_wave.py SEDSPH SRC_DIR"""
import os
import subprocess
import sys
import tempfile

SEDSPH, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

TOOL = os.path.join(SRC, "tools", "standing_wave.py")
DX = 0.02


def run(out, *sets):
    cmd = ["/usr/bin/python3", TOOL, "run", "--sedsph", SEDSPH, "--dx", str(DX), "--out", out, "--threads", "1",
           "--set", "run.end_time=4", "--set", "run.output_interval=1"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    return p.returncode, p.stdout + p.stderr


def compare(run_dir, json_path):
    import json
    p = subprocess.run(["/usr/bin/python3", TOOL, "compare", os.path.join(run_dir, f"dx_{DX:g}"), "--json", json_path],
                       capture_output=True, text=True)
    print(p.stdout.strip())
    return p.returncode, json.load(open(json_path))["results"][0] if p.returncode == 0 else None


with tempfile.TemporaryDirectory() as tmp:
    shipped = os.path.join(tmp, "shipped")
    code, out = run(shipped)
    check("the shipped case runs", code == 0, out[-2000:])
    c1, a = compare(shipped, os.path.join(tmp, "a.json"))
    check("the run has a decay rate", c1 == 0 and a is not None)
    if a:
        err = a["period_s"] / a["theory_period_s"] - 1
        check(f"period {a['period_s']:.4f} s within 5 % of linear theory's {a['theory_period_s']:.4f} s "
              f"({100 * err:+.1f} %)", abs(err) <= 0.05)
        check(f"decay rate {a['rate_per_s']:.4f} /s within 30 % of 2 nu_eff k^2 = {a['theory_rate_per_s']:.4f} /s "
              f"({a['ratio']:.2f}x, H/dx = {a['height_over_dx']:.1f})", abs(a["ratio"] - 1) <= 0.30)
sys.exit(finish())
