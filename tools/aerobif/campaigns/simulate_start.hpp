// Where `aerobif simulate` starts: [simulate].initial as given, or, with [simulate].perturb, the
// equilibrium found by Newton from it (or from zeros) moved along the real part of the rightmost
// eigenvector, so that the run shows how that equilibrium loses (or keeps) its stability.
#pragma once
#include <cont/types.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

/// The initial state and, for a perturbed equilibrium, what it was made from (for simulate.json).
struct Start {
  cont::Vec u0;
  bool from_equilibrium = false;
  cont::Vec equilibrium, direction;
  cont::Complex eigenvalue{0, 0};
  int newton_iterations = 0;
};

/// The start of the case's simulation at the model's parameters; InputError naming
/// simulate.initial (unknown state, partial table) or simulate.perturb (no equilibrium, Jacobian
/// not finite there). An empty u0 when neither is given (the model's own rest state is used).
Start initial_state(const CaseSpec& spec, const ModelInstance& model);

}  // namespace aerobif
