// Adaptive mesh for collocation (AUTO's ADAPT; Russell & Christiansen, SIAM J. Numer. Anal. 15,
// 1978): the local error of degree-m collocation behaves like h^(m+1)·|u^(m+1)|, so the new mesh
// equidistributes ∫|u^(m+1)|^(1/(m+1)) dt, with u^(m+1) estimated from jumps of the piecewise
// constant m-th derivative between neighbouring intervals.
#pragma once
#include "cont/po/collocation.hpp"

namespace cont::po {

/// A mesh of N intervals equidistributing the error estimate of o.
Vec adapted_mesh(const Orbit& o, int N);

/// Ratio of the largest to the smallest interval-wise error estimate: 1 on a perfect mesh.
double mesh_error_spread(const Orbit& o);

}  // namespace cont::po
