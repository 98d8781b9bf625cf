// Branch switching at a period-doubling point (AUTO's ISW = −1 at a PD label): the orbit traced
// twice (period 2T on a doubled mesh) is a branch point of the doubled-period problem; the new
// branch leaves it along the Floquet eigenfunction of the multiplier −1, which is 2T-periodic
// (v(t + T) = −v(t)).
#pragma once
#include "cont/po/periodic_continuer.hpp"

namespace cont::po {

/// The start of the period-doubled branch at a PD orbit; throws std::runtime_error if no
/// multiplier near −1 is found there.
PeriodicStart start_from_period_doubling(const PeriodicProblem& prob, const Orbit& pd_orbit,
                                         const std::string& label);

}  // namespace cont::po
