// Flexible GMRES (Saad 1993) on node vectors of conserved variables, for the Newton–Krylov finish
// of the steady solver: right preconditioned, the preconditioner may change from one Krylov step
// to the next (an LU-SGS sweep with flux differences is slightly nonlinear), one cycle without
// restart (an inexact Newton step needs a loose tolerance only). Inner products run over the
// level's owned nodes and sum over the MPI ranks, so every rank takes the same Krylov steps.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "cfd/solver/level.hpp"

namespace cfd::solver {

/// out = operator(v); v's halo nodes are not filled (the operator exchanges what it needs).
using NodeOperator = std::function<void(std::span<const Conserved> v, std::span<Conserved> out)>;

struct FgmresResult {
  int iterations = 0;            ///< Krylov vectors built (operator applications)
  double relative_residual = 1;  ///< ||b - A x|| / ||b|| at the end (the Arnoldi estimate)
};

/// Krylov basis kept between calls (no allocation per Newton step).
struct FgmresWorkspace {
  std::vector<std::vector<Conserved>> v, z;
};

/// <a, b> over the owned nodes of the level, summed over the ranks.
double owned_dot(const Level& level, std::span<const Conserved> a, std::span<const Conserved> b);

/// Solves A x = b from x = 0 with at most max_iterations Krylov vectors, stopping once the
/// residual is below tolerance ||b||. x is written on the owned nodes.
FgmresResult fgmres(const Level& level, std::span<const Conserved> b, std::span<Conserved> x, int max_iterations,
                    double tolerance, const NodeOperator& apply_a, const NodeOperator& apply_preconditioner,
                    FgmresWorkspace& ws);

}  // namespace cfd::solver
