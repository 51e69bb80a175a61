#!/usr/bin/python3
"""The standing wave of cases/standing_wave.toml at dx = 0.02 m to 4 s (3.4 periods), twice: as
shipped, and without the artificial viscosity. Linear theory (free-slip walls: Lamb §348) gives
the period, w^2 = g k tanh(k d), and the decay rate 2 nu k^2 of a viscosity nu; the artificial
viscosity acts like nu_a = alpha h c0 / 8 in 2-D. Checked: the period within 5 % of the theory's
in both runs; the part of the decay that the artificial viscosity adds (the rate as shipped less
the rate without it) within 30 % of 2 nu_a k^2 (the scheme's stated viscosity dissipates what it
says). The whole rate against the theory's is printed (docs/VALIDATION.md: not met).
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
    shipped, inviscid = os.path.join(tmp, "shipped"), os.path.join(tmp, "alpha0")
    code, out = run(shipped)
    check("the shipped case runs", code == 0, out[-2000:])
    code, out = run(inviscid, "numerics.artificial_viscosity=0")
    check("the case without the artificial viscosity runs", code == 0, out[-2000:])
    c1, a = compare(shipped, os.path.join(tmp, "a.json"))
    c2, b = compare(inviscid, os.path.join(tmp, "b.json"))
    check("both runs have a decay rate", c1 == 0 and c2 == 0)
    if a and b:
        for r, name in ((a, "shipped"), (b, "without alpha")):
            err = r["period_s"] / r["theory_period_s"] - 1
            check(f"{name}: period {r['period_s']:.4f} s within 5 % of linear theory's {r['theory_period_s']:.4f} s "
                  f"({100 * err:+.1f} %)", abs(err) <= 0.05)
        added, theory = a["rate_per_s"] - b["rate_per_s"], a["theory_rate_per_s"] - b["theory_rate_per_s"]
        check(f"the artificial viscosity adds {added:.4f} /s to the decay, within 30 % of 2 nu_a k^2 = {theory:.4f} /s "
              f"({added / theory:.2f}x)", abs(added / theory - 1) <= 0.30)
        print(f"whole decay as shipped: {a['rate_per_s']:.4f} /s, {a['ratio']:.2f}x the theory's for its viscosities "
              f"(H/dx = {a['height_over_dx']:.1f}; docs/VALIDATION.md)")
sys.exit(finish())
