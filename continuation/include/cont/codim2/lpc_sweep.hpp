// Fold-of-cycles curves of a two-parameter study, in the same shape as fold and Hopf curves
// (cont::Curve with type LPC): one through every generalised Hopf point of the given Hopf
// curves, by switching there (lpc_from_gh.hpp), each followed both ways.
#pragma once
#include <functional>
#include <vector>

#include "cont/codim2/curve.hpp"
#include "cont/codim2/lpc_curve.hpp"
#include "cont/po/periodic_continuer.hpp"

namespace cont {

/// An LpcCurve as a Curve (type LPC; u = the cycle's state at t = 0; data.period/min/max set).
Curve as_curve(const LpcCurve& lpc);

/// LPC curves born at the GH points of `hopf_curves` (curves of other types are ignored).
/// `note(text)` receives one line per GH where no curve could be started, saying why.
std::vector<Curve> lpc_curves_from_gh(std::shared_ptr<const System> sys, const Vec& params,
                                      int pa, int pb, const std::vector<Curve>& hopf_curves,
                                      const po::PeriodicSettings& ps, const LpcCurveSettings& cs,
                                      Labeler& labels,
                                      const std::function<void(const std::string&)>& note = {},
                                      const std::function<bool()>& interrupted = {});

}  // namespace cont
