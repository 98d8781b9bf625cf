#!/usr/bin/env python3
"""Draw a flutter run (RUN_DIR/vg.csv and flutter.json) into vg.png/.svg (V-g) and vf.png/.svg (V-f).

Each tracked mode is one line (its own speed column: for the k-method V = omega b / k); the flutter
point is marked with a circle on both figures. g = 2 Re(lambda)/|lambda| (NASTRAN g = 2 zeta).

usage: plot_vg.py RUN_DIR [--units si|imperial]
Exit codes: 0 drawn, 2 bad arguments or data, 4 matplotlib missing.
"""
import argparse
import csv
import json
import math
import os
import sys

FT = 0.3048  # m per ft


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--units", default=None, choices=["si", "imperial"])
    args = ap.parse_args()
    try:
        with open(os.path.join(args.run_dir, "flutter.json")) as f:
            doc = json.load(f)
        with open(os.path.join(args.run_dir, "vg.csv")) as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError) as e:
        print(f"plot_vg.py: cannot read the run: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install matplotlib)")
        return 4
    units = args.units or doc.get("units", "si")
    sc, vu = (1.0 / FT, "ft/s") if units == "imperial" else (1.0, "m/s")
    n = len(doc.get("modes", []))
    method = "k-method (Theodorsen C(k))" if doc.get("method") == "k" else "state-space eigenvalues"
    def series(i, key):  # vg.csv in long form: rows of mode i, in sweep order
        out = []
        for r in rows:
            if r.get("mode") != str(i):
                continue
            try:
                out.append(float(r[key]))
            except (KeyError, ValueError):
                out.append(math.nan)
        return out
    for name, key, ylabel in (("vg", "g", "damping g = 2 Re λ / |λ|"), ("vf", "f_hz", "frequency [Hz]")):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i in range(1, n + 1):
            dom = doc["modes"][i - 1].get("dominant", "")
            ax.plot([v * sc for v in series(i, "V")], series(i, key), lw=1.4, label=f"mode {i} ({dom})")
        if doc.get("found"):
            fx = doc["V_F"] * sc
            fy = 0.0 if key == "g" else doc["omega_F"] / (2 * math.pi)
            ax.plot([fx], [fy], "o", mfc="none", mec="k", ms=9,
                    label=f"flutter {fx:.4g} {vu}, {doc['omega_F']:.4g} rad/s")
        if key == "g":
            ax.axhline(0.0, color="0.5", lw=0.8)
            lo, hi = (min(doc["range"]), max(doc["range"])) if "range" in doc else (None, None)
            if lo is not None:
                ax.set_xlim(lo * sc, hi * sc)
            ax.set_ylim(-0.3, 0.3) if doc.get("method") == "k" else None
        ax.set_xlabel(f"V [{vu}]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{doc.get('case', '')}: {method}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        if "range" in doc:
            ax.set_xlim(min(doc["range"]) * sc, max(doc["range"]) * sc)
        elif doc.get("found"):
            ax.set_xlim(0, 2.0 * doc["V_F"] * sc)
        fig.tight_layout()
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(args.run_dir, f"{name}.{ext}"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
