"""A two-parameter sweep (aerobif sweep): Hopf, fold and fold-of-cycles curves in the plane of
(p_b, p_a), the swept parameter horizontal and the continuation parameter (e.g. V) vertical, as in
a flutter boundary V(beta_eta).

Hopf curves solid where supercritical (l1 < 0), dashed where subcritical, dotted where l1 is not
known; folds (LP) dash-dot; folds of cycles (LPC) dotted. Codimension-2 points one marker per type
(legend entry each) with labels placed clear of each other; the same point found on two curves is
one marker ("BT1 = BT2"). The thick translucent line is the first-instability boundary: at each
p_b the lowest p_a over the Hopf curves where the rest of the spectrum is stable.
"""
import math

import numpy as np

from .. import units as _units
from . import style
from .diagram import quantity_label

HOPF_STYLES = {"super": ("-", "Hopf, l1 < 0 (supercritical)"), "sub": ("--", "Hopf, l1 > 0 (subcritical)"),
               "unknown": (":", "Hopf, l1 unknown")}


def _criticality(l1):
    if l1 is None or (isinstance(l1, float) and math.isnan(l1)):
        return "unknown"
    return "super" if l1 < 0 else "sub"


def _runs(values):
    out, start = [], 0
    for i in range(1, len(values) + 1):
        if i == len(values) or values[i] != values[start]:
            out.append((start, min(i, len(values) - 1), values[start]))
            start = i
    return out


def first_instability(run, member=None, n=800):
    """(p_b grid, lowest p_a) over the Hopf curves' stretches where the rest of the spectrum is
    stable (stable_elsewhere); NaN where none spans p_b. Unconverted (SI)."""
    a, b = run.parameters
    (b_lo, b_hi) = run.ranges[1]
    segs = []
    for c in run.curves:
        if not len(c) or c["type"].iloc[0] != "HB" or (member is not None and c["member"].iloc[0] != member):
            continue
        pa, pb, se = c[a].to_numpy(), c[b].to_numpy(), c["stable_elsewhere"].to_numpy()
        for i in range(len(c) - 1):
            s0, s1 = bool(se[i]), bool(se[i + 1])
            if not (s0 or s1):
                continue
            a0, b0, a1, b1 = pa[i], pb[i], pa[i + 1], pb[i + 1]
            if s0 != s1:  # the rest of the spectrum changes inside: keep the stable half
                am, bm = 0.5 * (a0 + a1), 0.5 * (b0 + b1)
                a0, b0, a1, b1 = (a0, b0, am, bm) if s0 else (am, bm, a1, b1)
            segs.append((b0, a0, b1, a1))
    if not segs:
        return np.array([]), np.array([])
    grid = set(np.linspace(b_lo, b_hi, n + 1))
    for b0, _, b1, _ in segs:
        grid.update((b0, b1))
    xs = np.array(sorted(grid))
    ys = np.full(len(xs), math.inf)
    for b0, a0, b1, a1 in segs:
        lo, hi = min(b0, b1), max(b0, b1)
        sel = (xs >= lo) & (xs <= hi)
        if hi == lo:
            val = np.full(sel.sum(), min(a0, a1))
        else:
            val = a0 + (a1 - a0) * (xs[sel] - b0) / (b1 - b0)
        ys[sel] = np.minimum(ys[sel], val)
    ys[~np.isfinite(ys)] = np.nan
    return xs, ys


def plot_sweep(ax, run, units=None, color=None, label=None, legend=True, envelope=True, xlim=None, ylim=None):
    """Draws the sweep's curves into `ax` (see the module's doc). color/label: one colour and a
    legend entry for the whole run (overlays). Returns ax."""
    from matplotlib.lines import Line2D

    units = units or run.plot_units
    a, b = run.parameters
    fa, ua = _units.factor(run.unit(a), units)
    fb, ub = _units.factor(run.unit(b), units)
    colours = style.line_colours(max(len(run.members), 3))
    family = run.family
    grey = "0.3"
    for k, (index, values, _) in enumerate(run.members):
        member_colour = color or colours[k % len(colours)]
        hopf_c = member_colour
        fold_c = member_colour if (family or color) else colours[1]
        lpc_c = member_colour if (family or color) else colours[2]
        if family and not color:
            name = ", ".join(f"{n} = {v:g}" for n, v in values.items())
            style.add_legend_entry(ax, ("member", k), Line2D([], [], color=member_colour, lw=2.2, label=name))
        curves = [c for c in run.curves if len(c) and c["member"].iloc[0] == index]
        for c in curves:
            xs, ys = c[b].to_numpy() * fb, c[a].to_numpy() * fa
            kind = c["type"].iloc[0]
            if kind == "HB":
                crit = [_criticality(v) for v in c["l1"]]
                for i, j, cr in _runs(crit):
                    if j == i and len(c) > 1:
                        continue  # a lone end point (BT: l1 undefined) joins its neighbour's run
                    ls, text = HOPF_STYLES[cr]
                    ax.plot(xs[i:j + 1], ys[i:j + 1], color=hopf_c, lw=1.4, ls=ls)
                    ref = grey if (family or color) else hopf_c
                    style.add_legend_entry(ax, ("hopf", cr), Line2D([], [], color=ref, lw=1.4, ls=ls, label=text))
            elif kind == "LPC":
                ax.plot(xs, ys, color=lpc_c, lw=1.3, ls=(0, (1, 1.5)))
                style.add_legend_entry(ax, ("lpc",), Line2D([], [], color=grey if (family or color) else lpc_c,
                                                            lw=1.3, ls=(0, (1, 1.5)), label="fold of cycles (LPC)"))
            else:
                ax.plot(xs, ys, color=fold_c, lw=1.3, ls="-.")
                style.add_legend_entry(ax, ("lp",), Line2D([], [], color=grey if (family or color) else fold_c,
                                                           lw=1.3, ls="-.", label="fold (LP)"))
        if envelope:
            ex, ey = first_instability(run, member=index)
            if len(ex):
                ax.plot(ex * fb, ey * fa, color=member_colour, lw=6, alpha=0.22, solid_capstyle="round", zorder=1)
                style.add_legend_entry(ax, ("envelope",), Line2D([], [], color=grey if (family or color) else member_colour,
                                                                 lw=6, alpha=0.22, label="first instability"))
    if label:
        style.add_legend_entry(ax, ("run", label), Line2D([], [], color=color or "black", lw=2.2, label=label))

    # Codimension-2 points: one marker for a point found on two curves.
    (a_lo, a_hi), (b_lo, b_hi) = run.ranges
    xspan = max(abs(b_hi - b_lo) * fb, 1e-300)
    yspan = max(abs(a_hi - a_lo) * fa, 1e-300)
    merged = []
    sp = run.special[~run.special["type"].isin(list(style.NOT_DRAWN))]
    for _, p in sp.iterrows():
        x, y = p[b] * fb, p[a] * fa
        for m in merged:
            if m[2] == p["type"] and m[4] == p["member"] and abs(m[0] - x) < 1e-3 * xspan and abs(m[1] - y) < 1e-3 * yspan:
                m[3].append(p["label"])
                break
        else:
            merged.append([x, y, p["type"], [p["label"]], p["member"]])
    # In a family, a point and its label in its member's colour (GH4 of one member beside GH5 of another).
    member_colour = {index: (color or colours[k % len(colours)]) if (family or color) else "black"
                     for k, (index, _v, _c) in enumerate(run.members)}
    marks = {}
    for x, y, typ, labels, member in merged:
        mk = style.point_marker(typ)
        ax.plot([x], [y], marker=mk, ms=6.5 if mk != "*" else 9, mec=member_colour.get(member, "black"), mfc="white",
                mew=1.1, ls="none", zorder=5)
        style.add_legend_entry(ax, ("point", typ), Line2D([], [], marker=mk, ms=6, mec="black", mfc="white",
                                                          mew=1.1, ls="none", label=style.point_name(typ)))
        marks.setdefault(member, []).append((x, y, " = ".join(labels)))
    ax.set_xlabel(quantity_label(b, ub))
    ax.set_ylabel(quantity_label(a, ua))
    ax.grid(True, alpha=0.25, lw=0.5)
    style.set_limits(ax, xlim or (b_lo * fb, b_hi * fb), ylim)
    if legend:  # before the labels: the layout makes room for it first
        if family or label:  # a family fills the plane: the legend outside
            style.legend(ax, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        else:
            style.legend_above(ax, ncol=2)
    for member, pts in marks.items():
        style.place_labels(ax, pts, color=member_colour.get(member, "black"))
    style.status_note(ax, run)
    return ax
