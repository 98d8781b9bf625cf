"""One orbit of a diagram run (orbits/LABEL.csv): the measure over one period, and a phase portrait."""
from matplotlib.ticker import MaxNLocator

from .. import units as _units
from .diagram import quantity_label


def _orbit(run, point):
    if point not in run.orbits:
        raise ValueError(f"{run.path}: no orbit stored for label {point} (stored: {', '.join(sorted(run.orbits)) or 'none'})")
    return run.orbits[point]


def plot_orbit(ax, run, point, measure=None, units=None, color=None, **line):
    """The orbit of label `point` (e.g. "LPC1"): measure (a state or monitor column of the orbit; default the run's, else the first state)
    against t over one period, in `units` (default the run's). `line`: passed to ax.plot
    (label=... for overlays)."""
    orb = _orbit(run, point)
    measure = measure or run.default_measure
    if measure not in orb.columns or measure == "t":
        raise ValueError(f"unknown measure '{measure}' for an orbit (known: {', '.join(c for c in orb.columns if c != 't')})")
    units = units or run.plot_units
    y, yunit = _units.convert(orb[measure].to_numpy(), run.unit(measure), units)
    tu = "s" if run.unit(run.parameter) != "-" else "-"
    ax.plot(orb["t"], y, color=color, lw=1.4, **line)
    ax.set_xlabel(_units.axis_label("t", tu))
    ax.set_ylabel(quantity_label(measure, yunit))
    p, pu = _units.convert(orb.p, run.unit(run.parameter), units)
    text = f"{point}: {run.parameter} = {p:.5g}" + (f" {pu}" if pu != "-" else "") + f", T = {orb.period:.5g}"
    ax.set_title(text + (f" {tu}" if tu != "-" else ""))
    ax.grid(True, alpha=0.25, lw=0.5)
    return ax


def plot_orbit_phase(ax, run, point, columns=None, units=None, color=None, **line):
    """Phase portrait of the orbit: columns (X, Y); default the first state against its rate
    (d<state>, dq_<...>) or the first two states."""
    orb = _orbit(run, point)
    if columns is None:
        s0 = run.states[0]
        rates = ["d" + s0] + (["dq_" + s0[2:]] if s0.startswith("q_") else [])
        rate = next((c for c in rates if c in orb.columns), None)
        columns = (s0, rate) if rate else (run.states[0], run.states[1] if len(run.states) > 1 else run.states[0])
    a, b = columns
    for c in (a, b):
        if c not in orb.columns:
            raise ValueError(f"unknown phase-portrait column '{c}' (known: {', '.join(orb.columns[1:])})")
    units = units or run.plot_units
    xa, ua = _units.convert(orb[a].to_numpy(), run.unit(a), units)
    xb, ub = _units.convert(orb[b].to_numpy(), run.unit(b), units)
    ax.plot(xa, xb, color=color, lw=1.4, **line)
    ax.set_xlabel(quantity_label(a, ua))
    ax.xaxis.set_major_locator(MaxNLocator(5))  # a narrow panel: tick labels clear of each other
    ax.set_ylabel(quantity_label(b, ub))
    ax.grid(True, alpha=0.25, lw=0.5)
    return ax
