// Everything of the mesh layer in one include: sections, planform, layered wing and slab meshes,
// median-dual metrics, quality and VTU output. See cfd/README.md.
#pragma once

#include "cfd/mesh/edge_mesh.hpp"
#include "cfd/mesh/layered_mesh.hpp"
#include "cfd/mesh/partition.hpp"
#include "cfd/mesh/quality.hpp"
#include "cfd/mesh/section.hpp"
#include "cfd/mesh/vtu.hpp"
#include "cfd/mesh/wing_mesh.hpp"
