"""A simulation (aerobif simulate): the time history of a measure with the settled window, and
the phase portrait of two states (the settled cycle darker)."""
from matplotlib.ticker import MaxNLocator

from .. import units as _units
from .diagram import quantity_label


def plot_simulation(ax, run, measure=None, units=None, color=None, label=None, xlim=None, ylim=None):
    """measure (state or monitor; default the run's) against t; the settled window shaded and
    its min/max dotted."""
    measure = measure or run.default_measure
    if measure not in run.data.columns or measure == "t":
        raise ValueError(f"unknown measure '{measure}' (known: {', '.join(c for c in run.data.columns if c != 't')})")
    units = units or run.plot_units
    y, yunit = _units.convert(run.data[measure].to_numpy(), run.unit(measure), units)
    ax.plot(run.data["t"], y, lw=0.8, color=color, label=label)
    entry = run.settled_of(measure)
    window = entry.get("window") or [None, None]
    if window[0] is not None and window[1] is not None:
        ax.axvspan(window[0], window[1], color="0.9", zorder=0)
        for key in ("min", "max"):
            if entry.get(key) is not None:
                ax.axhline(_units.convert(entry[key], run.unit(measure), units)[0], color="0.45", lw=0.7, ls=":")
    ax.set_xlabel(_units.axis_label("t", run.unit("t")))
    ax.set_ylabel(quantity_label(measure, yunit))
    kind = run.settled.get("kind", "")
    tu = run.unit("t")
    if kind == "periodic" and run.settled.get("period") is not None:
        text = f"settled: periodic, T = {run.settled['period']:.5g}" + (f" {tu}" if tu != "-" else "")
    else:
        text = f"settled: {kind}" + (f" ({run.settled['trend']})" if run.settled.get("trend") else "") if kind else ""
    if text and window[0] is not None:
        text += " (shaded: the window it is from)"
    if text and not label:
        ax.set_title(text, loc="left", fontsize=8)
    if xlim:
        ax.set_xlim(*xlim)
    if ylim:
        ax.set_ylim(*ylim)
    ax.grid(True, alpha=0.25, lw=0.5)
    if label:
        ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3, frameon=False, borderaxespad=0.2)
    return ax


def plot_phase(ax, run, states=None, units=None, color=None, label=None):
    """Phase portrait of two states (default the run's `phase`): whole trajectory light, the
    settled window dark, the start a dot."""
    a, b = states or run.phase
    for c in (a, b):
        if c not in run.data.columns:
            raise ValueError(f"unknown state '{c}' for the phase portrait")
    units = units or run.plot_units
    xa, ua = _units.convert(run.data[a].to_numpy(), run.unit(a), units)
    xb, ub = _units.convert(run.data[b].to_numpy(), run.unit(b), units)
    ax.plot(xa, xb, lw=0.5, color="0.65" if color is None else color, alpha=1.0 if color is None else 0.35)
    window = run.settled_of(a).get("window") or [None, None]
    if window[0] is not None and window[1] is not None:
        t = run.data["t"].to_numpy()
        sel = (t >= window[0]) & (t <= window[1])
        ax.plot(xa[sel], xb[sel], lw=1.3, color=color or "C0", label=label or "settled cycle")
    ax.plot([xa[0]], [xb[0]], "o", ms=3.5, color="black", label=None if label else "start")
    ax.set_xlabel(quantity_label(a, ua))
    ax.xaxis.set_major_locator(MaxNLocator(5))  # a narrow panel: tick labels clear of each other
    ax.set_ylabel(quantity_label(b, ub))
    ax.grid(True, alpha=0.25, lw=0.5)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, frameon=False, borderaxespad=0.2)
    return ax
