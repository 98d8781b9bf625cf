// `aerobif verify`: checks a continuation result by a second, independent method — direct time
// integration of the same model (SUNDIALS CVODE) from a point of the diagram, analysed by
// cont::settle and compared with the branch.
//
//   aerobif verify runs/bru/UZ2                    # a labelled LCO: start on its orbit, compare
//   aerobif verify runs/bautin/UZ2                 # an unstable LCO: starts inside and outside it
//   aerobif verify runs/bru/UZ1                    # an equilibrium: perturb, decay or growth rate
//   aerobif verify runs/hgw-fig7a --branch 2 --p 21.336   # any point of a branch (Fig. 8a)
//
// The model and its parameters come from RUN_DIR/manifest.toml (the resolved case), the continuation
// parameter set to the point's value. What is done depends on the point:
//  - a label of a periodic branch (UZ, LPC, NS, PD, BP, EP): start at u(0) of the stored collocation
//    orbit and integrate; the settled period and the peak-to-peak amplitude of every state and
//    monitor are compared with the orbit's (sampled from the collocation polynomials). When the
//    orbit is unstable on the branch, two runs instead, from u_eq + (1 ∓ ε)(u_orbit(0) − u_eq)
//    (u_eq: the equilibrium at p by Newton from the orbit mean), and where each goes is reported:
//    the equilibrium, a periodic orbit (with its amplitude, matched against the diagram's LCO
//    branches at p) or growth — the hysteresis of subcritical flutter.
//  - a label of an equilibrium branch (HB, UZ, LP, BP, EP): start at u_eq + δ·d, d the real part of
//    the eigenvector of the rightmost eigenvalue λ (largest component 1), δ = perturb·max(1, |u_eq|∞);
//    the growth rate from successive peaks in the linear regime is compared with Re λ.
//  - RUN_DIR --branch ID --p VALUE: a periodic branch is interpolated at p (period, min and max of
//    every state and monitor) and compared with a run from the perturbed equilibrium at p; an
//    equilibrium branch is treated as an equilibrium label at the interpolated, Newton-corrected point.
// Runs last `periods` periods (of the orbit, or of the leading eigenvalue's oscillation) and are
// extended by as much again, up to `max_periods`, while the motion has not settled. A motion that
// repeats only over several periods of the branch's orbit in some quantities (a weakly damped mode
// at another frequency still beating with the LCO) has not settled either. From a perturbed
// equilibrium towards an LCO the default longest run adds the linear growth time ln(A/δ)/Re λ (A:
// the LCO's largest state amplitude; at most 10 x the default). A run that ends unsettled is reported
// with the diagram's LCO it is nearest to (within 5 % in amplitude), if any.
// Verdicts (verify.json "verdict"): confirmed (agreement within `tolerance`: period and every judged
// amplitude; the predicted decay/growth with the rate within tolerance·|λ|; an unstable orbit left by
// its starts), mismatch, not_confirmed (the motion leaves a stable orbit, or has not settled on its
// period), consistent (an unstable branch point the simulation leaves; or a stable LCO at a p where
// the equilibrium is stable too, which the perturbed equilibrium returns to), inconclusive (unstable orbit: neither start settles nor
// leaves its neighbourhood, e.g. a torus past an NS point), incomplete (an integration failed).
// Judged amplitudes: a state's at least 1e-6 of the largest state amplitude; a monitor's at least
// 1e-9 of its value and not so small against its value that the states' agreement blurs it (a
// monitor nearly constant on the orbit, such as x² + y² on a circle); for an interpolated branch,
// known to better than `tolerance` (|cubic − linear interpolation|); the others are reported only.
//
// Writes DIR (default RUN_DIR/verify-LABEL or RUN_DIR/verify-bID-pVALUE): history.csv (t, states,
// monitors; streamed; history-inside.csv and history-outside.csv for the two runs of an unstable
// orbit), orbit.csv (the continuation orbit, sampled), verify.json (inputs, branch values,
// simulated values, relative differences, verdict) and verify.png/.svg (tools/plot/plot_verify.py).
// Exit codes: 0 complete (whatever the verdict), 2 bad input (one line, nothing written), 3 an
// integration failed or was interrupted (what was computed is written).
#pragma once
#include <string>
#include <vector>

namespace aerobif {

struct VerifyOptions {
  std::string point;      ///< RUN_DIR/LABEL, or RUN_DIR with `branch` and `p`
  int branch = 0;         ///< --branch ID (0 = not given)
  std::string p;          ///< --p VALUE as typed ("" = not given)
  std::string solver = "rom";  ///< rom (CVODE on the reduced-order model) | cfd (not available yet)
  int periods = 50;       ///< length of a run and of each extension, in periods
  int max_periods = 0;    ///< longest run in periods; 0 = 10·periods
  double epsilon = 1e-2;  ///< unstable orbits: relative offset of the inside/outside starts
  double perturb = 1e-5;  ///< equilibria: perturbation relative to max(1, |u_eq|∞)
  double tolerance = 1e-3;  ///< relative agreement required for the verdict "confirmed"
  double rtol = 1e-10;    ///< CVODE relative tolerance
  double atol = 1e-12;    ///< CVODE absolute tolerance
  std::string out_dir;    ///< "" = RUN_DIR/verify-LABEL or RUN_DIR/verify-bID-pVALUE
  bool quiet = false;
  bool force = false;  ///< --force: replace same-named files in a directory not aerobif's
  bool plot = true;
  std::vector<std::string> argv;  ///< the command line, for verify.json
};

/// Runs the command; returns the exit code (InputError propagates to main, exit 2).
int run_verify(const VerifyOptions& options);

}  // namespace aerobif
