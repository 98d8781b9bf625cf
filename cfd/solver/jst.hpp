// Jameson–Schmidt–Turkel on the median dual, edge by edge (Jameson, Schmidt & Turkel, AIAA 81-1259;
// the node-centred form of Mavriplis and of SU2's CCentJST): the central flux (F_i + F_j)/2 . s_ij
// minus the dissipation lambda_ij [eps2 (w_j - w_i) - eps4 (L_j - L_i)], L the undivided Laplacian,
// eps2 = k2 max(nu_i, nu_j) switched on by the pressure sensor nu at shocks, eps4 = max(0, k4 -
// eps2) everywhere else, both scaled by the neighbour counts as in SU2 (so a node with many edges,
// as on an unstructured mesh, does not get more dissipation), lambda_ij = |u.s| + a |s|.
#pragma once

#include <span>

#include "cfd/solver/residual.hpp"

namespace cfd::solver {

/// Adds the JST interior fluxes of every edge to r (scattered to both nodes). Uses ws.q (the
/// primitive state, filled by the caller) and ws.laplacian / sensor_* as scratch.
void jst_edge_fluxes(const Level& level, std::span<const Conserved> w, const ResidualOptions& options, Workspace& ws,
                     std::span<Conserved> r);

}  // namespace cfd::solver
