#!/usr/bin/python3
"""Validates a run directory's outputs against docs/schemas/ (docs/outputs.md), after running it.

  check_schemas.py RUN_DIR -- COMMAND ...   run COMMAND (exit code 0 expected), then check RUN_DIR
  check_schemas.py RUN_DIR --partial -- COMMAND ...   the same, exit code 3 (a partial result) accepted too
  check_schemas.py RUN_DIR --no-run         check an existing RUN_DIR
  check_schemas.py --self-test              the schemas are valid draft 2020-12 and reject broken documents

Every diagram.json, sweep.json, optimize.json, verify.json, flutter.json and simulation.json under RUN_DIR (the
sweep's diagrams/, a diagram's verify-*/ included) is validated against its schema; the command's
own result file must be among them. The CSV tables a script loads (branches/, curves/, orbits/,
special_points.csv, vg.csv, history.csv) must be plain tables: a header line first (no comment
line) and every row as wide as the header. Prints one line per file; exit 0 when all pass, 1
otherwise, 77 (skipped) without python3-jsonschema (tools/setup installs it).
"""
import copy
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCHEMA_DIR = os.path.join(os.path.dirname(HERE), "docs", "schemas")
KINDS = ("diagram", "sweep", "optimize", "verify", "flutter", "simulation")
COMMAND_KIND = {"diagram": "diagram", "sweep": "sweep", "optimize": "optimize", "verify": "verify",
                "flutter": "flutter", "simulate": "simulation"}
TABLE_DIRS = ("branches", "curves", "orbits")
TABLE_FILES = ("special_points.csv", "vg.csv", "history.csv", "history-inside.csv", "history-outside.csv",
               "orbit.csv", "simulation.csv")


def load_schemas():
    try:
        import jsonschema
    except ImportError:
        print("python3-jsonschema is not installed (Debian: apt-get install python3-jsonschema): skipped")
        sys.exit(77)
    out = {}
    for kind in KINDS:
        with open(os.path.join(SCHEMA_DIR, f"{kind}.schema.json")) as f:
            schema = json.load(f)
        jsonschema.Draft202012Validator.check_schema(schema)
        out[kind] = jsonschema.Draft202012Validator(schema)
    return out


def errors_of(validator, doc, limit=5):
    errs = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    return [f"{'/'.join(str(p) for p in e.absolute_path) or '(top)'}: {e.message[:300]}" for e in errs[:limit]]


def check_table(path):
    """'' when path is a plain CSV table, else what is wrong."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return "empty"
    if rows[0] and rows[0][0].startswith("#"):
        return "starts with a comment line"
    width = len(rows[0])
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != width:
            return f"line {i} has {len(r)} fields, the header {width}"
    return ""


def check_dir(run_dir, validators, expect=None):
    failures, seen = 0, set()
    for root, dirs, files in os.walk(run_dir):
        dirs.sort()
        for name in sorted(files):
            path = os.path.join(root, name)
            rel = os.path.relpath(path, run_dir)
            kind = name[:-5] if name.endswith(".json") else None
            if kind in validators:
                with open(path) as f:
                    doc = json.load(f)
                errs = errors_of(validators[kind], doc)
                if os.path.abspath(root) == os.path.abspath(run_dir):
                    seen.add(kind)
                print(("ok    " if not errs else "FAIL  ") + f"{rel}: {kind}.schema.json")
                for e in errs:
                    print(f"        {e}")
                failures += bool(errs)
            elif name.endswith(".csv") and (name in TABLE_FILES or os.path.basename(root) in TABLE_DIRS):
                why = check_table(path)
                print(("ok    " if not why else "FAIL  ") + f"{rel}: plain table" + (f" ({why})" if why else ""))
                failures += bool(why)
    if expect and expect not in seen:
        print(f"FAIL  {run_dir}: no {expect}.json")
        failures += 1
    return failures


def result_kind(command):
    """The result file of an aerobif command line: diagram, sweep, optimize, verify, flutter or simulation."""
    for a in command[1:]:
        if a in COMMAND_KIND:
            return COMMAND_KIND[a]
    return None


def self_test(validators):
    """Each schema accepts a minimal right document and rejects the same with one thing broken."""
    failures = 0
    branch = {"id": 1, "kind": "equilibrium", "from": "start", "complete": True, "stop_reason": "", "warnings": [],
              "points": [{"p": 1.0, "u": [0.0], "stable": True, "n_unstable": 0, "monitors": {}}],
              "special": [{"p": 2.0, "u": [0.0], "stable": True, "n_unstable": 0, "monitors": {}, "label": "HB1",
                           "type": "HB", "row": 0, "located": "converged", "bracket": [2.0, 2.0],
                           "eigenvalues": [[0.0, 1.0]], "omega": 1.0, "l1": -1.0, "criticality": "supercritical"}]}
    diagram = {"parameter": "b", "states": ["x"], "monitors": [], "units": {"b": "-", "x": "-"}, "model": "user",
               "default_measure": "x", "plot_units": "si", "status": "complete", "warnings": [],
               "aerobif_version": "0", "aerobif_commit": "69aacd4c1e2a", "branches": [branch]}
    broken = []
    d = copy.deepcopy(diagram); del d["branches"][0]["special"][0]["omega"]; broken.append(("HB without omega", d))
    d = copy.deepcopy(diagram); d["branches"][0]["kind"] = "cycle"; broken.append(("unknown branch kind", d))
    d = copy.deepcopy(diagram); d["status"] = "done"; broken.append(("unknown status", d))
    d = copy.deepcopy(diagram); d["branches"][0]["points"][0]["n_unstable"] = -1; broken.append(("n_unstable < 0", d))
    d = copy.deepcopy(diagram); d["branches"][0]["kind"] = "periodic"; broken.append(("equilibrium points on a periodic branch", d))
    d = copy.deepcopy(diagram); del d["aerobif_commit"]; broken.append(("no aerobif_commit", d))
    d = copy.deepcopy(diagram); d["aerobif_commit"] = "v0.1"; broken.append(("a commit that is not a git hash", d))
    failures += not expect(validators["diagram"], "diagram: a minimal diagram", diagram, True)
    for what, doc in broken:
        failures += not expect(validators["diagram"], f"diagram: {what}", doc, False)
    curve = {"id": 1, "kind": "HB", "type": "HB", "from": ["HB1"], "complete": True, "closed": False, "stop_reason": "",
             "csv": "curves/1.csv", "points": [{"p": [0.0, -1.0], "u": [0.0, 0.0], "omega": 1.0, "l1": -0.1,
                                                "n_unstable_other": 0, "stable_elsewhere": True, "arclength": 0.0}],
             "special": [], "discontinuities": []}
    sweep = {"parameters": ["b1", "b2"], "p_order": ["b1", "b2"], "states": ["x", "y"], "units": {}, "model": "user",
             "ranges": [[-1, 1], [-1.5, 1]], "plot_units": "si", "aerobif_version": "0", "aerobif_commit": "unknown", "status": "complete",
             "warnings": [], "diagrams": [], "curves": [curve], "seconds": 1.0}
    failures += not expect(validators["sweep"], "sweep: a minimal sweep", sweep, True)
    d = copy.deepcopy(sweep); d["curves"][0]["points"][0]["p"] = [0.0]; failures += not expect(
        validators["sweep"], "sweep: a p that is not a pair", d, False)
    d = copy.deepcopy(sweep); del d["p_order"]; failures += not expect(validators["sweep"], "sweep: no p_order", d, False)
    d = copy.deepcopy(sweep); d["curves"][0]["kind"] = "hopf"; failures += not expect(
        validators["sweep"], "sweep: unknown curve kind", d, False)
    settled = {"kind": "periodic", "trend": None, "period": 2.0, "cycles": 20, "period_change": 1e-9,
               "amplitude_change": 1e-9}
    quantity = dict(settled, min=-1.0, max=1.0, mean=0.0, crossings_per_period=1, window=[10.0, 50.0])
    simulation = {"case": "c", "model": "user", "states": ["x"], "monitors": [], "units": {"t": "-", "x": "-"},
                  "parameters": {"mu": 0.5}, "status": "complete",
                  "integration": {"method": "bdf", "rtol": 1e-8, "atol": 1e-10, "t_end": 60.0, "dt_output": 0.03,
                                  "max_step": None, "max_steps": 1000000, "status": "success", "message": "",
                                  "t_reached": 60.0, "t_last_sample": 60.0, "samples": 2001, "steps": 900,
                                  "rhs_evals": 1200, "jacobian_evals": 40, "error_test_failures": 3,
                                  "nonlinear_failures": 0, "jacobian": "exact", "wall_time_s": 0.01},
                  "initial": {"from": "initial", "u0": [0.1]}, "final": {"t": 60.0, "u": [0.5]},
                  "settled": dict(settled, states={"x": quantity}, monitors={}, cycle_tolerance=1e-3),
                  "default_measure": "x", "plot_units": "si", "phase": [], "warnings": [], "aerobif_version": "0",
                  "aerobif_commit": "unknown"}
    failures += not expect(validators["simulation"], "simulation: a minimal simulation", simulation, True)
    d = copy.deepcopy(simulation); d["settled"]["period"] = None; failures += not expect(
        validators["simulation"], "simulation: a periodic settling without a period", d, False)
    d = copy.deepcopy(simulation); d["initial"]["from"] = "equilibrium"; failures += not expect(
        validators["simulation"], "simulation: a start from the equilibrium without its eigenvector", d, False)
    # The CSV check: a comment line first, or a row wider than the header, is not a plain table.
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for what, text, valid in (("a plain table", "t,x\n0,1\n", True),
                                  ("a table after a comment line", "# orbit UZ1\nt,x\n0,1\n", False),
                                  ("a row wider than the header", "t,x\n0,1,2\n", False)):
            path = os.path.join(tmp, "t.csv")
            with open(path, "w") as f:
                f.write(text)
            ok = (check_table(path) == "") == valid
            print(("ok    " if ok else "FAIL  ") + f"csv: {what} is {'accepted' if valid else 'rejected'}")
            failures += not ok
    return failures


def expect(validator, what, doc, valid):
    ok = validator.is_valid(doc) == valid
    print(("ok    " if ok else "FAIL  ") + f"{what} is {'accepted' if valid else 'rejected'}")
    return ok


def main(argv):
    if argv[1:2] == ["--self-test"]:
        return 1 if self_test(load_schemas()) else 0
    if len(argv) < 3:
        print(__doc__)
        return 2
    run_dir = argv[1]
    validators = load_schemas()
    expect_kind = None
    args = argv[2:]
    accepted = (0,)
    if args[:1] == ["--partial"]:
        accepted, args = (0, 3), args[1:]
    if args[:1] == ["--no-run"]:
        pass
    elif args[:1] == ["--"]:
        command = args[1:]
        expect_kind = result_kind(command)
        rc = subprocess.run(command).returncode
        print(("ok    " if rc in accepted else "FAIL  ") + f"exit code {rc} of {' '.join(command)}")
        if rc not in accepted:
            return 1
    else:
        print(__doc__)
        return 2
    return 1 if check_dir(run_dir, validators, expect_kind) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
