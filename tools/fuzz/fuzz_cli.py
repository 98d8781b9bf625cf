#!/usr/bin/python3
"""Fuzz pass over aerobif's case files and command-line arguments (issue 14, tools/fuzz/README.md).

Sample runs:
  /usr/bin/python3 tools/fuzz/fuzz_cli.py --binary build-asan/tools/aerobif --seed 1 --count 500
  /usr/bin/python3 tools/fuzz/fuzz_cli.py --binary build-asan/tools/aerobif --seed 2 --count 200 \
      --only diagram,simulate --timeout 20 --report /tmp/aerobif-fuzz-findings.jsonl

Each run mutates one of the project's case files (models/cases/*.toml; the cfd-* ones with a tiny
mesh forced by --set) or one of the small user-model cases below, and/or the arguments of one
subcommand, then runs the binary under `timeout` in a fresh scratch directory under /tmp with
ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 and UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1.
Runs are kept short by --set of small settings (max_points, t_end, mode counts, ...) wherever the
mutation does not target that key.

A FINDING is: a sanitizer report on stderr; a crash (a signal other than the timeout's); exit 1
("internal error" is for bugs only; a write failure inside the scratch directory is one too); an
exit code outside {0, 2, 3}; exit 2 with more than one line on stderr (plot warnings aside); a run
that reaches the timeout. Findings go to --report as JSON lines (case text, args, exit code, first
lines of stderr, the mutations applied) and a summary is printed. Findings that match an item
already being fixed elsewhere (KNOWN below) are reported as known; the exit status is 1 if there
is any other finding (any finding at all with --strict), else 0.

No dependencies beyond the Python 3.11 standard library (tomllib reads the case files).
"""
import argparse
import collections
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SUBCOMMANDS = ["diagram", "simulate", "flutter", "verify", "sweep", "optimize", "list", "plot", "cfd"]

# ---------------------------------------------------------------------------------------------
# Small user-model cases of our own (fast under ASan).
OWN_CASES = {
    "own-fold.toml": """[model]
states = ["x"]
[model.parameters]
p = -1.0
[model.equations]
x = "p - x^2"
[continuation]
parameter = "p"
range = [-1.0, 1.0]
start = { x = 1.0 }
""",
    "own-hopf.toml": """[model]
states = ["x", "y"]
[model.parameters]
mu = -0.5
w = 1.0
[model.equations]
x = "mu*x - w*y - x*(x^2 + y^2)"
y = "w*x + mu*y - y*(x^2 + y^2)"
[continuation]
parameter = "mu"
range = [-0.5, 0.5]
at = [0.25]
[continuation.periodic]
ntst = 10
max_points = 10
[simulate]
t_end = 5.0
perturb = 0.01
[plot]
measure = "x"
""",
    "own-sweep.toml": """[model]
states = ["x"]
[model.parameters]
a = -1.0
b = 0.0
[model.equations]
x = "a + b*x - x^3"
[continuation]
parameter = "a"
range = [-1.0, 1.0]
start = { x = -1.0 }
[sweep]
parameter = "b"
range = [-1.0, 2.0]
max_points = 20
""",
    "own-functions.toml": """[model]
states = ["x", "y", "z"]
[model.parameters]
p = 0.1
q = 2.0
[model.equations]
x = "-x + p*sin(y) + atan2(y, q) - tanh(z)"
y = "-y + min(x, p) + max(z, 0) + abs(x)^1.5"
z = "-z + exp(-x^2)*cos(p) + log(q) + sqrt(q)*sinh(p) - cosh(p) + 1 + pi*0"
[continuation]
parameter = "p"
range = [0.0, 1.0]
[simulate]
t_end = 2.0
initial = { x = 0.1, y = 0.0, z = 0.0 }
""",
}

# Small settings forced (by --set) per subcommand unless the mutation targets the key; only keys
# whose table the case has (or that the command creates anyway) are forced.
FORCE_COMMON_HGW = {"model.options.modes_v": "1", "model.options.modes_w": "1", "model.options.modes_phi": "1"}
FORCE = {
    "diagram": {"continuation.max_points": "30", "continuation.periodic.max_points": "10",
                "continuation.periodic.ntst": "10"},
    "simulate": {"simulate.t_end": "2.0", "simulate.max_steps": "20000"},
    "flutter": {"flutter.points": "20"},
    "sweep": {"continuation.max_points": "30", "continuation.periodic.enabled": "false",
              "sweep.max_points": "20"},
    "optimize": {"optimize.max_evaluations": "2", "continuation.max_points": "30"},
    "verify": {}, "list": {}, "plot": {},
    "cfd": {"cfd.mesh.points_around": "16", "cfd.mesh.o_grid_cells": "3", "cfd.mesh.far_field_radius": "3",
            "cfd.solver.max_iterations": "3", "cfd.solver.checkpoint_every": "2", "cfd.solver.print_every": "1"},
}
FORCE_CFD_WING = {"cfd.mesh.wing_layers": "1", "cfd.mesh.beyond_layers": "1"}

# Items another developer is fixing at the same time (issue 14 items 7, 8, 9, 12): a finding that
# matches one is reported as known, not fixed here.
KNOWN = {
    "int-wrap": "integer wrap of max_points/modes_v (issue 14 item 8)",
    "regular-file": "regular-file checks: /dev/zero, FIFO (issue 14 item 9)",
    "option-quote": "quotes/newlines in model option strings (issue 14 item 7)",
    "tiny-L": "L = 1e-300 (issue 14 item 7)",
    "run-json-shape": "list/plot on a diagram.json of unexpected shape (issue 14 item 7)",
    "plot-measure": "plot --measure nosuch (issue 14 item 7)",
    "verify-tol": "verify --atol inf / non-finite tolerances (issue 14 item 12)",
    "verify-periods": "verify --periods 2147483647 (issue 14 item 12)",
    "t-end-huge": "t_end = 1e300 (issue 14 item 12)",
    "dots-name": "a case named \"...toml\" (issue 14 item 12)",
    "dt-output": "dt_output huge (issue 14 item 12)",
}

# ---------------------------------------------------------------------------------------------
# TOML writing (tomllib reads only).


class Raw:
    """A TOML value written verbatim (e.g. -0, +nan, 0x10, an out-of-range integer)."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return f"Raw({self.text!r})"


def toml_string(s):
    out = ['"']
    for ch in s:
        o = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif o < 0x20 or o == 0x7F:
            out.append(f"\\u{o:04X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def toml_key(k):
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else toml_string(k)


def toml_value(v):
    if isinstance(v, Raw):
        return v.text
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dump_toml(doc):
    lines = []

    def table(d, prefix):
        scalars = [(k, v) for k, v in d.items() if not isinstance(v, dict)]
        subs = [(k, v) for k, v in d.items() if isinstance(v, dict)]
        if prefix and (scalars or not subs):
            lines.append("[" + ".".join(toml_key(p) for p in prefix) + "]")
        for k, v in scalars:
            lines.append(f"{toml_key(k)} = {toml_value(v)}")
        for k, v in subs:
            table(v, prefix + [k])

    table(doc, [])
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# Values.

EXTREME_NUMBERS = [0, Raw("-0"), Raw("-0.0"), 1e-300, 1e300, -1e308, 4294967297, 9223372036854775807,
                   -9223372036854775808, Raw("9223372036854775808"), 2147483647, 2147483648, -1, -2147483649,
                   float("nan"), float("inf"), float("-inf"), Raw("+nan"), Raw("-nan"), Raw("1e309"),
                   Raw("4.9e-324"), 2.2250738585072014e-308, 1.7976931348623157e308, Raw("0x7fffffffffffffff"),
                   Raw("0o777"), Raw("0b1"), Raw("1_000_000"), 0.5, 1e-12, 1e15, 3]
WEIRD_STRINGS = ["", " ", "\"", "'", "\"\"\"", "\\", "a\nb", "\n", "\r\n", "a\u0000b", "\u0000", "\t",
                 "x\"; y", "ümlaut", "日本語", "\U0001F600", "\u202e", "\ufeff", "%s%n%x", "{}", "{0}{1}",
                 "$(id)", "`id`", "..", "../../x", "/", "/dev/null", "-", "--help", "nan", "inf", "1e999",
                 "a" * 5000, "x" * 70000, "[model]", "x = 1\n[continuation]", "\x7f", "\x01\x02"]
IDENT_STRINGS = ["x", "y", "p", "pi", "exp", "sin", "x y", "1x", "x.y", "_", "__", "a-b", "ä", "", "x\u0000",
                 "V", "L", "norm", "t", "e", "inf", "nan", "x" * 300]
EXPRESSIONS = [
    "", " ", "x", "(", ")", "()", "(x", "x)", "x +", "* x", "x ** 2", "x^", "^x", "x^^2", "1/0", "0/0", "-1/0",
    "x^1e308", "x^-1e308", "1e308*1e308", "(-1)^0.5", "0^0", "0^-1", "log(-1)", "log(0)", "sqrt(-1)", "exp(1e308)",
    "exp(710)", "asin(2)", "acos(-2)", "atan2(0, 0)", "tan(pi/2)", "min(x)", "max(x, x, x)", "sin()", "sin(x,)",
    "sin(,x)", "sin x", "pi(1)", "x(1)", "nosuch(x)", "nosuch", "1e", "1e+", "1e999", "1e-999", ".5", "5.", "1.2.3",
    "2x", "0x10", "1_000", "x²", "ｘ", "x×2", "x\u00a0+1", "x # comment", "x; y", "x,y", "'x'", "\"x\"", "\\x",
    "x\u0000", "\u0000", "x\n+\n1", "\t x \t", "-" * 600 + "x", "+" * 600 + "x", "(" * 499 + "x" + ")" * 499,
    "(" * 501 + "x" + ")" * 501, "(" * 20000 + "x" + ")" * 20000, "(" * 300 + "x", "x" + ")" * 300,
    "x" + "^x" * 400, "x" + "^2" * 30, "2^2^2^2^2^2^2^2^2^2", "x^(x^(x^(x^(x^x))))", "sin(" * 300 + "x" + ")" * 300,
    "exp(" * 40 + "x" + ")" * 40, "+".join(["x"] * 3000), "*".join(["x"] * 300), "/".join(["x"] * 300),
    "-".join(["1e308"] * 100), "x^0.5^0.5", "abs(x)^-0.5", "x^4294967297", "x^2147483648", "x^-2147483649",
    "x^16", "x^17", "x^-16", "x^1.0000000000000002", "atan2(x)", "max(x,)", "min(,)", "pi", "pi^pi^pi^pi",
]


def random_value(rng, kind=None):
    kind = kind or rng.choice(["string", "int", "float", "bool", "array", "table", "raw"])
    if kind == "string":
        return rng.choice(WEIRD_STRINGS)
    if kind == "int":
        return rng.choice([0, -1, 1, 2, 4294967297, 9223372036854775807, -9223372036854775808, 2147483647])
    if kind == "float":
        return rng.choice([0.0, -0.0, 1e-300, 1e300, -1e308, float("nan"), float("inf"), float("-inf"), 0.5])
    if kind == "bool":
        return rng.choice([True, False])
    if kind == "array":
        return rng.choice([[], [1], [1.0, 2.0, 3.0], ["a", "b"], [[1, 2], [3, 4]], [True], [{}], [1, "a"],
                           [float("nan"), 1.0], [1e300, -1e300], [2.0, 1.0], [1.0, 1.0]])
    if kind == "table":
        return rng.choice([{}, {"x": 1.0}, {"a": {"b": {"c": 1}}}, {"": 1}, {"x": "y"}])
    return rng.choice([Raw("1979-05-27T07:32:00Z"), Raw("07:32:00"), Raw("1979-05-27"), Raw("'literal'"),
                       Raw("'''multi\nline'''"), Raw('"""a\nb"""'), Raw("-0"), Raw("+inf"), Raw("+nan")])


# ---------------------------------------------------------------------------------------------
# Structural mutations of a parsed case (a dict). Each returns a tag list.

def paths(doc, prefix=()):
    """Every (path, value) in the document, tables included."""
    out = []
    for k, v in doc.items():
        p = prefix + (k,)
        out.append((p, v))
        if isinstance(v, dict) and len(p) < 12:  # not into a deep-table mutation's nest
            out.extend(paths(v, p))
    return out


def get_parent(doc, path):
    d = doc
    for k in path[:-1]:
        d = d[k]
    return d


def model_table(doc):
    """[model] when it is still a table (an earlier mutation may have retyped it), else {}."""
    m = doc.get("model")
    return m if isinstance(m, dict) else {}


def mutate_structure(rng, doc, case_name, extra_files):
    """Mutates doc in place; returns (tags, targeted dotted paths)."""
    all_paths = paths(doc)
    tags, targets = [], []

    def target(p):
        targets.append(".".join(p))

    op = rng.choice(["delete", "delete", "retype", "retype", "extreme", "extreme", "extreme", "string", "huge-array",
                     "deep-table", "deep-array", "unknown-key", "expression", "expression", "expression",
                     "names", "builtin", "paths", "empty-table", "range", "option"])
    if not all_paths:
        op = "unknown-key"
    if op == "delete":
        p, _ = rng.choice(all_paths)
        del get_parent(doc, p)[p[-1]]
        tags.append("delete:" + ".".join(p))
        target(p)
    elif op == "retype":
        p, _ = rng.choice(all_paths)
        get_parent(doc, p)[p[-1]] = random_value(rng)
        tags.append("retype:" + ".".join(p))
        target(p)
    elif op == "extreme":
        nums = [(p, v) for p, v in all_paths if isinstance(v, (int, float)) and not isinstance(v, bool)]
        p, _ = rng.choice(nums or all_paths)
        v = rng.choice(EXTREME_NUMBERS)
        get_parent(doc, p)[p[-1]] = v
        tags.append(f"extreme:{'.'.join(p)}={toml_value(v)}")
        if p[-2:] == ("parameters", "L") and isinstance(v, (float, Raw)) and toml_value(v) in ("1e-300", "4.9e-324",
                                                                                              "2.2250738585072014e-308"):
            tags.append("known:tiny-L")
        target(p)
    elif op == "string":
        strs = [(p, v) for p, v in all_paths if isinstance(v, str)]
        p, _ = rng.choice(strs or all_paths)
        v = rng.choice(WEIRD_STRINGS)
        get_parent(doc, p)[p[-1]] = v
        tags.append(f"string:{'.'.join(p)}={toml_value(v)[:40]}")
        target(p)
    elif op == "huge-array":
        p, _ = rng.choice(all_paths)
        n = rng.choice([3, 1000, 100000])
        get_parent(doc, p)[p[-1]] = [rng.uniform(-1, 1) for _ in range(n)]
        tags.append(f"huge-array:{'.'.join(p)}[{n}]")
        target(p)
    elif op == "deep-table":
        depth = rng.choice([10, 100, 1000])
        p, v = rng.choice([(p, v) for p, v in all_paths if isinstance(v, dict)] or [((), doc)])
        d = get_parent(doc, p)[p[-1]] if p else doc
        node = d
        for i in range(depth):
            node[f"t{i}"] = {}
            node = node[f"t{i}"]
        node["k"] = 1
        tags.append(f"deep-table:{'.'.join(p)}x{depth}")
        target(p + ("t0",))
    elif op == "deep-array":
        depth = rng.choice([10, 100, 1000, 100000])
        p, _ = rng.choice(all_paths)
        get_parent(doc, p)[p[-1]] = Raw("[" * depth + "1" + "]" * depth)
        tags.append(f"deep-array:{'.'.join(p)}x{depth}")
        target(p)
    elif op == "unknown-key":
        tables = [p for p, v in all_paths if isinstance(v, dict)]
        p = rng.choice(tables) if tables and rng.random() < 0.8 else ()
        d = get_parent(doc, p)[p[-1]] if p else doc
        k = rng.choice(["nosuch", "Builtin", "ds ", "x", "", "range2", "\u00e9", "max_points"])
        d[k] = random_value(rng)
        tags.append(f"unknown-key:{'.'.join(p + (k,))}")
        target(p + (k,))
    elif op == "expression":
        eqs = model_table(doc).get("equations")
        if isinstance(eqs, dict) and eqs:
            k = rng.choice(list(eqs))
            e = rng.choice(EXPRESSIONS)
            if rng.random() < 0.3:  # splice into the real equation
                e = eqs[k] + rng.choice([" + ", "*", "/", "^"]) + e
            eqs[k] = e
            tags.append(f"expression:{k}={e[:60]!r}")
            target(("model", "equations", k))
        else:
            return mutate_structure(rng, doc, case_name, extra_files)
    elif op == "names":
        m = model_table(doc)
        if "states" in m and isinstance(m["states"], list):
            choice = rng.choice(["state", "param", "equation", "dup-state", "no-eq", "extra-eq"])
            name = rng.choice(IDENT_STRINGS)
            if choice == "state" and m["states"]:
                i = rng.randrange(len(m["states"]))
                m["states"][i] = name
            elif choice == "param" and isinstance(m.get("parameters"), dict):
                m["parameters"][name] = 1.0
            elif choice == "equation" and isinstance(m.get("equations"), dict):
                m["equations"][name] = "1"
            elif choice == "dup-state" and m["states"]:
                m["states"].append(m["states"][0])
            elif choice == "no-eq" and isinstance(m.get("equations"), dict) and m["equations"]:
                del m["equations"][rng.choice(list(m["equations"]))]
            elif choice == "extra-eq":
                m["states"] = list(m["states"]) + [name]
            tags.append(f"names:{choice}:{name[:30]!r}")
            target(("model",))
        else:
            return mutate_structure(rng, doc, case_name, extra_files)
    elif op == "builtin":
        m = doc.setdefault("model", {})
        if not isinstance(m, dict):
            m = doc["model"] = {}
        v = rng.choice(["nosuch", "", "HGW", "hgw ", "hgw\u0000", "goland", "user", "../hgw", 1, True, []])
        m["builtin"] = v
        tags.append(f"builtin:{toml_value(v)}")
        target(("model", "builtin"))
    elif op == "paths":
        # section_file (cfd) or the case file itself are paths; here: a path-valued key.
        v = rng.choice(["/dev/null", ".", "nosuch.dat", "", "/", "sub", "link-loop", "empty.dat", "/dev/zero",
                        "fifo"])
        if v == "/dev/zero" or v == "fifo":
            tags.append("known:regular-file")
        if "cfd" in doc and isinstance(doc["cfd"], dict):
            mesh = doc["cfd"].setdefault("mesh", {})
            if isinstance(mesh, dict):
                mesh.pop("section", None)
                mesh["section_file"] = v
                target(("cfd", "mesh", "section_file"))
        else:  # no path-valued key outside [cfd]: the case path itself is mutated in generate()
            return mutate_structure(rng, doc, case_name, extra_files)
        extra_files.add(v)
        tags.append(f"paths:{v}")
    elif op == "empty-table":
        tables = [p for p, v in all_paths if isinstance(v, dict)]
        if tables:
            p = rng.choice(tables)
            get_parent(doc, p)[p[-1]] = {}
            tags.append("empty-table:" + ".".join(p))
            target(p)
    elif op == "range":
        ranges = [(p, v) for p, v in all_paths if p[-1] in ("range", "bounds", "k_range", "seeds", "at")]
        if ranges:
            p, v = rng.choice(ranges)
            r = rng.choice([[], [1.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0, 3.0], [float("nan"), 1.0],
                            [-1e308, 1e308], [0.0, 1e-300], [1e300, 1e301], ["a", "b"], [[1], [2]],
                            [0, 4294967297], [-0.0, 0.0]])
            get_parent(doc, p)[p[-1]] = r
            tags.append(f"range:{'.'.join(p)}={toml_value(r)}")
            target(p)
        else:
            return mutate_structure(rng, doc, case_name, extra_files)
    elif op == "option":
        m = model_table(doc)
        if m.get("builtin") == "hgw":
            opts = m.setdefault("options", {})
            if not isinstance(opts, dict):
                opts = m["options"] = {}
            k = rng.choice(["modes_v", "modes_w", "modes_phi", "quadrature_points", "aero", "trim", "atmosphere",
                            "preset", "nosuch"])
            v = rng.choice([0, -1, 1, 2, 100, 4294967298, 9223372036854775807, 2.5, 2.0, "qs0", "x\"y", "a\nb",
                            "", True, "isa", "goland", "hgw20", float("nan")])
            opts[k] = v
            tags.append(f"option:{k}={toml_value(v)[:30]}")
            if isinstance(v, str) and ('"' in v or "\n" in v):
                tags.append("known:option-quote")
            if isinstance(v, int) and not isinstance(v, bool) and abs(v) > 2**31:
                tags.append("known:int-wrap")
            target(("model", "options", k))
        else:
            return mutate_structure(rng, doc, case_name, extra_files)
    return tags, targets


def text_mutation(rng, text):
    op = rng.choice(["dup-line", "truncate", "garbage", "binary", "nul", "bad-utf8", "bom", "crlf", "empty",
                     "long-line", "swap-lines", "drop-char", "dup-table"])
    lines = text.split("\n")
    if op == "dup-line":
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        text = "\n".join(lines)
    elif op == "truncate":
        text = text[: rng.randrange(len(text) + 1)]
    elif op == "garbage":
        i = rng.randrange(len(text) + 1)
        text = text[:i] + rng.choice(["[[", "]]", "=", "\"", "'''", "{", "}", "[model", "= =", "#", "\\u"]) + text[i:]
    elif op == "binary":
        return ("binary", bytes(rng.randrange(256) for _ in range(rng.choice([1, 100, 5000]))))
    elif op == "nul":
        i = rng.randrange(len(text) + 1)
        return ("nul", (text[:i] + "\x00" + text[i:]).encode())
    elif op == "bad-utf8":
        i = rng.randrange(len(text) + 1)
        return ("bad-utf8", text[:i].encode() + b"\xff\xfe\xc3" + text[i:].encode())
    elif op == "bom":
        text = "\ufeff" + text
    elif op == "crlf":
        text = text.replace("\n", "\r\n")
    elif op == "empty":
        text = ""
    elif op == "long-line":
        text += "# " + "x" * 1_000_000 + "\n" + "k = \"" + "y" * 100_000 + "\"\n"
    elif op == "swap-lines" and len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        text = "\n".join(lines)
    elif op == "drop-char" and text:
        i = rng.randrange(len(text))
        text = text[:i] + text[i + 1:]
    elif op == "dup-table":
        headers = [ln for ln in lines if ln.startswith("[")]
        if headers:
            text += "\n" + rng.choice(headers) + "\n"
    return (op, text.encode("utf-8", "surrogatepass"))


# ---------------------------------------------------------------------------------------------
# Command lines.

ODD_SETS = ["=", "==", "=1", "x", "a==1", "model=1", "model.parameters=1", "continuation=\"x\"",
            "continuation.range.0=1", "continuation.ds.x=1", "continuation..ds=1", ".ds=1", "ds.=1", ".=1",
            "continuation.ds=", "continuation.ds=[", "continuation.ds={", "continuation.ds=1e400",
            "continuation.ds=nan", "continuation.ds=inf", "continuation.ds=-0", "continuation.ds=\"0.1\"",
            "continuation.range=[1]", "continuation.range=[]", "continuation.range=[2,1]",
            "continuation.max_points=4294967297", "continuation.max_points=-1", "continuation.max_points=1.5",
            "continuation.max_points=1e300", "model.builtin=nosuch", "model.builtin=\"\"", "model.states=[]",
            "model.equations.x=1/0", "model.equations.x=\"(\"", "nosuch=1", "nosuch.key=1", "plot.measure=nosuch",
            "plot.units=furlongs", "simulate.t_end=0", "simulate.t_end=-1", "simulate.t_end=nan",
            "simulate.method=rk4", "simulate.initial=1", "simulate.max_steps=0", "simulate.rtol=1",
            "sweep.parameter=nosuch", "flutter.points=1", "flutter.points=100001", "flutter.range=[0,1]",
            "optimize.method=nosuch", "optimize.max_evaluations=0", "cfd.flow.mach=0", "cfd.nosuch=1",
            "a=1\nb=2", "a=1 # c", " =1", "a =1", " a=1", "a= 1", "\u00e9=1", "a\u0001=1", "x" * 5000 + "=1",
            "model.parameters.x.y=1", "continuation.periodic=1", "continuation.periodic.ntst=1",
            "continuation.periodic.ncol=8", "continuation.periodic.max_points=99999999999",
            "continuation.at=[nan]", "continuation.start.x=\"a\"", "continuation.start=1",
            "continuation.tolerance=0", "continuation.ds_min=1", "continuation.ds_max=1e-300",
            "model.options.modes_v=0", "model.options.modes_v=1000", "model.options.quadrature_points=1",
            "model.options.aero=\"\"", "model.options.trim=1", "model.options.atmosphere=\"isa\""]
NUMBERS = ["nan", "inf", "-inf", "-1", "0", "-0", "1e308", "1e-308", "2147483647", "2147483648", "-2147483649",
           "9223372036854775807", "99999999999999999999", "1.5", "0x10", "", " ", "abc", "1e", "--", "3"]
ODD_OUTS = ["", ".", "..", "run/", "run//x", "case.toml", "a/b/c/d", "x" * 300, "run\nx", "-", "--quiet",
            "sub", "link-out", "run with spaces", "\u00fcml", "./run/../run2", "occupied", "afile/inside"]


def forced_sets(sub, case_doc, targets):
    """--set arguments that keep the run short, skipping keys the mutation targets."""
    out = []
    keys = dict(FORCE.get(sub, {}))
    model = case_doc.get("model") if isinstance(case_doc, dict) else None
    if isinstance(model, dict) and model.get("builtin") == "hgw" and sub != "cfd":
        keys.update(FORCE_COMMON_HGW)
    if sub == "cfd" and isinstance(case_doc.get("cfd"), dict) and isinstance(case_doc["cfd"].get("mesh"), dict):
        if case_doc["cfd"]["mesh"].get("quasi_2d") is False:
            keys.update(FORCE_CFD_WING)
    for k, v in keys.items():
        top = k.split(".")
        if any(k == t or k.startswith(t + ".") or t.startswith(k + ".") for t in targets):
            continue
        # only into tables the case has (the forced key itself may be new)
        d = case_doc
        ok = isinstance(d, dict)
        for part in top[:-1]:
            if not ok:
                break
            if part in d and isinstance(d[part], dict):
                d = d[part]
            elif part == "periodic" and sub == "diagram":
                d = {}
            else:
                ok = False
        if ok:
            out += ["--set", f"{k}={v}"]
    return out


def cli_mutations(rng, sub, args):
    """Mutates an argument list (after the subcommand); returns (args, tags)."""
    tags = []
    n = rng.choice([1, 1, 1, 2, 3])
    for _ in range(n):
        op = rng.choice(["unknown", "missing-value", "odd-set", "odd-set", "huge-set", "number", "number", "out",
                         "drop-positional", "dup-option", "flag-value", "extra-positional", "help", "dash-dash"])
        if op == "unknown":
            o = rng.choice(["--nosuch", "-z", "---out", "--out=", "--Set", "-", "--", "--set=", "--quiet=yes", "-qq",
                            "--no-plot=1", "--force=false"])
            args.insert(rng.randrange(len(args) + 1), o)
        elif op == "missing-value":
            o = rng.choice(["--out", "--set", "--from", "--time", "--method", "--units", "--jobs", "--periods",
                            "--branch", "--p", "--measure", "--orbit", "--atol"])
            args.append(o)
        elif op == "odd-set":
            s = rng.choice(ODD_SETS)
            args += ["--set", s]
            if "4294967297" in s or "99999999999" in s:
                tags.append("known:int-wrap")
        elif op == "huge-set":
            k = rng.choice([500, 5000])
            for i in range(k):
                args += ["--set", f"continuation.at=[{i * 1e-3}]" if i % 2 else f"nosuch{i}.k={i}"]
        elif op == "number":
            o = {"diagram": ["--set"], "simulate": ["--time"], "flutter": ["--set"], "sweep": ["--jobs", "-j"],
                 "optimize": ["--set"], "cfd": ["--set"], "list": ["--set"], "plot": ["--units", "--measure"],
                 "verify": ["--periods", "--max-periods", "--epsilon", "--perturb", "--tolerance", "--rtol", "--atol",
                            "--p", "--branch"]}[sub]
            opt = rng.choice(o)
            v = rng.choice(NUMBERS)
            if opt == "--set":
                key = rng.choice(["continuation.ds", "continuation.max_points", "simulate.t_end", "flutter.points",
                                  "simulate.dt_output", "continuation.tolerance", "V", "L", "a", "b", "mu"])
                args += ["--set", f"{key}={v}"]
                if key == "simulate.t_end" and v in ("1e308", "9223372036854775807", "99999999999999999999"):
                    tags.append("known:t-end-huge")
                if key == "L" and v == "1e-308":
                    tags.append("known:tiny-L")
                if key in ("continuation.max_points", "flutter.points") and v in ("9223372036854775807",
                                                                                  "2147483648", "99999999999999999999"):
                    tags.append("known:int-wrap")
            else:
                args += [opt, v]
                if opt in ("--atol", "--rtol", "--tolerance", "--epsilon", "--perturb") and v in ("nan", "inf", "-inf"):
                    tags.append("known:verify-tol")
                if opt in ("--periods", "--max-periods") and v in ("2147483647", "9223372036854775807",
                                                                   "99999999999999999999", "1e308", "2147483648"):
                    tags.append("known:verify-periods")
                if opt == "--measure":
                    tags.append("known:plot-measure")
            tags.append(f"number:{opt}={v}")
            continue
        elif op == "out":
            o = rng.choice(ODD_OUTS)
            args += ["--out", o]
            tags.append(f"out:{o[:30]!r}")
            continue
        elif op == "drop-positional" and args:
            args.pop(0)
        elif op == "dup-option":
            args += args[:]
        elif op == "flag-value":
            args += [rng.choice(["--quiet", "--no-plot", "--force", "--restart"]), rng.choice(["1", "yes", "false"])]
        elif op == "extra-positional":
            args.insert(rng.randrange(len(args) + 1), rng.choice(["extra", "case.toml", "", "\u00e9", "-1"]))
        elif op == "help":
            args.append(rng.choice(["--help", "-h", "--version", "--help-all"]))
        elif op == "dash-dash":
            args.insert(rng.randrange(len(args) + 1), "--")
        tags.append(op)
    return args, tags


# ---------------------------------------------------------------------------------------------
# Running.

SAN_RE = re.compile(r"AddressSanitizer|UndefinedBehaviorSanitizer|LeakSanitizer|runtime error:|"
                    r"SUMMARY: .*Sanitizer|ThreadSanitizer|stack-overflow")
PLOT_WARNING_RE = re.compile(r"no plot|plot_\w+\.py|matplotlib|Warning|warning: plot", re.I)


def make_env():
    env = dict(os.environ)
    env["ASAN_OPTIONS"] = "detect_leaks=0:abort_on_error=0"
    env["UBSAN_OPTIONS"] = "print_stacktrace=1:halt_on_error=1"
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    env["OMPI_MCA_btl_vader_single_copy_mechanism"] = "none"
    env.setdefault("MPLBACKEND", "Agg")
    return env


def prepare_extras(run_dir, extra):
    """Files the mutated case or arguments refer to (relative names inside the run directory)."""
    os.makedirs(os.path.join(run_dir, "sub"), exist_ok=True)
    with open(os.path.join(run_dir, "sub", "f.txt"), "w") as f:
        f.write("x\n")
    with open(os.path.join(run_dir, "empty.dat"), "w"):
        pass
    with open(os.path.join(run_dir, "afile"), "w") as f:
        f.write("not a directory\n")
    os.makedirs(os.path.join(run_dir, "occupied"), exist_ok=True)
    with open(os.path.join(run_dir, "occupied", "notes.txt"), "w") as f:
        f.write("someone's file\n")
    os.symlink("sub", os.path.join(run_dir, "link-out"))
    os.symlink("link-loop", os.path.join(run_dir, "link-loop"))
    if "fifo" in extra:
        os.mkfifo(os.path.join(run_dir, "fifo"))


def run_one(binary, run_dir, argv, timeout, env):
    argv = [a.replace("\x00", "") for a in argv]  # an argument cannot hold a NUL byte
    t0 = time.monotonic()
    with open(os.path.join(run_dir, ".stdout"), "wb") as out, open(os.path.join(run_dir, ".stderr"), "wb") as err:
        p = subprocess.Popen(["timeout", "-k", "5", str(timeout), binary] + argv, cwd=run_dir, stdout=out,
                             stderr=err, stdin=subprocess.DEVNULL, env=env)
        try:
            rc = p.wait(timeout + 30)
        except subprocess.TimeoutExpired:  # timeout(1) itself stuck: should not happen
            p.kill()
            rc = p.wait()
    dt = time.monotonic() - t0
    with open(os.path.join(run_dir, ".stderr"), "rb") as f:
        stderr = f.read(200_000).decode("utf-8", "replace")
    return rc, stderr, dt


def classify(rc, stderr, dt, timeout):
    """A finding's kind, or None."""
    if SAN_RE.search(stderr):
        return "sanitizer"
    if rc == 124 or (rc in (137, -9) and dt >= timeout):  # -9: timeout's KILL (-k 5) passed on
        return "timeout"
    if rc < 0 or (128 < rc < 128 + 65 and rc != 124):
        return f"crash (signal {abs(rc) if rc < 0 else rc - 128})"
    if rc == 1:
        return "internal error" if "internal error" in stderr else "exit 1"
    if rc not in (0, 2, 3):
        return f"exit {rc}"
    if rc == 2:
        lines = [ln for ln in stderr.splitlines() if ln.strip() and not PLOT_WARNING_RE.search(ln)]
        if len(lines) > 1:
            return "exit 2 with several lines"
    return None


def known_of(tags, kind, stderr, case_name):
    for t in tags:
        if t.startswith("known:"):
            return KNOWN[t[6:]]
    if case_name.startswith("...") and kind:
        return KNOWN["dots-name"]
    return None


# ---------------------------------------------------------------------------------------------

class Fuzzer:
    def __init__(self, args):
        self.args = args
        self.rng = random.Random(args.seed)
        self.env = make_env()
        self.root = tempfile.mkdtemp(prefix=f"aerobif-fuzz-s{args.seed}-", dir="/tmp")
        self.cases = {}
        for fn in sorted(os.listdir(os.path.join(REPO, "models", "cases"))):
            if fn.endswith(".toml") and (not fn.startswith("cfd-") or fn in ("cfd-naca0012-m05.toml",
                                                                             "cfd-wing-ar6-m03.toml")):
                if fn == "cfd-wing-ar6-m03.toml" and not args.cfd_wing:
                    continue
                with open(os.path.join(REPO, "models", "cases", fn), "rb") as f:
                    self.cases[fn] = f.read().decode()
        self.cases.update(OWN_CASES)
        self.docs = {k: tomllib.loads(v) for k, v in self.cases.items()}
        self.fixtures = {}
        self.stats = collections.Counter()
        self.kinds = collections.Counter()
        self.findings = []
        self.slowest = []

    def cases_for(self, sub):
        def has(doc, t):
            return t in doc
        names = sorted(self.cases)
        if sub == "cfd":
            return [n for n in names if n.startswith("cfd-")]
        names = [n for n in names if not n.startswith("cfd-")]
        if sub == "diagram":
            return [n for n in names if has(self.docs[n], "continuation") and "sweep" not in n and "optimize" not in n]
        if sub == "simulate":
            return [n for n in names if has(self.docs[n], "simulate")] + ["brusselator.toml", "pitchfork-fold.toml"]
        if sub == "flutter":
            return [n for n in names if self.docs[n].get("model", {}).get("builtin") == "hgw"
                    and "sweep" not in n and "optimize" not in n] + ["own-hopf.toml"]
        if sub == "sweep":
            return [n for n in names if has(self.docs[n], "sweep")]
        if sub == "optimize":
            return [n for n in names if has(self.docs[n], "optimize")] + ["own-hopf.toml"]
        return names

    # --- fixtures: run directories for verify, list and plot ----------------------------------
    def make_fixtures(self):
        fx = os.path.join(self.root, "fixtures")
        os.makedirs(fx)
        specs = {
            "bru": ("diagram", "brusselator.toml", ["--set", "continuation.periodic.max_points=20"]),
            "hopf": ("diagram", "own-hopf.toml", []),
            "fold": ("diagram", "own-fold.toml", []),
            "sweep": ("sweep", "own-sweep.toml", []),
            "sim": ("simulate", "own-hopf.toml", []),
        }
        for name, (sub, case, extra) in specs.items():
            with open(os.path.join(fx, case), "w") as f:
                f.write(self.cases[case])
            argv = [sub, case, "--out", name, "--quiet", "--no-plot"] + extra
            rc, err, dt = run_one(self.args.binary, fx, argv, 120, self.env)
            labels = []
            if os.path.isfile(os.path.join(fx, name, "diagram.json")):
                with open(os.path.join(fx, name, "diagram.json")) as f:
                    try:
                        d = json.load(f)
                        for br in d.get("branches", []):
                            for sp in br.get("special", []):
                                if isinstance(sp, dict) and "label" in sp:
                                    labels.append(sp["label"])
                            labels += [f"#{br.get('id')}"]
                    except (json.JSONDecodeError, AttributeError):
                        pass
            print(f"fixture {name}: {sub} {case}: exit {rc} in {dt:.1f} s, labels {labels[:12]}", flush=True)
            if rc in (0, 3) and os.path.isdir(os.path.join(fx, name)):
                self.fixtures[name] = (os.path.join(fx, name), labels)
            else:
                print(err[:2000], file=sys.stderr)

    def copy_fixture(self, run_dir, rng):
        name = rng.choice(sorted(self.fixtures))
        src, labels = self.fixtures[name]
        shutil.copytree(src, os.path.join(run_dir, "rd"), symlinks=True,
                        ignore=shutil.ignore_patterns("*.lock", ".lock*"))
        return "rd", labels, name

    # --- one run ------------------------------------------------------------------------------
    def generate(self, index, run_dir):
        rng = random.Random(f"{self.args.seed}/{index}")
        sub = rng.choice(self.subs)
        tags, extra, argv = [], set(), []
        case_text, case_name = None, "case.toml"
        if sub in ("verify", "list", "plot"):
            rd, labels, fx = self.copy_fixture(run_dir, rng)
            tags.append(f"fixture:{fx}")
            if rng.random() < 0.3:
                tags += self.mutate_run_dir(rng, os.path.join(run_dir, rd), known=sub in ("list", "plot"))
            if sub == "verify":
                real = [l for l in labels if not l.startswith("#")]
                branches = [l[1:] for l in labels if l.startswith("#")]
                if rng.random() < 0.7 and real:
                    point = rd + "/" + rng.choice(real + ["NOSUCH", "HB0", "HB99", "", "..", "diagram.json"])
                    argv = [point]
                else:
                    argv = [rd, "--branch", rng.choice(branches + ["0", "-1", "99", "x"]) if branches else "1",
                            "--p", rng.choice(["0.5", "2.0", "1.5", "-0.3", "nan", "1e300"])]
                argv += ["--periods", "3", "--max-periods", "6", "--out", "vout", "--no-plot", "--quiet"]
            elif sub == "list":
                argv = [rd]
            else:
                argv = [rd] + (["--units", rng.choice(["si", "imperial"])] if rng.random() < 0.3 else [])
                if rng.random() < 0.5:
                    argv += ["--orbit", rng.choice(labels + ["NOSUCH", ""]) if labels else "x"]
            if rng.random() < 0.5:
                argv, t = cli_mutations(rng, sub, argv)
                tags += t
            if rng.random() < 0.1:  # odd run directories
                argv[0] = rng.choice(["nosuch", ".", "/dev/null", "afile", "sub", "link-loop", "", "occupied"])
                tags.append(f"run-dir:{argv[0]}")
            return sub, case_name, None, argv, tags, extra

        base = rng.choice(self.cases_for(sub))
        tags.append(f"base:{base}")
        doc = tomllib.loads(self.cases[base])
        targets = []
        mode = rng.random()
        raw_bytes = None
        if mode < 0.55:  # structural
            for _ in range(rng.choice([1, 1, 1, 2, 3])):
                t, tg = mutate_structure(rng, doc, base, extra)
                tags += t
                targets += tg
            case_text = dump_toml(doc)
        elif mode < 0.70:  # text level on the original file (comments and all)
            op, raw_bytes = text_mutation(rng, self.cases[base])
            tags.append(f"text:{op}")
            targets.append("*")
        else:
            case_text = self.cases[base]
        if raw_bytes is None:
            raw_bytes = case_text.encode("utf-8", "surrogatepass")
        # the case's name and path
        r = rng.random()
        if r < 0.04:
            case_name = rng.choice(["case", "case.json", "-case.toml", "case with spaces.toml", "\u00e9.toml",
                                    "...toml", ".toml", "x" * 250 + ".toml"])
            if case_name == "...toml":
                tags.append("known:dots-name")
        case_arg = case_name
        if r > 0.95:
            case_arg = rng.choice(["/dev/null", ".", "sub", "nosuch.toml", "", "link-loop", "empty.dat", "/dev/zero",
                                   "fifo"])
            if case_arg in ("/dev/zero", "fifo"):
                tags.append("known:regular-file")
                extra.add(case_arg)
            tags.append(f"case-path:{case_arg}")
        argv = [case_arg, "--quiet"]
        if rng.random() < 0.9 and sub != "cfd":
            argv.append("--no-plot")
        if rng.random() < 0.85:
            argv += ["--out", "out"]
        argv += forced_sets(sub, doc if isinstance(doc, dict) else {}, targets if "*" not in targets else [])
        if sub == "sweep":
            argv += ["--jobs", "1"]
        if sub == "diagram" and rng.random() < 0.05 and "bru" in self.fixtures:  # --from a label
            rd, labels, _ = self.copy_fixture(run_dir, rng)
            argv += ["--from", rd + "/" + rng.choice([l for l in labels if not l.startswith("#")] + ["NOSUCH"])]
            tags.append("from")
            if rng.random() < 0.5:
                tags += self.mutate_run_dir(rng, os.path.join(run_dir, rd), known=False)
        if mode >= 0.55 or rng.random() < 0.3:
            argv, t = cli_mutations(rng, sub, argv)
            tags += t
        return sub, case_name, raw_bytes, argv, tags, extra

    def mutate_run_dir(self, rng, rd, known):
        """Mutates the fixture's diagram.json / sweep.json (known item for list/plot: unexpected shape),
        or its manifest.toml (the resolved case that verify and --from read back)."""
        manifest = os.path.join(rd, "manifest.toml")
        if os.path.isfile(manifest) and rng.random() < 0.25:
            with open(manifest) as f:
                text = f.read()
            if rng.random() < 0.5:
                op, data = text_mutation(rng, text)
            else:
                doc = tomllib.loads(text)
                t, _ = mutate_structure(rng, doc, "manifest.toml", set())
                op, data = ",".join(t), dump_toml(doc).encode("utf-8", "surrogatepass")
            with open(manifest, "wb") as f:
                f.write(data)
            return [f"run-manifest:{op}"]
        for fn in ("diagram.json", "sweep.json"):
            path = os.path.join(rd, fn)
            if os.path.isfile(path):
                break
        else:
            return []
        with open(path) as f:
            text = f.read()
        op = rng.choice(["truncate", "retype", "retype", "delete", "delete", "resize", "resize", "resize", "label",
                         "label", "empty", "garbage"])
        if op == "truncate":
            text = text[: rng.randrange(len(text) + 1)]
        elif op == "empty":
            text = ""
        elif op == "garbage":
            text = "\x00\xff{" + text
        else:
            try:
                d = json.loads(text)
            except json.JSONDecodeError:
                return []

            def walk(x, pre=()):
                out = []
                if isinstance(x, dict):
                    for k, v in x.items():
                        out.append((pre + (k,), x))
                        out += walk(v, pre + (k,))
                elif isinstance(x, list):
                    for i, v in enumerate(x[:5]):
                        out.append((pre + (i,), x))
                        out += walk(v, pre + (i,))
                return out
            sites = walk(d)
            lists = [(p, parent) for p, parent in sites if isinstance(parent[p[-1]], list)]
            labels = [(p, parent) for p, parent in sites if p[-1] == "label"]
            if op == "label" and labels:  # labels are numbered on from a restart
                p, parent = rng.choice(labels)
                parent["label"] = rng.choice(["HB2147483647", "LP2147483647", "UZ99999999999", "HB", "H", "",
                                              "HB-1", "HB01", "LPC1", "HB1\n", "HB\u00b9"])
            elif op == "resize" and lists:  # sizes that disagree (a state vector one short, one long)
                p, parent = rng.choice(lists)
                a = parent[p[-1]]
                if a and rng.random() < 0.5:
                    a.pop()
                else:
                    a.append(a[-1] if a else 1.0)
            elif sites:
                p, parent = rng.choice(sites)
                if op == "delete":
                    del parent[p[-1]]
                else:
                    parent[p[-1]] = rng.choice([None, 1, -1, 1e308, "x", [], {}, [1, 2], True, 2**63])
            text = json.dumps(d)
        with open(path, "w", errors="surrogateescape") as f:
            f.write(text)
        return [f"run-json:{fn}:{op}"] + (["known:run-json-shape"] if known else [])

    def run(self):
        self.subs = [s for s in (self.args.only.split(",") if self.args.only else SUBCOMMANDS)]
        if "cfd" in self.subs and self.args.no_cfd:
            self.subs.remove("cfd")
        if any(s in self.subs for s in ("verify", "list", "plot")):
            self.make_fixtures()
            if not self.fixtures:
                self.subs = [s for s in self.subs if s not in ("verify", "list", "plot")]
        report = open(self.args.report, "a")
        t_start = time.monotonic()
        for i in range(self.args.start, self.args.start + self.args.count):
            if self.args.budget and time.monotonic() - t_start > self.args.budget:
                print(f"time budget reached after {i - self.args.start} runs", flush=True)
                break
            run_dir = os.path.join(self.root, f"run-{i:06d}")
            os.makedirs(run_dir)
            try:
                sub, case_name, raw, argv, tags, extra = self.generate(i, run_dir)
            except Exception as e:  # a bug of the fuzzer itself: report it, go on
                print(f"[{i}] fuzzer error in generate: {e!r}", file=sys.stderr, flush=True)
                self.stats["fuzzer errors"] += 1
                shutil.rmtree(run_dir, ignore_errors=True)
                continue
            prepare_extras(run_dir, extra)
            if raw is not None:
                with open(os.path.join(run_dir, case_name), "wb") as f:
                    f.write(raw)
            full = [sub] + argv
            rc, stderr, dt = run_one(self.args.binary, run_dir, full, self.args.timeout, self.env)
            self.stats[sub] += 1
            kind = classify(rc, stderr, dt, self.args.timeout)
            self.slowest = sorted(self.slowest + [(dt, i, sub)], reverse=True)[:5]
            if kind:
                known = known_of(tags, kind, stderr, case_name)
                rec = {"run": i, "seed": self.args.seed, "subcommand": sub, "kind": kind, "known": known,
                       "exit": rc, "seconds": round(dt, 2), "args": full, "tags": tags,
                       "case_name": case_name,
                       "case": raw.decode("utf-8", "replace")[:20000] if raw is not None else None,
                       "stderr": stderr.splitlines()[:30]}
                report.write(json.dumps(rec) + "\n")
                report.flush()
                self.findings.append(rec)
                self.kinds[(kind, bool(known))] += 1
                first = next((ln for ln in stderr.splitlines() if ln.strip()), "")
                print(f"[{i}] FINDING {kind}{' (known)' if known else ''}: {sub} exit {rc}: {first[:160]}",
                      flush=True)
            if not self.args.keep and (not kind or known):
                shutil.rmtree(run_dir, ignore_errors=True)
            if self.args.verbose:
                print(f"[{i}] {sub} exit {rc} {dt:.1f}s {tags}", flush=True)
            elif (i + 1) % 50 == 0:
                print(f"... {i + 1 - self.args.start} runs, {len(self.findings)} findings, "
                      f"{time.monotonic() - t_start:.0f} s", flush=True)
        report.close()
        self.summary()
        if not self.args.keep:
            shutil.rmtree(os.path.join(self.root, "fixtures"), ignore_errors=True)
            if not os.listdir(self.root):
                os.rmdir(self.root)
        unknown = [f for f in self.findings if not f["known"]]
        return 1 if (unknown or (self.args.strict and self.findings)) else 0

    def summary(self):
        total = sum(self.stats[s] for s in SUBCOMMANDS)
        print(f"\n== aerobif fuzz: seed {self.args.seed}, {total} runs")
        for s in SUBCOMMANDS:
            if self.stats[s]:
                print(f"   {s:<9} {self.stats[s]}")
        if self.stats["fuzzer errors"]:
            print(f"   (and {self.stats['fuzzer errors']} mutants the fuzzer failed to make: see stderr)")
        print(f"   slowest: " + ", ".join(f"run {i} ({s}) {dt:.1f} s" for dt, i, s in self.slowest))
        if not self.findings:
            print("no finding")
            return
        print(f"{len(self.findings)} findings ({sum(1 for f in self.findings if f['known'])} known, being fixed "
              f"elsewhere); report: {self.args.report}")
        for (kind, known), n in sorted(self.kinds.items()):
            print(f"   {n:5d}  {kind}{'  (known)' if known else ''}")
        if self.args.keep or any(not f["known"] for f in self.findings):
            print(f"scratch directories of the findings: {self.root}")


def main():
    sys.setrecursionlimit(20000)  # dump_toml of the deep-table mutation
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", required=True, help="the aerobif executable (a sanitizer build)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=100, help="number of runs")
    ap.add_argument("--start", type=int, default=0, help="index of the first run (re-run one: --start N --count 1)")
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per run (timeout(1))")
    ap.add_argument("--budget", type=float, default=0, help="stop after this many seconds (0: no limit)")
    ap.add_argument("--only", default="", help="comma-separated subcommands (default: all)")
    ap.add_argument("--no-cfd", action="store_true", help="leave out aerobif cfd")
    ap.add_argument("--cfd-wing", action="store_true", help="also the 3-D cfd wing case (slower)")
    ap.add_argument("--report", default="", help="findings, JSON lines (default: /tmp/aerobif-fuzz-SEED.jsonl)")
    ap.add_argument("--append", action="store_true", help="append to --report instead of replacing it")
    ap.add_argument("--keep", action="store_true", help="keep every scratch directory")
    ap.add_argument("--strict", action="store_true", help="exit 1 on known findings too")
    ap.add_argument("--verbose", "-v", action="store_true")
    args = ap.parse_args()
    args.binary = os.path.abspath(args.binary)
    if not os.access(args.binary, os.X_OK):
        sys.exit(f"fuzz_cli.py: {args.binary}: not an executable")
    if not args.report:
        args.report = f"/tmp/aerobif-fuzz-{args.seed}.jsonl"
    if os.path.exists(args.report) and not args.append:
        os.remove(args.report)
    sys.exit(Fuzzer(args).run())


if __name__ == "__main__":
    main()
