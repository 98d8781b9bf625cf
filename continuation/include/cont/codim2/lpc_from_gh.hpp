// Branch switching at a generalised Hopf (Bautin) point onto the fold-of-cycles curve born
// there: near GH the cycles born at the Hopf points on the subcritical side (l1 > 0) fold at
// once (Kuznetsov §8.3), so the LCO branch from a Hopf point of the curve next to GH, followed
// in p_a at fixed p_b, meets an LPC close by. That LPC starts the LPC curve.
#pragma once
#include <optional>
#include <string>

#include "cont/codim2/curve.hpp"
#include "cont/po/periodic_continuer.hpp"

namespace cont {

/// The orbit at the LPC near `gh` (a GH special point of `hopf`, a Hopf curve in (p_a, p_b)),
/// with p = p_a; its p_b is returned in `pb_value`. nullopt (and `why`) when no LPC was found.
std::optional<po::Orbit> lpc_near_generalised_hopf(std::shared_ptr<const System> sys,
                                                   const Vec& params, int pa, int pb,
                                                   const Curve& hopf, const CurveSpecialPoint& gh,
                                                   po::PeriodicSettings ps, double& pb_value,
                                                   std::string* why = nullptr);

}  // namespace cont
