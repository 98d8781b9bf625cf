"""A design optimisation (aerobif optimize): four panels against the evaluation number — the
flutter value (with the required one), the objective, the design scaled to its bounds, and l1.
Feasible designs filled markers, infeasible open, failed evaluations a dotted red line; the
result a star."""
import math

import numpy as np

from .. import units as _units


def _num(s):
    return np.array([math.nan if v is None else float(v) for v in s], dtype=float)


def plot_optimize(axes, run, units=None, label=None, colour_offset=0):
    """axes: a 2x2 array of axes (plt.subplots(2, 2)). Returns axes."""
    units = units or run.plot_units
    h = run.history
    res = run.result
    k = h["evaluation"].to_numpy()
    feas = h["feasible"].fillna(False).astype(bool).to_numpy() if "feasible" in h else np.ones(len(h), bool)
    ok = h["ok"].fillna(False).astype(bool).to_numpy() if "ok" in h else np.ones(len(h), bool)
    fp = run.flutter_parameter
    f, fu = _units.factor(run.unit(fp), units)
    c = lambda i: f"C{(i + colour_offset) % 10}"  # noqa: E731
    prefix = f"{label}: " if label else ""

    def scatter(ax, ys, colour):
        ax.plot(k, ys, "-", color=colour, lw=0.8, alpha=0.5)
        ax.plot(k[ok & feas], ys[ok & feas], "o", ms=4, color=colour, label=f"{prefix}feasible")
        if (ok & ~feas).any():  # a legend entry only for what is drawn
            ax.plot(k[ok & ~feas], ys[ok & ~feas], "o", ms=4, color=colour, mfc="none", label=f"{prefix}infeasible")
        for kk in k[~ok]:
            ax.axvline(kk, color="tab:red", lw=0.6, ls=":")

    def star(ax, y):
        if y is not None and math.isfinite(y):
            ax.plot([res["evaluation"]], [y], "*", ms=12, color="black", label=f"{prefix}result")

    ax = axes[0][0]
    scatter(ax, _num(h["flutter"]) * f, c(0))
    star(ax, (res.get("flutter") or math.nan) * f)
    vreq = run.doc.get("v_required")
    if vreq is not None:
        ax.axhline(vreq * f, color="0.4", ls="--", lw=1, label=f"required {vreq * f:.5g} {fu}")
    ax.set_ylabel(_units.axis_label(f"flutter {fp}", fu))
    ax.legend(loc="best")

    ax = axes[0][1]
    if run.doc.get("objective") == "min_cost":
        scatter(ax, _num(h["cost"]), c(1))
        star(ax, res.get("cost"))
        ax.set_ylabel("cost")
    else:
        scatter(ax, _num(h["omega"]), c(1))
        star(ax, res.get("omega"))
        ax.set_ylabel("flutter frequency \u03c9 [rad/s]")

    ax = axes[1][0]
    for i, d in run.design_parameters.iterrows():
        lo, hi = d["lower"], d["upper"]
        ax.plot(k, (_num(h[d["name"]]) - lo) / (hi - lo), "-o", ms=3, lw=1, color=c(i + 2),
                label=f"{prefix}{d['name']} in [{lo:.4g}, {hi:.4g}]")
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("design (scaled to its bounds)")
    ax.set_xlabel("evaluation")
    ax.legend(loc="best")

    ax = axes[1][1]
    scatter(ax, _num(h["l1"]), c(5))
    star(ax, res.get("l1"))
    ax.axhline(0.0, color="0.5", lw=0.8)
    if run.doc.get("supercritical") and run.doc.get("l1_max", 0.0) != 0.0:
        ax.axhline(run.doc["l1_max"], color="0.4", ls="--", lw=1, label=f"l1_max {run.doc['l1_max']:.3g}")
        ax.legend(loc="best")
    ax.set_ylabel("Lyapunov coefficient $l_1$ (< 0: supercritical)")
    ax.set_xlabel("evaluation")
    for a in np.ravel(axes):
        a.grid(True, alpha=0.25, lw=0.5)
    return axes
