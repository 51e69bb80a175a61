#!/usr/bin/python3
"""Hostile input: every case file of tests/hostile/ (and a few hostile command lines) must give a
clear message and exit code 2 before anything is written; none may crash or hang.
Usage: test_hostile.py SEDSPH SRC_DIR"""
import os
import shutil
import subprocess
import sys
import tempfile
from checks import check, finish  # noqa: E402

SEDSPH, SRC = sys.argv[1], sys.argv[2]
CORPUS = os.path.join(SRC, "tests", "hostile")


def run(*args):
    p = subprocess.run([SEDSPH, *args], capture_output=True, text=True, errors="replace", timeout=60)
    return p.returncode, p.stdout + p.stderr


expected = {}
for line in open(os.path.join(CORPUS, "expected.txt")):
    if line.strip() and not line.startswith("#"):
        name, needles = line.split(":", 1)
        expected[name.strip()] = [n.strip() for n in needles.split("|")]
files = sorted(f for f in os.listdir(CORPUS) if f.endswith(".toml"))
check("corpus has at least 30 files, each with an expectation", len(files) >= 30 and set(files) == set(expected),
      f"{len(files)} files; without expectation: {set(files) ^ set(expected)}")

with tempfile.TemporaryDirectory() as tmp:
    for f in files:
        path = os.path.join(CORPUS, f)
        outdir = os.path.join(tmp, "out_" + f)
        code, out = run("run", path, "--out", outdir, "-q")
        missing = [n for n in expected.get(f, []) if n not in out]
        ok = code == 2 and not missing and path in out and not os.path.exists(outdir)
        check(f"hostile {f}", ok, f"code {code}, missing {missing}: {out.strip()}")

    good = os.path.join(SRC, "cases", "hydrostatic_tank.toml")
    code, out = run("run", good, "--out", "/dev/null/sedsph_out", "-q")
    check("unwritable output directory", code == 2 and "/dev/null/sedsph_out" in out, f"code {code}: {out}")
    code, out = run("run", os.path.join(tmp, "no_such_case.toml"))
    check("missing case file", code == 2 and "no_such_case.toml" in out and "cannot open" in out, f"code {code}: {out}")
    code, out = run("run", tmp)
    check("case path is a directory", code == 2 and tmp in out, f"code {code}: {out}")
    code, out = run("check", good, "--set", "numerics.dx")
    check("override without '='", code == 2 and "numerics.dx" in out, f"code {code}: {out}")
    code, out = run("check", good, "--set", "numerics.nosuchkey=1")
    check("override of an unknown key", code == 2 and "numerics.nosuchkey" in out, f"code {code}: {out}")
    code, out = run("run", good, "--threads", "0")
    check("zero threads", code == 2 and "threads" in out, f"code {code}: {out}")
    code, out = run("run", good, "--restart", os.path.join(tmp, "never_ran"))
    check("restart of a directory without checkpoints", code == 2 and "checkpoint" in out, f"code {code}: {out}")

    # --force deletes only what sedsph wrote, and only in a directory it marked (.sedsph-run).
    ko = os.path.join(SRC, "cases", "dambreak_koshizuka.toml")
    quick = ["-q", "--threads", "1", "--set", "run.end_time=0.002", "--set", "run.output_interval=0.001"]

    def snapshot(root):  # every file below root (links not followed): its bytes and mtime
        found = {}
        for d, dirs, fs in os.walk(root):
            for f in fs + [x for x in dirs if os.path.islink(os.path.join(d, x))]:
                p = os.path.join(d, f)
                st = os.lstat(p)
                found[os.path.relpath(p, root)] = (open(p, "rb").read() if os.path.isfile(p) and not os.path.islink(p)
                                                   else os.readlink(p), st.st_mtime_ns)
        return found

    user = os.path.join(tmp, "thatdir")
    for rel, text in [("frames/holiday.jpg", b"\xff\xd8 a photo"), ("profiles/my_notes.csv", b"x,z\n1,2\n"),
                      ("run.log", b"my own log"), ("thesis.tex", b"\\documentclass{article}")]:
        os.makedirs(os.path.dirname(os.path.join(user, rel)), exist_ok=True)
        open(os.path.join(user, rel), "wb").write(text)
    before = snapshot(user)
    code, out = run("run", ko, "--out", user, "--force", *quick)
    check("--force refuses a non-empty directory without the marker (exit 2)",
          code == 2 and ".sedsph-run" in out and "will not delete" in out, f"code {code}: {out}")
    check("--force refusal leaves every user file as it was", snapshot(user) == before,
          f"{sorted(before)} vs {sorted(snapshot(user))}")

    link = os.path.join(tmp, "link_to_user_dir")
    os.symlink(user, link)
    code, out = run("run", ko, "--out", link, "--force", *quick)
    check("--force refuses a symlink to a non-empty unmarked directory", code == 2 and ".sedsph-run" in out,
          f"code {code}: {out}")
    check("symlink refusal leaves the target as it was", snapshot(user) == before)

    mine = os.path.join(tmp, "mine")
    code, out = run("run", ko, "--out", mine, *quick)
    check("a new run marks its directory", code == 0 and os.path.isfile(os.path.join(mine, ".sedsph-run")) and
          "fingerprint" in open(os.path.join(mine, ".sedsph-run")).read(), f"code {code}: {out}")
    extra = {"frames/my_plot.png": b"PNG of mine", "frames/frame_1.vtu": b"not sedsph's name",
             "notes.txt": b"notes", "analysis/profile_t0.5.csv": b"x,bed\n"}
    for rel, text in extra.items():
        os.makedirs(os.path.dirname(os.path.join(mine, rel)) or mine, exist_ok=True)
        open(os.path.join(mine, rel), "wb").write(text)
    stale = os.path.join(mine, "frames", "frame_00099.vtu")
    open(stale, "w").write("a frame of the earlier run")
    code, out = run("run", ko, "--out", mine, *quick)
    check("a marked directory without --force is refused", code == 2 and "--force" in out, f"code {code}: {out}")
    code, out = run("run", ko, "--out", mine, "--force", *quick)
    log = open(os.path.join(mine, "run.log")).read()
    check("--force replaces the run in a marked directory", code == 0 and not os.path.exists(stale) and
          log.count("sedsph 0") == 1, f"code {code}: {out}")
    check("--force keeps the user's files in it, unchanged",
          all(open(os.path.join(mine, r), "rb").read() == t for r, t in extra.items()))
    kept = ["analysis", "frames/frame_1.vtu", "frames/my_plot.png", "notes.txt"]
    check("--force names the files it kept, in the log and on stderr",
          all(r in log and r in out for r in kept), log)
    code, out = run("run", ko, "--out", mine, "--force", *quick)
    check("--force twice in a row works", code == 0 and os.path.exists(os.path.join(mine, "frames", "frame_00001.vtu")),
          f"code {code}: {out}")

    # A folder of a marked directory replaced by a symlink is not followed: the run is refused.
    elsewhere = os.path.join(tmp, "elsewhere")
    os.makedirs(elsewhere)
    open(os.path.join(elsewhere, "frame_00000.vtu"), "w").write("someone else's file")
    trap = os.path.join(tmp, "trap")
    run("run", ko, "--out", trap, *quick)
    shutil.rmtree(os.path.join(trap, "frames"))
    os.symlink(elsewhere, os.path.join(trap, "frames"))
    code, out = run("run", ko, "--out", trap, "--force", *quick)
    check("a symlinked frames/ in a marked directory is refused", code == 2 and "frames" in out and
          open(os.path.join(elsewhere, "frame_00000.vtu")).read() == "someone else's file", f"code {code}: {out}")

    # --restart continues only a marked directory written for the same case.
    ck = os.path.join(tmp, "ck")
    run("run", ko, "--out", ck, *quick, "--set", "run.checkpoint_interval=0.001")
    marker = os.path.join(ck, ".sedsph-run")
    text = open(marker).read()
    open(marker, "w").write(text.replace("fingerprint = \"", "fingerprint = \"0"))
    code, out = run("run", ko, "--restart", ck, *quick, "--set", "run.end_time=0.003")
    check("--restart refuses a marker of another case", code == 2 and "another case" in out, f"code {code}: {out}")
    os.remove(marker)
    code, out = run("run", ko, "--restart", ck, *quick, "--set", "run.end_time=0.003")
    check("--restart refuses a directory without the marker", code == 2 and ".sedsph-run" in out, f"code {code}: {out}")
    open(marker, "w").write(text)
    code, out = run("run", ko, "--restart", ck, *quick, "--set", "run.end_time=0.003")
    check("--restart continues its own marked directory", code == 0, f"code {code}: {out}")

sys.exit(finish())
