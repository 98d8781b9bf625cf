// What the diagram says at the verified point: the stored collocation orbit of a label, sampled,
// or a periodic branch interpolated at p (period, extremes of every state and monitor, stability).
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <cont/po/collocation.hpp>
#include <cont/types.hpp>

#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_json.hpp"

namespace aerobif::verify {

/// The largest |Floquet multiplier| of an orbit other than the trivial one (the one nearest 1):
/// how slowly a nearby motion approaches (or leaves) it. NaN without multipliers.
double slowest_multiplier(const nlohmann::json& point);

/// Values of a branch (or of an orbit) at p: period, extremes of every state and monitor.
struct BranchValues {
  int branch = 0;
  double p = kNaN;
  double period = kNaN;
  double slowest = kNaN;  ///< slowest_multiplier (interpolated: the larger of the two points')
  bool stable = false;
  /// False where the diagram leaves the stability open (`stable` null: the Floquet multipliers
  /// were not accurate enough to tell); `stable` is then false and means nothing.
  bool stability_known = true;
  /// Interpolated: the two branch points around p differ in stability, with no special point
  /// between them (a multiplier left the unit circle undetected): the stability at p is not known.
  bool stability_changes = false;
  cont::Vec min, max;  ///< per name (states, then monitors)
  std::string source;  ///< "orbit" (sampled collocation orbit) | "interpolated"
  std::string interpolation;  ///< linear | quadratic | cubic
  std::pair<double, double> bracket{kNaN, kNaN};
  int brackets = 0;    ///< how many intervals of the branch contain p
  double linear_period = kNaN;  ///< the linear interpolation, as a sensitivity estimate
  cont::Vec linear_min, linear_max;
  cont::Vec p2p() const { return max - min; }
};

/// "stable", "unstable" or, where the diagram could not tell, "unknown-stability" (as in "the ... LCO").
std::string stability_word(const BranchValues& v);
/// `stable` for verify.json: null where the diagram could not tell.
nlohmann::json stability_json(const BranchValues& v);

/// The stored orbit, sampled: extremes of states and monitors, the mean state, samples for plots.
struct SampledOrbit {
  cont::Vec min, max, mean;
  cont::Mat samples;  ///< (states + monitors) × K
  cont::Vec t;        ///< times of the samples (model time unit)
};

/// The orbit sampled kOrbitSamplesPerInterval times per mesh interval, monitors evaluated at c.params.
SampledOrbit sample_orbit(const cont::po::Orbit& o, const Context& c);

/// The collocation orbit stored with special point `sp` (diagram.json "orbit"); InputError naming
/// `where` and the label when absent or inconsistent with the model's n states.
cont::po::Orbit orbit_of(const nlohmann::json& sp, int n, const std::string& where);

/// Intervals [k, k+1] of the points' p that contain p.
std::vector<int> brackets_of(const std::vector<double>& ps, double p);

/// The parameter values of a branch's points, in order.
std::vector<double> p_list(const nlohmann::json& br);

/// A point's `stable` entry: empty where it is null (the diagram could not tell) or missing.
std::optional<bool> stability_of(const nlohmann::json& pt);

/// A periodic branch at p, interpolated in each bracket containing p; stable brackets first.
std::vector<BranchValues> interpolate_periodic(const nlohmann::json& br, const Context& c, double p);

/// Every periodic branch of the run at p (for matching where a simulation went).
std::vector<BranchValues> periodic_candidates(const Context& c, double p);

/// Index of the name compared in summaries and matches: the run's measure, else the state that
/// varies most on the reference.
int measure_index(const Context& c, const cont::Vec& p2p);

}  // namespace aerobif::verify
