"""Bifurcation diagram: the measure against the continuation parameter.

Conventions of the field: equilibria thin, solid where stable and dashed where unstable; periodic
branches (LCOs) by the maximum and minimum of the measure over the orbit, thick solid where stable,
dashed where unstable; dotted grey where the run could not tell ("stability unknown", never drawn
as unstable). One marker per special-point type, with a legend entry; labels placed clear of each
other.
"""
import numpy as np

from .. import units as _units
from . import style

# Readable names of the built-in wing's monitors (other quantities keep their own names).
QUANTITY_NAMES = {
    "v_mid": "mid-span deflection v(L/2)",
    "v_tip": "tip deflection v(L)",
    "w_tip": "tip in-plane deflection w(L)",
    "phi_tip_deg": "tip twist \u03c6(L)",
    "V": "speed V",
    "beta_eta": "stiffness ratio $\\beta_\\eta$",
    "alpha0_deg": "root angle of attack $\\alpha_0$",
    "norm": "|u|",
}


def quantity_label(name, unit):
    return _units.axis_label(QUANTITY_NAMES.get(name, name), unit)


def _segments(x, y, stable):
    """Runs of equal stability (True, False, None); neighbours share their end point."""
    flags = [None if v is None or v is np.nan or (not isinstance(v, (bool, np.bool_)) and v != v) else bool(v)
             for v in stable]
    out, start = [], 0
    for i in range(1, len(x) + 1):
        if i == len(x) or flags[i] != flags[start]:
            end = min(i + 1, len(x))
            out.append((x[start:end], y[start:end], flags[start]))
            start = i
    return out


def _stability_list(series):
    return [None if v is None or v is np.nan or str(v) == "<NA>" else bool(v) for v in series.astype(object)]


def plot_diagram(ax, run, measure=None, units=None, color=None, label=None, special=True, labels=True,
                 legend=True, lco_colors=None, xlim=None, ylim=None, branch_labels=True):
    """Draws `run`'s branches into `ax`.

    measure: a state, a monitor or "norm" (default the run's); units: "si" or "imperial"
    (default the run's); color: one colour for the whole run and `label` its legend entry (for
    overlays); special: mark the special points; labels: write their labels (placed for the
    axes' limits: give xlim/ylim here rather than after); branch_labels: name the LCO branches
    on the figure.
    Returns ax.
    """
    from matplotlib.lines import Line2D

    measure = measure or run.default_measure
    if measure not in run.measures:
        raise ValueError(f"unknown measure '{measure}' (known: {', '.join(sorted(run.measures))})")
    units = units or run.plot_units
    fx, xunit = _units.factor(run.unit(run.parameter), units)
    fy, yunit = _units.factor(run.unit(measure), units)
    eq_colour = color or "black"
    periodic_ids = [b.id for b in run.branches if b.periodic]
    lco_cycle = lco_colors or [c for c in style.line_colours(10) if True]
    grey = style.UNKNOWN_COLOUR
    seen = set()

    def draw(x, y, st, colour, periodic):
        for sx, sy, s in _segments(x, y, st):
            if s is None:
                ax.plot(sx, sy, color=grey, lw=1.6 if periodic else 1.0, ls=":", zorder=2)
                seen.add("unknown")
            elif s:
                ax.plot(sx, sy, color=colour, lw=2.2 if periodic else 1.1, ls="-", zorder=3 if periodic else 2)
                seen.add(("lco" if periodic else "eq", True))
            else:
                ax.plot(sx, sy, color=colour, lw=1.3 if periodic else 1.0, ls=(0, (5, 2.5)) if periodic else "--",
                        zorder=3 if periodic else 2)
                seen.add(("lco" if periodic else "eq", False))

    for br in run.branches:
        d = br.data
        if not len(d):
            continue
        x = d[run.parameter].to_numpy() * fx
        st = _stability_list(d["stable"])
        if br.periodic:
            k = periodic_ids.index(br.id)
            colour = color or lco_cycle[k % len(lco_cycle)]
            lo, hi = br.measure(measure)
            draw(x, hi * fy, st, colour, True)
            draw(x, lo * fy, st, colour, True)
            if color is None and len(periodic_ids) > 1:
                style.add_legend_entry(ax, ("lco-branch", br.id), Line2D([], [], color=colour, lw=2.2,
                                                                          label=f"LCO from {br.source}"))
        else:
            draw(x, d[measure].to_numpy() * fy, st, eq_colour, False)

    # Legend: the run (overlays), then the line styles, then one entry per point type.
    if label:
        style.add_legend_entry(ax, ("run", label), Line2D([], [], color=eq_colour, lw=2.0, label=label))
    ref = "0.25" if color or label else None
    lco_ref = ref or (lco_cycle[0] if len(periodic_ids) == 1 else "0.25")
    for key, text, kw in ((("eq", True), "equilibrium, stable", dict(color=ref or "black", lw=1.1)),
                          (("eq", False), "equilibrium, unstable", dict(color=ref or "black", lw=1.0, ls="--")),
                          (("lco", True), "LCO max/min, stable", dict(color=lco_ref, lw=2.2)),
                          (("lco", False), "LCO max/min, unstable", dict(color=lco_ref, lw=1.3, ls=(0, (5, 2.5)))),
                          ("unknown", "stability unknown", dict(color=grey, lw=1.3, ls=":"))):
        if key in seen:
            style.add_legend_entry(ax, ("style",) + (key if isinstance(key, tuple) else (key,)),
                                   Line2D([], [], label=text, **kw))

    marks = []
    if special and len(run.special):
        for _, sp in run.special.iterrows():
            if sp["type"] in style.NOT_DRAWN:
                continue
            xv = sp[run.parameter] * fx
            if sp["branch_kind"] == "periodic":
                yv = sp.get(f"max_{measure}")
            else:
                yv = sp.get(measure)
            if yv is None or yv != yv:
                continue
            yv = yv * fy
            mk = style.point_marker(sp["type"])
            ax.plot([xv], [yv], marker=mk, ms=6 if mk != "*" else 8, mec=color or "black", mfc="white", mew=1.1,
                    ls="none", zorder=5)
            style.add_legend_entry(ax, ("point", sp["type"]),
                                   Line2D([], [], marker=mk, ms=6, mec="black", mfc="white", mew=1.1, ls="none",
                                          label=style.point_name(sp["type"])))
            marks.append((xv, yv, sp["label"], style.LABEL_PRIORITY.get(sp["type"], 2)))

    # The LCO branches named on the figure, beside their maximum curve (stable part preferred).
    branch_marks = []
    if labels and branch_labels and len(periodic_ids) <= 2:  # more: the legend's colours name them
        for br in run.branches:
            if not br.periodic or len(br.data) < 3:
                continue
            st = _stability_list(br.data["stable"])
            rows = [i for i, v in enumerate(st) if v] or list(range(len(st)))
            i = rows[int(0.6 * (len(rows) - 1))]
            yv = br.measure(measure)[1][i] * fy
            text = "LCO" if len(periodic_ids) == 1 else f"LCO from {br.source}"
            branch_marks.append((br.data[run.parameter].iloc[i] * fx, yv, text))
    ax.set_xlabel(quantity_label(run.parameter, xunit))
    ax.set_ylabel(quantity_label(measure, yunit))
    ax.grid(True, alpha=0.25, lw=0.5)
    style.set_limits(ax, xlim, ylim)
    if legend:  # before the labels: the layout makes room for it first
        style.legend_above(ax)
    if labels and marks:
        ax.figure.canvas.draw_idle()
        style.place_labels(ax, marks, color=color or "black")
    if branch_marks:
        style.place_labels(ax, branch_marks, color=color or "black", fontsize=8, italic=True)
    style.status_note(ax, run)
    return ax
