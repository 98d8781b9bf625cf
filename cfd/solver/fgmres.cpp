#include "cfd/solver/fgmres.hpp"

#include <cmath>

namespace cfd::solver {

double owned_dot(const Level& level, std::span<const Conserved> a, std::span<const Conserved> b) {
  double s = 0;
  for (int i = level.node_begin; i < level.node_end; ++i)
    for (int k = 0; k < n_vars; ++k) s += a[i][k] * b[i][k];
  return level.sum(s);
}

FgmresResult fgmres(const Level& level, std::span<const Conserved> b, std::span<Conserved> x, int max_iterations,
                    double tolerance, const NodeOperator& apply_a, const NodeOperator& apply_preconditioner,
                    FgmresWorkspace& ws) {
  const int n = int(b.size()), m = std::max(1, max_iterations);
  const int i0 = level.node_begin, i1 = level.node_end;
  for (int i = 0; i < n; ++i) x[i] = Conserved{0, 0, 0, 0, 0};
  FgmresResult out;
  const double beta = std::sqrt(owned_dot(level, b, b));
  if (!(beta > 0)) {
    out.relative_residual = 0;
    return out;
  }
  if (int(ws.v.size()) < m + 1) ws.v.resize(m + 1), ws.z.resize(m);
  for (auto& v : ws.v) v.resize(n);
  for (auto& z : ws.z) z.resize(n);
  // Hessenberg matrix column by column, reduced to triangular by Givens rotations as it grows.
  std::vector<std::vector<double>> h(m, std::vector<double>(m + 1, 0.0));
  std::vector<double> cs(m), sn(m), g(m + 1, 0.0);
  g[0] = beta;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n_vars; ++k) ws.v[0][i][k] = i >= i0 && i < i1 ? b[i][k] / beta : 0.0;
  int j = 0;
  for (; j < m; ++j) {
    apply_preconditioner(ws.v[j], ws.z[j]);
    std::vector<Conserved>& w = ws.v[j + 1];
    apply_a(ws.z[j], w);
    for (int i = 0; i < n; ++i)
      if (i < i0 || i >= i1) w[i] = Conserved{0, 0, 0, 0, 0};
    for (int l = 0; l <= j; ++l) {  // modified Gram–Schmidt
      const double hl = owned_dot(level, w, ws.v[l]);
      h[j][l] = hl;
      for (int i = i0; i < i1; ++i)
        for (int k = 0; k < n_vars; ++k) w[i][k] -= hl * ws.v[l][i][k];
    }
    const double hn = std::sqrt(owned_dot(level, w, w));
    h[j][j + 1] = hn;
    if (hn > 0)
      for (int i = i0; i < i1; ++i)
        for (int k = 0; k < n_vars; ++k) w[i][k] /= hn;
    for (int l = 0; l < j; ++l) {
      const double a = h[j][l], c = h[j][l + 1];
      h[j][l] = cs[l] * a + sn[l] * c;
      h[j][l + 1] = -sn[l] * a + cs[l] * c;
    }
    const double r = std::hypot(h[j][j], h[j][j + 1]);
    cs[j] = r > 0 ? h[j][j] / r : 1.0;
    sn[j] = r > 0 ? h[j][j + 1] / r : 0.0;
    h[j][j] = r;
    h[j][j + 1] = 0;
    g[j + 1] = -sn[j] * g[j];
    g[j] = cs[j] * g[j];
    out.iterations = j + 1;
    out.relative_residual = std::abs(g[j + 1]) / beta;
    if (out.relative_residual <= tolerance || !(hn > 0)) {
      ++j;
      break;
    }
  }
  // y = H^-1 g (upper triangular), x = Z y.
  std::vector<double> y(j, 0.0);
  for (int l = j - 1; l >= 0; --l) {
    double s = g[l];
    for (int c = l + 1; c < j; ++c) s -= h[c][l] * y[c];
    y[l] = h[l][l] != 0 ? s / h[l][l] : 0.0;
  }
  for (int l = 0; l < j; ++l)
    for (int i = i0; i < i1; ++i)
      for (int k = 0; k < n_vars; ++k) x[i][k] += y[l] * ws.z[l][i][k];
  return out;
}

}  // namespace cfd::solver
