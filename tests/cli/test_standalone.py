#!/usr/bin/python3
"""The repository stands alone: a user's clone has nothing beside it.

  test_standalone.py SOURCE_DIR

- no tracked file names a folder outside the repository (the parent's shared/ folder, written
  as a path or as a path join);
- every data/*.csv opens with a provenance header (# lines naming its source) and is listed in
  data/README.md, and every data/ file that a tracked file names exists."""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

# (built from parts, so that this file does not name what it looks for)
PARENT_SHARED = [re.compile(re.escape("..") + r"[/\\]+" + "shared"),
                 re.compile(r"""["']\.\.["']\s*,\s*["']\.\.["']\s*,\s*["']""" + "shared" + """["']"""),
                 re.compile(r"""SRC\s*,\s*["']\.\.["']\s*,\s*["']""" + "shared" + """["']""")]


def tracked_files(src):
    r = subprocess.run(["git", "-C", src, "ls-files", "-z"], capture_output=True, text=True)
    if r.returncode == 0 and r.stdout:
        return [f for f in r.stdout.split("\0") if f]
    files = []  # (not a git checkout: every file under the tree, build folders aside)
    for root, dirs, names in os.walk(src):
        dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build") and d != "runs"]
        files += [os.path.relpath(os.path.join(root, n), src) for n in names]
    return files


def main():
    src = os.path.abspath(sys.argv[1])
    files = tracked_files(src)
    check("the tree has files", len(files) > 50, len(files))
    offenders, named = [], set()
    for rel in files:
        path = os.path.join(src, rel)
        if rel.endswith((".png", ".vtu")) or not os.path.isfile(path):
            continue
        try:
            text = open(path, encoding="utf-8").read()
        except UnicodeDecodeError:
            continue
        for k, line in enumerate(text.splitlines(), 1):
            if any(p.search(line) for p in PARENT_SHARED):
                offenders.append(f"{rel}:{k}: {line.strip()[:100]}")
        named.update(re.findall(r"data/([A-Za-z0-9_.{}-]+\.csv)", text))
    check("no tracked file names a folder beside the repository", not offenders, "\n  " + "\n  ".join(offenders))
    data = os.path.join(src, "data")
    csvs = sorted(f for f in os.listdir(data) if f.endswith(".csv"))
    readme = open(os.path.join(data, "README.md"), encoding="utf-8").read()
    for f in csvs:
        head = []
        with open(os.path.join(data, f), encoding="utf-8") as fh:
            for line in fh:
                if not line.startswith("#"):
                    break
                head.append(line)
        header = "".join(head).lower()
        check(f"data/{f} has a provenance header", len(head) >= 2 and ("source" in header or "digitis" in header),
              "".join(head))
        stem = f.split("_P")[0] if f.startswith("lobovsky") else f
        check(f"data/{f} is listed in data/README.md", f in readme or stem in readme)
    for f in sorted(named):
        if "{" in f:  # a pattern (lobovsky2014_H300_{}.csv): some file must match it
            pat = re.compile(re.escape(f).replace(r"\{\}", ".+"))
            check(f"data/{f} (a pattern) matches a file of data/", any(pat.fullmatch(c) for c in csvs))
        else:
            check(f"data/{f}, named in the tree, exists", f in csvs)
    return finish()


if __name__ == "__main__":
    sys.exit(main())
