#!/usr/bin/env python3
"""How the HGW flutter point and its LCO branch move with the constants the paper does not give.

Runs `aerobif diagram` on models/cases/hgw-fig7a.toml (L = 100 ft, beta_eta = 144, alpha0 = 0)
with one constant changed at a time — modal damping zeta, drag CD0, air density rho, the
aerodynamic variant and the mode counts — and records the Hopf speed, its frequency and l1, and
(for the LCO runs) the first loss of stability along the LCO branch (torus NS, branch point BP or
fold LPC). Writes sensitivity.csv and sensitivity.png here.

  run: /usr/bin/python3 notebooks-data/hgw_sensitivity.py [--aerobif build/tools/aerobif]
The paper (Cizmas et al. 2007, Fig. 7a/8a) has flutter near 60 ft/s and a stable LCO at 70 ft/s.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

FT = 0.3048
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(aerobif, out, sets, lco):
    cmd = [aerobif, "diagram", os.path.join(ROOT, "models/cases/hgw-fig7a.toml"), "--out", out,
           "--quiet", "--no-plot", "--set", f"continuation.periodic.enabled={'true' if lco else 'false'}"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=False)
    with open(os.path.join(out, "diagram.json")) as f:
        doc = json.load(f)
    hb = next((sp for b in doc["branches"] for sp in b["special"] if sp["type"] == "HB"), None)
    first_loss = None
    for b in doc["branches"]:
        if b["kind"] != "periodic":
            continue
        for sp in b["special"]:
            if sp["type"] in ("NS", "BP", "LPC", "PD"):
                first_loss = sp
                break
    return hb, first_loss


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--aerobif", default=os.path.join(ROOT, "build/tools/aerobif"))
    ap.add_argument("--work", default="/tmp/aerobif-sensitivity")
    args = ap.parse_args()
    modes2 = ["model.options.modes_v=2", "model.options.modes_w=2", "model.options.modes_phi=2"]
    cases = [("zeta", z, ["zeta=%g" % z] + modes2, z in (0.0, 0.003)) for z in (0.0, 0.001, 0.003, 0.005, 0.01)]
    cases += [("CD0", c, ["CD0=%g" % c, "zeta=0.003"] + modes2, False) for c in (0.0, 0.005, 0.01, 0.02)]
    cases += [("rho", r, ["rho=%g" % r, "zeta=0.003"] + modes2, False) for r in (0.9, 1.0066, 1.1, 1.225)]
    cases += [("aero", a, [f'model.options.aero="{a}"', "zeta=0"] + modes2, a == "relative_wind")
              for a in ("quasi_steady_theodorsen", "relative_wind", "qs0")]
    cases += [("modes", m, [f"model.options.modes_v={m}", f"model.options.modes_w={m}",
                            f"model.options.modes_phi={m}", "zeta=0.003"], False) for m in (2, 3, 4, 5)]
    rows = []
    for i, (what, value, sets, lco) in enumerate(cases):
        hb, loss = run(args.aerobif, os.path.join(args.work, f"case{i}"), sets, lco)
        row = {"varied": what, "value": value,
               "V_hopf_fts": hb["p"] / FT if hb else "", "omega": hb["omega"] if hb else "",
               "l1": hb["l1"] if hb else "",
               "lco_first_instability": f"{loss['type']} at {loss['p'] / FT:.2f} ft/s" if loss else ""}
        rows.append(row)
        print(row, flush=True)
    with open(os.path.join(HERE, "sensitivity.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: sensitivity.csv written, no plot", file=sys.stderr)
        return 0
    groups = ["zeta", "CD0", "rho", "modes"]
    fig, axes = plt.subplots(1, len(groups) + 1, figsize=(16, 3.6))
    for ax, g in zip(axes, groups):
        sel = [r for r in rows if r["varied"] == g and r["V_hopf_fts"] != ""]
        ax.plot([float(r["value"]) for r in sel], [r["V_hopf_fts"] for r in sel], "o-")
        ax.axhline(60.0, color="grey", ls=":", label="paper ~60 ft/s")
        ax.set_xlabel(g)
        ax.set_ylabel("Hopf speed [ft/s]")
        ax.grid(alpha=0.3)
    sel = [r for r in rows if r["varied"] == "aero"]
    axes[-1].bar([r["value"].replace("quasi_steady_theodorsen", "qs_theod.") for r in sel],
                 [r["V_hopf_fts"] for r in sel])
    axes[-1].axhline(60.0, color="grey", ls=":")
    axes[-1].set_ylabel("Hopf speed [ft/s] (zeta = 0)")
    axes[0].legend(fontsize=8)
    fig.suptitle("HGW 100 ft, beta_eta 144, alpha0 0: flutter speed vs the constants the paper does not give", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "sensitivity.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
