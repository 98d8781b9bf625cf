// FAS multigrid of the steady Euler solver (cfd/solver/agglomeration, steady): the coarse levels
// conserve volume and close, stay inside their layers and are numbered layer by layer; a cycle
// keeps the free stream; the multigrid solution is the single-grid one; multigrid gets to 1e-8
// in fewer work units; a restart is bit for bit; the case-file keys.
// Run: build-mg/tests/test_cfd -ts=cfd-multigrid      (CI-size table: -ts=cfd-multigrid-long --no-skip)
#include <doctest/doctest.h>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "cfd/mesh/wing_mesh.hpp"
#include "slab_and_wing_meshes.hpp"
#include "cfd/solver/agglomeration.hpp"
#include "cfd/solver/forces.hpp"
#include "cfd/solver/steady.hpp"
#include "tests/approx_rel.hpp"

using namespace cfd;
using solver::Conserved;

namespace {

solver::SteadySettings mg_settings(int levels, solver::MultigridCycle cycle, int max_iterations, double drop) {
  return {.scheme = solver::TimeScheme::lusgs, .cfl = 20, .max_iterations = max_iterations, .residual_drop = drop,
          .lusgs_omega = 1.1, .multigrid_levels = levels, .multigrid_cycle = cycle};
}

struct Run {
  solver::Forces forces;
  int cycles = 0, levels = 1;
  double drop = 1, seconds = 0, work_units = 0;
  std::vector<Conserved> w;
};

Run solve(const mesh::EdgeMesh& m, solver::FreeStream inf, solver::SteadySettings st, solver::ResidualOptions ro = {}) {
  const solver::Level level(m);
  solver::SteadySolver s(level, inf, ro, st);
  s.initialise_free_stream();
  const auto t0 = std::chrono::steady_clock::now();
  while (!s.converged() && s.iteration() < st.max_iterations) s.iterate();
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.forces = solver::compute_forces(level, s.state(), inf, cfd_test::slab_ref);
  r.cycles = s.iteration();
  r.levels = s.n_levels();
  r.drop = s.last_drop();
  r.work_units = s.work_units();
  r.w.assign(s.state().begin(), s.state().end());
  return r;
}

int layer_of(std::span<const int> layer_begin, int v) {
  return int(std::upper_bound(layer_begin.begin(), layer_begin.end(), v) - layer_begin.begin()) - 1;
}

}  // namespace

TEST_CASE("cfd-multigrid: agglomerated levels conserve volume and close and keep to their layers" *
          doctest::test_suite("cfd-multigrid")) {
  for (const mesh::BuiltMesh* b : {&cfd_test::coarse_slab(), &cfd_test::ci_slab(), &cfd_test::small_wing()}) {
    const solver::Level fine(b->mesh);
    std::vector<solver::Level> levels{fine};
    std::vector<solver::Agglomeration> aggs;
    levels.reserve(4);  // references to levels.back() stay valid
    aggs.reserve(3);
    double total = 0;
    for (double v : fine.volumes()) total += v;
    for (int l = 1; l <= 3; ++l) {
      const solver::Level& above = levels.back();
      aggs.push_back(l == 1 ? solver::agglomerate(above) : solver::agglomerate(above, aggs.back().coarse_class));
      const solver::Agglomeration& a = aggs.back();
      levels.push_back(solver::coarse_level(above, a));
      const solver::Level& c = levels.back();
      MESSAGE(fmt::format("{} fine nodes, level {}: {} nodes ({} per layer template, {} with the inside), ratio {:.2f}",
                          fine.n_nodes(), l, c.n_nodes(), a.n_template_flow, a.n_template_all, a.ratio()));
      CHECK(a.ratio() > 2.5);  // 2.6 - 3.9 per level in each 2D layer (measured)
      CHECK(c.node_begin == 0);
      CHECK(c.node_end == c.n_nodes());

      double sum = 0;
      for (double v : c.volumes()) sum += v;
      CHECK(std::abs(sum - total) <= 1e-12 * total);
      // Closure: the coarse faces and boundary areas of every agglomerate add up to zero.
      std::vector<mesh::Vec3> net(c.n_nodes(), mesh::Vec3::Zero());
      std::vector<double> mag(c.n_nodes(), 0.0);
      const auto edges = c.edges();
      const auto area = c.edge_areas();
      for (std::size_t e = 0; e < edges.size(); ++e) {
        CHECK(edges[e].n0 < edges[e].n1);
        net[edges[e].n0] += area[e], net[edges[e].n1] -= area[e];
        mag[edges[e].n0] += area[e].norm(), mag[edges[e].n1] += area[e].norm();
      }
      const auto bv = c.boundary_vertices();
      const auto ba = c.boundary_areas();
      for (std::size_t v = 0; v < bv.size(); ++v) net[bv[v].node] += ba[v], mag[bv[v].node] += ba[v].norm();
      double worst = 0;
      for (int i = 0; i < c.n_nodes(); ++i) worst = std::max(worst, net[i].norm() / mag[i]);
      MESSAGE(fmt::format("  worst closure {:.2e}", worst));
      CHECK(worst < 1e-12);

      // Every coarse node in one layer, numbered layer by layer, the same groups in every layer.
      const auto& flb = above.layer_begin;
      const auto& clb = c.layer_begin;
      REQUIRE(clb.size() == flb.size());
      for (std::size_t k = 0; k + 1 < clb.size(); ++k) CHECK(clb[k] < clb[k + 1]);
      CHECK(clb.back() == c.n_nodes());
      bool same_layer = true, same_groups = true;
      for (int i = 0; i < above.n_nodes(); ++i) {
        const int k = layer_of(flb, i), kc = layer_of(clb, a.coarse_of[i]);
        same_layer = same_layer && k == kc;
        // local coarse id of local fine id: as in layer 0 (all flow nodes exist there)
        const int local = i - flb[k];
        if (local < flb[1] - flb[0])
          same_groups = same_groups && a.coarse_of[i] - clb[k] == a.coarse_of[flb[0] + local] - clb[0];
      }
      CHECK(same_layer);
      CHECK(same_groups);
    }
  }
}

TEST_CASE("cfd-multigrid: a full cycle keeps the free stream to round-off" * doctest::test_suite("cfd-multigrid")) {
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  const solver::BoundaryMap open{.wall = solver::BoundaryKind::far_field};
  for (const mesh::BuiltMesh* b : {&cfd_test::coarse_slab(), &cfd_test::small_wing()}) {
    const solver::Level level(b->mesh, open);
    for (auto cycle : {solver::MultigridCycle::v, solver::MultigridCycle::w}) {
      solver::SteadySolver s(level, inf, {}, mg_settings(3, cycle, 10, 1e-8));
      s.initialise_free_stream();
      REQUIRE(s.n_levels() == 3);
      for (int k = 0; k < 5; ++k) s.iterate();
      double dev = 0;
      const Conserved w0 = inf.conserved();
      for (const Conserved& wi : s.state())
        for (int c = 0; c < solver::n_vars; ++c) dev = std::max(dev, std::abs(wi[c] - w0[c]));
      MESSAGE(fmt::format("{} nodes, 5 {}-cycles: max |w - w_inf| = {:.2e}", b->mesh.n_nodes(),
                          cycle == solver::MultigridCycle::v ? "V" : "W", dev));
      CHECK(dev < 1e-12);
    }
  }
}

TEST_CASE("cfd-multigrid: the multigrid solution is the single-grid solution" * doctest::test_suite("cfd-multigrid")) {
  // Same discrete equations on the fine grid; coarse levels only change the path. No limiter (M
  // 0.5 is smooth) so that the converged equations do not depend on where the limiter froze.
  // Tolerance: CL, CD and the state to 2e-6 at a residual drop of 1e-9 (measured: 6.5e-7; at that
  // drop each run is still ~1e-6 from the discrete solution along its slowest mode, so this is the
  // iteration error of the two runs, not a difference of the equations).
  const solver::FreeStream inf{.mach = 0.5, .alpha_deg = 1.25};
  const solver::ResidualOptions ro{.limiter = solver::Limiter::none};
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const Run one = solve(m, inf, mg_settings(1, solver::MultigridCycle::v, 8000, 1e-9), ro);
  const Run three = solve(m, inf, mg_settings(3, solver::MultigridCycle::w, 2000, 1e-9), ro);
  REQUIRE(one.drop <= 1e-9);
  REQUIRE(three.drop <= 1e-9);
  double dw = 0;
  for (std::size_t i = 0; i < one.w.size(); ++i)
    for (int c = 0; c < solver::n_vars; ++c) dw = std::max(dw, std::abs(one.w[i][c] - three.w[i][c]));
  MESSAGE(fmt::format("single grid {} iterations, CL {:.10f}; 3-level W {} cycles, CL {:.10f}; max |dw| = {:.1e}",
                      one.cycles, one.forces.CL, three.cycles, three.forces.CL, dw));
  CHECK(std::abs(one.forces.CL - three.forces.CL) < 2e-6);
  CHECK(std::abs(one.forces.CD - three.forces.CD) < 2e-6);
  CHECK(dw < 2e-6);
}

TEST_CASE("cfd-multigrid: 3-level multigrid reaches 1e-7 in fewer work units than single grid" *
          doctest::test_suite("cfd-multigrid")) {
  // The coarse slab (96 x 12, growth 1.3) does not get to 1e-8 with the limiter frozen: single grid
  // stops at 4.4e-8 (round-off), so the drop here is 1e-7; the CI slab's 1e-8 is cfd-multigrid-long.
  const solver::FreeStream inf{.mach = 0.5, .alpha_deg = 1.25};
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const Run one = solve(m, inf, mg_settings(1, solver::MultigridCycle::v, 6000, 1e-7));
  const Run three = solve(m, inf, mg_settings(3, solver::MultigridCycle::w, 2000, 1e-7));
  MESSAGE(fmt::format("single grid: {} iterations, {:.0f} WU, {:.2f} s, CL {:.5f}", one.cycles, one.work_units,
                      one.seconds, one.forces.CL));
  MESSAGE(fmt::format("3-level W:   {} cycles, {:.0f} WU, {:.2f} s, CL {:.5f}; speed-up {:.2f} (time), {:.2f} (WU)",
                      three.cycles, three.work_units, three.seconds, three.forces.CL, one.seconds / three.seconds,
                      one.work_units / three.work_units));
  REQUIRE(one.drop <= 1e-7);
  REQUIRE(three.drop <= 1e-7);
  // Work units, not seconds: wall time depends on the load of the machine (timings are in
  // tools/bench-cfd and cfd/README.md). Measured 1.5x here; 1.3x leaves room for the freezing point.
  CHECK(three.work_units * 1.3 < one.work_units);
  CHECK(std::abs(three.forces.CL - one.forces.CL) < 1e-4);  // limiter frozen at different states
}

TEST_CASE("cfd-multigrid: a stopped and restarted multigrid run ends where an uninterrupted one ends" *
          doctest::test_suite("cfd-multigrid")) {
  const mesh::EdgeMesh& m = cfd_test::coarse_slab().mesh;
  const solver::Level level(m);
  const solver::FreeStream inf{.mach = 0.8, .alpha_deg = 1.25};
  solver::SteadySettings st = mg_settings(3, solver::MultigridCycle::w, 40, 1e-12);
  st.freeze_limiter_drop = 0.3;
  solver::SteadySolver whole(level, inf, {}, st);
  whole.initialise_free_stream();
  for (int k = 0; k < 40; ++k) whole.iterate();
  const auto file = std::filesystem::temp_directory_path() / "aerobif-test-cfd-mg-restart.bin";
  {
    solver::SteadySolver first(level, inf, {}, st);
    first.initialise_free_stream();
    for (int k = 0; k < 20; ++k) first.iterate();
    first.write_checkpoint(file);
  }
  solver::SteadySolver second(level, inf, {}, st);
  second.read_checkpoint(file);
  CHECK(second.iteration() == 20);
  for (int k = 0; k < 20; ++k) second.iterate();
  double diff = 0;
  for (int i = 0; i < m.n_nodes(); ++i)
    for (int c = 0; c < solver::n_vars; ++c) diff = std::max(diff, std::abs(second.state()[i][c] - whole.state()[i][c]));
  MESSAGE(fmt::format("max |w_restarted - w_uninterrupted| = {:.1e} (limiter frozen: {})", diff,
                      whole.workspace().limiter_frozen));
  CHECK(diff == 0.0);  // the cycle starts from the fine state alone
  CHECK(second.last_drop() == whole.last_drop());
}

namespace {
struct Exit {
  int code;
  std::string err;
};
Exit aerobif_cfd_mg(const std::string& args) {
  const auto err = std::filesystem::temp_directory_path() / "aerobif-test-cfd-mg-stderr.txt";
  const std::string cmd = fmt::format("\"{}\" cfd {} --quiet 2> \"{}\"", AEROBIF_CFD_BINARY, args, err.string());
  const int status = std::system(cmd.c_str());
  std::stringstream ss;
  ss << std::ifstream(err).rdbuf();
  return {WEXITSTATUS(status), ss.str()};
}
}  // namespace

TEST_CASE("cfd-multigrid: bad multigrid keys in a case file are one-line errors" * doctest::test_suite("cfd-multigrid")) {
  const auto file = std::filesystem::temp_directory_path() / "aerobif-test-cfd-mg.toml";
  std::ofstream(file) << "[cfd.mesh]\nsection = \"naca0012\"\npoints_around = 64\no_grid_cells = 8\nfirst_height = 8e-3\n"
                         "growth = 1.4\nfar_field_radius = 10\n[cfd.flow]\nmach = 0.5\n[cfd.solver]\nmax_iterations = 3\n";
  const auto out = std::filesystem::temp_directory_path() / "aerobif-test-cfd-mg-out";
  struct Bad {
    const char* set;
    const char* message;
  };
  for (const Bad& b : {Bad{"cfd.solver.multigrid_levels=5", "cfd.solver.multigrid_levels: must be in [1, 4]"},
                       Bad{"cfd.solver.multigrid_cycle=\\\"f\\\"", "cfd.solver.multigrid_cycle: unknown cycle"},
                       Bad{"cfd.solver.multigrid_pre_smoothing=-1", "cfd.solver.multigrid_pre_smoothing: must be in"},
                       Bad{"cfd.solver.multigrid_levels=3 --set cfd.solver.scheme=\\\"rk5\\\"",
                           "cfd.solver.multigrid_levels: only for scheme = \"lusgs\""}}) {
    const Exit r = aerobif_cfd_mg(fmt::format("\"{}\" --out \"{}\" --set {}", file.string(), out.string(), b.set));
    MESSAGE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(b.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  const Exit ok = aerobif_cfd_mg(fmt::format("\"{}\" --out \"{}\" --set cfd.solver.multigrid_levels=3 --set "
                                             "cfd.solver.multigrid_cycle=\\\"w\\\"",
                                             file.string(), out.string()));
  CHECK(ok.code == 3);  // 3 cycles: not converged, files written
  CHECK(std::filesystem::exists(out / "forces.json"));
}

// ---- CI-size measurements (skipped in the default suite; the numbers are in cfd/README.md) ----

TEST_CASE("cfd-multigrid-long: multigrid of 1 to 3 levels V and W reaches 1e-8 on the CI slab with the single-grid CL and 3-level W in 1.6x fewer work units" *
          doctest::test_suite("cfd-multigrid-long") * doctest::skip()) {
  const char* env = std::getenv("AEROBIF_MG_MACH");
  const double mach = env ? std::atof(env) : 0.5;
  const solver::FreeStream inf{.mach = mach, .alpha_deg = 1.25};
  const mesh::EdgeMesh& m = cfd_test::ci_slab().mesh;
  const int max_single = mach > 0.7 ? 8000 : 20000;
  struct Config {
    int levels;
    solver::MultigridCycle cycle;
  };
  double t1 = 0, wu1 = 0, cl1 = 0;
  for (const Config& c : {Config{1, solver::MultigridCycle::v}, Config{2, solver::MultigridCycle::v},
                          Config{2, solver::MultigridCycle::w}, Config{3, solver::MultigridCycle::v},
                          Config{3, solver::MultigridCycle::w}}) {
    const Run r = solve(m, inf, mg_settings(c.levels, c.cycle, c.levels == 1 ? max_single : 4000, 1e-8));
    if (c.levels == 1) t1 = r.seconds, wu1 = r.work_units, cl1 = r.forces.CL;
    MESSAGE(fmt::format("M {} {} level(s) {}: {} cycles, {:.0f} WU, {:.1f} s, drop {:.2e}, CL {:.5f} CD {:.5f}; "
                        "speed-up {:.2f} (time) {:.2f} (WU)",
                        mach, c.levels, c.cycle == solver::MultigridCycle::v ? "V" : "W", r.cycles, r.work_units,
                        r.seconds, r.drop, r.forces.CL, r.forces.CD, t1 / r.seconds, wu1 / r.work_units));
    if (env) continue;  // another Mach number (M 0.8 stalls above 1e-8): the table only
    // The claims of cfd/README.md "Multigrid" at M 0.5 (measured: 3 983 iterations single grid; 2 levels
    // 947 cycles, 1.15x in WU; 3 V 1.43x; 3 W 533 cycles, 1.70x; CL 0.17338 single, 0.17326-0.17327 multigrid).
    CAPTURE(c.levels);
    CAPTURE(c.cycle == solver::MultigridCycle::v ? "V" : "W");
    CHECK(r.drop <= 1e-8);  // every configuration reaches 1e-8
    CHECK(r.levels == c.levels);
    // The same discrete solution up to where the frozen limiter stops each (1e-4 apart in CL: 7e-4 relative).
    CHECK_REL(r.forces.CL, cl1, 1e-3);
    CHECK_REL(r.forces.CL, 0.1733, 1e-3);  // 0.17326-0.17338 measured, the same mesh's single grid
    if (c.levels > 1) CHECK(r.work_units < wu1);  // multigrid gets to 1e-8 in fewer work units
    // 3-level W: 1.70x in work units (the paper's 3 levels: 1.9x in residual); WU are counted, not timed,
    // so they do not scatter with the machine's load: 1.6 leaves room for a few percent of change in the cycles.
    if (c.levels == 3 && c.cycle == solver::MultigridCycle::w) CHECK(wu1 / r.work_units >= 1.6);
  }
}
