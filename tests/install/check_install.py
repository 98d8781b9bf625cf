#!/usr/bin/env python3
"""The install rules, end to end (ctest "install: ..."; standard-library Python 3):

    check_install.py --build BUILD --source SOURCE --work WORKDIR

1. cmake --install BUILD --prefix WORKDIR/staged, then the tree is moved to WORKDIR/prefix, so
   nothing can rely on the prefix compiled in: the installed binary finds its plot scripts and
   its Python package next to itself (PREFIX/bin/../share/aerobif).
2. PREFIX/bin/aerobif --version: the version, a commit line, MPI and CGNS yes/no, and the plot
   scripts of PREFIX (not the source tree's), with AEROBIF_PLOT_DIR removed from the environment.
3. PREFIX/bin/aerobif diagram PREFIX/share/aerobif/cases/brusselator.toml --out WORKDIR/run:
   exit 0 and diagram.png, a PNG image, drawn by the installed scripts.
4. The man page and the bash completion are there, and the completion is valid bash offering
   the subcommands.
5. examples/continuation-api configured against PREFIX alone (-DCMAKE_PREFIX_PATH=PREFIX:
   find_package(aerobif)), built, run with a = 2: its Hopf point at the closed form b = 1 + a^2
   with omega = a, l1 < 0, the smallest cycle's period near 2 pi / a and stable, and the Hopf
   curve in (a, b) on the parabola b = 1 + a^2.
Exit 0 when every check holds; otherwise the failed checks on stderr, exit 1.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)
    return ok


def run(cmd, env=None, cwd=None):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd)
    if r.returncode != 0:
        sys.stderr.write(f"$ {' '.join(cmd)}\nexit {r.returncode}\n{r.stdout}{r.stderr}\n")
    return r


def magic(path):
    """The first 8 bytes of a file (b"" if it is not there)."""
    if not os.path.isfile(path):
        return b""
    with open(path, "rb") as f:
        return f.read(8)


def rel_close(x, ref, rel):
    return abs(x - ref) <= rel * abs(ref)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--cmake", default="cmake")
    args = ap.parse_args()
    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    staged, prefix = os.path.join(work, "staged"), os.path.join(work, "prefix")

    # 1. Install, then move the tree.
    r = run([args.cmake, "--install", args.build, "--prefix", staged])
    if not check(r.returncode == 0, "cmake --install succeeds"):
        return 1
    os.rename(staged, prefix)
    aerobif = os.path.join(prefix, "bin", "aerobif")
    share = os.path.join(prefix, "share", "aerobif")
    for path in ("bin/aerobif", "share/aerobif/plot/plot_diagram.py", "share/aerobif/cases/brusselator.toml",
                 "share/man/man1/aerobif.1", "share/bash-completion/completions/aerobif",
                 "include/cont/equilibrium_run.hpp", "include/models/hgw/hgw_model.hpp",
                 "lib/cmake/aerobif/aerobifConfig.cmake", "lib/cmake/aerobif/aerobifConfigVersion.cmake",
                 "lib/cmake/aerobif/aerobifTargets.cmake", "share/doc/aerobif/README.md"):
        check(os.path.exists(os.path.join(prefix, path)), f"installed {path}")
    if os.path.isdir(os.path.join(args.source, "python", "aerobif")):
        check(os.path.isfile(os.path.join(share, "python", "aerobif", "__init__.py")),
              "installed share/aerobif/python/aerobif/__init__.py")

    env = {k: v for k, v in os.environ.items() if k not in ("AEROBIF_PLOT_DIR", "AEROBIF_PYTHON")}

    # 2. --version.
    r = run([aerobif, "--version"], env=env)
    out = r.stdout
    check(r.returncode == 0, "aerobif --version exits 0")
    check(re.match(r"aerobif \d+\.\d+\.\d+\n", out) is not None, "--version starts with 'aerobif X.Y.Z'")
    check(re.search(r"^commit: ([0-9a-f]{12}(-dirty)?|unknown)$", out, re.M) is not None,
          "--version gives the commit (12 hex digits) or 'unknown'")
    for part in ("MPI", "CGNS"):
        check(re.search(rf"^{part}: (yes|no)", out, re.M) is not None, f"--version says whether {part} is built in")
    m = re.search(r"^plot scripts: (.*)$", out, re.M)
    check(m is not None and os.path.realpath(m.group(1)) == os.path.realpath(os.path.join(share, "plot")),
          "the installed binary takes the installed plot scripts (PREFIX/share/aerobif/plot)")
    if os.path.isdir(os.path.join(share, "python", "aerobif")):
        m = re.search(r"^python package: (.*)$", out, re.M)
        check(m is not None and os.path.realpath(m.group(1)) == os.path.realpath(os.path.join(share, "python")),
              "the installed binary takes the installed Python package (PREFIX/share/aerobif/python)")

    # 3. A diagram with its plot, from the installed case.
    run_dir = os.path.join(work, "run")
    r = run([aerobif, "diagram", os.path.join(share, "cases", "brusselator.toml"), "--out", run_dir, "--quiet"],
            env=env, cwd=work)
    check(r.returncode == 0, "installed aerobif diagram brusselator.toml exits 0")
    check("no plot" not in r.stdout + r.stderr, "no 'no plot' warning")
    check(magic(os.path.join(run_dir, "diagram.png")) == b"\x89PNG\r\n\x1a\n", "diagram.png exists and is a PNG image")

    # 4. Man page and completion.
    with open(os.path.join(prefix, "share/man/man1/aerobif.1"), encoding="utf-8") as f:
        man = f.read()
    check(man.startswith('.\\"') and ".TH AEROBIF 1" in man and ".SS diagram" in man and "AEROBIF_PLOT_DIR" in man,
          "the man page has its title, the diagram command and the environment")
    completion = os.path.join(prefix, "share/bash-completion/completions/aerobif")
    bash = shutil.which("bash")
    if bash:
        script = (f"source '{completion}'; COMP_WORDS=(aerobif di); COMP_CWORD=1; _aerobif; echo \"${{COMPREPLY[*]}}\";"
                  "COMP_WORDS=(aerobif plot r --units ''); COMP_CWORD=4; _aerobif; echo \"${COMPREPLY[*]}\"")
        r = run([bash, "-c", script])
        check(r.returncode == 0 and r.stdout.splitlines()[:2] == ["diagram", "si imperial"],
              "bash completion offers 'diagram' for 'di' and si/imperial for plot --units")

    # 5. The example program against the installed package only.
    example_build = os.path.join(work, "example-build")
    r = run([args.cmake, "-S", os.path.join(prefix, "share", "doc", "aerobif", "examples", "continuation-api"),
             "-B", example_build, f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"])
    if not check(r.returncode == 0, "the installed example configures with find_package(aerobif)"):
        return report()
    r = run([args.cmake, "--build", example_build])
    if not check(r.returncode == 0, "the example builds against aerobif::cont_core"):
        return report()
    a = 2.0
    r = run([os.path.join(example_build, "brusselator_continuation"), str(a)])
    check(r.returncode == 0, "the example runs")
    hb = re.search(r"^HB1: b = (\S+)\s+omega = (\S+)\s+l1 = (\S+) \((\w+), (\w+)\)", r.stdout, re.M)
    if check(hb is not None, "the example reports HB1"):
        b, omega, l1 = float(hb.group(1)), float(hb.group(2)), float(hb.group(3))
        # The location tolerance (1e-11 in arclength) leaves orders of magnitude below 1e-8.
        check(rel_close(b, 1 + a * a, 1e-8), f"HB1 at b = 1 + a^2 = {1 + a * a} (found {b})")
        check(rel_close(omega, a, 1e-8), f"omega = a = {a} (found {omega})")
        check(l1 < 0 and hb.group(4) == "supercritical" and hb.group(5) == "converged",
              f"l1 < 0, supercritical, located (found {l1}, {hb.group(4)}, {hb.group(5)})")
    cyc = re.search(r"^smallest cycle: b = (\S+)\s+period = (\S+) .*stable = (\w+)", r.stdout, re.M)
    if check(cyc is not None, "the example reports its smallest cycle"):
        # The first cycle is within about 1e-4 of the Hopf point in b; its period differs from
        # 2 pi / omega by O(b - b_H), measured 4e-5 relative: 1e-3 is the bound.
        T = float(cyc.group(2))
        check(rel_close(T, 2 * math.pi / a, 1e-3), f"smallest cycle's period near 2 pi / a = {2 * math.pi / a} (found {T})")
        check(cyc.group(3) == "true", "the cycles born at a supercritical Hopf point are stable")
    curve = re.search(r"^hopf curve: (\d+) points, a from (\S+) to (\S+), max \|b - \(1 \+ a\^2\)\| / b = (\S+)$",
                      r.stdout, re.M)
    if check(curve is not None, "the example reports its Hopf curve"):
        lo, hi, worst = float(curve.group(2)), float(curve.group(3)), float(curve.group(4))
        check(lo <= 0.5 + 1e-6 and hi >= 3.0 - 1e-6, f"the Hopf curve spans a in [0.5, 3] (found [{lo}, {hi}])")
        # Every point is a converged Hopf point (Newton to 1e-10): measured 2e-15.
        check(worst <= 1e-9, f"the Hopf curve is b = 1 + a^2 (relative deviation {worst})")
    return report()


def report():
    if failures:
        sys.stderr.write(f"{len(failures)} check(s) failed:\n" + "".join(f"  {f}\n" for f in failures))
        return 1
    print("all install checks hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
