#!/usr/bin/python3
"""Command-line behaviour of sedsph: exit codes, error messages naming file/line/key, nothing
written on bad input, outputs that meshio reads back, blow-up diagnostics. Usage: test_cli.py SEDSPH SRC_DIR"""
import os
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import meshio
import numpy as np
from checks import check, finish  # noqa: E402

SEDSPH, SRC = sys.argv[1], sys.argv[2]
CASES = os.path.join(SRC, "cases")


def run(*args, cwd=None):
    p = subprocess.run([SEDSPH, *args], capture_output=True, text=True, cwd=cwd, timeout=600)
    return p.returncode, p.stdout + p.stderr


GOOD = open(os.path.join(CASES, "dambreak_koshizuka.toml")).read()

with tempfile.TemporaryDirectory() as tmp:
    code, out = run("--version")
    check("--version", code == 0 and "sedsph" in out, out)
    code, out = run("--help")
    check("--help", code == 0 and "run" in out and "check" in out, out)
    shipped = [os.path.join(CASES, c) for c in sorted(os.listdir(CASES)) if c.endswith(".toml")]
    shipped += [os.path.join(SRC, "bench", "cases", c) for c in sorted(os.listdir(os.path.join(SRC, "bench", "cases")))]
    for case in shipped:
        code, out = run("check", case)
        check(f"check {os.path.basename(case)}", code == 0 and "ok" in out, out)

    # Malformed case files: exit 2, message names the file, line and key, nothing written.
    bad = {
        "negative_dx": (GOOD.replace("dx = 0.0073", "dx = -0.0073"), ["numerics.dx", ":13:", "> 0"]),
        "unknown_key": (GOOD.replace("cfl = 0.2", "cfl = 0.2\ncourant = 0.3"), ["numerics.courant", "unknown key"]),
        "wrong_type": (GOOD.replace("rho0 = 1000.0", "rho0 = \"water\""), ["phase.rho0", "expected a number"]),
        "syntax": (GOOD.replace("[numerics]", "[numerics"), ["syntax error", ":12:"]),
        "missing_end_time": (GOOD.replace("end_time = 0.40 ", "#"), ["run.end_time", "missing"]),
        "bad_kernel": (GOOD.replace('"cubic_spline"', '"gaussian"'), ["numerics.kernel", "cubic_spline"]),
        "h_out_of_range": (GOOD.replace("h_factor = 1.3", "h_factor = 7.0"), ["numerics.h_factor", "<= 3"]),
        "block_outside": (GOOD.replace("max = [0.14965, 0.29565]", "max = [0.14965, 2.0]"), ["outside the [domain]"]),
        "unknown_phase": (GOOD.replace('phase = "water"', 'phase = "oil"'), ["fluid.phase", "oil"]),
        "absurd_count": (GOOD.replace("dx = 0.0073", "dx = 0.000001"), ["particles", "max_particles"]),
    }
    for name, (text, needles) in bad.items():
        path = os.path.join(tmp, name + ".toml")
        with open(path, "w") as f:
            f.write(text)
        outdir = os.path.join(tmp, "out_" + name)
        code, out = run("run", path, "--out", outdir, "-q")
        ok = code == 2 and all(n in out for n in needles) and path in out and not os.path.exists(outdir)
        check(f"bad input {name}", ok, f"code {code}: {out.strip()}")

    # A bad value given on the command line is named as such (no line of the file), exit 2.
    outdir = os.path.join(tmp, "out_bad_set")
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", outdir, "-q", "--set", "run.end_time=0")
    ok = code == 2 and "--set: key 'run.end_time'" in out and ":0:" not in out and not os.path.exists(outdir)
    check("bad --set value", ok, f"code {code}: {out.strip()}")

    # A short real run: outputs exist and read back.
    outdir = os.path.join(tmp, "run")
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", outdir, "-q",
                    "--set", "run.end_time=0.04", "--set", "numerics.dx=0.0146",
                    "--set", "fluid.0.min=[0.0073,0.0073]", "--set", "fluid.0.max=[0.1533,0.2993]")
    check("short run exits 0", code == 0, out)
    pvd = ET.parse(os.path.join(outdir, "frames.pvd")).getroot()
    files = [d.get("file") for d in pvd.iter("DataSet")]
    check("pvd lists the frames", len(files) == 3, str(files))
    m = meshio.read(os.path.join(outdir, files[-1]))
    fields = {"velocity", "density", "pressure", "phase", "viscosity"}
    check("vtu fields", fields <= set(m.point_data), str(list(m.point_data)))
    series = np.genfromtxt(os.path.join(outdir, "series.csv"), delimiter=",", names=True, dtype=None, encoding=None)
    npts = int(series["n_fluid"][-1] + series["n_boundary"][-1])
    check("vtu point count matches the series", m.points.shape[0] == npts, f"{m.points.shape[0]} vs {npts}")
    rho = np.ravel(m.point_data["density"])
    check("densities physical", np.all((rho > 900) & (rho < 1100)), str(rho.min()))
    check("resolved config written", os.path.exists(os.path.join(outdir, "config.toml")))
    code, out = run("check", os.path.join(outdir, "config.toml"))
    check("resolved config parses", code == 0, out)
    check("no temporary files left", not any(".tmp." in f for _, _, fs in os.walk(outdir) for f in fs))
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", outdir, "-q")
    check("existing output refused", code == 2 and "--force" in out, out)

    # A run that cannot go on: a diagnostic, exit 3, the blow-up state and the last good frames kept.
    outdir = os.path.join(tmp, "blowup")
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", outdir, "-q",
                    "--set", "checks.density_band=0.001", "--set", "run.output_interval=0.001")
    check("blow-up exits 3", code == 3 and "density out of band" in out and "particle" in out, out)
    check("blow-up frame written", os.path.exists(os.path.join(outdir, "frames", "blowup.vtu")))
    check("last good frame kept", os.path.exists(os.path.join(outdir, "frames", "frame_00000.vtu")))

    # A time step below checks.dt_min stops the run the same way, naming the bound that limited it.
    outdir = os.path.join(tmp, "dtmin")
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", outdir, "-q",
                    "--set", "checks.dt_min=0.001")
    check("time-step collapse exits 3", code == 3 and "time step collapsed" in out and "checks.dt_min" in out
          and "step 1" in out and "set by particle" in out and "phase water" in out, out)
    check("time-step collapse keeps the first frame and writes the state",
          os.path.exists(os.path.join(outdir, "frames", "frame_00000.vtu")) and
          os.path.exists(os.path.join(outdir, "frames", "blowup.vtu")))

    # Particles leaving the domain box are removed, counted and logged; too many stop the run.
    # (Dam break with the far wall removed and the box ending at x = 0.3 m.)
    leaky = GOOD.replace("[0.65, 0.0], [0.65, 0.45]]", "[0.28, 0.0]]").replace("max = [0.70, 0.50]", "max = [0.30, 0.50]")
    path = os.path.join(tmp, "leaky.toml")
    with open(path, "w") as f:
        f.write(leaky)
    outdir = os.path.join(tmp, "leaky")
    code, out = run("run", path, "--out", outdir, "-q", "--set", "run.end_time=0.3",
                    "--set", "checks.max_escape_fraction=1.0")
    log = open(os.path.join(outdir, "run.log")).read()
    series = np.genfromtxt(os.path.join(outdir, "series.csv"), delimiter=",", names=True, dtype=None, encoding=None)
    check("escaped particles removed and counted",
          code == 0 and series["n_escaped"][-1] > 0 and series["n_fluid"][-1] + series["n_escaped"][-1] == 800,
          f"code {code}, {series['n_escaped'][-1]} escaped, {series['n_fluid'][-1]} left")
    check("escaped particles logged", "left the domain box" in log, log[-500:])
    code, out = run("run", path, "--out", os.path.join(tmp, "leaky2"), "-q", "--set", "run.end_time=0.3",
                    "--set", "checks.max_escape_fraction=0.05")
    check("too many escaped particles stop the run (exit 3)", code == 3 and "max_escape_fraction" in out, out)

    # Gauges: a point (dry in the air above the column at the start, wet once the surge arrives)
    # and a line, and the tank's wall named (forces.csv); an interrupted run restarted continues
    # every gauge file and forces.csv without a gap, byte for byte as the straight run's (the rows'
    # times have 17 digits: the restart keeps its rows exactly).
    gauged = os.path.join(tmp, "gauged.toml")
    with open(gauged, "w") as f:
        f.write(GOOD.replace("layers = 3", 'name = "tank"\nlayers = 3') + '\n[[gauge]]\nname = "P_floor"\nat = [0.3, 0.01]\ninterval = 0.005\n'
                '[[gauge]]\nname = "H1"\nkind = "line"\nx = 0.1\n')
    sets = ["--set", "run.end_time=0.3", "--set", "run.checkpoint_interval=0.1", "-q", "--threads", "1"]
    straight, cut = os.path.join(tmp, "g_straight"), os.path.join(tmp, "g_cut")
    code, out = run("run", gauged, "--out", straight, *sets)
    check("a run with gauges", code == 0, out)
    p = subprocess.run([SEDSPH, "run", gauged, "--out", cut, *sets], capture_output=True, text=True,
                       env={**os.environ, "SEDSPH_TEST_INTERRUPT_AT_STEP": "1501"})
    code, out = run("run", gauged, "--restart", cut, *sets)
    check("the gauged run interrupted and restarted", p.returncode == 5 and code == 0, p.stderr + out)
    for g in ("P_floor", "H1"):
        a = open(os.path.join(straight, "gauges", g + ".csv")).read()
        b = open(os.path.join(cut, "gauges", g + ".csv")).read()
        check(f"gauge {g}: the restarted file is the straight run's, byte for byte", a == b)
    a, b = (open(os.path.join(d, "forces.csv")).read() for d in (straight, cut))
    check("forces.csv: the restarted file is the straight run's, byte for byte", a == b)
    check("forces.csv: the named wall's columns", a.splitlines()[0] == "time,tank_fx,tank_fz,tank_moment",
          a.splitlines()[0])
    rows = open(os.path.join(straight, "gauges", "P_floor.csv")).read().splitlines()
    check("P_floor: header, dry before the surge, wet after it",
          rows[0] == "time,pressure,u,w,density" and rows[1].endswith("dry,dry,dry,dry") and
          "dry" not in rows[-1] and len(rows) > 55, f"{rows[:2]} ... {rows[-1]} ({len(rows)} rows)")
    wet = [r.split(",") for r in rows[1:] if "dry" not in r]
    measured = os.path.join(tmp, "measured.csv")
    with open(measured, "w") as f:
        f.write("# the gauge's own rows, 10 Pa higher\ntime,pressure\n")
        f.writelines(f"{r[0]},{float(r[1]) + 10.0}\n" for r in wet)
    t = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tools", "gauge.py"), "compare",
                        os.path.join(straight, "gauges", "P_floor.csv"), measured], capture_output=True, text=True)
    check("tools/gauge.py: a measured series 10 Pa above the gauge gives a mean |error| of 10",
          t.returncode == 0 and "mean |error| 10," in t.stdout, t.stdout + t.stderr)
    rows = open(os.path.join(straight, "gauges", "H1.csv")).read().splitlines()
    check("H1: header with the elevation and the top of each phase", rows[0] == "time,elevation,top_water", rows[0])

    # A directory that a live run writes is locked: --force and --restart into it are refused
    # (exit 2, nothing deleted); once that run has ended, --force replaces it. (The live run takes
    # the lock before its marker and handles signals before its first frame: that frame's presence
    # is the condition waited for.)
    busy = os.path.join(tmp, "busy")
    live = subprocess.Popen([SEDSPH, "run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", busy, "-q",
                             "--threads", "1", "--set", "run.end_time=100"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = os.path.join(busy, "frames", "frame_00000.vtu")
    deadline = time.monotonic() + 120
    while not os.path.exists(first) and live.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    check("the live run has started", os.path.exists(first) and live.poll() is None)
    before = sorted(os.listdir(busy))
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", busy, "-q", "--force",
                    "--set", "run.end_time=0.01")
    check("--force into a live run's directory: exit 2, in use", code == 2 and "in use" in out, out)
    check("... and nothing of it deleted", set(before) <= set(os.listdir(busy)), f"{before} -> {os.listdir(busy)}")
    live.send_signal(signal.SIGTERM)
    check("the live run stops on SIGTERM (exit 5)", live.wait(timeout=120) == 5)
    code, out = run("run", os.path.join(CASES, "dambreak_koshizuka.toml"), "--out", busy, "-q", "--force",
                    "--set", "run.end_time=0.01")
    check("--force after it ended replaces it", code == 0, out)

sys.exit(finish())
