// The CGNS solution file (cfd/solver/cgns_output.cpp), read back with libcgns: the zone's sizes,
// the cell and boundary sections with their boundary conditions, every cell of positive volume in
// CGNS's own node ordering (so a reader builds the cells right side out), and the fields equal to
// the state written.
// Run: build/tests/test_cfd -ts=cfd-output
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cfd/solver/cgns_output.hpp"
#include "cfd/solver/steady.hpp"
#include "slab_and_wing_meshes.hpp"

#ifdef AEROBIF_WITH_CGNS
#include <cgnslib.h>
#endif

using namespace cfd;

#ifndef AEROBIF_WITH_CGNS
TEST_CASE("cfd-output: without libcgns the CGNS writer refuses by name" * doctest::test_suite("cfd-output")) {
  const solver::Level level(cfd_test::small_wing().mesh);
  std::vector<solver::Conserved> w(level.n_nodes());
  CHECK_FALSE(solver::cgns_available());
  CHECK_THROWS_WITH(solver::write_solution_cgns("x.cgns", level, w, {.mach = 0.5}), doctest::Contains("no CGNS"));
}
#else
TEST_CASE("cfd-output: the CGNS file of a wing reads back with its cells and boundaries and fields" *
          doctest::test_suite("cfd-output")) {
  const mesh::EdgeMesh& m = cfd_test::small_wing().mesh;
  const mesh::MeshTopology& t = m.topology();
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.5, .alpha_deg = 2};
  solver::SteadySolver s(level, inf, {}, {.scheme = solver::TimeScheme::rk5, .cfl = 2});
  s.initialise_free_stream();
  for (int k = 0; k < 5; ++k) s.iterate();  // a non-uniform state
  const auto file = std::filesystem::temp_directory_path() / "aerobif-test-solution.cgns";
  REQUIRE(solver::cgns_available());
  solver::write_solution_cgns(file, level, s.state(), inf);

  int fn = 0;
  REQUIRE(cg_open(file.c_str(), CG_MODE_READ, &fn) == CG_OK);
  int n_bases = 0, n_zones = 0;
  cg_nbases(fn, &n_bases);
  REQUIRE(n_bases == 1);
  cg_nzones(fn, 1, &n_zones);
  REQUIRE(n_zones == 1);
  char name[33];
  cgsize_t size[3];
  cg_zone_read(fn, 1, 1, name, size);
  CHECK(size[0] == t.n_nodes);
  CHECK(size[1] == cgsize_t(t.hexahedra.size() + t.prisms.size()));

  std::vector<double> x(t.n_nodes), y(t.n_nodes), z(t.n_nodes);
  cgsize_t lo = 1, hi = t.n_nodes;
  cg_coord_read(fn, 1, 1, "CoordinateX", CGNS_ENUMV(RealDouble), &lo, &hi, x.data());
  cg_coord_read(fn, 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &lo, &hi, y.data());
  cg_coord_read(fn, 1, 1, "CoordinateZ", CGNS_ENUMV(RealDouble), &lo, &hi, z.data());
  CHECK(x[7] == m.coordinates()[7].x());
  CHECK(z[t.n_nodes - 1] == m.coordinates()[t.n_nodes - 1].z());
  auto point = [&](cgsize_t v) { return mesh::Vec3(x[v - 1], y[v - 1], z[v - 1]); };

  int n_sections = 0;
  cg_nsections(fn, 1, 1, &n_sections);
  std::map<std::string, cgsize_t> elements;  // per section
  int non_positive = 0;
  cgsize_t boundary_faces = 0;
  for (int sec = 1; sec <= n_sections; ++sec) {
    CGNS_ENUMT(ElementType_t) type;
    cgsize_t start = 0, end = 0;
    int nbndry = 0, parent = 0;
    cg_section_read(fn, 1, 1, sec, name, &type, &start, &end, &nbndry, &parent);
    cgsize_t data_size = 0;
    cg_ElementDataSize(fn, 1, 1, sec, &data_size);
    std::vector<cgsize_t> conn(data_size);
    cg_elements_read(fn, 1, 1, sec, conn.data(), nullptr);
    elements[name] = end - start + 1;
    // CGNS's reference elements: HEXA_8 N2 - N1, N4 - N1, N5 - N1 and PENTA_6 N2 - N1, N3 - N1,
    // N4 - N1 are right-handed in a cell of positive volume.
    if (type == CGNS_ENUMV(HEXA_8))
      for (std::size_t c = 0; c < conn.size(); c += 8) {
        const mesh::Vec3 o = point(conn[c]);
        non_positive += (point(conn[c + 1]) - o).cross(point(conn[c + 3]) - o).dot(point(conn[c + 4]) - o) <= 0;
      }
    else if (type == CGNS_ENUMV(PENTA_6))
      for (std::size_t c = 0; c < conn.size(); c += 6) {
        const mesh::Vec3 o = point(conn[c]);
        non_positive += (point(conn[c + 1]) - o).cross(point(conn[c + 2]) - o).dot(point(conn[c + 3]) - o) <= 0;
      }
    else
      boundary_faces += end - start + 1;
  }
  CHECK(elements["Hexahedra"] == cgsize_t(t.hexahedra.size()));
  CHECK(elements["Prisms"] == cgsize_t(t.prisms.size()));
  CHECK(non_positive == 0);
  CHECK(boundary_faces == cgsize_t(t.boundary_faces.size()));

  int n_bocos = 0;
  cg_nbocos(fn, 1, 1, &n_bocos);
  std::map<int, int> bc_types;
  for (int bc = 1; bc <= n_bocos; ++bc) {
    CGNS_ENUMT(BCType_t) type;
    CGNS_ENUMT(PointSetType_t) ptset;
    cgsize_t npnts = 0, normal_size = 0;
    int normal_index = 0, n_datasets = 0;
    CGNS_ENUMT(DataType_t) normal_type;
    cg_boco_info(fn, 1, 1, bc, name, &type, &ptset, &npnts, &normal_index, &normal_size, &normal_type, &n_datasets);
    ++bc_types[int(type)];
  }
  // A wing with a tip cap: wall quads and triangles (cap), far field quads, symmetry quads and triangles.
  CHECK(bc_types[int(CGNS_ENUMV(BCWallInviscid))] == 2);
  CHECK(bc_types[int(CGNS_ENUMV(BCFarfield))] >= 1);
  CHECK(bc_types[int(CGNS_ENUMV(BCSymmetryPlane))] >= 1);

  int n_sols = 0, n_fields = 0;
  cg_nsols(fn, 1, 1, &n_sols);
  REQUIRE(n_sols == 1);
  cg_nfields(fn, 1, 1, 1, &n_fields);
  CHECK(n_fields == 7);
  std::vector<double> rho(t.n_nodes), p(t.n_nodes);
  cg_field_read(fn, 1, 1, 1, "Density", CGNS_ENUMV(RealDouble), &lo, &hi, rho.data());
  cg_field_read(fn, 1, 1, 1, "Pressure", CGNS_ENUMV(RealDouble), &lo, &hi, p.data());
  double worst = 0;
  for (int i = 0; i < t.n_nodes; ++i)
    worst = std::max({worst, std::abs(rho[i] - s.state()[i][0]), std::abs(p[i] - solver::pressure(s.state()[i]))});
  CHECK(worst == 0.0);
  cg_close(fn);
}
#endif
