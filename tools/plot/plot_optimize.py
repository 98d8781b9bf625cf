#!/usr/bin/env python3
"""Draw a design optimisation (RUN_DIR/optimize.json) into optimize.png/.svg.

Four panels against the evaluation number: the flutter value (with the required value when there is
one), the objective (the cost for min_cost, the flutter frequency for max_flutter), the design
parameters scaled to [0, 1] by their bounds, and l1 (with l1_max when flutter must be
supercritical). Feasible designs are filled markers, infeasible ones open, failed evaluations
crosses; the result is a star.

usage: plot_optimize.py RUN_DIR
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import json
import math
import os
import sys


def num(v):
    return math.nan if v is None else float(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    args = ap.parse_args()
    try:
        with open(os.path.join(args.run_dir, "optimize.json")) as f:
            doc = json.load(f)
        hist = doc["history"]
        res = doc["result"]
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_optimize.py: cannot read the run: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib)")
        return 4
    fp = doc.get("flutter_parameter", "p")
    units = doc.get("units", {})
    fu = units.get(fp, "-")
    k = [h["evaluation"] for h in hist]
    feas = [bool(h.get("feasible")) for h in hist]
    ok = [bool(h.get("ok")) for h in hist]

    def scatter(ax, ys, color):
        ax.plot(k, ys, "-", color=color, lw=0.8, alpha=0.5)
        for kk, y, f, o in zip(k, ys, feas, ok):
            if not o:
                continue
            ax.plot([kk], [y], "o", ms=4, color=color, mfc=color if f else "none")
        for kk, o in zip(k, ok):
            if not o:
                ax.axvline(kk, color="r", lw=0.6, ls=":")

    def star(ax, y):
        if y is not None and math.isfinite(y):
            ax.plot([res["evaluation"]], [y], "*", ms=13, color="k", label="result")

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    ax = axes[0][0]
    scatter(ax, [num(h["flutter"]) for h in hist], "C0")
    star(ax, num(res["flutter"]))
    vreq = doc.get("v_required")
    if vreq is not None:
        ax.axhline(vreq, color="0.4", ls="--", lw=1, label=f"required {vreq:.6g} {fu}")
    ax.set_ylabel(f"flutter {fp} [{fu}]")
    ax.legend(fontsize=8)

    ax = axes[0][1]
    if doc.get("objective") == "min_cost":
        scatter(ax, [num(h["cost"]) for h in hist], "C1")
        star(ax, num(res["cost"]))
        ax.set_ylabel("cost")
    else:
        scatter(ax, [num(h["omega"]) for h in hist], "C1")
        star(ax, num(res["omega"]))
        ax.set_ylabel("flutter frequency ω")

    ax = axes[1][0]
    for i, d in enumerate(doc.get("design_parameters", [])):
        lo, hi = d["lower"], d["upper"]
        ys = [(num(h["design"][d["name"]]) - lo) / (hi - lo) for h in hist]
        ax.plot(k, ys, "-o", ms=3, lw=1, color=f"C{i + 2}", label=f"{d['name']} in [{lo:.4g}, {hi:.4g}]")
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("design (scaled to bounds)")
    ax.set_xlabel("evaluation")
    ax.legend(fontsize=8)

    ax = axes[1][1]
    scatter(ax, [num(h["l1"]) for h in hist], "C5")
    star(ax, num(res["l1"]))
    ax.axhline(0.0, color="0.5", lw=0.8)
    if doc.get("supercritical") and doc.get("l1_max", 0.0) != 0.0:
        ax.axhline(doc["l1_max"], color="0.4", ls="--", lw=1, label=f"l1_max {doc['l1_max']:.3g}")
        ax.legend(fontsize=8)
    ax.set_ylabel("l1 (< 0 supercritical)")
    ax.set_xlabel("evaluation")
    for a in axes.flat:
        a.grid(alpha=0.3)
    fig.suptitle(f"{doc.get('case', '')}: {doc.get('objective', '')} by {doc.get('method', '')} — "
                 f"{res.get('message', '')}", fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.run_dir, f"optimize.{ext}"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
