"""What every figure of the package shares: the markers of the point types, the line styles of
stability, colours that do not repeat, labels that do not overlap, and saving to png/pdf/svg."""
import math

# One marker per special-point type (the legend has one entry per type drawn).
POINT_STYLE = {
    "HB": ("o", "Hopf (HB)"),
    "LP": ("s", "fold (LP)"),
    "BP": ("^", "branch point (BP)"),
    "LPC": ("D", "fold of cycles (LPC)"),
    "PD": ("v", "period doubling (PD)"),
    "NS": ("p", "torus (NS)"),
    "UZ": ("X", "user point (UZ)"),
    "BT": ("s", "Bogdanov-Takens (BT)"),
    "CP": ("^", "cusp (CP)"),
    "GH": ("D", "generalised Hopf (GH)"),
    "ZH": ("v", "zero-Hopf (ZH)"),
    "HH": ("*", "double Hopf (HH)"),
}
NOT_DRAWN = {"EP"}
# Which labels are placed first where space is short: flutter (HB) and folds before the rest.
LABEL_PRIORITY = {"HB": 0, "LP": 1, "LPC": 1, "BT": 0, "GH": 0, "HH": 0, "ZH": 0, "CP": 0, "PD": 2, "NS": 2, "BP": 2, "UZ": 3}  # end points: where the run stopped, not a property of the system

UNKNOWN_COLOUR = "0.55"


def point_marker(kind):
    return POINT_STYLE.get(kind, ("o", kind))[0]


def point_name(kind):
    return POINT_STYLE.get(kind, ("o", kind))[1]


def line_colours(n):
    """n colours that do not repeat: tab10, then tab20's light shades, then a hue wheel."""
    import matplotlib
    base = list(matplotlib.colormaps["tab10"].colors)
    if n <= 10:
        return base[:n]
    extra = [c for i, c in enumerate(matplotlib.colormaps["tab20"].colors) if i % 2 == 1]
    cols = base + extra
    if n <= len(cols):
        return cols[:n]
    hsv = matplotlib.colormaps["hsv"]
    return cols + [hsv(k / (n - len(cols) + 1)) for k in range(n - len(cols))]


def mode_style(i, n):
    """(colour, linestyle) of line i of n: colours never repeat; past 10 the dash changes too."""
    colours = line_colours(n)
    dashes = ["-", "--", "-.", ":"]
    return colours[i], dashes[(i // 10) % len(dashes)]


def journal_rc():
    """rcParams for figures a journal takes: readable sizes, real text in SVG and PDF."""
    return {
        "font.size": 9,
        "axes.labelsize": 9,
        "axes.titlesize": 9,
        "legend.fontsize": 8,
        "xtick.labelsize": 8,
        "ytick.labelsize": 8,
        "axes.linewidth": 0.8,
        "lines.linewidth": 1.2,
        "svg.fonttype": "none",  # text stays text in SVG
        "pdf.fonttype": 42,  # TrueType in PDF: editable, no Type 3
        "ps.fonttype": 42,
        "figure.constrained_layout.use": True,  # panels' labels never run into each other
        "savefig.bbox": "tight",
        "savefig.pad_inches": 0.03,
        "legend.frameon": True,
        "legend.framealpha": 0.9,
        "legend.edgecolor": "0.8",
    }


def apply_style():
    import matplotlib
    matplotlib.rcParams.update(journal_rc())


def save(fig, stem, formats=("png", "svg"), dpi=200):
    """Writes stem.png/.pdf/.svg; returns the paths."""
    paths = []
    for ext in formats:
        path = f"{stem}.{ext}"
        fig.savefig(path, dpi=dpi if ext == "png" else None)
        paths.append(path)
    return paths


def _text_box(ax, text, fontsize):
    """Size in display pixels (width, height) of `text` at `fontsize`, measured with the renderer."""
    fig = ax.figure
    t = ax.text(0, 0, text, fontsize=fontsize, transform=None)
    try:
        bb = t.get_window_extent(renderer=fig.canvas.get_renderer())
        return bb.width, bb.height
    finally:
        t.remove()


def _overlap(a, b, pad=1.0):
    return not (a[2] + pad < b[0] or b[2] + pad < a[0] or a[3] + pad < b[1] or b[3] + pad < a[1])


def place_labels(ax, points, fontsize=8, color="black", avoid=(), boxed=False, italic=False, avoid_lines=True):
    """Labels next to points, none overlapping another or a marker, inside the axes; a label moved
    away from its point gets a thin leader line.

    points: [(x, y, text)] or [(x, y, text, priority)] in data coordinates (priority 0 placed
    first); avoid: further (x, y) to keep clear (markers).
    boxed: a white box behind each label (on a plot with many lines); avoid_lines: keep labels off
    the drawn lines where a place is free (False for a label that names a line).
    A label with no free place within 115 pt is left out and named in a note in the axes' corner
    (zoom in with xlim/ylim to label it). Call after the axes' limits are final (it works in
    display coordinates).
    """
    if not points:
        return []
    fig = ax.figure
    fig.canvas.draw()  # the layout (constrained or tight) settles the axes' size first
    trans = ax.transData
    px_per_pt = fig.dpi / 72.0
    ax_box = ax.get_window_extent(renderer=fig.canvas.get_renderer())
    marker_r = 4.0 * px_per_pt
    # The labels and markers of earlier calls (an overlay's first run) are kept on the axes as
    # artists and data points, and measured again here: the layout may have moved them since.
    earlier = getattr(ax, "_aerobif_labels", [])
    ax._aerobif_labels = earlier
    marker_xy = getattr(ax, "_aerobif_marker_xy", [])
    ax._aerobif_marker_xy = marker_xy
    marker_xy.extend([(x, y) for x, y in avoid] + [(p[0], p[1]) for p in points])
    renderer = fig.canvas.get_renderer()
    taken = []  # boxes (x0, y0, x1, y1) in pixels
    for a in earlier:
        bb = a.get_window_extent(renderer)
        taken.append((bb.x0, bb.y0, bb.x1, bb.y1))
    centres = []
    for x, y in marker_xy:
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        X, Y = trans.transform((x, y))
        taken.append((X - marker_r, Y - marker_r, X + marker_r, Y + marker_r))
        centres.append((X, Y))

    # The drawn lines, as display points: a label is kept off them where it can be.
    import numpy as np
    pts = []
    for line in ax.get_lines():
        xy = line.get_xydata()
        if len(xy) < 2 or line.get_linestyle() in ("None", "none", " ", ""):
            continue
        d = trans.transform(np.asarray(xy, dtype=float))
        d = d[np.all(np.isfinite(d), axis=1)]
        if len(d) < 2:
            continue
        # Points every ~3 px along each segment.
        seg = np.diff(d, axis=0)
        n = np.maximum(1, (np.hypot(seg[:, 0], seg[:, 1]) / 3.0).astype(int))
        for (x0, y0), (sx, sy), k in zip(d[:-1], seg, n):
            t = np.arange(k) / k
            pts.append(np.column_stack([x0 + sx * t, y0 + sy * t]))
    line_pts = np.concatenate(pts) if pts else np.zeros((0, 2))

    def on_a_line(box):
        if not len(line_pts):
            return False
        inside = ((line_pts[:, 0] >= box[0] - 1) & (line_pts[:, 0] <= box[2] + 1) &
                  (line_pts[:, 1] >= box[1] - 1) & (line_pts[:, 1] <= box[3] + 1))
        return bool(inside.any())

    def box_distance(box, X, Y):
        dx = max(box[0] - X, 0.0, X - box[2])
        dy = max(box[1] - Y, 0.0, Y - box[3])
        return math.hypot(dx, dy)
    # Points whose markers sit on each other (closer than half a marker) share one label: "LPC1, NS1".
    merged = []
    for p in points:
        x, y, text = p[0], p[1], p[2]
        prio = p[3] if len(p) > 3 else 0
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        X, Y = trans.transform((x, y))
        for m in merged:
            if math.hypot(m[3] - X, m[4] - Y) < 0.6 * marker_r:
                m[2] = f"{m[2]}, {text}"
                m[5] = min(m[5], prio)
                break
        else:
            merged.append([x, y, text, X, Y, prio])
    points = [(m[0], m[1], m[2], m[5]) for m in merged]
    # The most important first (priority, e.g. Hopf points before tori), then in order of x, so that
    # neighbours are placed after each other.
    order = sorted(range(len(points)), key=lambda i: (points[i][3], points[i][0], points[i][1]))
    # Candidate offsets (points): ring by ring, right/up first.
    rings = []
    for r in (6, 12, 20, 30, 42, 56, 72, 92, 115):
        for ang in (30, -30, 90, -90, 150, -150, 0, 180, 60, -60, 120, -120):
            a = math.radians(ang)
            rings.append((r * math.cos(a), r * math.sin(a), r))
    out, skipped = [], []
    for i in order:
        x, y, text = points[i][:3]
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        X, Y = trans.transform((x, y))
        names = text.split(", ")
        # A shared label that does not fit is tried as its first name and a count: "HB1 (+2)".
        for text in [text] + ([f"{names[0]} (+{len(names) - 1})"] if len(names) > 1 else []):
            w, h = _text_box(ax, text, fontsize)
            best = None
            # Off the lines when a place is near (42 pt); else near, over a line, rather than far away.
            passes = ([(True, c) for c in rings if c[2] <= 42] if avoid_lines else []) + [(False, c) for c in rings]
            for strict, (dx, dy, r) in passes:
                ox, oy = dx * px_per_pt, dy * px_per_pt
                # Anchor the box on the side it is pushed to.
                x0 = X + ox if dx > 0.1 else (X + ox - w if dx < -0.1 else X + ox - w / 2)
                y0 = Y + oy if dy > 0.1 else (Y + oy - h if dy < -0.1 else Y + oy - h / 2)
                box = (x0, y0, x0 + w, y0 + h)
                inside = box[0] >= ax_box.x0 and box[2] <= ax_box.x1 and box[1] >= ax_box.y0 and box[3] <= ax_box.y1
                if not inside or any(_overlap(box, t) for t in taken) or (strict and on_a_line(box)):
                    continue
                # A label must read as its own point's: no other marker nearer to it (farther out a
                # leader line says whose it is).
                if r > 12:
                    best = (box, dx, dy, r)
                    break
                own = min(box_distance(box, X, Y), 1e300)
                mx, my = 0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])
                own_c = math.hypot(mx - X, my - Y)
                if any(box_distance(box, cx, cy) < own or math.hypot(mx - cx, my - cy) < own_c
                       for cx, cy in centres if math.hypot(cx - X, cy - Y) >= 0.6 * marker_r):
                    continue
                best = (box, dx, dy, r)
                break
            if best is not None:
                break
        if best is None:  # no free place: left out rather than written over another label
            skipped.append(", ".join(names))
            continue
        box, dx, dy, r = best
        taken.append(box)
        ha = "left" if dx > 0.1 else ("right" if dx < -0.1 else "center")
        va = "bottom" if dy > 0.1 else ("top" if dy < -0.1 else "center")
        arrow = dict(arrowstyle="-", lw=0.5, color="0.35", shrinkA=0, shrinkB=3) if r > 6 else None
        out.append(ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=fontsize,
                               ha=ha, va=va, color=color, arrowprops=arrow, zorder=6,
                               fontstyle="italic" if italic else "normal",
                               bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85) if boxed else None))
    earlier.extend(out)
    if skipped:  # the reader is told, once per axes, which labels did not fit
        left = getattr(ax, "_aerobif_skipped", [])
        ax._aerobif_skipped = left + skipped
        note = getattr(ax, "_aerobif_skipped_note", None)
        if note is not None:
            note.remove()
        names = ax._aerobif_skipped
        shown = ", ".join(names[:8]) + (f" and {len(names) - 8} more" if len(names) > 8 else "")
        note = ax.text(0.01, 0.99, f"not labelled (crowded): {shown}", transform=ax.transAxes,
                       ha="left", va="top", fontsize=6.5, color="0.35", zorder=7, clip_on=True)
        note.set_in_layout(False)  # a note inside the axes never resizes them
        ax._aerobif_skipped_note = note
    return out


def add_legend_entry(ax, key, handle):
    """Registers a legend entry once per axes (by key); `legend` draws them all."""
    entries = getattr(ax, "_aerobif_legend", None)
    if entries is None:
        entries = {}
        ax._aerobif_legend = entries
    if key not in entries:
        entries[key] = handle


def legend(ax, **kw):
    """The legend of the registered entries (in the order they were registered)."""
    entries = getattr(ax, "_aerobif_legend", {})
    if not entries:
        return None
    # The runs of an overlay first, then line styles and point types in the order drawn.
    keys = sorted(entries, key=lambda k: 0 if isinstance(k, tuple) and k and k[0] in ("run", "member") else 1)
    handles = [entries[k] for k in keys]
    kw.setdefault("loc", "best")
    kw.setdefault("fontsize", 7.5)
    kw.setdefault("handlelength", 2.4)
    return ax.legend(handles=handles, labels=[h.get_label() for h in handles], **kw)


def legend_above(ax, ncol=3):
    """The registered entries in columns above the axes: never over the data, and no wider than
    the figure (fewer columns on a narrow one: the figure keeps the width the journal asks for)."""
    fig = ax.figure
    for n in range(ncol, 0, -1):
        leg = legend(ax, loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=n,
                     borderaxespad=0.0, frameon=False, handlelength=2.2, columnspacing=1.0)
        if leg is None:
            return None
        renderer = fig.canvas.get_renderer()
        if leg.get_window_extent(renderer).width <= 0.98 * fig.bbox.width or n == 1:
            return leg
    return leg


def status_note(ax, run):
    """A run that did not finish says so in the axes' corner."""
    if run.status in ("partial", "running"):
        ax.text(0.99, 0.01, f"{run.name}: {run.status} run", transform=ax.transAxes, ha="right", va="bottom",
                fontsize=7, color="0.4")


def set_limits(ax, xlim=None, ylim=None):
    """Final axis limits (autoscaled first, so that labels placed after see them)."""
    ax.relim()
    ax.autoscale_view()
    if xlim is not None:
        ax.set_xlim(*xlim)
    if ylim is not None:
        ax.set_ylim(*ylim)


def power_scale(values):
    """(scale, text) to show tiny or huge values as numbers near 1: scale = 10**-k and text
    "×10^k" for the axis label (1, "" when 1e-3 <= max|v| < 1e4)."""
    import numpy as np
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    top = v.max() if len(v) else 0.0
    if top == 0.0 or 1e-3 <= top < 1e4:
        return 1.0, ""
    k = int(np.floor(np.log10(top)))
    return 10.0 ** -k, f"\u00d710$^{{{k}}}$"


def scaled_label(name, unit, text):
    """'y − equilibrium [×10^-5]' or with a unit '... [×10^-5 m]'."""
    if not text:
        return f"{name} [{unit}]" if unit and unit != "-" else name
    return f"{name} [{text}" + (f" {unit}]" if unit and unit != "-" else "]")
