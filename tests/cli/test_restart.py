#!/usr/bin/python3
"""Checkpoint/restart and signals, on real runs of the granular collapse (HBP sediment and a moving
gate, so that every kind of state is exercised). Usage: test_restart.py SEDSPH SRC_DIR

- a run 0 -> T and a run 0 -> T/2 restarted to T give the same frames, byte for byte, on one
  thread and on two; the series and the frame list continue without gaps or duplicates;
- a run interrupted at a step that is no checkpoint's (SEDSPH_TEST_INTERRUPT_AT_STEP) and
  restarted gives the uninterrupted run's frames and series byte for byte: the Koshizuka-Oka
  dam break, the granular collapse and Spinewine at dx = 0.02 m on one thread, the first and the
  last on two as well (the checkpoint keeps the neighbour list's build positions), and the
  leapfrog on the piston wave maker, a channel with a current and (two threads) the
  Koshizuka-Oka dam break, Verlet on the piston;
- SIGTERM makes a run write a checkpoint and frames/interrupted.vtu and exit 5; the run
  restarts; a second signal exits at once (128 + signal number);
- a corrupt newest checkpoint is skipped for the older one; a case that changed is refused;
- a write that fails mid-run (file-size limit) stops the run with exit 4 naming the file."""
import json
import os
import resource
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
CASE = os.path.join(SRC, "cases", "granular_collapse.toml")
# The restart machinery, not the physics, is under test: the paper's softer m = 1.5 s law has a
# 7 times longer explicit step than the case's stiff plug, which keeps this test short.
COARSE = ["--set", "numerics.dx=0.004", "--set", "run.output_interval=0.02", "--set", "run.series_interval=0.002",
          "--set", "run.checkpoint_interval=0.03", "--set", "run.stop_kinetic_fraction=0",
          "--set", "phase.0.m=1.5", "--set", "phase.0.eta_max=1000", "--set", 'numerics.viscous_update="explicit"', "-q"]


def run(*args, end, threads=1, **kw):
    p = subprocess.run([SEDSPH, "run", CASE, *COARSE, "--set", f"run.end_time={end}", "--threads", str(threads), *args],
                       capture_output=True, text=True, timeout=600, **kw)
    return p.returncode, p.stdout + p.stderr


def frames(d):
    return [(float(x.get("timestep")), x.get("file")) for x in ET.parse(os.path.join(d, "frames.pvd")).iter("DataSet")]


def series(d):  # every column but the wall-clock one
    rows = [line.rsplit(",", 1)[0] for line in open(os.path.join(d, "series.csv"))]
    return rows[0], rows[1:]


def same_series_and_frames(a, b, label):
    fa, fb = frames(a), frames(b)
    check(f"{label}: same frame list", fa == fb, f"{fa} vs {fb}")
    ha, ra = series(a)
    hb, rb = series(b)
    check(f"{label}: series continues without gaps or duplicates", ha == hb and ra == rb,
          f"{len(ra)} vs {len(rb)} rows")
    t = [float(r.split(",")[0]) for r in rb]
    check(f"{label}: series times strictly increasing", all(x < y for x, y in zip(t, t[1:])))


T, HALF = 0.12, 0.06  # HALF is on the frame and series schedules, so both runs write the same outputs
with tempfile.TemporaryDirectory() as tmp:
    full, part = os.path.join(tmp, "full"), os.path.join(tmp, "part")
    c1, o1 = run("--out", full, end=T)
    c2, o2 = run("--out", part, end=HALF)
    c3, o3 = run("--restart", part, end=T)
    check("runs and restart exit 0", c1 == c2 == c3 == 0, o1 + o2 + o3)
    check("restart says where it continued from", "restarted at t = " in o3, o3)
    # a restart's speed is its own window's: its steps and those before its checkpoint add up to
    # the whole run's, and its finished line names the totals too
    pf, pp = (json.load(open(os.path.join(d, "performance.json"))) for d in (full, part))
    check("restart: performance.json counts the window's steps",
          pp["first_step"] > 0 and pp["steps"] + pp["first_step"] == pf["steps"] and pf["first_step"] == 0,
          f"{pp['first_step']} + {pp['steps']} vs {pf['steps']}")
    check("restart: finished line gives this run's steps and the totals",
          f"in {pp['steps']} steps" in o3 and f"in all {pf['steps']} steps" in o3, o3)
    same_series_and_frames(full, part, "1 thread")
    identical = all(open(os.path.join(full, f), "rb").read() == open(os.path.join(part, f), "rb").read()
                    for _, f in frames(full))
    check("1 thread: restarted frames bit for bit equal", identical)
    ck = sorted(os.listdir(os.path.join(part, "checkpoints")))
    check("the last two checkpoints are kept", len(ck) == 2, str(ck))

    # The implicit viscous update (the case's own) carries its solves' first guess (the last
    # solve's viscous acceleration) as state: its restart is bitwise too (a later --set overrides
    # an earlier one).
    imp = ["--set", 'numerics.viscous_update="implicit"']
    full_i, part_i = os.path.join(tmp, "full_i"), os.path.join(tmp, "part_i")
    run("--out", full_i, *imp, end=T)
    run("--out", part_i, *imp, end=HALF)
    c, o = run("--restart", part_i, *imp, end=T)
    same_series_and_frames(full_i, part_i, "implicit viscosity")
    check("implicit viscosity: restarted frames bit for bit equal",
          all(open(os.path.join(full_i, f), "rb").read() == open(os.path.join(part_i, f), "rb").read()
              for _, f in frames(full_i)))

    # The lagged rheology (numerics.velocity_gradient = "lagged": shear rate and concentration) is
    # state carried from one evaluation to the next: on the granular collapse, the restart is
    # bitwise too.
    lag = imp + ["--set", 'numerics.velocity_gradient="lagged"', "--set", "implicit.picard=0"]
    full_l, part_l = os.path.join(tmp, "full_l"), os.path.join(tmp, "part_l")
    c1, o1 = run("--out", full_l, *lag, end=T)
    c2, o2 = run("--out", part_l, *lag, end=HALF)
    c3, o3 = run("--restart", part_l, *lag, end=T)
    check("lagged rheology: runs and restart exit 0", c1 == c2 == c3 == 0, o1 + o2 + o3)
    same_series_and_frames(full_l, part_l, "lagged rheology")
    check("lagged rheology: restarted frames bit for bit equal",
          all(open(os.path.join(full_l, f), "rb").read() == open(os.path.join(part_l, f), "rb").read()
              for _, f in frames(full_l)))

    # The lagged SPS stress (numerics.velocity_gradient = "lagged", water only) is state carried from one evaluation
    # to the next: on a water dam break with SPS, its restart is bitwise too.
    water = ["--set", 'numerics.velocity_gradient="lagged"', "--set", "run.output_interval=0.02",
             "--set", "run.series_interval=0.002", "--set", "run.checkpoint_interval=0.03", "-q"]
    ko = os.path.join(SRC, "cases", "dambreak_koshizuka.toml")

    def run_water(*args, end):
        p = subprocess.run([SEDSPH, "run", ko, *water, "--set", f"run.end_time={end}", "--threads", "1", *args],
                           capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout + p.stderr
    full_w, part_w = os.path.join(tmp, "full_w"), os.path.join(tmp, "part_w")
    c1, o1 = run_water("--out", full_w, end=T)
    c2, o2 = run_water("--out", part_w, end=HALF)
    c3, o3 = run_water("--restart", part_w, end=T)
    check("lagged SPS: runs and restart exit 0", c1 == c2 == c3 == 0, o1 + o2 + o3)
    same_series_and_frames(full_w, part_w, "lagged SPS")
    check("lagged SPS: restarted frames bit for bit equal",
          all(open(os.path.join(full_w, f), "rb").read() == open(os.path.join(part_w, f), "rb").read()
              for _, f in frames(full_w)))

    full2, part2 = os.path.join(tmp, "full2"), os.path.join(tmp, "part2")
    run("--out", full2, end=T, threads=2)
    run("--out", part2, end=HALF, threads=2)
    c, o = run("--restart", part2, end=T, threads=2)
    same_series_and_frames(full2, part2, "2 threads")
    check("2 threads: restarted frames bit for bit equal",
          all(open(os.path.join(full2, f), "rb").read() == open(os.path.join(part2, f), "rb").read()
              for _, f in frames(full2)))

    # Interrupted at a step that is no checkpoint's, then restarted: bit for bit the straight run.
    sw = ["--set", "numerics.dx=0.02", "--set", "fluid.0.min=[0.01,0.01]", "--set", "fluid.0.max=[5.99,0.11]",
          "--set", "fluid.1.min=[0.01,0.11]", "--set", "fluid.1.max=[3.01,0.46]", "--set", "run.end_time=0.1",
          "--set", "run.output_interval=0.02", "--set", "run.checkpoint_interval=0.04"]
    ko_sets = ["--set", "run.end_time=0.06", "--set", "run.output_interval=0.01", "--set", "run.checkpoint_interval=0.02"]
    gc = [a for a in COARSE if a != "-q"] + ["--set", "run.end_time=0.12"]
    # (the loose Rondon column with the pore-pressure feedback at dx = 0.004 m: phi and p_e too)
    rp = ["--set", "numerics.dx=0.004", "--set", "fluid.0.min=[0.002,0.002]", "--set", "fluid.0.max=[0.062,0.05]",
          "--set", "fluid.1.min=[0.062,0.002]", "--set", "fluid.1.max=[0.248,0.05]",
          "--set", "fluid.2.min=[0.002,0.05]", "--set", "fluid.2.max=[0.248,0.082]", "--set", "run.end_time=0.2",
          "--set", "run.output_interval=0.05", "--set", "run.checkpoint_interval=0.1"]
    # (the piston wave maker at dx = 0.02 m: a wall moved by a law)
    wm = ["--set", "numerics.dx=0.02", "--set", "wall.0.points=[[-0.01,0.6],[-0.01,0.01]]",
          "--set", "wall.1.points=[[-0.1,-0.01],[5.01,-0.01],[5.01,0.6]]", "--set", "run.end_time=0.4",
          "--set", "run.output_interval=0.1", "--set", "run.checkpoint_interval=0.2"]
    # (the leapfrog keeps its evaluation's predicted velocities and densities in the checkpoint)
    leapfrog = ["--set", 'numerics.integrator="leapfrog"']
    for label, case, sets, step, threads in (
            ("Koshizuka-Oka", "dambreak_koshizuka.toml", ko_sets, 333, 1),
            ("piston wave maker", "wavemaker_piston.toml", wm, 777, 1),
            ("granular collapse", "granular_collapse.toml", gc, 1777, 1),
            ("Spinewine dx = 0.02", "spinewine_dambreak.toml", sw, 77, 1),
            ("Rondon loose, pore pressure", "rondon_loose_pore_pressure.toml", rp, 1505, 1),
            ("Koshizuka-Oka, 2 threads", "dambreak_koshizuka.toml", ko_sets, 333, 2),
            ("piston wave maker, leapfrog", "wavemaker_piston.toml", wm + leapfrog, 777, 1),
            ("piston wave maker, Verlet", "wavemaker_piston.toml", wm + ["--set", 'numerics.integrator="verlet"'], 777, 1),
            # (the current's controller: its body force is read by the leapfrog's evaluation)
            ("channel with a current, leapfrog", "channel_over_fixed_bed.toml",
             ["--set", "run.end_time=0.2", "--set", "run.output_interval=0.05", "--set", "run.checkpoint_interval=0.1",
              "--set", "physics.target_velocity=0.001"] + leapfrog, 150, 1),
            ("Koshizuka-Oka, leapfrog, 2 threads", "dambreak_koshizuka.toml", ko_sets + leapfrog, 333, 2),
            ("Spinewine dx = 0.02, 2 threads", "spinewine_dambreak.toml", sw, 77, 2)):
        tag = "".join(c for c in label if c.isalnum())
        straight, cut = os.path.join(tmp, "s_" + tag), os.path.join(tmp, "i_" + tag)
        cmd = [SEDSPH, "run", os.path.join(SRC, "cases", case), *sets, "-q", "--threads", str(threads)]
        a = subprocess.run(cmd + ["--out", straight], capture_output=True, text=True, timeout=600)
        b = subprocess.run(cmd + ["--out", cut], capture_output=True, text=True, timeout=600,
                           env={**os.environ, "SEDSPH_TEST_INTERRUPT_AT_STEP": str(step)})
        ck = sorted(os.listdir(os.path.join(cut, "checkpoints"))) if b.returncode == 5 else []
        check(f"{label}: interrupted at step {step}, not a checkpoint step of the straight run",
              a.returncode == 0 and b.returncode == 5 and f"ckpt_{step:010d}.bin" in ck and
              not os.path.exists(os.path.join(straight, "checkpoints", f"ckpt_{step:010d}.bin")) and
              os.path.exists(os.path.join(cut, "frames", "interrupted.vtu")), a.stderr + b.stderr)
        c = subprocess.run(cmd + ["--restart", cut], capture_output=True, text=True, timeout=600)
        check(f"{label}: restart exits 0", c.returncode == 0, c.stderr)
        same_series_and_frames(straight, cut, label)
        check(f"{label}: frames bit for bit the straight run's",
              not os.path.exists(os.path.join(cut, "frames", "interrupted.vtu")) and
              all(open(os.path.join(straight, f), "rb").read() == open(os.path.join(cut, f), "rb").read()
                  for _, f in frames(straight)))

    # A changed case is refused; a corrupt newest checkpoint is skipped for the older one.
    c, o = subprocess.run([SEDSPH, "run", CASE, *COARSE, "--set", "numerics.dx=0.005", "--restart", part],
                          capture_output=True, text=True).returncode, ""
    check("restart with another dx refused (exit 2)", c == 2)
    ck = sorted(os.listdir(os.path.join(part, "checkpoints")))
    newest = os.path.join(part, "checkpoints", ck[-1])
    data = bytearray(open(newest, "rb").read())
    data[len(data) // 2] ^= 0xFF
    open(newest, "wb").write(bytes(data))
    c, o = run("--restart", part, end=T)
    check("corrupt newest checkpoint skipped", c == 0 and "checksum" in o and ck[0] in o, o)
    for f in ck:
        p = os.path.join(part, "checkpoints", f)
        if os.path.exists(p):
            open(p, "wb").write(b"SEDSPHCK garbage")
    c, o = run("--restart", part, end=T)
    check("no usable checkpoint: exit 2", c == 2 and "no usable checkpoint" in o, o)

    # SIGTERM: checkpoint + frame, exit 5; the run then restarts to its end.
    sig = os.path.join(tmp, "sig")
    proc = subprocess.Popen([SEDSPH, "run", CASE, *COARSE, "--set", "run.end_time=0.3", "--threads", "1",
                             "--out", sig], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    while not os.path.exists(os.path.join(sig, "frames", "frame_00001.vtu")) and proc.poll() is None:
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=60)
    check("SIGTERM: exit 5 with a checkpoint", proc.returncode == 5 and "interrupted by SIGTERM" in out and
          bool(os.listdir(os.path.join(sig, "checkpoints"))), f"code {proc.returncode}: {out}")
    check("SIGTERM: the current state is written to frames/interrupted.vtu, outside the frame list",
          os.path.exists(os.path.join(sig, "frames", "interrupted.vtu")) and
          all("interrupted" not in f for _, f in frames(sig)), str(frames(sig)))
    c, o = run("--restart", sig, end=0.3)
    f = frames(sig)
    names = [x[1] for x in f]
    check("interrupted run restarts to its end", c == 0 and abs(f[-1][0] - 0.3) < 0.01, o)
    check("frame list without gaps or duplicates",
          names == [f"frames/frame_{k:05d}.vtu" for k in range(len(f))] and all(x[0] < y[0] for x, y in zip(f, f[1:])))
    _, rows = series(sig)
    t = [float(r.split(",")[0]) for r in rows]
    check("series without duplicates after an interruption", all(x < y for x, y in zip(t, t[1:])))

    # A second signal exits at once. The test hook holds the run once it has noticed the first
    # signal and says so on stderr: the second is sent while the first is provably being handled.
    sig2 = os.path.join(tmp, "sig2")
    proc = subprocess.Popen([SEDSPH, "run", CASE, *COARSE, "--set", "run.end_time=0.3", "--threads", "1",
                             "--out", sig2], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "SEDSPH_TEST_HOLD_AFTER_SIGNAL": "1"})
    while not os.path.exists(os.path.join(sig2, "frames", "frame_00001.vtu")) and proc.poll() is None:
        time.sleep(0.01)  # (polls for a file the run writes; no race: the run holds on the signal below)
    proc.send_signal(signal.SIGINT)
    held = False
    for line in proc.stderr:
        if "holding after the first signal" in line:
            held = True
            break
    if held:
        proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=60)
    check("second SIGINT exits at once (code 130)", held and proc.returncode == 130, f"held {held}, code {proc.returncode}")

    # A write that fails mid-run (here a file-size limit, as a full disk would) stops the run cleanly.
    lim = os.path.join(tmp, "limited")
    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, 50_000))  # a frame here is about 56 kB
    c, o = run("--out", lim, end=T, preexec_fn=small_files)
    check("failed write: exit 4 naming the file", c == 4 and "cannot write" in o and lim in o, f"code {c}: {o}")
    check("failed write: earlier outputs intact", os.path.exists(os.path.join(lim, "config.toml")) and
          not any(".tmp." in f for _, _, fs in os.walk(lim) for f in fs))

sys.exit(finish())
