// The parts of a user-defined model that manifest.toml must carry beyond states, parameters and
// equations: [model.monitors] and [model.units], so that `aerobif verify` and restarts, which
// rebuild the model from the manifest, have the same monitors (with their units) as the run.
#pragma once
#include <toml++/toml.h>

#include "aerobif/input/case_file.hpp"

namespace aerobif {

/// Adds `monitors` (name = "expression", or { expression, unit } where a unit was given) and
/// `units` to the [model] table `model` of a manifest; nothing when the case has neither.
void add_user_monitors_and_units(toml::table& model, const ModelSpec& spec);

}  // namespace aerobif
