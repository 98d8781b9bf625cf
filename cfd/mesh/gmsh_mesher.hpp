// The unstructured triangles of a layer, by Gmsh run as an external program: aerobif writes a
// .geo file, runs `gmsh FILE.geo -2`, and reads the ASCII .msh (format 2.2) back. Gmsh is GPL and
// is never linked into aerobif (which also links EPL Ipopt).
#pragma once

#include <array>
#include <atomic>
#include <stdexcept>
#include <filesystem>
#include <string>
#include <vector>

#include "cfd/mesh/types.hpp"

namespace cfd::mesh {

/// The 2D domain: the region between a fixed closed polyline (the O-grid's outer ring; every one of
/// its points becomes a mesh node and no node is added on it) and a far-field circle; optionally
/// also the interior of a second closed polyline (the section surface). With `half`, only z >= 0 is
/// meshed (both polylines must then be mirror-symmetric with points n/2 and 0 on z = 0) and the
/// caller mirrors the result, which makes the triangles exactly symmetric.
struct GmshDomain {
  std::vector<Vec2> ring;      ///< counter-clockwise inner boundary of the fluid region [chords]
  std::vector<Vec2> interior;  ///< counter-clockwise curve whose inside is also meshed (empty: none)
  Vec2 center{0.5, 0.0};       ///< far-field circle centre [chords]
  double radius = 25.0;        ///< far-field circle radius [chords]
  double far_size = 0;         ///< triangle size on the far field [chords] (0: 2 pi radius / 48)
  bool half = false;
};

/// Triangles as read back from the .msh: node coordinates and counter-clockwise triangles of the
/// fluid region and of the interior region.
struct GmshTriangles {
  std::vector<Vec2> nodes;
  std::vector<std::array<int, 3>> fluid, interior;
};

struct GmshRun {
  std::string command = "gmsh";    ///< the Gmsh executable (a name on PATH or a path)
  std::filesystem::path work_dir;  ///< where mesh.geo / mesh.msh / gmsh.log go (empty: a temporary directory, removed)
  /// Polled while Gmsh runs (every 20 ms), e.g. set by the caller's SIGINT/SIGTERM handler: when
  /// true, Gmsh (its own process group) is terminated and MeshInterrupted thrown. nullptr: never.
  const std::atomic<bool>* interrupted = nullptr;
};

/// The caller's `GmshRun::interrupted` flag was raised while Gmsh ran: Gmsh is stopped and its
/// temporary work directory removed. Not a MeshError: the input is not at fault.
class MeshInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the .geo text for the domain (exposed for the tests and for users who want to look at it).
std::string gmsh_geo(const GmshDomain& domain);
/// Runs Gmsh on the domain and reads the triangles. MeshError (one line) when Gmsh is missing,
/// fails, or writes a file that does not parse; MeshInterrupted when run.interrupted was raised.
/// A temporary work directory is removed on every way out.
GmshTriangles gmsh_triangulate(const GmshDomain& domain, const GmshRun& run = {});
/// Reads the triangles (element type 2) of an ASCII .msh 2.2 file, with their physical tag
/// (1 = fluid, 2 = interior), counter-clockwise in (x, y).
GmshTriangles read_msh22(const std::filesystem::path& file);

}  // namespace cfd::mesh
