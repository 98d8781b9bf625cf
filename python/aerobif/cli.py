"""The command-line figure makers behind tools/plot/*.py (run by `aerobif plot` and by every
command after its run): parse the options, load the runs, draw with aerobif.figures, save.

Every maker takes one run directory or several of one kind (an overlay) and the options of the
case's [plot] table: --measure A[,B] --units si|imperial --size W,H --dpi N --format png,pdf,svg
--xlim LO,HI --ylim LO,HI --title T --out PATH (without extension; default: in the run
directory). Options not given come from the first run's manifest [plot] table.
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib or pandas missing.
"""
import argparse
import os
import sys

from . import run as _run
from . import units as _units

EXIT_BAD = 2


class Settings:
    """The figure settings: the command line over the run's [plot] table over the defaults."""

    def __init__(self, args, run, default_size):
        table = run.plot if run is not None else {}

        def pick(name, default=None):
            v = getattr(args, name, None)
            return v if v is not None else table.get(name, default)

        m = getattr(args, "measure", None)
        if m:
            self.measures = [s for s in m.split(",") if s]
        else:
            tm = table.get("measure")
            self.measures = [tm] if isinstance(tm, str) else list(tm or [])
        self.units = pick("units") or (run.plot_units if run is not None else "si")
        _units.check_system(self.units)
        size = args.size if args.size is not None else table.get("size")
        self.size = tuple(size) if size else None
        self.default_size = default_size
        self.dpi = int(pick("dpi", 200))
        fmt = args.format if args.format is not None else table.get("format", ["png", "svg"])
        self.formats = [fmt] if isinstance(fmt, str) else list(fmt)
        self.xlim = tuple(args.xlim) if args.xlim is not None else (tuple(table["xlim"]) if "xlim" in table else None)
        self.ylim = tuple(args.ylim) if args.ylim is not None else (tuple(table["ylim"]) if "ylim" in table else None)
        self.title = args.title if args.title is not None else table.get("title")

    def figsize(self, default=None):
        return self.size or default or self.default_size


def _pair(text):
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers A,B, got {text!r}")
    return a, b


def _formats(text):
    out = [f for f in text.split(",") if f]
    for f in out:
        if f not in ("png", "pdf", "svg"):
            raise argparse.ArgumentTypeError(f"format {f!r}: expected png, pdf or svg")
    return out


def parser(description, measure=True, extra=None):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("run_dirs", nargs="+", help="run directory; several of one kind are drawn over each other")
    if measure:
        ap.add_argument("--measure", default=None, help="quantity drawn; A,B: one panel each")
    ap.add_argument("--units", default=None, choices=list(_units.SYSTEMS))
    ap.add_argument("--size", type=_pair, default=None, help="figure width,height [in]")
    ap.add_argument("--dpi", type=int, default=None, help="png resolution")
    ap.add_argument("--format", type=_formats, default=None, help="png,pdf,svg")
    ap.add_argument("--xlim", type=_pair, default=None)
    ap.add_argument("--ylim", type=_pair, default=None)
    ap.add_argument("--title", default=None, help="figure title ('' none; default none)")
    ap.add_argument("--out", default=None, help="output path without extension")
    for args, kw in extra or []:
        ap.add_argument(*args, **kw)
    return ap


def _start():
    """pyplot with the Agg backend and the package's style."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import style
    style.apply_style()
    return plt


def _load_all(dirs, kind):
    runs = [_run.load(d) for d in dirs]
    for r in runs:
        if r.kind != kind:
            raise _run.RunError(f"{r.path}: a {r.kind} run, not a {kind} run")
    return runs


def _run_labels(runs):
    names = [r.name for r in runs]
    if len(set(names)) < len(names):
        names = [os.path.normpath(r.path) for r in runs]
    return names


def _finish(plt, fig, settings, stem):
    from .figures import style
    if settings.title:
        fig.suptitle(settings.title)
    paths = style.save(fig, stem, settings.formats, settings.dpi)
    plt.close(fig)
    return paths


def _guarded(body, argv, ap):
    args = ap.parse_args(argv)
    try:
        return body(args)
    except ImportError as e:
        print(f"{e} (Debian: apt-get install python3-matplotlib python3-pandas)", file=sys.stderr)
        return 4
    except (_run.RunError, ValueError, KeyError) as e:
        msg = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"{ap.prog}: {msg}", file=sys.stderr)
        return EXIT_BAD


def _stem(args, runs, name):
    if args.out:
        return args.out
    if len(runs) > 1:
        return os.path.join(runs[0].path, "overlay")
    return os.path.join(runs[0].path, name)


# ---- the makers -------------------------------------------------------------------------------
def main_diagram(argv=None):
    """plot_diagram.py RUN... : the bifurcation diagram (one panel per measure)."""
    ap = parser("Draw a run's bifurcation diagram into diagram.png/.svg (or overlays of several runs).")

    def body(args):
        plt = _start()
        from .figures.diagram import plot_diagram
        from .figures.style import line_colours
        runs = _load_all(args.run_dirs, "diagram")
        s = Settings(args, runs[0], (6.0, 4.0))
        measures = s.measures or [runs[0].default_measure]
        for r in runs:
            for m in measures:
                if m not in r.measures:
                    raise ValueError(f"unknown measure '{m}' (known: {', '.join(sorted(r.measures))})")
        n = len(measures)
        fig, axes = plt.subplots(n, 1, figsize=s.figsize((6.0, 2.5 * n + 1.0) if n > 1 else None), sharex=True,
                                 squeeze=False)
        colours = line_colours(len(runs)) if len(runs) > 1 else [None]
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for k, m in enumerate(measures):
            ax = axes[k][0]
            for r, c, lab in zip(runs, colours, labels):
                plot_diagram(ax, r, measure=m, units=s.units, color=c, label=lab, legend=(r is runs[-1] and k == 0),
                             xlim=s.xlim, ylim=s.ylim if n == 1 else None)
            if k < n - 1:
                ax.set_xlabel("")
        _finish(plt, fig, s, _stem(args, runs, "diagram"))
        return 0
    return _guarded(body, argv, ap)


def main_orbit(argv=None):
    """plot_orbit.py RUN --orbit LABEL : one orbit, time history and phase portrait."""
    ap = parser("Draw one labelled orbit of a run into orbit_LABEL.png/.svg.",
                extra=[(("--orbit",), dict(required=True, help="label, e.g. LPC1")),
                       (("--phase",), dict(default=None, help="two columns X,Y of the phase portrait"))])

    def body(args):
        plt = _start()
        from .figures.orbit import plot_orbit, plot_orbit_phase
        runs = _load_all(args.run_dirs, "diagram")
        s = Settings(args, runs[0], (8.0, 3.4))
        for r in runs:
            if args.orbit not in r.orbits:
                raise ValueError(f"{r.path}: no orbit stored for label {args.orbit} "
                                 f"(stored: {', '.join(sorted(r.orbits)) or 'none'})")
        measure = (args.measure.split(",")[0] if args.measure else None)
        phase = args.phase.split(",") if args.phase else None
        fig, (a1, a2) = plt.subplots(1, 2, figsize=s.figsize(), gridspec_kw={"width_ratios": [1.5, 1.0]})
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for r, lab in zip(runs, labels):
            plot_orbit(a1, r, args.orbit, measure=measure, units=s.units, label=lab)
            plot_orbit_phase(a2, r, args.orbit, columns=phase, units=s.units, label=lab)
        if len(runs) > 1:
            a1.legend()
        _finish(plt, fig, s, args.out or os.path.join(runs[0].path, f"orbit_{args.orbit}"))
        return 0
    return _guarded(body, argv, ap)


def main_sweep(argv=None):
    """plot_sweep.py RUN... : the curves of a sweep in its parameter plane."""
    ap = parser("Draw a two-parameter sweep into sweep.png/.svg.", measure=False)

    def body(args):
        plt = _start()
        from .figures.sweep import plot_sweep
        from .figures.style import line_colours
        runs = _load_all(args.run_dirs, "sweep")
        s = Settings(args, runs[0], (6.0, 4.2))
        family = runs[0].family or len(runs) > 1
        fig, ax = plt.subplots(figsize=s.figsize((7.6, 4.4) if family else None))
        colours = line_colours(len(runs)) if len(runs) > 1 else [None]
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for r, c, lab in zip(runs, colours, labels):
            plot_sweep(ax, r, units=s.units, color=c, label=lab, legend=(r is runs[-1]), xlim=s.xlim, ylim=s.ylim)
        _finish(plt, fig, s, _stem(args, runs, "sweep"))
        return 0
    return _guarded(body, argv, ap)


def main_vg(argv=None):
    """plot_vg.py RUN... : V-g (vg.*) and V-f (vf.*) of a flutter run."""
    ap = parser("Draw a flutter run into vg.png/.svg (V-g) and vf.png/.svg (V-f).", measure=False)

    def body(args):
        plt = _start()
        from .figures.flutter import plot_vf, plot_vg
        runs = _load_all(args.run_dirs, "flutter")
        s = Settings(args, runs[0], (6.0, 4.0))
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        dashes = ["-", "--", "-.", ":"]
        for name, fn in (("vg", plot_vg), ("vf", plot_vf)):
            fig, ax = plt.subplots(figsize=s.figsize())
            for k, (r, lab) in enumerate(zip(runs, labels)):
                fn(ax, r, units=s.units, label=lab, run_style=dashes[k % 4] if len(runs) > 1 else None,
                   legend=(r is runs[-1]), xlim=s.xlim, ylim=s.ylim if name == "vg" else None)
            stem = (args.out + "-" + name) if args.out else (
                os.path.join(runs[0].path, ("overlay-" if len(runs) > 1 else "") + name))
            _finish(plt, fig, s, stem)
        return 0
    return _guarded(body, argv, ap)


def main_simulation(argv=None):
    """plot_simulation.py RUN... : time history and phase portrait."""
    ap = parser("Draw a simulation into simulation.png/.svg.",
                extra=[(("--phase",), dict(default=None, help="two states A,B for the phase portrait"))])

    def body(args):
        plt = _start()
        from .figures.simulation import plot_phase, plot_simulation
        runs = _load_all(args.run_dirs, "simulate")
        s = Settings(args, runs[0], (8.0, 3.4))
        measure = s.measures[0] if s.measures else None
        phase = args.phase.split(",") if args.phase else None
        has_phase = len(phase or runs[0].phase) == 2
        fig, axes = plt.subplots(1, 2 if has_phase else 1, figsize=s.figsize(None if has_phase else (6.0, 3.6)),
                                 squeeze=False, gridspec_kw={"width_ratios": [1.6, 1.0]} if has_phase else None)
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for r, lab in zip(runs, labels):
            plot_simulation(axes[0][0], r, measure=measure, units=s.units, label=lab, xlim=s.xlim, ylim=s.ylim)
            if has_phase:
                plot_phase(axes[0][1], r, states=phase, units=s.units, label=lab)
        _finish(plt, fig, s, _stem(args, runs, "simulation"))
        return 0
    return _guarded(body, argv, ap)


def main_verify(argv=None):
    """plot_verify.py RUN : time history, phase portrait, growth rate."""
    ap = parser("Draw a verification into verify.png/.svg.")

    def body(args):
        plt = _start()
        from .figures.verify import verify_figure
        runs = _load_all(args.run_dirs, "verify")
        s = Settings(args, runs[0], None)
        measure = args.measure.split(",")[0] if args.measure else None
        for k, r in enumerate(runs):
            fig = verify_figure(plt, r, measure=measure, units=s.units, size=s.size)
            stem = _stem(args, [r], "verify") if len(runs) == 1 else (
                (args.out or os.path.join(runs[0].path, "overlay")) + f"-{k + 1}")
            _finish(plt, fig, s, stem)
        return 0
    return _guarded(body, argv, ap)


def main_optimize(argv=None):
    """plot_optimize.py RUN : the history of an optimisation, four panels."""
    ap = parser("Draw a design optimisation into optimize.png/.svg.", measure=False)

    def body(args):
        plt = _start()
        from .figures.optimize import plot_optimize
        runs = _load_all(args.run_dirs, "optimize")
        s = Settings(args, runs[0], (8.0, 5.6))
        fig, axes = plt.subplots(2, 2, figsize=s.figsize(), sharex=True)
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for k, (r, lab) in enumerate(zip(runs, labels)):
            plot_optimize(axes, r, units=s.units, label=lab, colour_offset=4 * k)
        _finish(plt, fig, s, _stem(args, runs, "optimize"))
        return 0
    return _guarded(body, argv, ap)


def main_cfd(argv=None):
    """plot_cfd.py RUN... : residual history, CL history, Cp at the span stations, span loading."""
    ap = parser("Draw a CFD run into cfd.png/.svg: residual history, CL, Cp at span stations.", measure=False,
                extra=[(("--stations",), dict(default=None, help="mesh layers of the Cp panel, e.g. 0,4,8"))])

    def body(args):
        plt = _start()
        from .figures.cfd import plot_cfd_cl, plot_cfd_cp, plot_cfd_residual, plot_cfd_span
        runs = _load_all(args.run_dirs, "cfd")
        s = Settings(args, runs[0], (8.0, 5.8))
        stations = [int(v) for v in args.stations.split(",")] if args.stations else None
        span = any(len(r.span) > 1 for r in runs)
        fig, axes = plt.subplots(2, 2, figsize=s.figsize())
        labels = _run_labels(runs) if len(runs) > 1 else [None]
        for k, (r, lab) in enumerate(zip(runs, labels)):
            plot_cfd_residual(axes[0][0], r, label=lab)
            plot_cfd_cl(axes[0][1], r, label=lab)
            plot_cfd_cp(axes[1][0], r, stations=stations, label=lab, run_index=k)
            if span:
                plot_cfd_span(axes[1][1], r, units=s.units, label=lab)
        if not span:
            from .figures.cfd import plot_cfd_drag
            for r, lab in zip(runs, labels):
                plot_cfd_drag(axes[1][1], r, label=lab)
        _finish(plt, fig, s, _stem(args, runs, "cfd"))
        return 0
    return _guarded(body, argv, ap)
