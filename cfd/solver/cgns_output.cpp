#include "cfd/solver/cgns_output.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "cfd/solver/forces.hpp"

#ifdef AEROBIF_WITH_CGNS
#include <cgnslib.h>
#endif

namespace cfd::solver {

#ifndef AEROBIF_WITH_CGNS

bool cgns_available() { return false; }

void write_solution_cgns(const std::filesystem::path& file, const Level&, std::span<const Conserved>, const FreeStream&) {
  throw std::runtime_error(fmt::format("cfd solver: {}: this build has no CGNS (install libcgns-dev and rebuild)",
                                       file.string()));
}

#else

bool cgns_available() { return true; }

namespace {

/// Throws with CGNS's own message when a call fails.
void check(int status, const std::filesystem::path& file, const char* what) {
  if (status != CG_OK)
    throw std::runtime_error(fmt::format("cfd solver: {}: CGNS {}: {}", file.string(), what, cg_get_error()));
}

}  // namespace

void write_solution_cgns(const std::filesystem::path& file, const Level& level, std::span<const Conserved> w,
                         const FreeStream& inf) {
  const mesh::EdgeMesh& m = *level.mesh;
  const mesh::MeshTopology& t = m.topology();
  const std::filesystem::path tmp = file.string() + ".tmp";
  int fn = 0, base = 0, zone = 0, section = 0, sol = 0, field = 0, coord = 0;
  check(cg_open(tmp.c_str(), CG_MODE_WRITE, &fn), file, "open");
  try {
    check(cg_base_write(fn, "Base", 3, 3, &base), file, "base");
    const cgsize_t n_cells = cgsize_t(t.hexahedra.size() + t.prisms.size());
    const cgsize_t size[3] = {cgsize_t(t.n_nodes), n_cells, 0};
    check(cg_zone_write(fn, base, "Fluid", size, CGNS_ENUMV(Unstructured), &zone), file, "zone");
    std::vector<double> c(t.n_nodes);
    const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int d = 0; d < 3; ++d) {
      for (int i = 0; i < t.n_nodes; ++i) c[i] = m.coordinates()[i][d];
      check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), names[d], c.data(), &coord), file, "coordinates");
    }
    // Our cells have the base face's right-hand normal pointing into the cell, as CGNS's HEXA_8 and
    // PENTA_6 do: written as they are, 1-based.
    cgsize_t next = 1;
    auto write_section = [&](const char* name, CGNS_ENUMT(ElementType_t) type, std::vector<cgsize_t>& conn, int nodes_per) {
      const cgsize_t n = cgsize_t(conn.size()) / nodes_per;
      if (n == 0) return std::pair<cgsize_t, cgsize_t>{0, -1};
      check(cg_section_write(fn, base, zone, name, type, next, next + n - 1, 0, conn.data(), &section), file, name);
      const std::pair<cgsize_t, cgsize_t> range{next, next + n - 1};
      next += n;
      return range;
    };
    std::vector<cgsize_t> conn;
    for (const auto& h : t.hexahedra)
      for (int v : h) conn.push_back(v + 1);
    write_section("Hexahedra", CGNS_ENUMV(HEXA_8), conn, 8);
    conn.clear();
    for (const auto& p : t.prisms)
      for (int v : p) conn.push_back(v + 1);
    write_section("Prisms", CGNS_ENUMV(PENTA_6), conn, 6);
    // Boundary faces per marker, quadrilaterals and triangles in sections of their own, each
    // section a boundary condition over its element range.
    struct Patch {
      mesh::Marker marker;
      const char* name;
      CGNS_ENUMT(BCType_t) bc;
    };
    const Patch patches[] = {{mesh::Marker::wall, "wall", CGNS_ENUMV(BCWallInviscid)},
                             {mesh::Marker::far_field, "far_field", CGNS_ENUMV(BCFarfield)},
                             {mesh::Marker::symmetry, "symmetry", CGNS_ENUMV(BCSymmetryPlane)}};
    for (const Patch& p : patches)
      for (const int corners : {4, 3}) {
        conn.clear();
        for (const mesh::BoundaryFace& f : t.boundary_faces)
          if (f.marker == p.marker && f.vertex_count() == corners)
            for (int k = 0; k < corners; ++k) conn.push_back(f.nodes[k] + 1);
        const std::string name = fmt::format("{}_{}", p.name, corners == 4 ? "quads" : "triangles");
        const auto range = write_section(name.c_str(), corners == 4 ? CGNS_ENUMV(QUAD_4) : CGNS_ENUMV(TRI_3), conn, corners);
        if (range.second < range.first) continue;
        const cgsize_t pts[2] = {range.first, range.second};
        int bc = 0;
        check(cg_boco_write(fn, base, zone, name.c_str(), p.bc, CGNS_ENUMV(PointRange), 2, pts, &bc), file, "boundary");
        check(cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(FaceCenter)), file, "boundary location");
      }
    check(cg_sol_write(fn, base, zone, "Solution", CGNS_ENUMV(Vertex), &sol), file, "solution");
    auto field_of = [&](const char* name, auto f) {
      for (int i = 0; i < t.n_nodes; ++i) c[i] = f(w[i]);
      check(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), name, c.data(), &field), file, name);
    };
    field_of("Density", [](const Conserved& x) { return x[0]; });
    field_of("VelocityX", [](const Conserved& x) { return x[1] / x[0]; });
    field_of("VelocityY", [](const Conserved& x) { return x[2] / x[0]; });
    field_of("VelocityZ", [](const Conserved& x) { return x[3] / x[0]; });
    field_of("Pressure", [](const Conserved& x) { return pressure(x); });
    field_of("Mach", [](const Conserved& x) {
      const Primitive q = to_primitive(x);
      return std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) / sound_speed(q);
    });
    field_of("CoefPressure", [&](const Conserved& x) { return pressure_coefficient(x, inf); });
  } catch (...) {
    cg_close(fn);
    std::filesystem::remove(tmp);
    throw;
  }
  check(cg_close(fn), file, "close");
  std::filesystem::rename(tmp, file);
}

#endif

}  // namespace cfd::solver
