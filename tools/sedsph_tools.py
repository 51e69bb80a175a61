#!/usr/bin/python3
"""sedsph-tools: the post-processing tools behind one command.

  sedsph-tools                      list the tools
  sedsph-tools TOOL [ARGS...]       run one (sedsph-tools TOOL --help for its options)

Installed as PREFIX/bin/sedsph-tools, it runs the tools of PREFIX/share/sedsph/tools, which find
the sedsph of PREFIX/bin (sedsph_io.find_sedsph); in the source tree, tools/sedsph_tools.py runs the
tools beside it, which find build/sedsph. Debian's python3 only."""
import os
import subprocess
import sys

# The user-facing tools: command name -> script (the others are the project's own build tools).
TOOLS = {
    "plot-frames": "plot_frames.py",
    "plot-csv": "plot_csv.py",
    "gauge": "gauge.py",
    "analyze-collapse": "analyze_collapse.py",
    "collapse-aspect": "collapse_aspect.py",
    "dambreak-front": "dambreak_front.py",
    "hydrostatic": "hydrostatic.py",
    "bingham": "bingham.py",
    "spinewine": "spinewine.py",
    "rondon": "rondon.py",
    "lobovsky": "lobovsky.py",
    "wavemaker": "wavemaker.py",
    "standing-wave": "standing_wave.py",
    "wall-checks": "wall_checks.py",
}


def tools_dir():
    here = os.path.dirname(os.path.realpath(__file__))
    if os.path.isfile(os.path.join(here, "sedsph_io.py")):
        return here  # the source tree
    return os.path.join(here, "..", "share", "sedsph", "tools")  # PREFIX/bin -> PREFIX/share


def summary(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    start = text.find('"""')
    return text[start + 3:].split("\n", 1)[0].strip() if start >= 0 else ""


def main(argv):
    where = os.path.normpath(tools_dir())
    if len(argv) < 2 or argv[1] in ("-h", "--help", "list"):
        print(__doc__.split("\n\n")[0])
        print(f"\ntools ({where}):")
        for name, script in TOOLS.items():
            print(f"  {name:17s} {summary(os.path.join(where, script))}")
        return 0
    name = argv[1]
    if name not in TOOLS:
        print(f"sedsph-tools: unknown tool '{name}'; expected one of: {', '.join(TOOLS)}", file=sys.stderr)
        return 2
    # (the tool finds the program itself: sedsph_io.find_sedsph)
    return subprocess.run(["/usr/bin/python3", os.path.join(where, TOOLS[name])] + argv[2:]).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv))
