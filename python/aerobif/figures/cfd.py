"""A CFD run (aerobif cfd): the residual history, the lift coefficient over the iterations,
the pressure coefficient around the section at span stations (-Cp up, the aerodynamicists'
convention) and the spanwise loading."""
import numpy as np

from .. import units as _units


def _label(label, text):
    return f"{label}: {text}" if label else text


def plot_cfd_residual(ax, run, label=None):
    """L2 norm of the density residual against the iteration, log scale."""
    h = run.history
    if not len(h):
        raise ValueError(f"{run.path}: no history.csv rows")
    ax.semilogy(h["iteration"], h["rho_l2"], lw=1.0, label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("density residual (L2)")
    ax.grid(True, alpha=0.25, which="major", lw=0.5)
    if label:
        ax.legend(loc="best")
    return ax


def plot_cfd_cl(ax, run, label=None):
    """C_L against the iteration (against t where the history has a time column), the final
    value dotted."""
    h = run.history
    x = h["t"] if "t" in h else h["iteration"]
    ax.plot(x, h["CL"], lw=1.0, label=label)
    cl = run.forces.get("CL")
    if cl is not None:
        ax.axhline(cl, color="0.4", lw=0.7, ls=":")
        ax.text(0.99, 0.02, f"$C_L$ = {cl:.5f}", transform=ax.transAxes, ha="right", va="bottom", fontsize=7.5)
    ax.set_xlabel("t [s]" if "t" in h else "iteration")
    ax.set_ylabel("lift coefficient $C_L$")
    ax.grid(True, alpha=0.25, lw=0.5)
    if label:
        ax.legend(loc="best")
    return ax


def stations_of(run, n=3):
    """Up to n span stations (mesh layers) spread over the span: root, middle, tip. A layer with
    more wall nodes than the others (the tip cap's) is not a section and is left out."""
    if not len(run.surface_cp):
        return []
    counts = run.surface_cp.groupby("layer").size()
    layers = sorted(counts[counts == int(counts.median())].index)
    if len(layers) <= n:
        return layers
    idx = np.linspace(0, len(layers) - 1, n).round().astype(int)
    return [layers[i] for i in idx]


def plot_cfd_cp(ax, run, stations=None, label=None, run_index=0):
    """-Cp around the section against x/c at the given mesh layers (default root, middle, tip)."""
    if not len(run.surface_cp):
        raise ValueError(f"{run.path}: no surface_cp.csv (the run has not finished)")
    stations = stations if stations is not None else stations_of(run)
    dashes = ["-", "--", "-.", ":"]
    span = run.span.set_index("layer") if len(run.span) and "layer" in run.span else None
    for i, layer in enumerate(stations):
        d = run.station_cp(layer)
        if not len(d):
            raise ValueError(f"{run.path}: no wall nodes at layer {layer}")
        where = f"y = {span.loc[layer, 'y']:.3g} m" if span is not None and layer in span.index else f"layer {layer}"
        ax.plot(np.append(d["x_c"], d["x_c"].iloc[0]), -np.append(d["cp"], d["cp"].iloc[0]), lw=1.0,
                color=f"C{i}", ls=dashes[run_index % 4], label=_label(label, where))
    ax.set_xlabel("x/c")
    ax.set_ylabel("\u2212$C_p$")
    ax.grid(True, alpha=0.25, lw=0.5)
    ax.legend(loc="best")
    return ax


def plot_cfd_span(ax, run, units=None, label=None):
    """Sectional lift coefficient c_l against the span coordinate y."""
    units = units or run.plot_units
    if not len(run.span):
        raise ValueError(f"{run.path}: no span loading in forces.json")
    y, yu = _units.convert(run.span["y"].to_numpy(), "m", units)
    ax.plot(y, run.span["cl"], "-o", ms=3, lw=1.0, label=label)
    ax.set_xlabel(_units.axis_label("span y", yu))
    ax.set_ylabel("sectional lift $c_l$")
    ax.grid(True, alpha=0.25, lw=0.5)
    if label:
        ax.legend(loc="best")
    return ax


def plot_cfd_drag(ax, run, label=None):
    """C_D against the iteration (the fourth panel of a two-dimensional run)."""
    h = run.history
    ax.plot(h["iteration"], h["CD"], lw=1.0, color="C1", label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("drag coefficient $C_D$")
    ax.grid(True, alpha=0.25, lw=0.5)
    if label:
        ax.legend(loc="best")
    return ax
