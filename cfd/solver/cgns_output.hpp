// The volume solution as CGNS (the CFD exchange format; ParaView, Tecplot and most post-processors
// read it): one unstructured zone with the hexahedra and prisms, the boundary faces as element
// sections with their boundary conditions (inviscid wall, far field, symmetry plane), and the
// point data of the .vtu (density, velocity, pressure, Mach, Cp) under their SIDS names. Written
// through Debian's libcgns (HDF5) when the build found it (cgns_available()).
#pragma once

#include <filesystem>
#include <span>

#include "cfd/solver/gas.hpp"
#include "cfd/solver/level.hpp"

namespace cfd::solver {

/// Whether this build links libcgns (else write_solution_cgns throws).
bool cgns_available();

/// The whole mesh of the fine level and the state w on its nodes; std::runtime_error naming the
/// file and CGNS's message on failure.
void write_solution_cgns(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                         const FreeStream& inf);

}  // namespace cfd::solver
