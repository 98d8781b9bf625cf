#!/usr/bin/env python3
"""Draw a verification (DIR/verify.json, DIR/history*.csv, DIR/orbit.csv) into verify.png and .svg.

Left: the simulated time history of the measure (default: the run's default_measure), with the
branch's min/max at the point as horizontal lines (the equilibrium value for an equilibrium point).
Middle: the phase portrait of the two states that vary most: the simulated trajectory (light), its
settled cycle (dark) and the continuation orbit (dashed; for a point between labels of an LCO
branch, the box of the branch's interpolated extremes). Right, for an equilibrium: the peaks of the
perturbation on a log scale with the fitted growth rate and the eigenvalue's Re(lambda).

usage: plot_verify.py DIR [--measure NAME] [--units si|imperial]
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import csv
import json
import math
import os
import sys

FT = 0.3048  # m per ft
COLOURS = {"on_orbit": "C0", "perturbed_equilibrium": "C0", "inside": "C2", "outside": "C3"}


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


def read_csv(path):
    """Columns of a CSV with a header (lines starting with '#' skipped) as lists of floats."""
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    if len(rows) < 2:
        raise ValueError(f"{path}: no samples")
    header = rows[0]
    return {name: [float(r[i]) for r in rows[1:] if len(r) == len(header)] for i, name in enumerate(header)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--measure", default=None)
    ap.add_argument("--units", default=None, choices=["si", "imperial"])
    args = ap.parse_args()
    try:
        with open(os.path.join(args.dir, "verify.json")) as f:
            doc = json.load(f)
        runs = []
        for r in doc.get("runs", []):
            runs.append((r, read_csv(os.path.join(args.dir, r["history"]))))
        orbit = None
        if doc.get("orbit_file"):
            orbit = read_csv(os.path.join(args.dir, doc["orbit_file"]))
    except (OSError, ValueError, KeyError) as e:
        print(f"{args.dir}: cannot read the verification: {e}", file=sys.stderr)
        return 2
    if not runs:
        print(f"{args.dir}: no runs in verify.json", file=sys.stderr)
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
    measure = args.measure or doc.get("measure") or doc.get("default_measure") or doc["states"][0]
    if measure not in runs[0][1] or measure == "t":
        known = ", ".join(h for h in runs[0][1] if h != "t")
        print(f"unknown measure '{measure}' (known: {known})", file=sys.stderr)
        return 2
    mode = doc.get("mode", "")
    bv = doc.get("branch_values", {})
    phase = doc.get("phase", [])
    tunit = unit_of.get("t", "-")

    panels = 1 + (len(phase) == 2) + (mode == "equilibrium" and bool(doc.get("growth", {}).get("peaks")))
    widths = [1.6, 1.0, 1.0][:panels]
    fig, axes = plt.subplots(1, panels, figsize=(5.0 + 3.6 * (panels - 1), 4.6), squeeze=False,
                             gridspec_kw={"width_ratios": widths})
    axes = axes[0]

    # Time history of the measure.
    ax = axes[0]
    fy, yunit = to_display(unit_of.get(measure, "-"), units)
    for r, cols in runs:
        ax.plot(cols["t"], [v * fy for v in cols[measure]], lw=0.7, color=COLOURS.get(r["name"], None),
                label=r["name"].replace("_", " "))
    if mode == "equilibrium":
        v = doc.get("equilibrium", {}).get("values", {}).get(measure)
        if v is not None:
            ax.axhline(v * fy, color="black", lw=0.8, ls="--", label="equilibrium")
    else:
        for key in ("min", "max"):
            v = bv.get(key, {}).get(measure)
            if v is not None:
                ax.axhline(v * fy, color="black", lw=0.8, ls="--", label="branch min/max" if key == "min" else None)
    ax.set_xlabel(label("t", tunit))
    ax.set_ylabel(label(measure, yunit))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    param = doc.get("parameter", "p")
    p = doc.get("p")
    punit = unit_of.get(param, "-")
    fp, pu = to_display(punit, units)
    where = doc["label"] if doc.get("label") else f"branch {doc.get('branch')}"
    ptext = f"{param} = {p * fp:.6g}" + (f" {pu}" if pu and pu != "-" else "") if p is not None else ""
    verdict = doc.get("verdict", {})
    ax.set_title(f"verify {where} ({ptext}): {verdict.get('result', '?')}", fontsize=10)

    # Phase portrait.
    k = 1
    if len(phase) == 2:
        bx = axes[k]
        k += 1
        a, b = phase
        fa, ua = to_display(unit_of.get(a, "-"), units)
        fb, ub = to_display(unit_of.get(b, "-"), units)
        for r, cols in runs:
            colour = COLOURS.get(r["name"], None)
            xa = [v * fa for v in cols[a]]
            xb = [v * fb for v in cols[b]]
            bx.plot(xa, xb, lw=0.4, color=colour, alpha=0.35)
            win = r.get("settled", {}).get("quantities", {}).get(a, {}).get("window") or [None, None]
            if win[0] is not None and win[1] is not None and r.get("settled", {}).get("kind") == "periodic":
                sel = [i for i, t in enumerate(cols["t"]) if win[0] <= t <= win[1]]
                bx.plot([xa[i] for i in sel], [xb[i] for i in sel], lw=1.4, color=colour,
                        label=f"{r['name'].replace('_', ' ')}: settled cycle")
            bx.plot([xa[0]], [xb[0]], marker="o", ms=3, color=colour or "black", ls="none")
        if orbit is not None:
            bx.plot([v * fa for v in orbit[a]], [v * fb for v in orbit[b]], color="black", lw=1.0, ls="--",
                    label="continuation orbit")
        elif mode == "branch_periodic" and bv.get("min"):
            lo_a, hi_a = bv["min"].get(a), bv["max"].get(a)
            lo_b, hi_b = bv["min"].get(b), bv["max"].get(b)
            if None not in (lo_a, hi_a, lo_b, hi_b):
                bx.plot([lo_a * fa, hi_a * fa, hi_a * fa, lo_a * fa, lo_a * fa],
                        [lo_b * fb, lo_b * fb, hi_b * fb, hi_b * fb, lo_b * fb], color="black", lw=0.9, ls="--",
                        label="branch extremes (interpolated)")
        eq = doc.get("equilibrium", {}).get("values", {})
        if eq.get(a) is not None and eq.get(b) is not None:
            bx.plot([eq[a] * fa], [eq[b] * fb], marker="x", ms=6, color="black", ls="none", label="equilibrium")
        bx.set_xlabel(label(a, ua))
        bx.set_ylabel(label(b, ub))
        bx.set_title("phase portrait", fontsize=10)
        bx.grid(True, alpha=0.3)
        bx.legend(fontsize=7, loc="best")

    # Growth of the perturbation (equilibrium points).
    if mode == "equilibrium" and k < panels:
        cx = axes[k]
        g = doc["growth"]
        tp = [q[0] for q in g["peaks"]]
        ap_ = [q[1] for q in g["peaks"]]
        cx.semilogy(tp, ap_, "o", ms=3, label="peaks" if g.get("method") == "peaks" else "samples")
        re = (bv.get("eigenvalue") or [None])[0]
        for rate, style, name in ((g.get("rate"), "-", "fit"), (re, ":", "Re(lambda)")):
            if rate is None or not tp:
                continue
            t0, a0 = tp[0], ap_[0]
            cx.semilogy([tp[0], tp[-1]], [a0, a0 * math.exp(rate * (tp[-1] - t0))], style, color="black", lw=0.9,
                        label=f"{name} = {rate:.6g}")
        cx.set_xlabel(label("t", tunit))
        cx.set_ylabel(f"{g.get('signal', '')} - equilibrium")
        cx.set_title("growth rate", fontsize=10)
        cx.grid(True, alpha=0.3, which="both")
        cx.legend(fontsize=8, loc="best")

    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.dir, f"verify.{ext}"), dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
