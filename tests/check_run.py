#!/usr/bin/python3
"""Checks a long validation run by its published numbers, not only by its exit code (issue 14).

  check_run.py EXPECTATION RUN_DIR -- COMMAND ...   run COMMAND, then check its exit code and RUN_DIR
  check_run.py EXPECTATION RUN_DIR --no-run         check an existing RUN_DIR (exit code not checked)
  check_run.py --list                               the expectations
  check_run.py --self-test                          accepts right numbers and rejects doctored ones

tests/CMakeLists.txt runs every `long` diagram, sweep and verify test through it: the exit code must be
0 and diagram.json / sweep.json / verify.json must hold the numbers of the case. Each number below says
where it comes from and why its tolerance is what it is: the values of the 4+4+4-mode HGW (the default,
converged modes) are those written in models/cases/*.toml and notebooks-data/verify_lco.md, given to 4 or
5 significant digits, so a value is checked to half a unit of its last digit (the continuation locates
them to 1e-6 relative, far below that rounding). Prints one line per check; exit 0 when all pass, 1
otherwise. Standard library only.
"""
import json
import math
import os
import subprocess
import sys

FT = 0.3048  # m per ft


def half_unit(value, decimals):
    """Relative tolerance of a number printed with `decimals` decimals: half a unit of its last digit."""
    return 0.5 * 10.0 ** (-decimals) / abs(value)


class Checker:
    def __init__(self, quiet=False):
        self.failures = 0
        self.quiet = quiet

    def check(self, ok, what):
        if not self.quiet:
            print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            self.failures += 1
        return ok

    def rel(self, actual, expected, rel, what):
        """|actual - expected| <= rel |expected| (purely relative), with both values printed."""
        if actual is None or not isinstance(actual, (int, float)) or not math.isfinite(actual):
            return self.check(False, f"{what}: {actual!r}, expected {expected:.10g}")
        err = abs(actual - expected) / abs(expected)
        return self.check(err <= rel, f"{what}: {actual:.10g}, expected {expected:.10g}, relative error "
                                      f"{err:.2e} (allowed {rel:.2e})")

    def present(self, obj, what):
        return self.check(obj is not None, what + (" found" if obj is not None else " missing"))


def curve_kind(cv):
    """HB, LP or LPC: a sweep curve's `kind` (its `type` in sweeps written before `kind`)."""
    return cv.get("kind", cv.get("type"))


# ---- diagram.json ----------------------------------------------------------------------------

def special(doc, label):
    """(branch, special point) with this run-wide label (HB1, LPC1, ...), or (None, None)."""
    for br in doc.get("branches", []):
        for sp in br.get("special", []):
            if sp.get("label") == label:
                return br, sp
    return None, None


def specials(doc, kind, type_):
    """Special points of a type on branches of a kind, in the order of the run."""
    return [(br, sp) for br in doc.get("branches", []) if br.get("kind") == kind
            for sp in br.get("special", []) if sp.get("type") == type_]


def hopf(c, doc, label, v_ms, decimals_ms, criticality):
    """Hopf point `label` at v_ms (m/s, given with decimals_ms decimals); criticality by the sign of l1."""
    _, sp = special(doc, label)
    if not c.present(sp, label):
        return None
    c.check(sp.get("type") == "HB", f"{label} is a Hopf point (type {sp.get('type')})")
    c.check(sp.get("located") == "converged", f"{label} located: {sp.get('located')}")
    c.rel(sp.get("p"), v_ms, half_unit(v_ms, decimals_ms), f"{label} speed [m/s]")
    l1 = sp.get("l1")
    ok = isinstance(l1, (int, float)) and ((l1 < 0) if criticality == "super" else (l1 > 0))
    c.check(ok, f"{label} {criticality}critical: l1 = {l1!r}")
    return sp


def lco_point(c, doc, label, type_, v_ms, rel, from_label=None):
    """Special point `label` of type type_ on a periodic branch at v_ms, to rel; born at from_label."""
    br, sp = special(doc, label)
    if not c.present(sp, label):
        return None
    c.check(br.get("kind") == "periodic" and sp.get("type") == type_,
            f"{label} is {type_} on a periodic branch ({br.get('kind')}, {sp.get('type')})")
    if from_label is not None:
        c.check(br.get("from") == from_label, f"{label}'s branch starts at {from_label} (from {br.get('from')!r})")
    c.rel(sp.get("p"), v_ms, rel, f"{label} speed [m/s]")
    return sp


def lco_stable_at(c, doc, from_label, v_ms, stable=True):
    """The periodic branch from from_label passes v_ms between two points both of that stability (on one
    of its passes: a branch that turns back at a fold passes a speed more than once)."""
    near = []
    for br in doc.get("branches", []):
        if br.get("kind") != "periodic" or br.get("from") != from_label:
            continue
        pts = br.get("points", [])
        near += [(a, b) for a, b in zip(pts, pts[1:]) if (a["p"] - v_ms) * (b["p"] - v_ms) <= 0]
    ok = any(a.get("stable") is stable and b.get("stable") is stable for a, b in near)
    c.check(ok, f"the LCO branch from {from_label} is {'stable' if stable else 'unstable'} at "
                f"{v_ms / FT:.2f} ft/s (passes: {[(a.get('stable'), b.get('stable')) for a, b in near]})")


def complete(c, doc, name):
    c.check(doc.get("status") == "complete", f"{name} status: {doc.get('status')!r}")
    for br in doc.get("branches", doc.get("curves", [])):
        c.check(br.get("complete") is True, f"branch/curve {br.get('id')} complete (stop: {br.get('stop_reason')!r})")


def diagram_fig7a(c, doc):
    # models/cases/hgw-fig7a.toml, 4+4+4 modes: Hopf at 18.2011 m/s (59.71 ft/s), supercritical (targets.md
    # row 17: l1 < 0, stable LCOs above); the LCO is stable to a branch point of cycles at 73.4 ft/s and folds
    # (LPC) at 74.99 ft/s; stable at 70 ft/s, as in the paper (Fig. 7a).
    complete(c, doc, "diagram")
    hopf(c, doc, "HB1", 18.2011, 4, "super")
    bps = specials(doc, "periodic", "BP")
    c.check(len(bps) >= 1, f"a branch point of cycles on the LCO branch ({len(bps)})")
    if bps:
        c.rel(bps[0][1]["p"] / FT, 73.4, half_unit(73.4, 1), "first BP of cycles [ft/s]")
    lpcs = specials(doc, "periodic", "LPC")
    c.check(len(lpcs) >= 1, f"a fold of cycles on the LCO branch ({len(lpcs)})")
    if lpcs:
        c.rel(lpcs[0][1]["p"] / FT, 74.99, half_unit(74.99, 2), "first LPC [ft/s]")
    lco_stable_at(c, doc, "HB1", 70 * FT)


def diagram_fig7b(c, doc):
    # notebooks-data/verify_lco.md "The diagrams", Fig. 7b, 4+4+4 modes: HB1 at 16.507 m/s supercritical
    # (l1 = -7.3e-3), HB2 at 21.293 m/s subcritical, HB3 at 22.184 m/s supercritical; the LCO from HB1 folds
    # at once (LPC1, 54.26 ft/s); the family joining HB2 and HB3 folds at LPC5 (22.243 m/s).
    complete(c, doc, "diagram")
    sp = hopf(c, doc, "HB1", 16.507, 3, "super")
    if sp is not None:
        c.rel(sp.get("l1"), -7.3e-3, half_unit(7.3e-3, 4), "HB1 l1")
    hopf(c, doc, "HB2", 21.293, 3, "sub")
    hopf(c, doc, "HB3", 22.184, 3, "super")
    lco_point(c, doc, "LPC1", "LPC", 54.26 * FT, half_unit(54.26, 2), "HB1")
    lco_point(c, doc, "LPC5", "LPC", 22.243, half_unit(22.243, 3))


def diagram_ar33(c, doc):
    # notebooks-data/verify_lco.md, Fig. 10 AR 33, 4+4+4 modes: HB1 at 19.619 m/s (64.37 ft/s), supercritical
    # with l1 = -3.8e-2; its LCO is stable up to the range end at 100 ft/s (EP2); HB2 at 27.985 m/s, subcritical.
    complete(c, doc, "diagram")
    sp = hopf(c, doc, "HB1", 19.619, 3, "super")
    if sp is not None:
        c.rel(sp.get("l1"), -3.8e-2, half_unit(3.8e-2, 3), "HB1 l1")
    hopf(c, doc, "HB2", 27.985, 3, "sub")
    ep = lco_point(c, doc, "EP2", "EP", 30.48, 1e-9, "HB1")  # the range end, exactly
    if ep is not None:
        c.check(ep.get("stable") is True, f"EP2 (LCO at 100 ft/s) stable: {ep.get('stable')!r}")
    lco_stable_at(c, doc, "HB1", 90 * FT)


def diagram_ar40(c, doc):
    # notebooks-data/verify_lco.md, Fig. 10 AR 40, 4+4+4 modes: HB1 at 17.086 m/s (56.06 ft/s), supercritical
    # with l1 = -5.5e-2; its LCO is stable up to NS1 at 23.857 m/s (78.27 ft/s); HB2 at 23.915 m/s, supercritical.
    complete(c, doc, "diagram")
    sp = hopf(c, doc, "HB1", 17.086, 3, "super")
    if sp is not None:
        c.rel(sp.get("l1"), -5.5e-2, half_unit(5.5e-2, 3), "HB1 l1")
    hopf(c, doc, "HB2", 23.915, 3, "super")
    lco_point(c, doc, "NS1", "NS", 23.857, half_unit(23.857, 3), "HB1")
    lco_stable_at(c, doc, "HB1", 70 * FT)


# ---- sweep.json --------------------------------------------------------------------------------

def first_instability(curves, beta_eta):
    """Lowest V of the Hopf curves at beta_eta (linear interpolation along each curve) with the rest of
    the spectrum stable; None if no curve passes there."""
    best = None
    for cv in curves:
        if curve_kind(cv) != "HB":
            continue
        pts = cv.get("points", [])
        for a, b in zip(pts, pts[1:]):
            (va, ba), (vb, bb) = a["p"], b["p"]
            if (ba - beta_eta) * (bb - beta_eta) > 0 or ba == bb:
                continue
            if not (a.get("stable_elsewhere") and b.get("stable_elsewhere")):
                continue
            v = va + (vb - va) * (beta_eta - ba) / (bb - ba)
            best = v if best is None else min(best, v)
    return best


def member(doc, alpha0):
    for m in doc.get("members", []):
        if abs(m.get("set", {}).get("alpha0_deg", math.nan) - alpha0) < 1e-12:
            return m
    return None


def sweep_betaeta(c, doc):
    # models/cases/hgw-sweep-betaeta.toml with 4+4+4 modes (relative_wind, zeta = 0; the paper's Fig. 9,
    # targets.md rows 9 and 14). First instability: alpha0 = 2.8: 52.36 ft/s at beta_eta = 144, 58.40 at 20;
    # alpha0 = 0: flat at 55.7 ft/s (row 9: independent of beta_eta to 3 s.f.; 2+2+2 gives 55.71 ... 55.73,
    # and 4+4+4 moves it by less than the 3rd digit). The curves' values between points are interpolated
    # along the curve (ds_max = 1 in beta_eta), which costs less than the rounding of these numbers.
    c.check(doc.get("status") == "complete", f"sweep status: {doc.get('status')!r}")
    for alpha0, at in ((2.8, ((144.0, 52.36, 2), (20.0, 58.40, 2))), (0.0, ((144.0, 55.7, 1), (2.0, 55.7, 1)))):
        m = member(doc, alpha0)
        if not c.present(m, f"member alpha0 = {alpha0}"):
            continue
        c.check(m.get("status") == "complete", f"member alpha0 = {alpha0} status: {m.get('status')!r}")
        for cv in m.get("curves", []):
            c.check(cv.get("complete") is True, f"alpha0 = {alpha0} curve {cv.get('id')} ({cv.get('type')}) complete "
                                                f"(stop: {cv.get('stop_reason')!r})")
        for beta_eta, v_fts, decimals in at:
            v = first_instability(m.get("curves", []), beta_eta)
            c.rel(None if v is None else v / FT, v_fts, half_unit(v_fts, decimals),
                  f"alpha0 = {alpha0}: first instability at beta_eta = {beta_eta} [ft/s]")
    # the minimum near beta_eta 42 at alpha0 = 2.8: 43.6 ft/s
    m = member(doc, 2.8)
    if m is not None:
        vs = [(first_instability(m.get("curves", []), b), b) for b in [30 + 0.5 * k for k in range(41)]]
        vs = [(v, b) for v, b in vs if v is not None]
        if c.check(len(vs) > 0, "alpha0 = 2.8: first instability between beta_eta 30 and 50"):
            v, b = min(vs)
            c.rel(v / FT, 43.6, half_unit(43.6, 1), f"alpha0 = 2.8: its minimum (at beta_eta {b}) [ft/s]")
            c.check(abs(b - 42) <= 3, f"alpha0 = 2.8: the minimum is near beta_eta 42 ({b})")


def sweep_hysteresis(c, doc):
    # models/cases/hgw-sweep-hysteresis.toml (2+2+2 modes, measured 2026-12-14): the Hopf curves of
    # alpha0 = 2.8 with the double-Hopf point HH, five GH points and five LPC curves born at them; with
    # these 2+2+2 modes the first instability at beta_eta = 144 is 53.32 ft/s (hgw-sweep-betaeta.toml).
    c.check(doc.get("status") == "complete", f"sweep status: {doc.get('status')!r}")
    curves = doc.get("curves", [])
    for cv in curves:
        c.check(cv.get("complete") is True, f"curve {cv.get('id')} ({cv.get('type')}) complete (stop: {cv.get('stop_reason')!r})")
    gh = {sp.get("label") for cv in curves if curve_kind(cv) == "HB" for sp in cv.get("special", []) if sp.get("type") == "GH"}
    c.check(len(gh) == 5, f"five GH points on the Hopf curves ({len(gh)}: {sorted(gh)})")
    hh = [sp for cv in curves for sp in cv.get("special", []) if sp.get("type") == "HH"]
    c.check(len(hh) >= 1, f"the double-Hopf point HH ({len(hh)})")
    lpc = [cv for cv in curves if curve_kind(cv) == "LPC"]
    c.check(len(lpc) == 5, f"five LPC curves ({len(lpc)})")
    c.check(all(len(cv.get("points", [])) > 1 for cv in lpc), "every LPC curve has points")
    v = first_instability(curves, 144.0)
    c.rel(None if v is None else v / FT, 53.32, half_unit(53.32, 2), "first instability at beta_eta = 144 [ft/s]")


# ---- verify.json --------------------------------------------------------------------------------

def verify(point_v_ms, rel):
    """An LCO point confirmed by time integration: verdict confirmed, settled period and every peak-to-peak
    amplitude within 1e-3 of the orbit (verify's own tolerance; measured 1e-5 to 1e-4,
    notebooks-data/verify_lco.md), at the published speed of the point (to rel)."""
    def run(c, doc):
        c.check(doc.get("verdict", {}).get("result") == "confirmed", f"verdict: {doc.get('verdict')!r}")
        rd = doc.get("relative_difference", {})
        mx = rd.get("max")
        c.check(isinstance(mx, (int, float)) and mx <= 1e-3, f"largest relative difference to the orbit {mx!r} <= 1e-3")
        c.check(isinstance(rd.get("period"), (int, float)) and rd["period"] <= 1e-3,
                f"period relative difference {rd.get('period')!r} <= 1e-3")
        bv = doc.get("branch_values", {})
        c.rel(bv.get("p"), point_v_ms, rel, "the point's speed [m/s]")
        c.rel(doc.get("simulated", {}).get("period"), bv.get("period") or math.nan, 1e-3, "simulated period vs orbit [s]")
    return run


EXPECTATIONS = {
    "diagram hgw-fig7a": ("diagram.json", diagram_fig7a),
    "diagram hgw-fig7b": ("diagram.json", diagram_fig7b),
    "diagram hgw-fig10-ar33": ("diagram.json", diagram_ar33),
    "diagram hgw-fig10-ar40": ("diagram.json", diagram_ar40),
    "sweep hgw-sweep-betaeta": ("sweep.json", sweep_betaeta),
    "sweep hgw-sweep-hysteresis": ("sweep.json", sweep_hysteresis),
    # notebooks-data/verify_lco.md: LPC1 54.26 ft/s, LPC5 22.243 m/s, AR 33 EP2 at the range end, AR 40 NS1 23.857 m/s
    "verify hgw-fig7b/LPC1": ("verify.json", verify(54.26 * FT, half_unit(54.26, 2))),
    "verify hgw-fig7b/LPC5": ("verify.json", verify(22.243, half_unit(22.243, 3))),
    "verify hgw-fig10-ar33/EP2": ("verify.json", verify(30.48, 1e-9)),
    "verify hgw-fig10-ar40/NS1": ("verify.json", verify(23.857, half_unit(23.857, 3))),
    "verify hgw-fig10-ar33 branch 2 at V = 22 m/s": ("verify.json", verify(22.0, 1e-12)),
}


# ---- self-test: documents of the right shape with the right numbers, then each number doctored ----

def _fig7a_doc():
    return {"status": "complete", "branches": [
        {"id": 1, "kind": "equilibrium", "from": "start", "complete": True, "points": [],
         "special": [{"label": "HB1", "type": "HB", "located": "converged", "p": 18.2011, "l1": -2.9e-2}]},
        {"id": 2, "kind": "periodic", "from": "HB1", "complete": True,
         "points": [{"p": 21.0, "stable": True}, {"p": 21.5, "stable": True}],
         "special": [{"label": "BP1", "type": "BP", "p": 73.4 * FT}, {"label": "LPC1", "type": "LPC", "p": 74.99 * FT}]}]}


def _curve(points_fts):
    return {"id": 1, "type": "HB", "complete": True, "special": [],
            "points": [{"p": [v * FT, b], "stable_elsewhere": True} for b, v in points_fts]}


def _betaeta_doc():
    return {"status": "complete", "members": [
        {"set": {"alpha0_deg": 0.0}, "status": "complete", "curves": [_curve([(144, 55.7), (2, 55.7)])]},
        {"set": {"alpha0_deg": 2.8}, "status": "complete", "curves": [_curve(
            [(144, 52.36), (50, 45.91), (42, 43.6), (30, 53.58), (20, 58.40), (2, 50.1)])]}]}


def _verify_doc():
    return {"verdict": {"result": "confirmed"}, "relative_difference": {"max": 1e-5, "period": 1e-7},
            "branch_values": {"p": 54.26 * FT, "period": 1.5}, "simulated": {"period": 1.5000001}}


def self_test():
    import copy

    def run(name, doc):
        c = Checker(quiet=True)
        EXPECTATIONS[name][1](c, doc)
        return c.failures

    def setp(path, value):
        def edit(doc):
            obj = doc
            for k in path[:-1]:
                obj = obj[k]
            obj[path[-1]] = value
        return edit

    cases = [
        ("diagram hgw-fig7a", _fig7a_doc, [
            ("HB1 speed 1e-4 off", setp(["branches", 0, "special", 0, "p"], 18.2011 * (1 + 1e-4))),
            ("HB1 subcritical", setp(["branches", 0, "special", 0, "l1"], 1e-3)),
            ("HB1 a guess", setp(["branches", 0, "special", 0, "located"], "guess")),
            ("LPC at 75.00 ft/s", setp(["branches", 1, "special", 1, "p"], 75.00 * FT)),
            ("LCO unstable at 70 ft/s", setp(["branches", 1, "points", 0, "stable"], False)),
            ("run partial", setp(["status"], "partial")),
            ("branch stopped early", setp(["branches", 1, "complete"], False))]),
        ("sweep hgw-sweep-betaeta", _betaeta_doc, [
            ("V at 144 0.1 ft/s off", setp(["members", 1, "curves", 0, "points", 0, "p"], [52.46 * FT, 144])),
            ("minimum 43.7", setp(["members", 1, "curves", 0, "points", 2, "p"], [43.7 * FT, 42])),
            ("alpha0 = 0 at 55.8", setp(["members", 0, "curves", 0, "points", 0, "p"], [55.8 * FT, 144])),
            ("member partial", setp(["members", 0, "status"], "partial"))]),
        ("verify hgw-fig7b/LPC1", _verify_doc, [
            ("mismatch", setp(["verdict", "result"], "mismatch")),
            ("amplitude 2e-3 off", setp(["relative_difference", "max"], 2e-3)),
            ("another point", setp(["branch_values", "p"], 54.30 * FT)),
            ("period 2e-3 off", setp(["simulated", "period"], 1.503))]),
    ]
    bad = 0
    for name, make, doctorings in cases:
        n = run(name, make())
        print(f"{'ok  ' if n == 0 else 'FAIL'}  {name}: the right numbers pass ({n} failures)")
        bad += n != 0
        for what, edit in doctorings:
            doc = copy.deepcopy(make())
            edit(doc)
            n = run(name, doc)
            print(f"{'ok  ' if n > 0 else 'FAIL'}  {name}: {what} is rejected ({n} failures)")
            bad += n == 0
    print("self-test: " + ("passed" if bad == 0 else f"{bad} wrong"))
    return 0 if bad == 0 else 1


def main(argv):
    if argv[1:] == ["--list"]:
        print("\n".join(EXPECTATIONS))
        return 0
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) < 4 or argv[3] not in ("--", "--no-run"):
        print(__doc__, file=sys.stderr)
        return 2
    name, run_dir = argv[1], argv[2]
    if name not in EXPECTATIONS:
        print(f"check_run.py: unknown expectation {name!r} (--list)", file=sys.stderr)
        return 2
    file, check = EXPECTATIONS[name]
    c = Checker()
    if argv[3] == "--":
        rc = subprocess.call(argv[4:])
        c.check(rc == 0, f"exit code {rc} (0 expected)")
    path = os.path.join(run_dir, file)
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        c.check(False, f"{path}: {e}")
        return 1
    check(c, doc)
    print(f"{name}: {'all checks passed' if c.failures == 0 else f'{c.failures} check(s) failed'}")
    return 0 if c.failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
