"""Flutter (aerobif flutter): V-g and V-f of the tracked modes, NASTRAN/ZAERO practice.

g = 2 Re(lambda)/|lambda| (NASTRAN g = 2 zeta), g > 0 unstable. Each mode one line; colours never
repeat (past ten modes the dash changes too). The damping axis shows the near-zero region (|g| up
to 0.1 at most, whatever the overdamped roots do) and every g = 0 crossing is marked: filled where
a mode goes unstable, open where it comes back; the flutter point is labelled with its speed.
"""
import math

import numpy as np

from .. import units as _units
from . import style

FIELD = {"v": "bending v", "w": "in-plane w", "phi": "torsion \u03c6"}
G_SHOWN = 0.1  # |g| beyond which the damping axis is cut (5 % damping ratio: past any structural damping)


def _mode_label(run, mode):
    dom = run.vg.loc[run.vg["mode"] == mode, "dominant"]
    d = dom.iloc[0] if len(dom) and isinstance(dom.iloc[0], str) and dom.iloc[0] else ""
    return f"mode {mode}" + (f" ({FIELD.get(d, d)})" if d else "")


def _lines(ax, run, column, units, label, run_style, xlim):
    from matplotlib.lines import Line2D
    fv, vu = _units.factor("m/s", units)
    modes = run.mode_ids
    for i, m in enumerate(modes):
        d = run.vg[run.vg["mode"] == m].sort_values("V")
        colour, ls = style.mode_style(i, len(modes))
        ax.plot(d["V"] * fv, d[column], color=colour, ls=run_style or ls, lw=1.2)
        style.add_legend_entry(ax, ("mode", m), Line2D([], [], color=colour, ls=ls, lw=1.2, label=_mode_label(run, m)))
    if label:
        style.add_legend_entry(ax, ("run", label), Line2D([], [], color="0.2", ls=run_style or "-", lw=1.2, label=label))
    ax.set_xlabel(_units.axis_label("V", vu))
    if xlim:
        ax.set_xlim(*xlim)
    elif run.range:
        ax.set_xlim(min(run.range) * fv, max(run.range) * fv)
    return fv, vu


def _legend(ax, run):
    n = len(run.mode_ids)
    if n > 6:
        style.legend(ax, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, ncol=1 if n <= 14 else 2)
    else:
        style.legend(ax, loc="best")


def damping_limits(run, xlim_si=None):
    """y-range of the V-g plot that shows the near-zero damping region."""
    d = run.vg
    if xlim_si:
        d = d[(d["V"] >= xlim_si[0]) & (d["V"] <= xlim_si[1])]
    g = d["g"].to_numpy(dtype=float)
    g = g[np.isfinite(g)]
    if not len(g):
        return -0.1, 0.1
    lo, hi = max(g.min(), -G_SHOWN), min(g.max(), G_SHOWN)
    hi = max(hi, 0.1 * (hi - lo), 0.02)  # zero always inside, with room above for the crossing
    lo = min(lo, -0.02)
    pad = 0.05 * (hi - lo)
    return lo - pad, hi + pad


def frequency_limits(run):
    """y-range of the V-f plot: the modes up to three times the flutter frequency (the lowest
    five without flutter), so that the coalescing modes are not squeezed by far higher ones."""
    top_of = run.vg.groupby("mode")["f"].max().dropna().sort_values()
    if not len(top_of):
        return 0.0, 1.0
    if run.flutter and run.flutter.get("f_hz"):
        kept = top_of[top_of <= 3.0 * run.flutter["f_hz"]]
        top = kept.max() if len(kept) else top_of.iloc[0]
        top = max(top, 1.2 * run.flutter["f_hz"])
    else:
        top = top_of.iloc[:5].max()
    return 0.0, 1.1 * top


def plot_vg(ax, run, units=None, label=None, run_style=None, legend=True, xlim=None, ylim=None):
    """Damping g against V for every mode; g = 0 crossings marked. Returns ax."""
    from matplotlib.lines import Line2D
    units = units or run.plot_units
    fv, vu = _lines(ax, run, "g", units, label, run_style, xlim)
    ax.axhline(0.0, color="black", lw=0.8, zorder=1)
    ax.set_ylabel("damping g = 2 Re \u03bb / |\u03bb|")
    xlim_si = (xlim[0] / fv, xlim[1] / fv) if xlim else None
    ax.set_ylim(*(ylim or damping_limits(run, xlim_si)))
    marks = []
    if len(run.crossings):
        for _, c in run.crossings.iterrows():
            up = c.get("direction", "destabilising") == "destabilising"
            ax.plot([c["V"] * fv], [0.0], "o", ms=6, mec="black", mfc="black" if up else "white", mew=1.0, zorder=5)
            key = "up" if up else "down"
            style.add_legend_entry(ax, ("crossing", key), Line2D(
                [], [], marker="o", ms=6, mec="black", mfc="black" if up else "white", ls="none",
                label="g = 0, mode goes unstable" if up else "g = 0, mode comes back stable"))
    if run.flutter:
        vf = run.flutter["V"] * fv
        marks.append((vf, 0.0, f"$V_F$ = {vf:.4g} {vu}"))
    ax.grid(True, alpha=0.25, lw=0.5)
    if legend:  # before the labels: the layout makes room for it first
        _legend(ax, run)
    style.place_labels(ax, marks, boxed=True)
    return ax


def plot_vf(ax, run, units=None, label=None, run_style=None, legend=True, xlim=None, ylim=None):
    """Frequency f [Hz] against V for every mode (the range: frequency_limits); the flutter point
    marked. Returns ax."""
    from matplotlib.lines import Line2D
    units = units or run.plot_units
    fv, vu = _lines(ax, run, "f", units, label, run_style, xlim)
    ax.set_ylabel("frequency f [Hz]")
    ax.set_ylim(*(ylim or frequency_limits(run)))
    if run.flutter:
        vF, fF = run.flutter["V"] * fv, run.flutter.get("f_hz", run.doc.get("f_F_hz", math.nan))
        ax.plot([vF], [fF], "o", ms=6, mec="black", mfc="black", zorder=5)
        style.add_legend_entry(ax, ("flutter",), Line2D([], [], marker="o", ms=6, mec="black", mfc="black", ls="none",
                                                        label="flutter point"))
    ax.grid(True, alpha=0.25, lw=0.5)
    if legend:  # before the labels: the layout makes room for it first
        _legend(ax, run)
    if run.flutter:
        style.place_labels(ax, [(vF, fF, f"{fF:.4g} Hz at {vF:.4g} {vu}")], boxed=True)
    return ax
