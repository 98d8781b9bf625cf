#!/usr/bin/env python3
"""Draw a simulation run (RUN_DIR/simulation.csv and simulation.json) into simulation.png and .svg.

Left: the time history of the measure (a state or a monitor; default the run's), with the window
the settled result comes from shaded and its min/max as dotted lines. Right: the phase portrait of
the two states that vary most (simulation.json "phase"), the settled window drawn darker.

usage: plot_simulation.py RUN_DIR [--measure NAME] [--units si|imperial] [--phase A,B]
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import csv
import json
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


def label(name, unit):
    return f"{name} [{unit}]" if unit and unit != "-" else name


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--measure", default=None)
    ap.add_argument("--units", default=None, choices=["si", "imperial"])
    ap.add_argument("--phase", default=None, help="two states A,B for the phase portrait")
    args = ap.parse_args()
    jpath = os.path.join(args.run_dir, "simulation.json")
    cpath = os.path.join(args.run_dir, "simulation.csv")
    try:
        with open(jpath) as f:
            doc = json.load(f)
        with open(cpath) as f:
            rows = list(csv.reader(f))
    except (OSError, ValueError) as e:
        print(f"{args.run_dir}: cannot read the simulation: {e}", file=sys.stderr)
        return 2
    if len(rows) < 2:
        print(f"{cpath}: no samples", file=sys.stderr)
        return 2
    header = rows[0]
    try:
        cols = {name: [float(r[i]) for r in rows[1:] if len(r) == len(header)] for i, name in enumerate(header)}
    except ValueError as e:
        print(f"{cpath}: bad number: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 4

    units = args.units or doc.get("plot_units", "si")
    unit_of = doc.get("units", {})
    measure = args.measure or doc.get("default_measure") or doc["states"][0]
    if measure not in cols or measure == "t":
        known = ", ".join(h for h in header if h != "t")
        print(f"unknown measure '{measure}' (known: {known})", file=sys.stderr)
        return 2
    phase = args.phase.split(",") if args.phase else doc.get("phase", [])
    for p in phase:
        if p not in cols:
            print(f"unknown state '{p}' for --phase", file=sys.stderr)
            return 2

    t = cols["t"]
    tunit = unit_of.get("t", "-")
    settled = doc.get("settled", {})
    entry = settled.get("states", {}).get(measure) or settled.get("monitors", {}).get(measure) or {}
    window = entry.get("window") or [None, None]

    ncols = 2 if len(phase) == 2 else 1
    fig, axes = plt.subplots(1, ncols, figsize=(11.0 if ncols == 2 else 7.5, 4.6),
                             gridspec_kw={"width_ratios": [1.7, 1.0]} if ncols == 2 else None)
    ax = axes[0] if ncols == 2 else axes
    fy, yunit = to_display(unit_of.get(measure, "-"), units)
    ax.plot(t, [v * fy for v in cols[measure]], lw=0.8)
    if window[0] is not None and window[1] is not None:
        ax.axvspan(window[0], window[1], color="0.85", zorder=0, label="settled window")
        for key in ("min", "max"):
            if entry.get(key) is not None:
                ax.axhline(entry[key] * fy, color="0.4", lw=0.7, ls=":")
    ax.set_xlabel(label("t", tunit))
    ax.set_ylabel(label(measure, yunit))
    ax.grid(True, alpha=0.3)

    kind = settled.get("kind", "?")
    verdict = kind
    if kind == "periodic" and settled.get("period") is not None:
        verdict += f", period {settled['period']:.6g}" + (f" {tunit}" if tunit != "-" else "")
    elif kind == "transient" and settled.get("trend"):
        verdict += f" ({settled['trend']})"
    title = f"{doc.get('case', os.path.basename(os.path.abspath(args.run_dir)))}: {verdict}"
    if doc.get("status") == "partial":
        title += f" - stopped at t = {doc.get('integration', {}).get('t_reached', float('nan')):.6g}"
    ax.set_title(title, fontsize=10)

    if ncols == 2:
        bx = axes[1]
        a, b = phase
        fa, ua = to_display(unit_of.get(a, "-"), units)
        fb, ub = to_display(unit_of.get(b, "-"), units)
        xa = [v * fa for v in cols[a]]
        xb = [v * fb for v in cols[b]]
        bx.plot(xa, xb, lw=0.5, color="0.6")
        if window[0] is not None and window[1] is not None:
            sel = [i for i, tt in enumerate(t) if window[0] <= tt <= window[1]]
            bx.plot([xa[i] for i in sel], [xb[i] for i in sel], lw=1.2)
        bx.plot([xa[0]], [xb[0]], marker="o", ms=4, color="black", ls="none", label="start")
        bx.set_xlabel(label(a, ua))
        bx.set_ylabel(label(b, ub))
        bx.set_title("phase portrait", fontsize=10)
        bx.grid(True, alpha=0.3)
        bx.legend(fontsize=8, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.run_dir, f"simulation.{ext}"), dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
