#!/usr/bin/env python3
"""Draw a run's bifurcation diagram from RUN_DIR/diagram.json into diagram.png and diagram.svg.

Conventions of the field: equilibria thin solid where stable, dashed where unstable; periodic
branches (LCOs) drawn by their maximum (and minimum) of the measure, thick solid where stable,
dashed where unstable; where the run could not tell (`stable` null: Floquet multipliers not
accurate enough) dotted grey, "stability unknown", never drawn as unstable; special points marked
"+" and labelled.

usage: plot_diagram.py RUN_DIR [--measure NAME] [--units si|imperial]
  NAME: a state, a monitor, or "norm" (Euclidean norm of the state); default: the run's.
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import json
import math
import os
import sys

FT = 0.3048  # m per ft


def to_display(unit, units):
    """Factor and unit label for showing a quantity in the chosen unit system."""
    if units == "imperial":
        if unit == "m/s":
            return 1.0 / FT, "ft/s"
        if unit == "m":
            return 1.0 / FT, "ft"
    return 1.0, unit


def measure_of(point, name, states, kind):
    """Value of the measure at an equilibrium point, or (min, max) on a periodic one."""
    if name == "norm":
        if kind == "periodic":
            lo = math.sqrt(sum(v * v for v in point["min"]))
            hi = math.sqrt(sum(v * v for v in point["max"]))
            return min(lo, hi), max(lo, hi)
        return math.sqrt(sum(v * v for v in point["u"]))
    if name in states:
        i = states.index(name)
        if kind == "periodic":
            return point["min"][i], point["max"][i]
        return point["u"][i]
    mon = point.get("monitors", {})
    if name in mon:
        v = mon[name]
        if kind == "periodic":
            return v["min"], v["max"]
        return v
    raise KeyError(name)


UNKNOWN_COLOUR = "0.55"  # grey: a branch stretch whose stability the run could not tell
UNKNOWN_LABEL = "stability unknown"


def stability_of(point):
    """True, False, or None where diagram.json has `stable` null (or missing): unknown."""
    v = point.get("stable")
    return None if v is None else bool(v)


def line_style(stable, thick):
    """Line width and style: solid stable, dashed unstable, dotted (grey) unknown."""
    if stable is None:
        return (1.8 if thick else 1.0), ":"
    if stable:
        return (2.6 if thick else 1.0), "-"
    return 1.0, "--"


def segments(xs, ys, flags):
    """Split a polyline into runs of equal stability; neighbouring runs share their end point."""
    out = []
    start = 0
    for i in range(1, len(xs) + 1):
        if i == len(xs) or flags[i] != flags[start]:
            end = min(i + 1, len(xs))
            out.append((xs[start:end], ys[start:end], flags[start]))
            start = i
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--measure", default=None)
    ap.add_argument("--units", default=None, choices=["si", "imperial"])
    args = ap.parse_args()
    path = os.path.join(args.run_dir, "diagram.json")
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        print(f"{path}: cannot read: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 4

    states = doc["states"]
    units = args.units or doc.get("plot_units", "si")
    measure = args.measure or doc.get("default_measure") or states[0]
    known = set(states) | set(doc.get("monitors", [])) | {"norm"}
    if measure not in known:
        print(f"unknown measure '{measure}' (known: {', '.join(sorted(known))})", file=sys.stderr)
        return 2
    pname = doc["parameter"]
    px, punit = to_display(doc["units"].get(pname, "-"), units)
    my, munit = to_display(doc["units"].get(measure, "-"), units)

    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    unknown_labelled = False

    def draw(sx, sy, st, colour, thick, label):
        """One stretch of equal stability; the first unknown one carries the legend's entry."""
        nonlocal unknown_labelled
        lw, ls = line_style(st, thick)
        if st is not None:
            ax.plot(sx, sy, color=colour, lw=lw, ls=ls, label=label)
            return
        if label:  # the branch's legend entry in its colour, even where it starts unknown
            ax.plot([], [], color=colour, lw=lw, ls="-", label=label)
        ax.plot(sx, sy, color=UNKNOWN_COLOUR, lw=lw, ls=ls, label=None if unknown_labelled else UNKNOWN_LABEL)
        unknown_labelled = True
    for k, br in enumerate(doc["branches"]):
        colour = colours[k % len(colours)]
        pts = br["points"]
        if not pts:
            continue
        kind = br.get("kind", "equilibrium")
        xs = [p["p"] * px for p in pts]
        stable = [stability_of(p) for p in pts]
        if kind == "periodic":
            lo_hi = [measure_of(p, measure, states, kind) for p in pts]
            labelled = False
            for sel in (1, 0):
                ys = [v[sel] * my for v in lo_hi]
                for sx, sy, st in segments(xs, ys, stable):
                    draw(sx, sy, st, colour, True,
                         None if labelled else f"LCO {br['id']} (from {br['from']}): max/min")
                    labelled = True
        else:
            ys = [measure_of(p, measure, states, kind) * my for p in pts]
            first = True
            for sx, sy, st in segments(xs, ys, stable):
                draw(sx, sy, st, colour, False, f"branch {br['id']} (from {br['from']})" if first else None)
                first = False
        for sp in br.get("special", []):
            if sp["type"] == "EP":
                continue
            x = sp["p"] * px
            if kind == "periodic":
                y = measure_of(sp, measure, states, kind)[1] * my
            else:
                y = measure_of(sp, measure, states, "equilibrium") * my
            ax.plot([x], [y], marker="+", ms=11, mew=1.6, color="black", ls="none")
            ax.annotate(sp["label"], (x, y), textcoords="offset points", xytext=(4, 5), fontsize=9)
    ax.set_xlabel(f"{pname} [{punit}]" if punit != "-" else pname)
    ax.set_ylabel(f"{measure} [{munit}]" if munit != "-" else measure)
    title = (f"{os.path.basename(os.path.abspath(args.run_dir))}: equilibria thin, LCO extremes thick; "
             "solid stable, dashed unstable")
    if unknown_labelled:
        title += ", dotted stability unknown"
    if doc.get("status") in ("partial", "running"):
        title += f" ({doc.get('status')} run)"  # "running": still going, or killed before its end
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    if len(doc["branches"]) > 1 or unknown_labelled:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.run_dir, f"diagram.{ext}"), dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
