#!/usr/bin/python3
"""An installed sedsph, away from the source tree: `cmake --install BUILD --prefix TMP`, then from
another empty directory TMP/bin/sedsph runs an installed case, and TMP/bin/sedsph-tools lists the
tools and runs one of them on that run (it must find the installed program and data).

  test_install.py BUILD_DIR"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402


def main():
    build = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        prefix, work = os.path.join(tmp, "prefix"), os.path.join(tmp, "work")
        os.makedirs(work)
        r = subprocess.run(["cmake", "--install", build, "--prefix", prefix], capture_output=True, text=True)
        check("cmake --install succeeds", r.returncode == 0, r.stderr[-2000:])
        sedsph, tools = os.path.join(prefix, "bin", "sedsph"), os.path.join(prefix, "bin", "sedsph-tools")
        share = os.path.join(prefix, "share", "sedsph")
        for rel in ("cases/hydrostatic_tank.toml", "data/README.md", "docs/MODEL.md", "tools/sedsph_io.py"):
            check(f"installed {rel}", os.path.isfile(os.path.join(share, rel)))
        env = {k: v for k, v in os.environ.items() if k != "SEDSPH"}
        case = os.path.join(share, "cases", "hydrostatic_tank.toml")
        r = subprocess.run([sedsph, "run", case, "--out", "tank", "-q", "--set", "run.end_time=0.02",
                            "--set", "run.output_interval=0.01"], cwd=work, env=env, capture_output=True, text=True)
        check("the installed sedsph runs an installed case from another directory", r.returncode == 0,
                r.stderr[-2000:])
        check("the run's frames are written", os.path.isfile(os.path.join(work, "tank", "frames.pvd")))
        r = subprocess.run([tools], cwd=work, env=env, capture_output=True, text=True)
        check("sedsph-tools lists the tools", r.returncode == 0 and "plot-frames" in r.stdout, r.stdout + r.stderr)
        r = subprocess.run([tools, "plot-csv", "tank/series.csv", "kinetic_energy", "--out", "ke.png"], cwd=work,
                           env=env, capture_output=True, text=True)
        check("sedsph-tools plot-csv draws the run's series", r.returncode == 0 and
                os.path.isfile(os.path.join(work, "ke.png")), r.stdout + r.stderr)
        r = subprocess.run([tools, "no-such-tool"], cwd=work, env=env, capture_output=True, text=True)
        check("an unknown tool is refused with exit 2", r.returncode == 2 and "unknown tool" in r.stderr, r.stderr)
        # the installed tools find the installed program (not a source tree's build/sedsph)
        probe = ("import sys; sys.path.insert(0, sys.argv[1]); import sedsph_io; print(sedsph_io.find_sedsph())")
        r = subprocess.run(["/usr/bin/python3", "-c", probe, os.path.join(share, "tools")], cwd=work, env=env,
                           capture_output=True, text=True)
        check("the installed tools find the installed sedsph",
                os.path.realpath(r.stdout.strip()) == os.path.realpath(sedsph), r.stdout + r.stderr)
    return finish()


if __name__ == "__main__":
    sys.exit(main())
