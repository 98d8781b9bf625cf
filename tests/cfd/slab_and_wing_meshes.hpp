// The meshes the cfd solver tests share (built once per test process): the CI slab of
// models/cases/cfd-naca0012-m05.toml, a coarse slab for quick checks, a small wing with a tip cap,
// and the slab's force reference.
#pragma once

#include "cfd/mesh/wing_mesh.hpp"
#include "cfd/solver/forces.hpp"

namespace cfd_test {

/// NACA 0012, 192 x 24 O-grid, far field 25 chords (13 438 nodes).
inline const cfd::mesh::BuiltMesh& ci_slab() {
  static const cfd::mesh::BuiltMesh m = [] {
    cfd::mesh::SlabSettings st;
    st.layer.o_grid = {.n_normal = 24, .first_height = 2e-3, .growth = 1.15};
    st.layer.far_field_radius = 25;
    return cfd::mesh::build_slab_mesh(cfd::mesh::naca4("0012", 192), st);
  }();
  return m;
}

/// NACA 0012, 96 x 12 O-grid, far field 25 chords.
inline const cfd::mesh::BuiltMesh& coarse_slab() {
  static const cfd::mesh::BuiltMesh m = [] {
    cfd::mesh::SlabSettings st;
    st.layer.o_grid = {.n_normal = 12, .first_height = 4e-3, .growth = 1.3};
    st.layer.far_field_radius = 25;
    return cfd::mesh::build_slab_mesh(cfd::mesh::naca4("0012", 96), st);
  }();
  return m;
}

/// A rectangular wing with a tip cap and layers past the tip (AR 4 on the half span 2 m).
inline const cfd::mesh::BuiltMesh& small_wing() {
  static const cfd::mesh::BuiltMesh m = [] {
    cfd::mesh::WingMeshSettings st;
    st.layer.o_grid = {.n_normal = 8, .first_height = 8e-3, .growth = 1.4};
    st.layer.far_field_radius = 10;
    st.n_wing_layers = 4;
    st.n_beyond_layers = 3;
    return cfd::mesh::build_wing_mesh(cfd::mesh::naca4("0012", 64), cfd::mesh::Planform::rectangular(1.0, 2.0), st);
  }();
  return m;
}

inline const cfd::solver::ForceReference slab_ref{.area = 0.05, .chord = 1.0, .moment_center = {0.25, 0, 0}};

}  // namespace cfd_test
