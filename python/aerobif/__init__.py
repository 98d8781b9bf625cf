"""aerobif: load the run directories of the `aerobif` command line and draw their figures.

    import matplotlib.pyplot as plt
    import aerobif
    run = aerobif.load("runs/hgw-fig7a")
    fig, ax = plt.subplots()
    aerobif.plot_diagram(ax, run, measure="v_mid", units="imperial")

Loading needs numpy and pandas; the figure functions need matplotlib (imported when drawn).
"""
from .run import (CfdRun, DiagramRun, FlutterRun, OptimizeRun, RunError, SimulationRun, SweepRun, VerifyRun,
                  kind_of, load)
from .units import axis_label, convert

__version__ = "0.1.0"


def plot_diagram(ax, run, **kw):
    """Bifurcation diagram of a diagram run (see aerobif.figures.diagram.plot_diagram)."""
    from .figures.diagram import plot_diagram as f
    return f(ax, run, **kw)


def plot_orbit(ax, run, point, **kw):
    """One stored orbit against t over a period (aerobif.figures.orbit)."""
    from .figures.orbit import plot_orbit as f
    return f(ax, run, point, **kw)


def plot_orbit_phase(ax, run, point, **kw):
    """Phase portrait of one stored orbit (aerobif.figures.orbit)."""
    from .figures.orbit import plot_orbit_phase as f
    return f(ax, run, point, **kw)


def plot_sweep(ax, run, **kw):
    """Curves of a sweep in its parameter plane (aerobif.figures.sweep)."""
    from .figures.sweep import plot_sweep as f
    return f(ax, run, **kw)


def plot_vg(ax, run, **kw):
    """V-g of a flutter run, g = 0 crossings marked (aerobif.figures.flutter)."""
    from .figures.flutter import plot_vg as f
    return f(ax, run, **kw)


def plot_vf(ax, run, **kw):
    """V-f of a flutter run (aerobif.figures.flutter)."""
    from .figures.flutter import plot_vf as f
    return f(ax, run, **kw)


def plot_simulation(ax, run, **kw):
    """Time history of a simulation with its settled window (aerobif.figures.simulation)."""
    from .figures.simulation import plot_simulation as f
    return f(ax, run, **kw)


def plot_phase(ax, run, **kw):
    """Phase portrait of a simulation (aerobif.figures.simulation)."""
    from .figures.simulation import plot_phase as f
    return f(ax, run, **kw)


def plot_verify(ax, run, **kw):
    """Time history of a verification against the branch's values (aerobif.figures.verify has
    the phase-portrait and growth panels too)."""
    from .figures.verify import plot_verify_history as f
    return f(ax, run, **kw)


def plot_optimize(axes, run, **kw):
    """History of an optimisation into a 2x2 array of axes (aerobif.figures.optimize)."""
    from .figures.optimize import plot_optimize as f
    return f(axes, run, **kw)


def plot_cfd(axes, run, stations=None, **kw):
    """A CFD run into a 2x2 array of axes: residual, C_L, Cp at span stations, span loading (or C_D)."""
    from .figures import cfd
    cfd.plot_cfd_residual(axes[0][0], run)
    cfd.plot_cfd_cl(axes[0][1], run)
    cfd.plot_cfd_cp(axes[1][0], run, stations=stations)
    if len(run.span) > 1:
        cfd.plot_cfd_span(axes[1][1], run, **kw)
    else:
        cfd.plot_cfd_drag(axes[1][1], run)
    return axes


def use_style():
    """The package's rcParams (journal sizes, real text in SVG/PDF) for the user's own figures."""
    from .figures.style import apply_style
    apply_style()

