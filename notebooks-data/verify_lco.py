#!/usr/bin/env python3
"""Collects every verify.json under the given diagram run directories into verify_lco.csv.

One row per verification: which diagram and point, how it was started (on the stored orbit, inside and
outside an unstable orbit, or from the perturbed equilibrium at a parameter value), the branch's and the
simulation's period, the largest relative difference over all peak-to-peak amplitudes, and the verdict.
Usage: verify_lco.py [RUN_DIR[:CAMPAIGN] ...] [--out CSV]
(default: runs-verify/hgw-fig7b-uz, fig10-ar33-uz, fig10-ar40-uz). CAMPAIGN names the run in the
`campaign` column (default: the date of the verify.json files).
"""
import argparse
import csv
import json
import pathlib

FT = 3.280839895  # ft per m: the paper's speeds are in ft/s

DEFAULT_RUNS = ["runs-verify/hgw-fig7b-uz", "runs-verify/hgw-fig10-ar33-uz", "runs-verify/hgw-fig10-ar40-uz"]


def row(run_dir: pathlib.Path, f: pathlib.Path, campaign: str) -> dict:
    v = json.loads(f.read_text())
    bv = v.get("branch_values") or {}
    rd = v.get("relative_difference") or {}
    sim = v.get("simulated") or {}
    runs = v.get("runs") or []
    t_end = max((r.get("integration", {}).get("t_reached") or 0.0) for r in runs) if runs else None
    wall = sum((r.get("integration", {}).get("wall_time_s") or 0.0) for r in runs) if runs else None
    if not campaign:
        import datetime
        campaign = datetime.date.fromtimestamp(f.stat().st_mtime).isoformat()
    return {
        "campaign": campaign,
        "diagram": run_dir.name,
        "point": v.get("label") or f"branch {v.get('branch')}",
        "start": v.get("mode"),
        "V_m_s": v.get("p"),
        "V_ft_s": v["p"] * FT if v.get("p") is not None else None,
        "branch_stable": bv.get("stable"),
        "branch_period_s": bv.get("period"),
        "simulated_period_s": sim.get("period"),
        "rel_diff_period": rd.get("period"),
        "rel_diff_max_amplitude": rd.get("max"),
        "worst_quantity": rd.get("worst"),
        "simulated_time_s": t_end,
        "wall_s": wall,
        "verdict": v["verdict"]["result"],
        "text": v["verdict"]["text"],
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="*", default=DEFAULT_RUNS)
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("verify_lco.csv")))
    a = ap.parse_args()
    rows = []
    for r in a.runs:
        path, _, campaign = r.partition(":")
        d = pathlib.Path(path)
        for f in sorted(d.glob("verify-*/verify.json")):
            rows.append(row(d, f, campaign))
    rows.sort(key=lambda x: (x["campaign"], x["diagram"], x["start"] or "", x["V_m_s"] or 0))
    with open(a.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for x in rows:
            w.writerow({k: (f"{y:.6g}" if isinstance(y, float) else y) for k, y in x.items()})
    counts = {}
    for x in rows:
        counts[x["verdict"]] = counts.get(x["verdict"], 0) + 1
    print(f"{len(rows)} verifications -> {a.out}: " + ", ".join(f"{k} {n}" for k, n in sorted(counts.items())))


if __name__ == "__main__":
    main()
