// Flow solution files: the volume solution as XML VTK (.vtu, ParaView: point data density,
// velocity, pressure, Mach, Cp) and the surface pressure coefficient per wall node (CSV).
#pragma once

#include <filesystem>
#include <span>

#include "cfd/solver/gas.hpp"
#include "cfd/solver/level.hpp"

namespace cfd::solver {

/// Volume cells (hexahedra, wedges) with point data in free-stream units (gas.hpp).
void write_solution_vtu(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                        const FreeStream& inf);

/// "node,layer,x,y,z,cp" for every wall node, in node order (per layer, surface ring first).
void write_surface_cp(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                      const FreeStream& inf);

}  // namespace cfd::solver
