#!/usr/bin/env python3
"""The Python package python/aerobif on real runs of the built `aerobif` (a few seconds).

usage: test_aerobif_package.py AEROBIF_BINARY SOURCE_DIR SCRATCH_DIR
Runs the Brusselator diagram, its verification at HB1, the Goland flutter case, the Hopf normal
form simulation and the Bogdanov-Takens sweep into SCRATCH_DIR, then checks what aerobif.load
returns against the known answers, the unit conversion, and that the figures are written (PNG,
PDF, SVG with real text) with labels that do not overlap.
"""
import math
import os
import shutil
import subprocess
import sys
import unittest

BINARY, SOURCE, SCRATCH = sys.argv[1], sys.argv[2], sys.argv[3]
del sys.argv[1:4]  # what is left is unittest's
sys.path.insert(0, os.path.join(SOURCE, "python"))

import aerobif  # noqa: E402
from aerobif import units  # noqa: E402

CASES = os.path.join(SOURCE, "models", "cases")


def aerobif_run(*args):
    r = subprocess.run([BINARY, *args], cwd=SCRATCH, capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise AssertionError(f"aerobif {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r


def setUpModule():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    aerobif_run("diagram", os.path.join(CASES, "brusselator.toml"), "--out", "bru", "--quiet", "--no-plot")
    aerobif_run("verify", "bru/HB1", "--out", "bru-verify", "--quiet", "--no-plot")
    aerobif_run("flutter", os.path.join(CASES, "goland.toml"), "--out", "goland", "--quiet", "--no-plot")
    aerobif_run("simulate", os.path.join(CASES, "hopf-simulate.toml"), "--out", "sim", "--quiet", "--no-plot")
    aerobif_run("sweep", os.path.join(CASES, "bt-sweep.toml"), "--out", "bt", "--quiet", "--no-plot")


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


class Units(unittest.TestCase):
    def test_one_metre_per_second_is_3_28084_ft_per_second(self):
        v, u = units.convert(1.0, "m/s", "imperial")
        self.assertEqual(u, "ft/s")
        self.assertLess(rel(v, 3.28084), 1e-6)  # 1/0.3048 = 3.280839895...

    def test_si_and_unknown_units_are_left_as_they_are(self):
        self.assertEqual(units.convert(2.5, "m/s", "si"), (2.5, "m/s"))
        self.assertEqual(units.convert(2.5, "deg", "imperial"), (2.5, "deg"))

    def test_density_converts_to_slug_per_cubic_foot(self):
        v, u = units.convert(1.225, "kg/m^3", "imperial")
        self.assertEqual(u, "slug/ft^3")
        self.assertLess(rel(v, 0.0023769), 1e-4)  # sea-level ISA density in slug/ft^3, 5 digits

    def test_an_unknown_system_is_refused(self):
        with self.assertRaises(ValueError):
            units.convert(1.0, "m/s", "furlongs")


class BrusselatorDiagram(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.diagram = aerobif.load(os.path.join(SCRATCH, "bru"))

    def test_the_kind_is_told_from_the_files(self):
        self.assertEqual(self.diagram.kind, "diagram")
        self.assertEqual(self.diagram.parameter, "b")

    def test_hopf_point_at_b_equal_one_plus_a_squared(self):
        hb = self.diagram.point("HB1")
        self.assertEqual(hb["type"], "HB")
        self.assertLess(rel(hb["b"], 2.0), 1e-8)  # located by bisection to the engine's tolerance
        self.assertLess(rel(hb["omega"], 1.0), 1e-8)  # omega = a
        self.assertLess(hb["l1"], 0.0)  # supercritical
        self.assertLess(rel(hb["period"], 2 * math.pi), 1e-8)  # special_points.csv: 2 pi / omega

    def test_equilibrium_branch_is_x_a_y_b_over_a(self):
        eq = self.diagram.branch(1)
        self.assertEqual(eq.kind, "equilibrium")
        d = eq.data
        self.assertLess(max(abs(d["x"] - 1.0)), 1e-9)
        self.assertLess(max(abs(d["y"] - d["b"])), 1e-9)
        # stable below the Hopf point, unstable above
        self.assertTrue(d[d["b"] < 1.99]["stable"].all())
        self.assertFalse(d[d["b"] > 2.01]["stable"].any())

    def test_period_at_the_hopf_point_is_two_pi_from_the_orbit_data(self):
        orb = self.diagram.orbits["HB1"]
        self.assertLess(rel(orb.period, 2 * math.pi), 1e-9)  # 2 pi / omega, omega = a = 1
        self.assertLess(rel(float(orb["t"].iloc[-1] - orb["t"].iloc[0]), 2 * math.pi), 1e-9)

    def test_periodic_branch_has_min_max_columns_and_starts_at_the_hopf_point(self):
        lco = next(b for b in self.diagram.branches if b.periodic)
        self.assertEqual(lco.source, "HB1")
        lo, hi = lco.measure("y")
        self.assertTrue((hi >= lo).all())
        self.assertLess(rel(lco.data["b"].iloc[0], 2.0), 1e-8)
        self.assertLess(rel(lco.data["period"].iloc[0], 2 * math.pi), 1e-6)

    def test_user_point_orbit_carries_its_parameter(self):
        uz = self.diagram.special[(self.diagram.special["type"] == "UZ") & (self.diagram.special["branch_kind"] == "periodic")]
        label = uz["label"].iloc[0]
        self.assertLess(rel(self.diagram.orbits[label].p, 2.5), 1e-8)  # continuation.at = [2.5]

    def test_orbit_csv_reads_with_and_without_a_leading_comment_line(self):
        src = os.path.join(SCRATCH, "bru", "orbits", "HB1.csv")
        with open(src) as f:
            lines = [line for line in f if not line.startswith("#")]
        for name, text in (("with", "# orbit HB1: b = 2, period = 6.28318530717959\n" + "".join(lines)),
                           ("without", "".join(lines))):
            copy = os.path.join(SCRATCH, f"orbit-{name}.csv")
            with open(copy, "w") as f:
                f.write(text)
            from aerobif.run import _read_csv
            df = _read_csv(copy)
            self.assertEqual(list(df.columns), ["t", "x", "y"])
            self.assertEqual(len(df), len(lines) - 1)

    def test_the_plot_table_of_the_manifest_is_read(self):
        self.assertEqual(self.diagram.plot.get("measure"), "y")
        self.assertEqual(self.diagram.plot_units, "si")


class OtherRuns(unittest.TestCase):
    def test_flutter_vg_is_long_form_and_g_changes_sign_at_the_flutter_speed(self):
        run = aerobif.load(os.path.join(SCRATCH, "goland"))
        self.assertEqual(run.kind, "flutter")
        self.assertEqual(set(run.vg.columns) >= {"V", "mode", "g", "f", "omega", "dominant"}, True)
        vf, mode = run.flutter["V"], run.flutter["mode"]
        d = run.vg[run.vg["mode"] == mode].sort_values("V")
        below, above = d[d["V"] < vf]["g"].iloc[-1], d[d["V"] > vf]["g"].iloc[0]
        self.assertLess(below, 0.0)
        self.assertGreater(above, 0.0)
        self.assertGreater(len(run.mode_ids), 10)  # the colours must not repeat: see the figure test

    def test_simulation_settles_on_the_normal_form_cycle(self):
        run = aerobif.load(os.path.join(SCRATCH, "sim"))
        self.assertEqual(run.kind, "simulate")
        self.assertEqual(run.settled["kind"], "periodic")
        # r' = r (mu + sigma r^2), theta' = omega: period 2 pi / omega, radius sqrt(-mu / sigma)
        omega, mu, sigma = run.parameters["omega"], run.parameters["mu"], run.parameters["sigma"]
        self.assertLess(rel(run.settled["period"], 2 * math.pi / omega), 1e-5)
        self.assertLess(rel(run.settled_of("x")["max"], math.sqrt(-mu / sigma)), 1e-3)  # sampled maximum

    def test_verification_at_hb1_is_read_with_its_history(self):
        run = aerobif.load(os.path.join(SCRATCH, "bru-verify"))
        self.assertEqual(run.kind, "verify")
        self.assertEqual(run.label, "HB1")
        self.assertIn("perturbed_equilibrium", run.histories)
        self.assertGreater(len(run.histories["perturbed_equilibrium"]), 100)

    def test_sweep_has_the_bogdanov_takens_point_at_the_origin(self):
        run = aerobif.load(os.path.join(SCRATCH, "bt"))
        self.assertEqual(run.kind, "sweep")
        bt = run.special[run.special["type"] == "BT"]
        self.assertGreater(len(bt), 0)
        a, b = run.parameters
        self.assertLess(max(abs(bt[a])), 1e-6)  # BT at (b1, b2) = (0, 0)
        self.assertLess(max(abs(bt[b])), 1e-6)

    def test_a_directory_that_is_no_run_is_refused(self):
        with self.assertRaises(aerobif.RunError):
            aerobif.load(SCRATCH)


class PlotTable(unittest.TestCase):
    """The case file's [plot] table, read in C++ (tools/aerobif/input/plot_settings.cpp)."""

    @classmethod
    def setUpClass(cls):
        with open(os.path.join(CASES, "brusselator.toml")) as f:
            cls.case = f.read()  # ends with its [plot] table
        assert cls.case.rstrip().splitlines()[-1].startswith("measure")

    def write_case(self, name, extra):
        path = os.path.join(SCRATCH, name)
        with open(path, "w") as f:
            f.write(self.case.rstrip() + "\n" + extra + "\n")
        return name

    def test_bad_values_are_exit_2_with_one_line_naming_the_key(self):
        for extra, fragment in (("dpi = 10", "plot.dpi: expected an integer in [50, 2400]"),
                                ('format = "gif"', "plot.format: 'gif': expected png, pdf or svg"),
                                ("xlim = [3.0, 1.0]", "plot.xlim: empty range: need lo < hi"),
                                ("size = [0.0, 4.0]", "plot.size: width and height must be > 0 (inches)"),
                                ('units = "cgs"', 'plot.units: expected "si" or "imperial"'),
                                ("colour = 1", "plot.colour: unknown key")):
            with self.subTest(extra=extra):
                name = self.write_case("bad-plot.toml", extra)
                r = subprocess.run([BINARY, "diagram", name, "--out", "bad-plot", "--quiet", "--no-plot"], cwd=SCRATCH,
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
                self.assertIn(f"bad-plot.toml: {fragment}", r.stderr)

    def test_the_table_reaches_the_manifest_and_the_figures(self):
        name = self.write_case("pdf-plot.toml", 'format = ["pdf", "svg"]\nsize = [3.5, 2.5]\ndpi = 150\nxlim = [1.5, 3.0]')
        aerobif_run("diagram", name, "--out", "pdf-run", "--quiet")
        d = os.path.join(SCRATCH, "pdf-run")
        self.assertTrue(os.path.exists(os.path.join(d, "diagram.pdf")))
        self.assertTrue(os.path.exists(os.path.join(d, "diagram.svg")))
        self.assertFalse(os.path.exists(os.path.join(d, "diagram.png")))
        run = aerobif.load(d)
        self.assertEqual(run.plot["format"], ["pdf", "svg"])
        self.assertEqual(run.plot["xlim"], [1.5, 3.0])
        self.assertEqual(run.plot["measure"], "y")
        with open(os.path.join(d, "diagram.svg")) as f:
            head = f.read(2000)
        self.assertIn('width="', head)  # 3.5 in wide before the tight crop: at most 252 pt
        width = float(head.split('width="', 1)[1].split("pt", 1)[0])
        self.assertLessEqual(width, 3.5 * 72)


def overlapping(texts):
    boxes = []
    for t in texts:
        bb = t.get_window_extent()
        boxes.append((bb.x0, bb.y0, bb.x1, bb.y1))
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i], boxes[j]
            if not (a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]):
                return texts[i].get_text(), texts[j].get_text()
    return None


class Figures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        cls.plt = plt

    def test_diagram_labels_do_not_overlap_in_a_small_figure(self):
        run = aerobif.load(os.path.join(SCRATCH, "bru"))
        fig, ax = self.plt.subplots(figsize=(2.6, 2.0))  # crowded on purpose
        aerobif.plot_diagram(ax, run, measure="x")
        fig.canvas.draw()
        labels = [t for t in ax.texts if t.get_text() in set(run.special["label"]) | {"LCO"}]
        self.assertGreaterEqual(len(labels), 3)  # HB1, UZ1, UZ2 (EP not drawn) and "LCO"
        self.assertIsNone(overlapping(labels))
        self.plt.close(fig)

    def test_the_lco_label_sits_beside_its_curve_not_on_it(self):
        import numpy as np
        run = aerobif.load(os.path.join(SCRATCH, "bru"))
        fig, ax = self.plt.subplots(figsize=(6.0, 4.2))
        aerobif.plot_diagram(ax, run, measure="y")
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        (lco,) = [t for t in ax.texts if t.get_text() == "LCO"]
        bb = lco.get_window_extent(renderer)
        # Every drawn line, sampled densely in display coordinates: none passes through the label.
        for line in ax.get_lines():
            xy = line.get_xydata()
            if len(xy) < 2 or line.get_linestyle() in ("None", "none", " ", ""):
                continue
            d = ax.transData.transform(np.asarray(xy, dtype=float))
            fine = np.concatenate([np.linspace(a, b, 50) for a, b in zip(d[:-1], d[1:])])
            inside = ((fine[:, 0] > bb.x0) & (fine[:, 0] < bb.x1) & (fine[:, 1] > bb.y0) & (fine[:, 1] < bb.y1))
            self.assertFalse(inside.any(), f"a line crosses the LCO label at {fine[inside][:1]}")
        self.plt.close(fig)

    def test_one_legend_entry_per_point_type(self):
        run = aerobif.load(os.path.join(SCRATCH, "bru"))
        fig, ax = self.plt.subplots()
        aerobif.plot_diagram(ax, run)
        names = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertEqual(names.count("Hopf (HB)"), 1)
        self.assertEqual(names.count("user point (UZ)"), 1)  # two UZ points, one entry
        self.plt.close(fig)

    def test_vg_colours_do_not_repeat_past_ten_modes(self):
        run = aerobif.load(os.path.join(SCRATCH, "goland"))
        fig, ax = self.plt.subplots()
        aerobif.plot_vg(ax, run, units="imperial")
        styles = [(tuple(line.get_color()) if not isinstance(line.get_color(), str) else line.get_color(),
                   line.get_linestyle()) for line in ax.get_legend().get_lines()
                  if line.get_label().startswith("mode")]
        self.assertEqual(len(styles), len(run.mode_ids))
        self.assertEqual(len(set(styles)), len(styles))
        lo, hi = ax.get_ylim()
        self.assertTrue(lo < 0.0 < hi)
        self.assertLessEqual(hi - lo, 0.25)  # the near-zero region, not the overdamped roots at g = -2
        self.assertIn("ft/s", ax.get_xlabel())
        self.plt.close(fig)

    def test_scripts_write_png_pdf_and_svg_with_real_text(self):
        script = os.path.join(SOURCE, "tools", "plot", "plot_diagram.py")
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)  # the script's own fallback to the source tree
        out = os.path.join(SCRATCH, "bru-fig")
        r = subprocess.run([sys.executable, script, os.path.join(SCRATCH, "bru"), "--format", "png,pdf,svg",
                            "--out", out], capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        for ext in ("png", "pdf", "svg"):
            self.assertTrue(os.path.getsize(f"{out}.{ext}") > 1000)
        with open(f"{out}.svg") as f:
            svg = f.read()
        self.assertIn(">HB1<", svg)  # svg.fonttype none: the label is text, not paths
        with open(f"{out}.pdf", "rb") as f:
            self.assertEqual(f.read(4), b"%PDF")

    def test_an_unknown_measure_is_exit_2_naming_the_known_ones(self):
        script = os.path.join(SOURCE, "tools", "plot", "plot_diagram.py")
        r = subprocess.run([sys.executable, script, os.path.join(SCRATCH, "bru"), "--measure", "nosuch"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown measure 'nosuch' (known: norm, x, y)", r.stderr)

    def test_aerobif_plot_draws_every_kind_and_overlays(self):
        for run, files in (("bru", ["diagram.png"]), ("goland", ["vg.png", "vf.png"]), ("sim", ["simulation.png"]),
                           ("bru-verify", ["verify.png"]), ("bt", ["sweep.png"])):
            r = aerobif_run("plot", run)
            for f in files:
                self.assertIn(os.path.join(run, f), r.stdout)
                self.assertTrue(os.path.exists(os.path.join(SCRATCH, run, f)))
        r = subprocess.run([BINARY, "plot", "sim", "--measure", "zz"], cwd=SCRATCH, capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--measure: zz: unknown measure (known: x, y)", r.stderr)
        r = subprocess.run([BINARY, "plot", "bru", "goland"], cwd=SCRATCH, capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("a flutter run cannot be drawn over a diagram run", r.stderr)
        aerobif_run("diagram", os.path.join(CASES, "brusselator.toml"), "--out", "bru2", "--quiet", "--no-plot",
                    "--set", "model.parameters.a=1.2")
        r = aerobif_run("plot", "bru", "bru2", "--format", "pdf")
        self.assertIn(os.path.join("bru", "overlay.pdf"), r.stdout)
        self.assertTrue(os.path.exists(os.path.join(SCRATCH, "bru", "overlay.pdf")))
        # A verification's figure has several panels: an overlay draws one figure per run, and the
        # files printed are the files written.
        r = aerobif_run("plot", "bru-verify", "bru-verify", "--format", "png")
        for k in (1, 2):
            f = os.path.join("bru-verify", f"overlay-{k}.png")
            self.assertIn(f, r.stdout)
            self.assertTrue(os.path.exists(os.path.join(SCRATCH, f)))
        self.assertNotIn(os.path.join("bru-verify", "overlay.png"), r.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
