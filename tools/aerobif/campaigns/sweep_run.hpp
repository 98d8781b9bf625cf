// One member of a two-parameter sweep (`aerobif sweep`, mission.md "sweep.json"): the
// one-parameter equilibrium diagrams at the base value of the second parameter p_b and at its
// seeds, then a curve in (p_a, p_b) through every Hopf (HB) and fold (LP) point they found —
// once per curve: a point that lies on a curve already computed joins that curve's `from` list.
//
// A member computes with its own ModelInstance (systems are not thread-safe); members of a
// family run on separate threads. Everything a member writes goes under its root directory:
//   diagrams/<k>/   a diagram run directory (diagram.json, branches/, manifest.toml, ...)
//   curves/<id>.csv one row per curve point, streamed as it is computed, rewritten at the end in
//                   arclength order
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <cont/codim2/curve.hpp>
#include <cont/equilibrium_continuer.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

/// One one-parameter diagram of a member, at a fixed value of the second parameter.
struct SweepDiagram {
  double value = 0.0;            ///< p_b
  bool seed = false;             ///< from [sweep].seeds (false: the case's own value of p_b)
  std::string dir;               ///< relative to the sweep directory ("diagrams/1", ...)
  cont::BranchStart start;       ///< corrected start at p_a = range[0]
  std::vector<std::string> found;  ///< the HB and LP labels it found (results)
  bool complete = true;
};

struct SweepMember {
  int index = 0;  ///< 1, 2, ... for a family; 0 without one
  std::vector<std::pair<std::string, double>> set;  ///< the family values of this member
  CaseSpec spec;          ///< the case (periodic branches off: HB/LP curves do not need them)
  ModelInstance model;    ///< this member's own instance
  int pa = 0, pb = 0;     ///< indices of the first and second parameter
  std::filesystem::path root;  ///< where this member writes (the sweep directory, or members/<index>)
  std::string rel;             ///< root relative to the sweep directory ("" or "members/2/")
  std::vector<SweepDiagram> diagrams;
  /// Fold-of-cycles curves from the GH points of the Hopf curves ([continuation.periodic]
  /// enabled, the default).
  bool lpc_curves = true;
  // Results (changed only through SweepObserver::commit while the member runs).
  std::vector<cont::Curve> curves;
  std::vector<std::string> warnings;
  bool complete = true;
  bool failed = false;    ///< an internal error ended the member
  std::string state = "pending";  ///< pending | running | done

  /// "alpha0_deg = 1.4" (the family values), "" without a family.
  std::string name() const;
};

/// How a running member reports; every callback may be called from a worker thread.
struct SweepObserver {
  std::function<void(const SweepMember&, const std::string&)> progress;  ///< a status line
  std::function<void(const SweepMember&, const std::string&)> message;   ///< a line that stays
  /// Applies a change to the member's results under the results lock, then saves them.
  std::function<void(const std::function<void()>&)> commit;
  std::function<bool()> interrupted;
};

/// Corrects the start of every diagram of the member (base value, then seeds); InputError when
/// Newton fails there. Called before anything is written.
void plan_member(SweepMember& member, const std::vector<double>& values);

/// Runs the member's diagrams and curves, writing under member.root. Never throws on numerical
/// trouble (it becomes a warning and complete = false); `argv` goes into the manifests.
void run_member(SweepMember& member, const std::vector<std::string>& argv, const SweepObserver& observer);

/// Fold-of-cycles (LPC) curves: one born at every GH point of the Hopf curves in `curves`, by
/// switching there (cont/codim2/lpc_sweep.hpp), with the collocation settings of
/// [continuation.periodic] and the curve bounds and steps of [sweep]. The caller numbers them,
/// writes their CSV and adds them to sweep.json. Nothing when member.lpc_curves is false.
std::vector<cont::Curve> cycle_fold_curves(const SweepMember& member, const std::vector<cont::Curve>& curves,
                                           cont::Labeler& labels, const SweepObserver& observer);

}  // namespace aerobif
