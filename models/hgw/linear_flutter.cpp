// Linear flutter analysis of the HGW model: state-space V-sweep with mode tracking and the
// Theodorsen k-method (linear_flutter.hpp).
#include "models/hgw/linear_flutter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace models::hgw {

namespace {

using cd = std::complex<double>;

int index_of(const HgwModel& m, const char* name) {
  const int i = m.param_index(name);
  if (i < 0) throw std::invalid_argument(std::string("linear_flutter: model has no parameter ") + name);
  return i;
}

std::string dominant_field(const Participation& p) {
  if (p.share_phi >= p.share_v && p.share_phi >= p.share_w) return "phi";
  return p.share_v >= p.share_w ? "v" : "w";
}

/// Eigenvalues (and eigenvectors) at one point of a sweep, in a fixed order.
struct Spectrum {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd vectors;  ///< empty unless asked for
};

/// The n_q eigenvalues of J(V) with the largest imaginary parts (one of each conjugate pair).
Spectrum state_spectrum(const HgwModel& m, Eigen::VectorXd p, int iV, double V, const EquilibriumAt& eq,
                        bool vectors) {
  p[iV] = V;
  const Eigen::VectorXd x = eq(V);
  Eigen::MatrixXd J(m.dim(), m.dim());
  m.jacobian(x, p, J);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(J, vectors);
  std::vector<int> order(m.dim());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return es.eigenvalues()[a].imag() > es.eigenvalues()[b].imag(); });
  Spectrum s;
  s.lambda.resize(m.n_q());
  if (vectors) s.vectors.resize(m.dim(), m.n_q());
  for (int i = 0; i < m.n_q(); ++i) {
    s.lambda[i] = es.eigenvalues()[order[i]];
    if (vectors) s.vectors.col(i) = es.eigenvectors().col(order[i]);
  }
  return s;
}

/// k-method at one k: Z = (1 + ig)/ω² of each branch (and eigenvectors on the v, φ coordinates).
struct KProblem {
  const HgwModel& m;
  bool full;
  double rho, b, L, a;
  int nv, np, op;
  std::vector<int> idx;
  Eigen::MatrixXd Ms, Ks;

  KProblem(const HgwModel& model, const Eigen::VectorXd& p, bool full_theodorsen) : m(model), full(full_theodorsen) {
    rho = m.density(p);
    b = p[index_of(m, "b")];
    L = p[index_of(m, "L")];
    a = p[index_of(m, "x_ea")] / b - 1;
    nv = m.modes_v(), np = m.modes_phi(), op = nv + m.modes_w();
    const Eigen::MatrixXd M0 = m.structural_mass(p), K = m.stiffness(p);
    // Keep only v and φ (in-plane bending has no linear aerodynamic coupling at α0 = 0).
    for (int j = 0; j < nv; ++j) idx.push_back(j);
    for (int i = 0; i < np; ++i) idx.push_back(op + i);
    const int n = static_cast<int>(idx.size());
    if (n == 0) throw std::invalid_argument("k-method: needs at least one v or phi mode");
    Ms.resize(n, n), Ks.resize(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) Ms(r, c) = M0(idx[r], idx[c]), Ks(r, c) = K(idx[r], idx[c]);
  }
  int size() const { return static_cast<int>(idx.size()); }

  Spectrum eval(double k, bool vectors) const {
    const cd I(0, 1);
    const cd C = full ? theodorsen(k) : cd(1.0);
    const double pr = std::numbers::pi * rho * b * b;
    const auto& B = m.basis();
    // Lift (up) and nose-up moment per unit span, divided by ω², on (v, φ) at one station.
    const cd avv = pr * (1.0 - 2.0 * I * C / k);
    const cd avp = pr * (b * a + I * b / k + 2.0 * C / k * (b / k + I * b * (0.5 - a)));
    const cd apv = pr * (b * a - 2.0 * I * C / k * b * (a + 0.5));
    const cd app = pr * (-(I * b * b / k) * (0.5 - a) + b * b * (0.125 + a * a) +
                         2.0 * C / k * b * (a + 0.5) * (b / k + I * b * (0.5 - a)));
    const int n = size();
    Eigen::MatrixXcd A(n, n);
    A.topLeftCorner(nv, nv) = avv * L * B.XX.topLeftCorner(nv, nv);
    A.topRightCorner(nv, np) = avp * L * B.XP.topRows(nv);
    A.bottomLeftCorner(np, nv) = apv * L * B.XP.topRows(nv).transpose();
    A.bottomRightCorner(np, np) = app * L * B.PP;
    const Eigen::MatrixXcd G = Ks.cast<cd>().partialPivLu().solve(Ms.cast<cd>() + A);
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(G, vectors);
    Spectrum s{es.eigenvalues(), {}};
    if (vectors) {  // expand to all n_q modal coordinates (w = 0)
      s.vectors = Eigen::MatrixXcd::Zero(m.n_q(), n);
      for (int r = 0; r < n; ++r) s.vectors.row(idx[r]) = es.eigenvectors().row(r);
    }
    return s;
  }
};

double z_omega(cd Z) { return Z.real() > 0 ? 1.0 / std::sqrt(Z.real()) : NAN; }
double z_g(cd Z) { return Z.imag() / Z.real(); }

int nearest(const Eigen::VectorXcd& values, cd target) {
  int best = 0;
  for (int i = 1; i < values.size(); ++i)
    if (std::abs(values[i] - target) < std::abs(values[best] - target)) best = i;
  return best;
}

/// Tracks `points` spectra (already in sweep order): result[j][i] = eigenvalue index at point j
/// of mode i (mode i = index i at point 0).
std::vector<std::vector<int>> track(const std::vector<Spectrum>& s, const std::vector<double>& t) {
  const int n = static_cast<int>(s.front().lambda.size());
  std::vector<std::vector<int>> id(s.size(), std::vector<int>(n));
  std::iota(id[0].begin(), id[0].end(), 0);
  for (size_t j = 1; j < s.size(); ++j) {
    Eigen::VectorXcd pred(n);
    for (int i = 0; i < n; ++i) {
      const cd l1 = s[j - 1].lambda[id[j - 1][i]];
      if (j >= 2 && t[j - 1] != t[j - 2]) {
        const cd l0 = s[j - 2].lambda[id[j - 2][i]];
        pred[i] = l1 + (l1 - l0) * ((t[j] - t[j - 1]) / (t[j - 1] - t[j - 2]));
      } else {
        pred[i] = l1;
      }
    }
    id[j] = match_modes(pred, s[j].lambda);
  }
  return id;
}

/// Illinois (regula falsi) on f(t) = Re of the tracked eigenvalue, bracket [a, b] with f(a), f(b)
/// of opposite signs; `at(t, guess)` returns the eigenvalue of the tracked mode at t nearest guess.
template <class At, class F>
double illinois(double a, double b, cd la, cd lb, const At& at, const F& f, double rel_tol) {
  double fa = f(la), fb = f(lb);
  int side = 0;
  double c = a;
  for (int it = 0; it < 200; ++it) {
    c = (it < 100) ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const cd guess = la + (lb - la) * ((c - a) / (b - a));
    const cd lc = at(c, guess);
    const double fc = f(lc);
    if (fc == 0) return c;
    if ((fc < 0) == (fa < 0)) {
      a = c, fa = fc, la = lc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c, fb = fc, lb = lc;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
    if (std::abs(b - a) <= rel_tol * std::abs(c)) break;
  }
  return b - fb * (b - a) / (fb - fa);
}

void finish(Sweep& s) {
  std::sort(s.crossings.begin(), s.crossings.end(),
            [](const FlutterPoint& x, const FlutterPoint& y) { return x.V < y.V; });
  for (const auto& c : s.crossings)
    if (c.direction > 0) {
      s.flutter = c;
      break;
    }
}

}  // namespace

std::vector<double> linspace(double lo, double hi, int n) {
  if (n < 2) throw std::invalid_argument("linspace: need at least 2 points");
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  v.back() = hi;
  return v;
}

EquilibriumAt rest_state(const HgwModel& m) {
  const int n = m.dim();
  return [n](double) { return Eigen::VectorXd::Zero(n).eval(); };
}

EquilibriumAt newton_equilibria(const HgwModel& m, const Eigen::VectorXd& p) {
  auto solved = std::make_shared<std::map<double, Eigen::VectorXd>>();
  const int iV = index_of(m, "V");
  return [&m, p, iV, solved](double V) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.dim());
    double V0 = 0;
    if (!solved->empty()) {  // nearest solved speed
      auto it = solved->lower_bound(V);
      if (it == solved->end() || (it != solved->begin() && std::abs(std::prev(it)->first - V) < std::abs(it->first - V)))
        --it;
      V0 = it->first, x = it->second;
    }
    const int steps = (V0 == 0) ? 10 : std::max(1, static_cast<int>(std::ceil(std::abs(V - V0) / (0.1 * V))));
    Eigen::VectorXd pv = p, f(m.dim());
    Eigen::MatrixXd J(m.dim(), m.dim());
    for (int s = 1; s <= steps; ++s) {
      pv[iV] = V0 + (V - V0) * s / steps;
      for (int it = 0; it < 50; ++it) {
        m.rhs(x, pv, f);
        m.jacobian(x, pv, J);
        const Eigen::VectorXd dx = J.partialPivLu().solve(f);
        x -= dx;
        if (dx.norm() <= 1e-14 * (1.0 + x.norm())) break;
      }
    }
    m.rhs(x, pv, f);
    if (!(f.norm() < 1e-8 * (1.0 + x.norm())))
      throw std::runtime_error("linear_flutter: equilibrium Newton did not converge at V = " + std::to_string(V));
    (*solved)[V] = x;
    return x;
  };
}

std::vector<int> match_modes(const Eigen::VectorXcd& predicted, const Eigen::VectorXcd& next) {
  const int n = static_cast<int>(predicted.size());
  if (next.size() != n) throw std::invalid_argument("match_modes: sizes differ");
  std::vector<std::tuple<double, int, int>> pairs;
  pairs.reserve(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pairs.emplace_back(std::abs(predicted[i] - next[j]), i, j);
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> out(n, -1);
  std::vector<bool> used(n, false);
  for (const auto& [d, i, j] : pairs)
    if (out[i] < 0 && !used[j]) out[i] = j, used[j] = true;
  return out;
}

std::complex<double> theodorsen(double k) {
  const cd I(0, 1);
  const cd H1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  const cd H0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  return H1 / (H1 + I * H0);
}

Sweep state_space_sweep(const HgwModel& m, const Eigen::VectorXd& p, const std::vector<double>& speeds,
                        const EquilibriumAt& equilibrium, const SweepOptions& opt) {
  if (speeds.size() < 2) throw std::invalid_argument("state_space_sweep: need at least 2 speeds");
  for (size_t j = 0; j < speeds.size(); ++j)
    if (!(speeds[j] > 0) || (j > 0 && !(speeds[j] > speeds[j - 1])))
      throw std::invalid_argument("state_space_sweep: speeds must be > 0 and ascending");
  const int iV = index_of(m, "V"), b_idx = index_of(m, "b");
  const double b = p[b_idx];
  Sweep s;
  s.method = "state_space";
  s.abscissa = speeds;
  std::vector<Spectrum> spec;
  for (size_t j = 0; j < speeds.size(); ++j) spec.push_back(state_spectrum(m, p, iV, speeds[j], equilibrium, j == 0));
  // Mode 0 = lowest frequency at the first speed.
  {
    std::vector<int> order(m.n_q());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int x, int y) { return spec[0].lambda[x].imag() < spec[0].lambda[y].imag(); });
    Spectrum s0{Eigen::VectorXcd(m.n_q()), Eigen::MatrixXcd(m.dim(), m.n_q())};
    for (int i = 0; i < m.n_q(); ++i) s0.lambda[i] = spec[0].lambda[order[i]], s0.vectors.col(i) = spec[0].vectors.col(order[i]);
    spec[0] = s0;
  }
  const auto id = track(spec, speeds);
  const int n = m.n_q();
  s.modes.resize(n);
  for (int i = 0; i < n; ++i) {
    auto& md = s.modes[i];
    for (size_t j = 0; j < speeds.size(); ++j) {
      const cd l = spec[j].lambda[id[j][i]];
      md.lambda.push_back(l);
      md.V.push_back(speeds[j]);
      md.g.push_back(std::abs(l) > 0 ? 2 * l.real() / std::abs(l) : 0.0);
      md.omega.push_back(l.imag());
    }
    md.participation = m.participation(spec[0].vectors.col(i));
    md.dominant = dominant_field(md.participation);
  }
  auto at = [&](double V, cd guess) {
    const Spectrum sp = state_spectrum(m, p, iV, V, equilibrium, false);
    return sp.lambda[nearest(sp.lambda, guess)];
  };
  for (int i = 0; i < n; ++i) {
    const auto& md = s.modes[i];
    for (size_t j = 0; j + 1 < speeds.size(); ++j) {
      const double r0 = md.lambda[j].real(), r1 = md.lambda[j + 1].real();
      if (std::abs(md.g[j]) <= opt.neutral_g && std::abs(md.g[j + 1]) <= opt.neutral_g) continue;
      if ((r0 < 0) == (r1 < 0)) continue;
      FlutterPoint fp;
      fp.found = true;
      fp.mode = i;
      fp.direction = r1 > r0 ? +1 : -1;
      fp.V = illinois(speeds[j], speeds[j + 1], md.lambda[j], md.lambda[j + 1], at,
                      [](cd l) { return l.real(); }, opt.rel_tol);
      const cd guess = md.lambda[j] + (md.lambda[j + 1] - md.lambda[j]) *
                                          ((fp.V - speeds[j]) / (speeds[j + 1] - speeds[j]));
      const Spectrum sp = state_spectrum(m, p, iV, fp.V, equilibrium, true);
      const int c = nearest(sp.lambda, guess);
      fp.omega = std::abs(sp.lambda[c].imag());
      fp.k = fp.omega * b / fp.V;
      fp.eigenvector = sp.vectors.col(c);
      fp.participation = m.participation(fp.eigenvector);
      s.crossings.push_back(fp);
    }
  }
  finish(s);
  return s;
}

Sweep k_method_sweep(const HgwModel& m, const Eigen::VectorXd& p, const std::vector<double>& k_values,
                     bool full_theodorsen, const SweepOptions& opt) {
  if (k_values.size() < 2) throw std::invalid_argument("k_method_sweep: need at least 2 reduced frequencies");
  std::vector<double> ks = k_values;
  for (double k : ks)
    if (!(k > 0)) throw std::invalid_argument("k_method_sweep: reduced frequencies must be > 0");
  std::sort(ks.begin(), ks.end(), std::greater<>());
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
  const KProblem kp(m, p, full_theodorsen);
  const int n = kp.size();
  Sweep s;
  s.method = "k";
  s.abscissa = ks;
  std::vector<Spectrum> spec;
  for (size_t j = 0; j < ks.size(); ++j) spec.push_back(kp.eval(ks[j], j == 0));
  {  // mode 0 = lowest frequency (largest Re Z) at the largest k
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int x, int y) { return spec[0].lambda[x].real() > spec[0].lambda[y].real(); });
    Spectrum s0{Eigen::VectorXcd(n), Eigen::MatrixXcd(m.n_q(), n)};
    for (int i = 0; i < n; ++i) s0.lambda[i] = spec[0].lambda[order[i]], s0.vectors.col(i) = spec[0].vectors.col(order[i]);
    spec[0] = s0;
  }
  const auto id = track(spec, ks);
  s.modes.resize(n);
  for (int i = 0; i < n; ++i) {
    auto& md = s.modes[i];
    for (size_t j = 0; j < ks.size(); ++j) {
      const cd Z = spec[j].lambda[id[j][i]];
      const double w = z_omega(Z), g = z_g(Z);
      md.lambda.push_back(cd(0.5 * g * w, w));
      md.V.push_back(w * kp.b / ks[j]);
      md.g.push_back(g);
      md.omega.push_back(w);
    }
    md.participation = m.participation(spec[0].vectors.col(i));
    md.dominant = dominant_field(md.participation);
  }
  auto at = [&](double k, cd guess) {
    const Spectrum sp = kp.eval(k, false);
    return sp.lambda[nearest(sp.lambda, guess)];
  };
  for (int i = 0; i < n; ++i) {
    const auto& md = s.modes[i];
    for (size_t j = 0; j + 1 < ks.size(); ++j) {
      const double g0 = md.g[j], g1 = md.g[j + 1];
      if (!std::isfinite(g0) || !std::isfinite(g1) || !std::isfinite(md.omega[j]) || !std::isfinite(md.omega[j + 1]))
        continue;
      if (std::abs(g0) <= opt.neutral_g && std::abs(g1) <= opt.neutral_g) continue;
      if ((g0 < 0) == (g1 < 0)) continue;
      const cd Z0 = spec[j].lambda[id[j][i]], Z1 = spec[j + 1].lambda[id[j + 1][i]];
      FlutterPoint fp;
      fp.found = true;
      fp.mode = i;
      fp.direction = g1 > g0 ? +1 : -1;  // k decreases = V increases along the sweep
      fp.k = illinois(ks[j], ks[j + 1], Z0, Z1, at, [](cd Z) { return z_g(Z); }, opt.rel_tol);
      const cd guess = Z0 + (Z1 - Z0) * ((fp.k - ks[j]) / (ks[j + 1] - ks[j]));
      const Spectrum sp = kp.eval(fp.k, true);
      const int c = nearest(sp.lambda, guess);
      fp.omega = z_omega(sp.lambda[c]);
      fp.V = fp.omega * kp.b / fp.k;
      fp.eigenvector = sp.vectors.col(c);
      fp.participation = m.participation(fp.eigenvector);
      s.crossings.push_back(fp);
    }
  }
  finish(s);
  return s;
}

}  // namespace models::hgw
