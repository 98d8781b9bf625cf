#!/usr/bin/env python3
"""Draw one labelled orbit of a run: time series over one period and a phase portrait.

usage: plot_orbit.py RUN_DIR LABEL [--measure NAME] [--phase X,Y]
Reads RUN_DIR/orbits/LABEL.csv (t, states, monitors); writes RUN_DIR/orbit_LABEL.png and .svg.
Default measure: the run's; default phase portrait: the first state against its rate (or the
first two states). Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import csv
import json
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("label")
    ap.add_argument("--measure", default=None)
    ap.add_argument("--phase", default=None, help="two columns, e.g. q_phi1,dq_phi1")
    args = ap.parse_args()
    path = os.path.join(args.run_dir, "orbits", f"{args.label}.csv")
    try:
        with open(path) as f:
            lines = [l for l in f if not l.startswith("#")]
    except OSError as e:
        print(f"{path}: no orbit stored for label {args.label} ({e.strerror})", file=sys.stderr)
        return 2
    rows = list(csv.reader(lines))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    cols = {name: [r[i] for r in data] for i, name in enumerate(header)}
    try:
        with open(os.path.join(args.run_dir, "diagram.json")) as f:
            doc = json.load(f)
    except (OSError, ValueError):
        doc = {}
    states = doc.get("states", header[1:])
    measure = args.measure or doc.get("default_measure") or states[0]
    if measure not in cols:
        print(f"unknown measure '{measure}' (known: {', '.join(header[1:])})", file=sys.stderr)
        return 2
    if args.phase:
        px, py = args.phase.split(",")
    else:
        first = states[0]
        px, py = (first, "d" + first) if "d" + first in cols else (states[0], states[1] if len(states) > 1 else states[0])
    if px not in cols or py not in cols:
        print(f"unknown phase-portrait columns '{px},{py}'", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 4
    units = doc.get("units", {})
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    a1.plot(cols["t"], cols[measure], lw=1.5)
    a1.set_xlabel("t [s]" if units.get(doc.get("parameter", ""), "-") != "-" else "t")
    a1.set_ylabel(f"{measure} [{units.get(measure, '-')}]")
    a1.grid(True, alpha=0.3)
    a2.plot(cols[px], cols[py], lw=1.5)
    a2.set_xlabel(px)
    a2.set_ylabel(py)
    a2.grid(True, alpha=0.3)
    # The orbit's parameter and period are its special point's in diagram.json (the CSV is a plain table).
    title = f"orbit {args.label}"
    for br in doc.get("branches", []):
        for sp in br.get("special", []):
            if sp.get("label") == args.label and "period" in sp:
                title += f": {doc.get('parameter', 'p')} = {sp['p']:.15g}, period = {sp['period']:.15g}"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.run_dir, f"orbit_{args.label}.{ext}"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
