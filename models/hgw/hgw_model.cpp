#include "models/hgw/hgw_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "models/hgw/structure.hpp"

namespace models::hgw {

namespace {
void require(bool ok, const std::string& option, const std::string& reason) {
  if (!ok) throw std::invalid_argument("model.options." + option + ": " + reason);
}
}  // namespace

HgwModel::HgwModel(const Options& o) : options_(o) {
  (void)preset_parameters(o.preset);  // throws model.options.preset: ...
  require(o.modes_v >= 0, "modes_v", "must be >= 0");
  require(o.modes_w >= 0, "modes_w", "must be >= 0");
  require(o.modes_phi >= 0, "modes_phi", "must be >= 0");
  require(o.modes_v <= 40, "modes_v", "must be <= 40");
  require(o.modes_w <= 40, "modes_w", "must be <= 40");
  require(o.modes_phi <= 40, "modes_phi", "must be <= 40");
  require(o.modes_v + o.modes_w + o.modes_phi >= 1, "modes_v", "at least one mode is needed in total");
  const int max_modes = std::max({o.modes_v, o.modes_w, o.modes_phi});
  require(o.quadrature_points > max_modes && o.quadrature_points <= 2000, "quadrature_points",
          "must exceed the largest mode count (" + std::to_string(max_modes) + ") and be <= 2000");
  if (o.aero == "quasi_steady_theodorsen")
    aero_ = AeroVariant::quasi_steady_theodorsen;
  else if (o.aero == "relative_wind")
    aero_ = AeroVariant::relative_wind;
  else if (o.aero == "qs0")
    aero_ = AeroVariant::qs0;
  else
    require(false, "aero", "must be \"quasi_steady_theodorsen\", \"relative_wind\" or \"qs0\", got \"" +
                               o.aero + "\"");
  require(o.atmosphere == "fixed" || o.atmosphere == "isa", "atmosphere",
          "must be \"fixed\" or \"isa\", got \"" + o.atmosphere + "\"");

  basis_ = make_modal_basis(o.modes_v, o.modes_w, o.modes_phi, o.quadrature_points);
  nq_ = o.modes_v + o.modes_w + o.modes_phi;
  for (int pass = 0; pass < 2; ++pass) {
    const std::string pre = pass == 0 ? "q_" : "dq_";
    const std::string lin = pass == 0 ? "m" : "m/s", ang = pass == 0 ? "rad" : "rad/s";
    auto add = [&](const char* field, int count, const std::string& unit) {
      for (int i = 1; i <= count; ++i) {
        state_names_.push_back(pre + field + std::to_string(i));
        state_units_.push_back(unit);
      }
    };
    add("v", o.modes_v, lin);
    add("w", o.modes_w, lin);
    add("phi", o.modes_phi, ang);
  }
}

const std::vector<std::string>& HgwModel::param_names() const { return parameter_names(); }
const std::vector<std::string>& HgwModel::param_units() const { return parameter_units(); }

int HgwModel::param_index(std::string_view name) const {
  const auto& n = parameter_names();
  for (int i = 0; i < static_cast<int>(n.size()); ++i)
    if (n[i] == name) return i;
  return -1;
}

Eigen::VectorXd HgwModel::default_params() const { return preset_parameters(options_.preset); }

std::string HgwModel::check_params(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  return check_parameters(p, options_.trim, options_.atmosphere == "isa");
}

const std::vector<std::string>& HgwModel::state_names() const { return state_names_; }
const std::vector<std::string>& HgwModel::state_units() const { return state_units_; }
const std::vector<std::string>& HgwModel::monitor_names() const {
  static const std::vector<std::string> names{"v_mid", "v_tip", "w_tip", "phi_tip_deg"};
  return names;
}
const std::vector<std::string>& HgwModel::monitor_units() const {
  static const std::vector<std::string> units{"m", "m", "m", "deg"};
  return units;
}

void HgwModel::monitors(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>&,
                        Eigen::Ref<Eigen::VectorXd> out) const {
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi;
  double vm = 0, vt = 0, wt = 0, pt = 0;
  for (int j = 0; j < nv; ++j) {
    vm += basis_.X_mid[j] * x[j];
    vt += basis_.X_tip[j] * x[j];
  }
  for (int j = 0; j < nw; ++j) wt += basis_.X_tip[j] * x[nv + j];
  for (int i = 0; i < np; ++i) pt += basis_.P_tip[i] * x[nv + nw + i];
  out[0] = vm;
  out[1] = vt;
  out[2] = wt;
  out[3] = pt * 180.0 / std::numbers::pi;
}

// ---- parameter-dependent constants ----------------------------------------------------------

void HgwModel::fill_structural_mass(const Resolved& R, Eigen::MatrixXd& M) const {
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, ow = nv, op = nv + nw;
  M.setZero(nq_, nq_);
  const double L = R.L;
  M.block(0, 0, nv, nv) = R.m * L * basis_.XX.topLeftCorner(nv, nv) + (R.I_zeta / L) * basis_.XsXs.topLeftCorner(nv, nv);
  M.block(ow, ow, nw, nw) = R.m * L * basis_.XX.topLeftCorner(nw, nw) + (R.I_eta / L) * basis_.XsXs.topLeftCorner(nw, nw);
  M.block(0, op, nv, np) = -R.m * R.e * L * basis_.XP.topRows(nv);
  M.block(op, 0, np, nv) = M.block(0, op, nv, np).transpose();
  M.block(op, op, np, np) = R.I_xi * L * basis_.PP;
}

void HgwModel::fill_added_mass(const Resolved& R, Eigen::MatrixXd& M) const {
  M.setZero(nq_, nq_);
  if (aero_ != AeroVariant::quasi_steady_theodorsen || R.rho == 0.0) return;
  // πρb²[[1, ba], [ba, b²(⅛ + a²)]] in (v, φ), projected on the modes.
  const int nv = basis_.nv, np = basis_.nphi, op = basis_.nv + basis_.nw;
  const double c = std::numbers::pi * R.rho * R.b * R.b * R.L;
  M.block(0, 0, nv, nv) = c * basis_.XX.topLeftCorner(nv, nv);
  M.block(0, op, nv, np) = c * R.b * R.a * basis_.XP.topRows(nv);
  M.block(op, 0, np, nv) = M.block(0, op, nv, np).transpose();
  M.block(op, op, np, np) = c * R.b * R.b * (0.125 + R.a * R.a) * basis_.PP;
}

LinearModes HgwModel::modes_of(const Resolved& R) const {
  Eigen::MatrixXd M0, K;
  fill_structural_mass(R, M0);
  K = Eigen::MatrixXd::Zero(nq_, nq_);
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, ow = nv, op = nv + nw;
  const double L = R.L, L3 = L * L * L;
  K.block(0, 0, nv, nv) = (R.D_zeta / L3) * basis_.XssXss.topLeftCorner(nv, nv);
  K.block(ow, ow, nw, nw) = (R.D_eta / L3) * basis_.XssXss.topLeftCorner(nw, nw);
  K.block(op, op, np, np) = (R.D_xi / L) * basis_.PsPs;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M0);
  if (es.info() != Eigen::Success) throw std::runtime_error("hgw: in-vacuo eigenproblem failed");
  LinearModes m;
  m.omega = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  m.shapes = es.eigenvectors();  // Eigen normalises to Φᵀ M₀ Φ = I
  return m;
}

const ParamCache& HgwModel::cache(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  if (cache_valid_ && cache_.p.size() == p.size() && cache_.p == p) return cache_;
  if (p.size() != kNumParams)
    throw std::invalid_argument("hgw: parameter vector has " + std::to_string(p.size()) + " entries, expected " +
                                std::to_string(kNumParams));
  cache_valid_ = false;
  cache_.p = p;
  cache_.R = resolve(p, options_.trim, options_.atmosphere == "isa");
  // The structural mass and the damping matrix (an eigen-decomposition) do not depend on the
  // flight condition: keep them while only V, α0, ρ, … change — which is every Newton iteration
  // of a continuation in V, and every finite-difference step in V.
  Eigen::VectorXd key = p;
  for (int i : {kV, kAlpha0Deg, kRho, kAltitude, kCLa, kAlphaSDeg, kCD0, kCD2, kWEff}) key[i] = 0.0;
  const bool structure_known = structure_valid_ && structure_key_ == key;
  Eigen::MatrixXd Ma;
  if (!structure_known) fill_structural_mass(cache_.R, structure_mass_);
  cache_.M_lin = structure_mass_;
  fill_added_mass(cache_.R, Ma);
  cache_.M_lin += Ma;
  cache_.damped = cache_.R.zeta > 0.0;
  if (structure_known) {
    // cache_.C still holds the damping of this structure
  } else if (cache_.damped) {
    // C = M₀ Φ diag(2ζω) Φᵀ M₀ with the in-vacuo (structural) M₀: in the modal coordinates of the
    // undamped structure this is exactly diag(2ζω_k), the usual meaning of "modal damping ζ".
    const LinearModes lm = modes_of(cache_.R);
    Eigen::MatrixXd M0;
    fill_structural_mass(cache_.R, M0);
    const Eigen::MatrixXd MPhi = M0 * lm.shapes;
    cache_.C = MPhi * (2.0 * cache_.R.zeta * lm.omega).asDiagonal() * MPhi.transpose();
  } else {
    cache_.C.setZero(nq_, nq_);
  }
  structure_key_ = key;
  structure_valid_ = true;
  cache_valid_ = true;
  return cache_;
}

template <class S>
Workspace<S>& HgwModel::workspace() const {
  return std::get<Workspace<S>>(workspaces_);
}

// ---- evaluation ------------------------------------------------------------------------------

void HgwModel::rhs(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                   Eigen::Ref<Eigen::VectorXd> f) const {
  const ParamCache& pc = cache(p);
  // f must not alias x (q̈ is written into f's tail while x is read).
  accelerations(basis_, aero_, pc, x.data(), x.data() + nq_, workspace<double>(), f.data() + nq_);
  f.head(nq_) = x.tail(nq_);
}

void HgwModel::jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& p,
                        Eigen::Ref<Eigen::MatrixXd> J) const {
  const ParamCache& pc = cache(p);
  const int n = nq_, N = 2 * n;
  J.topRows(n).setZero();
  J.topRightCorner(n, n).setIdentity();
  dual_x_.resize(N);
  dual_out_.resize(n);
  Workspace<DualJ>& ws = workspace<DualJ>();
  for (int c0 = 0; c0 < N; c0 += kDualWidth) {
    for (int i = 0; i < N; ++i) {
      dual_x_[i] = DualJ(x[i]);
      const int k = i - c0;
      if (k >= 0 && k < kDualWidth) dual_x_[i].d[k] = 1.0;
    }
    accelerations(basis_, aero_, pc, dual_x_.data(), dual_x_.data() + n, ws, dual_out_.data());
    const int width = std::min(kDualWidth, N - c0);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < width; ++k) J(n + i, c0 + k) = dual_out_[i].d[k];
  }
}

template <int N>
void HgwModel::taylor_direction(const Eigen::Ref<const Eigen::VectorXd>& x, const ParamCache& pc,
                                const Eigen::VectorXd& d, Eigen::VectorXd& coeff) const {
  // coeff = c_N of f(x + t d): the top half (q̇ + t d_q̇) has no coefficient of order ≥ 2.
  const int n = nq_;
  std::vector<Taylor<N>> tx(2 * n), tq(n);
  for (int i = 0; i < 2 * n; ++i) tx[i] = Taylor<N>::variable(x[i], d[i]);
  accelerations(basis_, aero_, pc, tx.data(), tx.data() + n, workspace<Taylor<N>>(), tq.data());
  coeff.setZero(2 * n);
  for (int i = 0; i < n; ++i) coeff[n + i] = tq[i].c[N];
}

void HgwModel::second_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& a,
                                 const Eigen::Ref<const Eigen::VectorXd>& b,
                                 Eigen::Ref<Eigen::VectorXd> out) const {
  const ParamCache& pc = cache(p);
  Eigen::VectorXd cp, cm;
  taylor_direction<2>(x, pc, a + b, cp);
  taylor_direction<2>(x, pc, a - b, cm);
  out = 0.5 * (cp - cm);  // (D²[a+b] − D²[a−b])/4 with D² = 2 c₂
}

void HgwModel::third_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& p,
                                const Eigen::Ref<const Eigen::VectorXd>& a,
                                const Eigen::Ref<const Eigen::VectorXd>& b,
                                const Eigen::Ref<const Eigen::VectorXd>& c,
                                Eigen::Ref<Eigen::VectorXd> out) const {
  const ParamCache& pc = cache(p);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(2 * nq_), t;
  for (int s : {1, -1})
    for (int u : {1, -1}) {
      taylor_direction<3>(x, pc, a + s * b + u * c, t);
      acc += (s * u) * t;
    }
  out = 0.25 * acc;  // (1/24) Σ s t D³ with D³ = 6 c₃
}

// ---- linear analysis and diagnostics ---------------------------------------------------------

Eigen::MatrixXd HgwModel::structural_mass(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  Eigen::MatrixXd M;
  fill_structural_mass(cache(p).R, M);
  return M;
}

Eigen::MatrixXd HgwModel::added_mass(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  Eigen::MatrixXd M;
  fill_added_mass(cache(p).R, M);
  return M;
}

Eigen::MatrixXd HgwModel::mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& p) const {
  // The same terms as the assembly in equations.hpp (M depends on q only), written out in double.
  const ParamCache& pc = cache(p);
  const Resolved& R = pc.R;
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, nb = basis_.nb, op = nv + nw;
  Eigen::MatrixXd M = pc.M_lin;
  const double L = R.L, iL = 1.0 / L;
  std::vector<double> a(nv + nw);
  for (int g = 0; g < basis_.ng; ++g) {
    const double W = basis_.w[g] * L;
    const double* Xs = &basis_.Xs[g * nb];
    const double* P = &basis_.P[g * np];
    const double* A = &basis_.A[g * nb * nb];
    double w1 = 0;
    for (int j = 0; j < nw; ++j) w1 += Xs[j] * x[nv + j];
    w1 *= iL;
    // g = ∂ω/∂q̇: X_j′w′ on v, Φ_i on φ (the φφ part is constant, already in M_lin).
    for (int j = 0; j < nv; ++j) {
      for (int k = 0; k < nv; ++k) M(j, k) += R.I_xi * W * Xs[j] * Xs[k] * iL * iL * w1 * w1;
      for (int i = 0; i < np; ++i) {
        const double t = R.I_xi * W * Xs[j] * iL * w1 * P[i];
        M(j, op + i) += t;
        M(op + i, j) += t;
      }
    }
    for (int k = 0; k < nv; ++k) {
      a[k] = 0;
      for (int j = 0; j < nv; ++j) a[k] += A[j * nb + k] * x[j] * iL;
    }
    for (int k = 0; k < nw; ++k) {
      a[nv + k] = 0;
      for (int j = 0; j < nw; ++j) a[nv + k] += A[j * nb + k] * x[nv + j] * iL;
    }
    for (int k = 0; k < nv + nw; ++k)
      for (int l = 0; l < nv + nw; ++l) M(k, l) += R.m * W * a[k] * a[l];
  }
  return M;
}

Eigen::MatrixXd HgwModel::stiffness(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const Resolved& R = cache(p).R;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nq_, nq_);
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, ow = nv, op = nv + nw;
  const double L = R.L, L3 = L * L * L;
  K.block(0, 0, nv, nv) = (R.D_zeta / L3) * basis_.XssXss.topLeftCorner(nv, nv);
  K.block(ow, ow, nw, nw) = (R.D_eta / L3) * basis_.XssXss.topLeftCorner(nw, nw);
  K.block(op, op, np, np) = (R.D_xi / L) * basis_.PsPs;
  return K;
}

Eigen::MatrixXd HgwModel::damping_matrix(const Eigen::Ref<const Eigen::VectorXd>& p) const { return cache(p).C; }

LinearModes HgwModel::in_vacuo_modes(const Eigen::Ref<const Eigen::VectorXd>& p) const {
  return modes_of(cache(p).R);
}

Participation HgwModel::participation(const Eigen::Ref<const Eigen::VectorXcd>& e) const {
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi;
  Participation r;
  r.v = e.segment(0, nv).norm();
  r.w = e.segment(nv, nw).norm();
  r.phi = e.segment(nv + nw, np).norm();
  const double s = r.v * r.v + r.w * r.w + r.phi * r.phi;
  if (s > 0) {
    r.share_v = r.v * r.v / s;
    r.share_w = r.w * r.w / s;
    r.share_phi = r.phi * r.phi / s;
  }
  return r;
}

double HgwModel::kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const Resolved& R = cache(p).R;
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, nb = basis_.nb, n = nq_;
  const double L = R.L, iL = 1.0 / L;
  const double* q = x.data();
  const double* qd = x.data() + n;
  double T = 0;
  for (int g = 0; g < basis_.ng; ++g) {
    const double *X = &basis_.X[g * nb], *Xs = &basis_.Xs[g * nb], *P = &basis_.P[g * np];
    const double* A = &basis_.A[g * nb * nb];
    double vd = 0, vd1 = 0, wd = 0, wd1 = 0, w1 = 0, phd = 0, ud = 0;
    for (int j = 0; j < nv; ++j) vd += X[j] * qd[j], vd1 += Xs[j] * qd[j] * iL;
    for (int j = 0; j < nw; ++j) wd += X[j] * qd[nv + j], wd1 += Xs[j] * qd[nv + j] * iL, w1 += Xs[j] * q[nv + j] * iL;
    for (int i = 0; i < np; ++i) phd += P[i] * qd[nv + nw + i];
    // u̇(s) = −∫₀ˢ (v′v̇′ + w′ẇ′) dσ = −Σ_jk q_j q̇_k A_jk(s).
    for (int j = 0; j < nv; ++j)
      for (int k = 0; k < nv; ++k) ud -= q[j] * qd[k] * A[j * nb + k] * iL;
    for (int j = 0; j < nw; ++j)
      for (int k = 0; k < nw; ++k) ud -= q[nv + j] * qd[nv + k] * A[j * nb + k] * iL;
    const double om = phd + vd1 * w1;
    const double t = 0.5 * R.m * (vd * vd + wd * wd) - R.m * R.e * vd * phd + 0.5 * R.I_zeta * vd1 * vd1 +
                     0.5 * R.I_eta * wd1 * wd1 + 0.5 * R.I_xi * om * om + 0.5 * R.m * ud * ud;
    T += basis_.w[g] * L * t;
  }
  return T;
}

double HgwModel::strain_energy(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const Resolved& R = cache(p).R;
  const int nv = basis_.nv, nw = basis_.nw, np = basis_.nphi, nb = basis_.nb;
  const double L = R.L, iL = 1.0 / L;
  double U = 0;
  for (int g = 0; g < basis_.ng; ++g) {
    const double *Xs = &basis_.Xs[g * nb], *Xss = &basis_.Xss[g * nb];
    const double *P = &basis_.P[g * np], *Ps = &basis_.Ps[g * np];
    double v1 = 0, v2 = 0, w1 = 0, w2 = 0, ph = 0, ph1 = 0;
    for (int j = 0; j < nv; ++j) v1 += Xs[j] * x[j] * iL, v2 += Xss[j] * x[j] * iL * iL;
    for (int j = 0; j < nw; ++j) w1 += Xs[j] * x[nv + j] * iL, w2 += Xss[j] * x[nv + j] * iL * iL;
    for (int i = 0; i < np; ++i) ph += P[i] * x[nv + nw + i], ph1 += Ps[i] * x[nv + nw + i] * iL;
    U += basis_.w[g] * L * strain_density(R.D_zeta, R.D_eta, R.D_xi, v1, v2, w1, w2, ph, ph1);
  }
  return U;
}

double HgwModel::density(const Eigen::Ref<const Eigen::VectorXd>& p) const { return cache(p).R.rho; }
double HgwModel::alpha0_rad(const Eigen::Ref<const Eigen::VectorXd>& p) const { return cache(p).R.alpha0; }

}  // namespace models::hgw
