#!/usr/bin/env python3
"""Draw a two-parameter sweep from RUN_DIR/sweep.json into sweep.png and sweep.svg.

Axes: the second parameter p_b (the swept one, e.g. beta_eta) horizontal, the first parameter
p_a (the diagram's continuation parameter, e.g. the speed V) vertical: a flutter boundary reads
as V(beta_eta), the convention of the paper's Fig. 9.
Hopf (HB) curves solid where supercritical (l1 < 0), dashed where subcritical (l1 > 0), dotted
where l1 is not known; fold (LP) curves dash-dot and fold-of-cycles (LPC) curves dotted in other colours (with a family: in the
member's colour, thinner). Codimension-2 points (BT, CP, GH, ZH, HH) marked and labelled. The
thick translucent line is the first-instability boundary: at each p_b, the lowest p_a over all
Hopf curves where the rest of the spectrum is stable (n_unstable_other == 0). Family members in
distinct colours, with a legend.

usage: plot_sweep.py RUN_DIR [--units si|imperial]
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import json
import math
import os
import sys

FT = 0.3048  # m per ft
MARKERS = {"BT": "s", "CP": "^", "GH": "D", "ZH": "v", "HH": "*"}


def to_display(unit, units):
    """Factor and unit label for showing a quantity in the chosen unit system."""
    if units == "imperial":
        if unit == "m/s":
            return 1.0 / FT, "ft/s"
        if unit == "m":
            return 1.0 / FT, "ft"
    return 1.0, unit


def criticality(point):
    l1 = point.get("l1")
    if l1 is None:
        return "unknown"
    return "super" if l1 < 0 else "sub"


def runs(values):
    """Index ranges [i, j] (inclusive, neighbours sharing their end point) of equal values."""
    out, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or values[i] != values[start]:
            out.append((start, min(i, len(values) - 1), values[start]))
            start = i
    return out


def envelope(curves, b_lo, b_hi):
    """Lowest p_a over the Hopf curves' segments where the rest of the spectrum is stable, on a
    grid of p_b (NaN where no such segment spans p_b)."""
    segs = []
    for c in curves:
        if c["type"] != "HB":
            continue
        pts = c["points"]
        for p0, p1 in zip(pts, pts[1:]):
            s0, s1 = bool(p0.get("stable_elsewhere")), bool(p1.get("stable_elsewhere"))
            if not (s0 or s1):
                continue
            (a0, b0), (a1, b1) = p0["p"], p1["p"]
            if s0 != s1:
                # The rest of the spectrum changes within the segment (at a double-Hopf or
                # zero-Hopf point, not always located exactly): keep the half on the stable side.
                am, bm = 0.5 * (a0 + a1), 0.5 * (b0 + b1)
                (a0, b0, a1, b1) = (a0, b0, am, bm) if s0 else (am, bm, a1, b1)
            segs.append((b0, a0, b1, a1))
    if not segs:
        return [], []
    grid = {b_lo + (b_hi - b_lo) * k / 800.0 for k in range(801)}
    for b0, _, b1, _ in segs:
        grid.update((b0, b1))
    xs, ys = [], []
    for b in sorted(grid):
        best = math.inf
        for b0, a0, b1, a1 in segs:
            lo, hi = min(b0, b1), max(b0, b1)
            if b < lo or b > hi:
                continue
            a = min(a0, a1) if hi == lo else a0 + (a1 - a0) * (b - b0) / (b1 - b0)
            best = min(best, a)
        xs.append(b)
        ys.append(best if best < math.inf else math.nan)
    return xs, ys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--units", default=None, choices=["si", "imperial"])
    args = ap.parse_args()
    path = os.path.join(args.run_dir, "sweep.json")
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
        from matplotlib.lines import Line2D
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 4

    na, nb = doc["parameters"]
    units = args.units or doc.get("plot_units", "si")
    fa, ua = to_display(doc["units"].get(na, "-"), units)
    fb, ub = to_display(doc["units"].get(nb, "-"), units)
    (a_lo, a_hi), (b_lo, b_hi) = doc["ranges"]
    if "members" in doc:
        members = [(", ".join(f"{k} = {v:g}" for k, v in m["set"].items()), m["curves"]) for m in doc["members"]]
    else:
        members = [("", doc.get("curves", []))]
    family = len(members) > 1 or members[0][0] != ""

    fig, ax = plt.subplots(figsize=(9.8 if family else 7.5, 5.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = {"super": "-", "sub": "--", "unknown": ":"}
    seen_styles = set()
    for k, (name, curves) in enumerate(members):
        marks = []  # codimension-2 points: (x, y, type, label)
        hopf_colour = colours[k % len(colours)]
        fold_colour = hopf_colour if family else colours[1]
        lpc_colour = hopf_colour if family else colours[2]
        for c in curves:
            pts = c["points"]
            if not pts:
                continue
            xs = [p["p"][1] * fb for p in pts]
            ys = [p["p"][0] * fa for p in pts]
            if c["type"] == "HB":
                for i, j, crit in runs([criticality(p) for p in pts]):
                    if j == i and len(pts) > 1:
                        continue  # a lone end point (BT: l1 undefined) joins its neighbour's run
                    ax.plot(xs[i:j + 1], ys[i:j + 1], color=hopf_colour, lw=1.5, ls=styles[crit])
                    seen_styles.add(crit)
            elif c["type"] == "LPC":  # folds of cycles: with the subcritical Hopf curve they bound hysteresis
                ax.plot(xs, ys, color=lpc_colour, lw=1.0 if family else 1.5, ls=(0, (1, 1.5)))
                seen_styles.add("lpc")
            else:
                ax.plot(xs, ys, color=fold_colour, lw=1.0 if family else 1.5, ls="-.")
                seen_styles.add("fold")
            for sp in c.get("special", []):
                if sp["type"] != "EP":
                    marks.append((sp["p"][1] * fb, sp["p"][0] * fa, sp["type"], sp["label"]))
        # One marker per point: the same BT is found on the Hopf and on the fold curve ("BT1 = BT2").
        xspan = max(abs(b_hi - b_lo) * fb, 1e-300)
        yspan = max(abs(a_hi - a_lo) * fa, 1e-300)
        merged = []
        for x, y, typ, label in marks:
            for m in merged:
                if m[2] == typ and abs(m[0] - x) < 1e-3 * xspan and abs(m[1] - y) < 1e-3 * yspan:
                    m[3].append(label)
                    break
            else:
                merged.append((x, y, typ, [label]))
        for x, y, typ, labels in merged:
            edge = hopf_colour if family else "black"
            ax.plot([x], [y], marker=MARKERS.get(typ, "o"), ms=7, color=edge, mfc="white", ls="none", zorder=5)
            ax.annotate(" = ".join(labels), (x, y), textcoords="offset points", xytext=(5, 4), fontsize=8,
                        color=edge)
            seen_styles.add("codim2")
        ex, ey = envelope(curves, b_lo, b_hi)
        if ex:
            ax.plot([x * fb for x in ex], [y * fa for y in ey], color=hopf_colour, lw=6, alpha=0.25,
                    solid_capstyle="round", zorder=1)
            seen_styles.add("envelope")

    handles = []
    if family:
        for k, (name, _) in enumerate(members):
            handles.append(Line2D([], [], color=colours[k % len(colours)], lw=2.5, label=name))
    grey = "0.35"
    if "super" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[0], ls="-", label="Hopf, l1 < 0 (supercritical)"))
    if "sub" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[0], ls="--", label="Hopf, l1 > 0 (subcritical)"))
    if "unknown" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[0], ls=":", label="Hopf, l1 unknown"))
    if "fold" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[1], ls="-.", label="fold (LP)"))
    if "lpc" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[2], ls=(0, (1, 1.5)), label="fold of cycles (LPC)"))
    if "envelope" in seen_styles:
        handles.append(Line2D([], [], color=grey if family else colours[0], lw=6, alpha=0.25,
                              label="first instability (rest of spectrum stable)"))
    if handles and family:  # outside the axes: a family fills the plane
        ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    elif handles:
        ax.legend(handles=handles, fontsize=8, loc="best")
    ax.set_xlim(b_lo * fb, b_hi * fb)
    ax.set_xlabel(f"{nb} [{ub}]" if ub != "-" else nb)
    ax.set_ylabel(f"{na} [{ua}]" if ua != "-" else na)
    title = f"{os.path.basename(os.path.abspath(args.run_dir))}: Hopf and fold curves in ({nb}, {na})"
    if doc.get("status") != "complete":
        title += f" ({doc.get('status', 'partial')} run)"
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(args.run_dir, f"sweep.{ext}"), dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
