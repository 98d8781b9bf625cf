// Where a steady run's residual sits: runs the CI NACA 0012 slab (or a given n_layers) with LU-SGS
// and prints, every `every` iterations, the drop and the nodes with the largest |R_rho / V|
// (position, boundary kind, layer), and the share of the L2 norm on far-field and wall nodes.
//   build/cfd/examples/cfd_residual_probe [mach] [iterations] [every] [n_layers]
// Environment: FREEZE (freeze_limiter_drop, 1e-4), MG (multigrid levels), VCYCLE (1: V, else W), PRE,
// POST, CSMOOTH (multigrid smoothing), CFL (20), OMEGA (1.1), LIMK (Wang's K, 0.05).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "cfd/mesh/wing_mesh.hpp"
#include "cfd/solver/steady.hpp"

using namespace cfd;

int main(int argc, char** argv) {
  const double mach = argc > 1 ? std::atof(argv[1]) : 0.8;
  const int iters = argc > 2 ? std::atoi(argv[2]) : 4000;
  const int every = argc > 3 ? std::atoi(argv[3]) : 500;
  mesh::SlabSettings slab;
  slab.layer.o_grid = {.n_normal = 24, .first_height = 2e-3, .growth = 1.15};
  slab.layer.far_field_radius = 25;
  if (argc > 4) slab.n_layers = std::atoi(argv[4]);
  const auto built = mesh::build_slab_mesh(mesh::naca4("0012", 192), slab);
  const mesh::EdgeMesh& m = built.mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = mach, .alpha_deg = 1.25};
  solver::SteadySettings st{.scheme = solver::TimeScheme::lusgs, .cfl = 20, .lusgs_omega = 1.1};
  auto env = [](const char* k, double d) { const char* v = std::getenv(k); return v ? std::atof(v) : d; };
  st.freeze_limiter_drop = env("FREEZE", 1e-4);
  st.multigrid_levels = int(env("MG", 1));
  if (st.multigrid_levels > 1) st.multigrid_cycle = env("VCYCLE", 0) ? solver::MultigridCycle::v : solver::MultigridCycle::w;
  st.multigrid_pre_smoothing = int(env("PRE", 1));
  st.multigrid_post_smoothing = int(env("POST", 1));
  st.multigrid_correction_smoothing = int(env("CSMOOTH", 2));
  st.cfl = env("CFL", 20);
  st.lusgs_omega = env("OMEGA", 1.1);
  st.newton_finish_drop = env("NEWTON", 0);
  st.newton_cfl = env("NCFL", 100);
  st.newton_cfl_max = env("NCFLMAX", 1e3);
  st.newton_krylov = int(env("NKRYLOV", 20));
  st.newton_tolerance = env("NTOL", 0.01);
  solver::ResidualOptions ro;
  ro.limiter_k = env("LIMK", 0.05);
  solver::SteadySolver s(level, inf, ro, st);
  s.initialise_free_stream();
  std::vector<int> kind(m.n_nodes(), -1);
  const auto bv = level.boundary_vertices();
  for (std::size_t v = 0; v < bv.size(); ++v) kind[bv[v].node] = std::max(kind[bv[v].node], int(level.vertex_kind[v]));
  std::vector<solver::Conserved> r(m.n_nodes());
  solver::Workspace ws;
  const char* names[] = {"wall", "far", "sym"};
  for (int it = 1; it <= iters; ++it) {
    const auto rep = s.iterate();
    if (rep.newton)
      fmt::print("newton it {} drop {:.3e} krylov {} linear {:.2e} WU {:.0f}\n", it, rep.drop, rep.krylov_iterations,
                 rep.linear_residual, s.work_units());
    if (rep.drop < std::min(1e-8, env("STOP", 1e-8))) {
      fmt::print("reached 1e-8 after {} iterations, {:.0f} work units\n", it, s.work_units());
      break;
    }
    if (it % every) continue;
    ws = s.workspace();
    solver::compute_residual(level, s.state(), inf, s.residual_options(), ws, r);
    std::vector<double> e(m.n_nodes());
    double tot = 0, far = 0, wall = 0;
    for (int i = 0; i < m.n_nodes(); ++i) {
      e[i] = std::abs(r[i][0] / m.dual().volume[i]);
      tot += e[i] * e[i];
      // kind: 0 wall, 1 far, 2 sym only (a node on wall and sym gets max = sym; test wall first)
    }
    for (std::size_t v = 0; v < bv.size(); ++v) {
      const int i = bv[v].node;
      if (level.vertex_kind[v] == solver::BoundaryKind::far_field) far += e[i] * e[i];
      if (level.vertex_kind[v] == solver::BoundaryKind::slip_wall) wall += e[i] * e[i];
    }
    std::vector<int> idx(m.n_nodes());
    std::iota(idx.begin(), idx.end(), 0);
    std::partial_sort(idx.begin(), idx.begin() + 6, idx.end(), [&](int a, int b) { return e[a] > e[b]; });
    fmt::print("it {} drop {:.3e} frozen {}  far share {:.3f} wall share {:.3f}\n", it, rep.drop, rep.limiter_frozen,
               far / tot, wall / tot);
    for (int k = 0; k < 6; ++k) {
      const int i = idx[k];
      const auto x = m.coordinates()[i];
      bool on_wall = false;
      for (std::size_t v = 0; v < bv.size(); ++v)
        if (bv[v].node == i && level.vertex_kind[v] == solver::BoundaryKind::slip_wall) on_wall = true;
      const auto q = solver::to_primitive(s.state()[i]);
      fmt::print("   node {:6d} |R/V| {:.3e} x {:8.4f} y {:7.4f} z {:8.4f} {} rho {:.5f} p {:.5f}\n", i, e[i], x.x(), x.y(),
                 x.z(), on_wall ? "wall" : kind[i] < 0 ? "int" : names[kind[i]], q[0], q[4]);
    }
  }
}
