"""A verification (aerobif verify): the simulated time history against the branch's values, the
phase portrait (simulated cycles and the continuation orbit), and for an equilibrium point the
growth of the perturbation against the eigenvalue's Re(lambda)."""
import math

import numpy as np

from matplotlib.ticker import MaxNLocator

from .. import units as _units
from . import style
from .diagram import QUANTITY_NAMES, quantity_label

COLOURS = {"on_orbit": "C0", "perturbed_equilibrium": "C0", "inside": "C2", "outside": "C3"}


def plot_verify_history(ax, run, measure=None, units=None):
    """The measure of every simulated start against t, with the branch's min/max (or the
    equilibrium) dashed; the verdict in the title."""
    measure = measure or run.default_measure
    first = next(iter(run.histories.values()))
    if measure not in first.columns or measure == "t":
        raise ValueError(f"unknown measure '{measure}' (known: {', '.join(c for c in first.columns if c != 't')})")
    units = units or run.plot_units
    f, yunit = _units.factor(run.unit(measure), units)
    bv = run.doc.get("branch_values", {})
    # About an equilibrium the perturbation is what matters: drawn as the difference from it.
    eq = run.doc.get("equilibrium", {}).get("values", {}).get(measure) if run.mode == "equilibrium" else None
    shift = eq if eq is not None else 0.0
    k, ktext = style.power_scale(np.concatenate([(h[measure] - shift).to_numpy() * f for h in run.histories.values()]))
    for name, h in run.histories.items():
        ax.plot(h["t"], (h[measure] - shift) * f * k, lw=0.7, color=COLOURS.get(name), label=name.replace("_", " "))
    if run.mode == "equilibrium":
        if eq is not None:
            ax.axhline(0.0, color="black", lw=0.8, ls="--", label="equilibrium")
    else:
        for key in ("min", "max"):
            v = (bv.get(key) or {}).get(measure)
            if v is not None:
                ax.axhline(v * f * k, color="black", lw=0.8, ls="--", label="branch min/max" if key == "min" else None)
    ax.set_xlabel(_units.axis_label("t", run.unit("t")))
    name = QUANTITY_NAMES.get(measure, measure)
    ax.set_ylabel(style.scaled_label(name if eq is None else f"{name} \u2212 equilibrium", yunit, ktext))
    ax.ticklabel_format(axis="y", useOffset=False)
    ax.grid(True, alpha=0.25, lw=0.5)
    ax.legend(loc="upper right", framealpha=0.9)
    return ax


def verdict_text(run, units=None):
    """'HB1 (b = 2): confirmed', in the run's units."""
    units = units or run.plot_units
    fp, pu = _units.factor(run.unit(run.parameter), units)
    where = run.label or f"branch {run.doc.get('branch')}"
    ptext = f"{run.parameter} = {run.p * fp:.6g}" + (f" {pu}" if pu != "-" else "") if run.p is not None else ""
    return f"verify {where} ({ptext}): {run.verdict.get('result', '?')}"


def plot_verify_phase(ax, run, units=None):
    """Phase portrait of the run's two states: simulated trajectories light, settled cycles dark,
    the continuation orbit dashed (or the box of a branch's interpolated extremes)."""
    if len(run.phase) != 2:
        raise ValueError("the verification names no two states for a phase portrait")
    a, b = run.phase
    units = units or run.plot_units
    fa, ua = _units.factor(run.unit(a), units)
    fb, ub = _units.factor(run.unit(b), units)
    eq = run.doc.get("equilibrium", {}).get("values", {})
    about_eq = run.mode == "equilibrium" and eq.get(a) is not None and eq.get(b) is not None
    sa, sb = (eq[a], eq[b]) if about_eq else (0.0, 0.0)
    ka, ta = style.power_scale(np.concatenate([(h[a].to_numpy() - sa) * fa for h in run.histories.values()]))
    kb, tb = style.power_scale(np.concatenate([(h[b].to_numpy() - sb) * fb for h in run.histories.values()]))
    for r in run.runs:
        h = run.histories[r["name"]]
        colour = COLOURS.get(r["name"])
        xa, xb = (h[a].to_numpy() - sa) * fa * ka, (h[b].to_numpy() - sb) * fb * kb
        ax.plot(xa, xb, lw=0.4, color=colour, alpha=0.35)
        settled = r.get("settled", {})
        win = (settled.get("quantities", {}).get(a, {}) or {}).get("window") or [None, None]
        if win[0] is not None and win[1] is not None and settled.get("kind") == "periodic":
            t = h["t"].to_numpy()
            sel = (t >= win[0]) & (t <= win[1])
            ax.plot(xa[sel], xb[sel], lw=1.4, color=colour, label=f"{r['name'].replace('_', ' ')}: settled cycle")
        ax.plot([xa[0]], [xb[0]], "o", ms=3, color=colour or "black")
    bv = run.doc.get("branch_values", {})
    if run.orbit is not None:
        ax.plot((run.orbit[a] - sa) * fa * ka, (run.orbit[b] - sb) * fb * kb, color="black", lw=1.0, ls="--", label="continuation orbit")
    elif run.mode == "branch_periodic" and bv.get("min"):
        lo_a, hi_a, lo_b, hi_b = bv["min"].get(a), bv["max"].get(a), bv["min"].get(b), bv["max"].get(b)
        if None not in (lo_a, hi_a, lo_b, hi_b):
            ax.plot((np.array([lo_a, hi_a, hi_a, lo_a, lo_a]) - sa) * fa * ka,
                    (np.array([lo_b, lo_b, hi_b, hi_b, lo_b]) - sb) * fb * kb,
                    color="black", lw=0.9, ls="--", label="branch extremes (interpolated)")
    if eq.get(a) is not None and eq.get(b) is not None:
        ax.plot([(eq[a] - sa) * fa * ka], [(eq[b] - sb) * fb * kb], "x", ms=6, color="black", label="equilibrium")
    ax.set_xlabel(style.scaled_label(a if not about_eq else f"{a} \u2212 equilibrium", ua, ta))
    ax.xaxis.set_major_locator(MaxNLocator(5))  # a narrow panel: tick labels clear of each other
    ax.set_ylabel(style.scaled_label(b if not about_eq else f"{b} \u2212 equilibrium", ub, tb))
    ax.ticklabel_format(useOffset=False)
    ax.grid(True, alpha=0.25, lw=0.5)
    ax.legend(loc="upper right", framealpha=0.9, fontsize=7)
    return ax


def plot_verify_growth(ax, run):
    """Peaks of the perturbation (log scale) with the fitted rate and the eigenvalue's Re(lambda)."""
    g = run.doc.get("growth", {})
    if not g.get("peaks"):
        raise ValueError("the verification has no growth data (not an equilibrium point)")
    tp = [q[0] for q in g["peaks"]]
    ap = [q[1] for q in g["peaks"]]
    # Log scale where the amplitude changes by a decade or more; a shorter change reads better linear.
    log = max(ap) / max(min(ap), 1e-300) >= 10.0
    k, ktext = (1.0, "") if log else style.power_scale(ap)
    ap = [v * k for v in ap]
    plot = ax.semilogy if log else ax.plot
    plot(tp, ap, "o", ms=3, label="peaks" if g.get("method") == "peaks" else "samples")
    re = (run.doc.get("branch_values", {}).get("eigenvalue") or [None])[0]
    for rate, ls, name in ((g.get("rate"), "-", "fit"), (re, ":", "Re \u03bb")):
        if rate is None or not tp:
            continue
        ts = np.linspace(tp[0], tp[-1], 50)
        plot(ts, ap[0] * np.exp(rate * (ts - tp[0])), ls, color="black", lw=0.9, label=f"{name} = {rate:.4g}")
    ax.set_xlabel(_units.axis_label("t", run.unit("t")))
    if not log:
        ax.ticklabel_format(axis="y", useOffset=False)
    ax.set_ylabel(style.scaled_label(f"peak |{g.get('signal', '')} \u2212 equilibrium|", "", ktext))
    ax.grid(True, alpha=0.25, which="both", lw=0.5)
    ax.legend(loc="upper right", framealpha=0.9, fontsize=7)
    return ax


def verify_figure(plt, run, measure=None, units=None, size=None):
    """A figure with the panels the verification has (history; phase portrait; growth)."""
    panels = [plot_verify_history]
    if len(run.phase) == 2:
        panels.append(plot_verify_phase)
    if run.mode == "equilibrium" and run.doc.get("growth", {}).get("peaks"):
        panels.append(plot_verify_growth)
    widths = [1.5, 1.0, 1.0][:len(panels)]
    fig, axes = plt.subplots(1, len(panels), figsize=size or (4.2 + 2.9 * (len(panels) - 1), 3.4), squeeze=False,
                             gridspec_kw={"width_ratios": widths})
    fig.suptitle(verdict_text(run, units))
    for ax, fn in zip(axes[0], panels):
        if fn is plot_verify_history:
            fn(ax, run, measure=measure, units=units)
        elif fn is plot_verify_phase:
            fn(ax, run, units=units)
        else:
            fn(ax, run)
    return fig
