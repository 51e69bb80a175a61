"""Readers for sedsph run directories (frames.pvd + VTU frames, series.csv, profiles/*.csv).
Uses Debian's python3-numpy and python3-meshio only."""
import os
import xml.etree.ElementTree as ET

import numpy as np


def read_series(run_dir):
    """series.csv as a dict of numpy arrays (dt_limit kept as strings)."""
    path = os.path.join(run_dir, "series.csv")
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    out = {}
    for k, name in enumerate(header):
        col = [r[k] for r in rows]
        out[name] = np.array(col) if name == "dt_limit" else np.array(col, dtype=float)
    return out


def frame_list(run_dir):
    """[(time, path)] of the frames listed in frames.pvd."""
    root = ET.parse(os.path.join(run_dir, "frames.pvd")).getroot()
    return [(float(d.get("timestep")), os.path.join(run_dir, d.get("file"))) for d in root.iter("DataSet")]


def read_frame(path):
    """One VTU frame: dict with 'points' (N,2) and every point array by name."""
    import meshio
    m = meshio.read(path)
    out = {k: np.asarray(v) for k, v in m.point_data.items()}
    out["points"] = np.asarray(m.points)[:, :2]
    return out


def read_profile(path):
    """profiles/frame_NNNNN.csv: (time, dict of columns)."""
    with open(path) as f:
        t = float(f.readline().split("=")[1].split()[0])
    with open(path) as f:
        f.readline()
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2)
    return t, {n: data[:, k] for k, n in enumerate(names)}


def read_table(path):
    """A CSV of a run (series.csv, forces.csv, gauges/NAME.csv) or of measured data: lines
    starting with '#' are comments, the first other line the header; the rows as a float array,
    "dry", a word (series.csv's dt_limit) and a missing value of a short row as NaN. Returns
    (header, array)."""
    rows = [line.strip().split(",") for line in open(path) if line.strip() and not line.startswith("#")]
    head = rows[0]
    d = np.full((len(rows) - 1, len(head)), np.nan)
    for i, r in enumerate(rows[1:]):
        for k, v in enumerate(r[:len(head)]):
            try:
                d[i, k] = float(v)
            except ValueError:
                pass  # (dry, empty, or a word)
    return head, d


def write_results(path, **fields):
    """A results file of docs/results/ (JSON, written atomically): the fields, with the date and the
    commit of the checkout they were measured in, as tools/doc_tables.py prints them."""
    import datetime
    import json
    import subprocess
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    commit = subprocess.run(["git", "-C", src, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    with open(path + ".tmp", "w") as f:
        json.dump({"measured_on": datetime.date.today().isoformat(), "commit": commit, **fields}, f, indent=1)
    os.replace(path + ".tmp", path)


def find_sedsph():
    """The sedsph program the tools run: $SEDSPH if set, else the installed one beside these tools
    (PREFIX/share/sedsph/tools -> PREFIX/bin/sedsph), else the source tree's build/sedsph, else
    the first sedsph on PATH."""
    import shutil
    here = os.path.dirname(os.path.abspath(__file__))
    if os.environ.get("SEDSPH"):
        return os.environ["SEDSPH"]
    for cand in (os.path.join(here, "..", "..", "..", "bin", "sedsph"),
                 os.path.join(here, "..", "build", "sedsph")):
        if os.path.isfile(cand) and os.access(cand, os.X_OK):
            return os.path.normpath(cand)
    return shutil.which("sedsph") or "sedsph"


def resolution_cli(doc, dx, out):
    """The command line of a tool that runs a case at several dx (`run`) and compares the runs
    (`compare RUN ...`): the parser, and the compare subcommand's parser for its own options."""
    import argparse
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--sedsph", default=find_sedsph(), help="the program (default: sedsph_io.find_sedsph)")
    r.add_argument("--dx", type=float, nargs="+", default=dx)
    r.add_argument("--out", default=os.path.join("runs", out), help="the runs' folder (default: %(default)s)")
    r.add_argument("--threads", type=int)
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a further --set for every run (repeatable)")
    c = sub.add_parser("compare")
    c.add_argument("runs", nargs="+")
    c.add_argument("--figure")
    c.add_argument("--json")
    ap.subcommands = sub  # (a tool adds its own subcommands to it)
    return ap, c


def run_at_dx(a, case, dx, sets):
    """One run of `case` at dx into a.out/dx_<dx> with the --set values `sets` (the walls and
    blocks that move with dx)."""
    import subprocess
    cmd = [a.sedsph, "run", case, "--out", os.path.join(a.out, f"dx_{dx:g}"), "--force", "--quiet",
           "--set", f"numerics.dx={dx}"]
    for s in list(sets) + list(getattr(a, "set", None) or []):
        cmd += ["--set", s]
    cmd += ["--threads", str(a.threads)] if a.threads else []
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
