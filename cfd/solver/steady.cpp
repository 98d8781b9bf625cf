#include "cfd/solver/steady.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace cfd::solver {

namespace {
constexpr char kMagic[] = "aerobif-cfd-checkpoint-2";
}

SteadySolver::SteadySolver(const Level& level, const FreeStream& inf, const ResidualOptions& residual,
                           const SteadySettings& settings)
    : level_(&level), inf_(inf), ropt_(residual), settings_(settings) {
  const int n = level.n_nodes();
  ws_.resize(n);
  w_.assign(n, inf.conserved());
  w0_ = r_ = rs_ = tmp_ = w_;
  const auto bv = level.mesh->boundary_vertices();
  for (std::size_t v = 0; v < bv.size(); ++v)
    if (level.vertex_kind[v] == BoundaryKind::symmetry && bv[v].node >= level.node_begin && bv[v].node < level.node_end)
      sym_vertices_.push_back(int(v));
}

void SteadySolver::initialise_free_stream() {
  std::fill(w_.begin(), w_.end(), inf_.conserved());
  iteration_ = 0;
  explicit_finish_ = false;
  first_ = 0;
  last_drop_ = 1;
  ws_.limiter_frozen = ws_.phi_valid = false;
}

void SteadySolver::smooth() {
  // Central implicit residual smoothing (Jameson): (1 + eps n_i) Rs_i - eps sum_j Rs_j = R_i, by
  // Jacobi sweeps. It widens the explicit stability region, so a larger CFL pays for the sweeps.
  const double eps = settings_.smoothing;
  const auto edges = level_->mesh->edges();
  std::copy(r_.begin(), r_.end(), rs_.begin());
  for (int sweep = 0; sweep < settings_.smoothing_sweeps; ++sweep) {
    level_->exchange(rs_);
    for (auto& t : tmp_) t = Conserved{0, 0, 0, 0, 0};
    for (const mesh::Edge& e : edges)
      for (int k = 0; k < n_vars; ++k) tmp_[e.n0][k] += rs_[e.n1][k], tmp_[e.n1][k] += rs_[e.n0][k];
    for (int i = level_->node_begin; i < level_->node_end; ++i) {
      const double d = 1.0 / (1.0 + eps * level_->n_neighbours[i]);
      for (int k = 0; k < n_vars; ++k) rs_[i][k] = (r_[i][k] + eps * tmp_[i][k]) * d;
    }
  }
}

void SteadySolver::apply_symmetry() {
  // The normal momentum is removed (pressure kept), so a symmetry plane stays exactly one.
  const auto& m = *level_->mesh;
  const auto bv = m.boundary_vertices();
  for (int v : sym_vertices_) {
    const mesh::Vec3 n = m.boundary_area(v).normalized();
    Conserved& w = w_[bv[v].node];
    const double mn = w[1] * n[0] + w[2] * n[1] + w[3] * n[2];
    w[4] -= 0.5 * mn * mn / w[0];
    for (int k = 0; k < 3; ++k) w[1 + k] -= mn * n[k];
  }
}

void SteadySolver::check_state(int stage) const {
  int bad = -1;
  for (int i = level_->node_begin; i < level_->node_end && bad < 0; ++i) {
    const Conserved& w = w_[i];
    if (!(w[0] > 0) || !(pressure(w) > 0) || !std::isfinite(w[4]) || !std::isfinite(w[1] + w[2] + w[3])) bad = i;
  }
  // Every rank learns of a divergence anywhere, so all stop together (none waits in an exchange).
  if (level_->max(bad >= 0 ? 1.0 : 0.0) == 0) return;
  if (bad < 0)
    throw DivergenceError(fmt::format("cfd solver: diverged at iteration {} (stage {}) on another rank",
                                      iteration_ + 1, stage + 1),
                          iteration_ + 1, -1);
  const Conserved& w = w_[bad];
  const mesh::Vec3& x = level_->mesh->coordinates()[bad];
  throw DivergenceError(
      fmt::format("cfd solver: diverged at iteration {} (stage {}): node {} at ({:.4g}, {:.4g}, {:.4g}) "
                  "has density {:.4g}, pressure {:.4g}",
                  iteration_ + 1, stage + 1, bad, x.x(), x.y(), x.z(), w[0], pressure(w)),
      iteration_ + 1, bad);
}

void SteadySolver::update_stage(double alpha, std::span<const Conserved> w0) {
  const std::vector<Conserved>& r = settings_.smoothing > 0 ? rs_ : r_;
  const double cfl = explicit_finish_ ? settings_.explicit_cfl : settings_.cfl;
  for (int i = level_->node_begin; i < level_->node_end; ++i) {
    const double f = alpha * cfl / lambda_[i];  // dt_i / V_i
    for (int k = 0; k < n_vars; ++k) w_[i][k] = w0[i][k] - f * r[i][k];
  }
}

void SteadySolver::lusgs_update() {
  // (D + L) D^-1 (D + U) dw = -R with the Jacobians split by their spectral radius, the
  // off-diagonal products as flux differences (no matrices): D_i = V_i / dt_i + omega/2 sum_j
  // lambda_ij, and the neighbour j contributes (F(w_j + dw_j) - F(w_j)) . s_ij / 2 - omega
  // lambda_ij dw_j / 2. Forward sweep over j < i, backward over j > i, in node order. A halo
  // node's dw stays 0, so across an MPI cut the sweeps are block Jacobi (the converged state
  // does not depend on it; the path to it does, slightly).
  const Level& L = *level_;
  const auto& m = *L.mesh;
  const auto edges = m.edges();
  const double omega = settings_.lusgs_omega;
  edge_lambda_.resize(edges.size());
  diag_.assign(w_.size(), 0.0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const int a = edges[e].n0, b = edges[e].n1;
    const mesh::Vec3& s = m.edge_area(int(e));
    const Primitive qa = ws_.q[a], qb = ws_.q[b];
    const double un = 0.5 * ((qa[1] + qb[1]) * s[0] + (qa[2] + qb[2]) * s[1] + (qa[3] + qb[3]) * s[2]);
    const double l = std::abs(un) + 0.5 * (sound_speed(qa) + sound_speed(qb)) * s.norm();
    edge_lambda_[e] = l;
    diag_[a] += 0.5 * omega * l, diag_[b] += 0.5 * omega * l;
  }
  for (int i = L.node_begin; i < L.node_end; ++i) diag_[i] += lambda_[i] / settings_.cfl;
  auto& dw = tmp_;
  auto neighbour = [&](int i, int k, Conserved& acc) {
    const int e = L.adj_edge[k], j = L.adj_node[k];
    const mesh::Vec3& se = m.edge_area(e);
    const double sg = edges[e].n0 == i ? 1.0 : -1.0;
    const double s[3] = {sg * se[0], sg * se[1], sg * se[2]};
    Conserved wj = w_[j];
    for (int c = 0; c < n_vars; ++c) wj[c] += dw[j][c];
    const Conserved f1 = euler_flux(to_primitive(wj), s), f0 = euler_flux(ws_.q[j], s);
    const double ol = omega * edge_lambda_[e];
    for (int c = 0; c < n_vars; ++c) acc[c] -= 0.5 * (f1[c] - f0[c] - ol * dw[j][c]);
  };
  for (auto& d : dw) d = Conserved{0, 0, 0, 0, 0};
  for (int i = L.node_begin; i < L.node_end; ++i) {
    Conserved acc;
    for (int c = 0; c < n_vars; ++c) acc[c] = -r_[i][c];
    for (int k = L.adj_begin[i]; k < L.adj_begin[i + 1]; ++k)
      if (L.adj_node[k] < i) neighbour(i, k, acc);
    for (int c = 0; c < n_vars; ++c) dw[i][c] = acc[c] / diag_[i];
  }
  for (int i = L.node_end - 1; i >= L.node_begin; --i) {
    Conserved acc{0, 0, 0, 0, 0};
    for (int k = L.adj_begin[i]; k < L.adj_begin[i + 1]; ++k)
      if (L.adj_node[k] > i) neighbour(i, k, acc);
    for (int c = 0; c < n_vars; ++c) dw[i][c] += acc[c] / diag_[i];
  }
  for (int i = L.node_begin; i < L.node_end; ++i)
    for (int c = 0; c < n_vars; ++c) w_[i][c] += dw[i][c];
}

IterationReport SteadySolver::iterate() {
  const auto& m = *level_->mesh;
  std::copy(w_.begin(), w_.end(), w0_.begin());
  spectral_radius(*level_, w_, lambda_);
  IterationReport rep;
  try {
    auto stage_residual = [&](int stage) {
      compute_residual(*level_, w_, inf_, ropt_, ws_, r_);
      if (settings_.smoothing > 0) smooth();
      if (stage == 0) {
        double sum = 0;
        int bad = -1;
        for (int i = level_->node_begin; i < level_->node_end; ++i) {
          const double x = r_[i][0] / m.volume(i);
          if (!std::isfinite(x) && bad < 0) bad = i;
          sum += x * x;
        }
        if (level_->max(bad >= 0 ? 1.0 : 0.0) > 0) {
          if (bad < 0)
            throw DivergenceError(fmt::format("cfd solver: diverged at iteration {}: residual is not finite on "
                                              "another rank", iteration_ + 1),
                                  iteration_ + 1, -1);
          const mesh::Vec3& x = m.coordinates()[bad];
          throw DivergenceError(fmt::format("cfd solver: diverged at iteration {}: residual is not finite at node {} "
                                            "at ({:.4g}, {:.4g}, {:.4g})",
                                            iteration_ + 1, bad, x.x(), x.y(), x.z()),
                                iteration_ + 1, bad);
        }
        rep.rho_l2 = std::sqrt(level_->sum(sum) / std::max(1.0, level_->sum(level_->node_end - level_->node_begin)));
      }
    };
    if (settings_.scheme == TimeScheme::lusgs && !explicit_finish_) {
      stage_residual(0);
      lusgs_update();
      apply_symmetry();
      check_state(0);
      level_->exchange(w_);
    } else if (settings_.scheme == TimeScheme::rk5 || explicit_finish_) {
      static constexpr double alpha[5] = {0.0695, 0.1602, 0.2898, 0.5060, 1.0};
      for (int s = 0; s < 5; ++s) {
        stage_residual(s);
        update_stage(alpha[s], w0_);
        apply_symmetry();
        check_state(s);
        level_->exchange(w_);
      }
    } else {
      // SSP RK3 (Shu & Osher 1988) written as convex combinations of forward Euler steps.
      static constexpr double c0[3] = {0.0, 0.75, 1.0 / 3.0};
      for (int s = 0; s < 3; ++s) {
        stage_residual(s);
        std::copy(w_.begin(), w_.end(), tmp_.begin());
        update_stage(1.0, tmp_);
        for (int i = level_->node_begin; i < level_->node_end; ++i)
          for (int k = 0; k < n_vars; ++k) w_[i][k] = c0[s] * w0_[i][k] + (1 - c0[s]) * w_[i][k];
        apply_symmetry();
        check_state(s);
        level_->exchange(w_);
      }
    }
  } catch (const DivergenceError&) {
    std::copy(w0_.begin(), w0_.end(), w_.begin());
    throw;
  }
  ++iteration_;
  if (iteration_ == 1 || first_ == 0) first_ = rep.rho_l2 > 0 ? rep.rho_l2 : 1e-300;
  rep.iteration = iteration_;
  rep.drop = rep.rho_l2 / first_;
  last_drop_ = rep.drop;
  if (settings_.freeze_limiter_drop > 0 && rep.drop < settings_.freeze_limiter_drop && ws_.phi_valid)
    ws_.limiter_frozen = true;
  rep.limiter_frozen = ws_.limiter_frozen;
  if (settings_.scheme == TimeScheme::lusgs && settings_.explicit_finish_drop > 0 && rep.drop < settings_.explicit_finish_drop)
    explicit_finish_ = true;
  return rep;
}

void SteadySolver::write_checkpoint(const std::filesystem::path& file) const {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw CheckpointError(fmt::format("cfd solver: {}: cannot write the checkpoint", file.string()));
    const std::int64_t head[6] = {std::int64_t(w_.size()), iteration_, ws_.limiter_frozen, ws_.phi_valid, n_vars,
                                  explicit_finish_};
    const double values[4] = {first_, last_drop_, inf_.mach, inf_.alpha_deg};
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(head), sizeof head);
    out.write(reinterpret_cast<const char*>(values), sizeof values);
    out.write(reinterpret_cast<const char*>(w_.data()), std::streamsize(w_.size() * sizeof(Conserved)));
    out.write(reinterpret_cast<const char*>(ws_.phi.data()), std::streamsize(ws_.phi.size() * sizeof(Primitive)));
    if (!out) throw CheckpointError(fmt::format("cfd solver: {}: write failed", file.string()));
  }
  std::filesystem::rename(tmp, file);  // a reader never sees half a checkpoint
}

void SteadySolver::read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot open the checkpoint", file.string()));
  char magic[sizeof kMagic] = {};
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw CheckpointError(fmt::format("{}: not an aerobif cfd checkpoint", file.string()));
  std::int64_t head[6];
  double values[4];
  in.read(reinterpret_cast<char*>(head), sizeof head);
  in.read(reinterpret_cast<char*>(values), sizeof values);
  if (!in || head[4] != n_vars)
    throw CheckpointError(fmt::format("{}: truncated checkpoint header", file.string()));
  if (head[0] != std::int64_t(w_.size()))
    throw CheckpointError(fmt::format("{}: checkpoint has {} nodes, the mesh has {}", file.string(), head[0], w_.size()));
  std::vector<Conserved> w(w_.size());
  std::vector<Primitive> phi(w_.size());
  in.read(reinterpret_cast<char*>(w.data()), std::streamsize(w.size() * sizeof(Conserved)));
  in.read(reinterpret_cast<char*>(phi.data()), std::streamsize(phi.size() * sizeof(Primitive)));
  if (!in) throw CheckpointError(fmt::format("{}: truncated checkpoint", file.string()));
  w_ = std::move(w);
  ws_.phi = std::move(phi);
  iteration_ = int(head[1]);
  ws_.limiter_frozen = head[2] != 0;
  ws_.phi_valid = head[3] != 0;
  explicit_finish_ = head[5] != 0;
  first_ = values[0];
  last_drop_ = values[1];
}

}  // namespace cfd::solver
