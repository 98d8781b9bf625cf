#include "cont/codim2/curve_problems.hpp"

#include <Eigen/LU>
#include <limits>

#include "cont/lyapunov.hpp"
#include "cont/spectrum.hpp"

namespace cont {

namespace {

/// Counts and the nearest-to-the-axis real part among eigenvalues of one kind (real or complex)
/// outside `skip`: a test that fires when an eigenvalue of that kind crosses the imaginary axis.
struct AxisCrossing {
  int n_right = 0;
  double nearest_real_part = 1.0;  ///< +1 when there is no eigenvalue of that kind
};

AxisCrossing axis_crossing(const CVec& values, const std::vector<bool>& skip, bool complex_kind,
                           double scale, const SpectrumTolerances& tol) {
  AxisCrossing a;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < values.size(); ++i) {
    if (skip[i]) continue;
    const bool is_complex = std::abs(values[i].imag()) > tol.imag * scale;
    if (is_complex != complex_kind) continue;
    const double re = values[i].real();
    a.n_right += re > tol.real * scale;
    if (std::abs(re) < best) {
      best = std::abs(re);
      a.nearest_real_part = re;
    }
  }
  return a;
}

/// ZH defect: the smallest |λ| among eigenvalues outside `skip`, relative to `scale` (a real
/// eigenvalue at 0; a complex pair with Re = 0 but ω ≠ 0 does not meet it).
double zero_eigenvalue_defect(const CVec& values, const std::vector<bool>& skip, double scale) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < values.size(); ++i)
    if (!skip[i]) best = std::min(best, std::abs(values[i]));
  return best / scale;
}

/// HH defect (and ZH on a fold curve): the smallest |Re λ| among complex eigenvalues outside
/// `skip`, relative to `scale`; +∞ when there is none (a real pair does not meet it).
double imaginary_pair_defect(const CVec& values, const std::vector<bool>& skip, double scale,
                             const SpectrumTolerances& tol) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < values.size(); ++i)
    if (!skip[i] && std::abs(values[i].imag()) > tol.imag * scale)
      best = std::min(best, std::abs(values[i].real()));
  return best / scale;
}

CurveTest counted_test(PointType type, const AxisCrossing& a, double defect) {
  CurveTest t{type, a.nearest_real_part, a.n_right, true};
  t.defect = defect;
  return t;
}

int count_right(const CVec& values, const std::vector<bool>& skip, double scale,
                const SpectrumTolerances& tol) {
  int k = 0;
  for (int i = 0; i < values.size(); ++i) k += !skip[i] && values[i].real() > tol.real * scale;
  return k;
}

/// Newton on G(z) = 0 with the entry `pinned` of z held fixed (square system).
bool newton_pinned(const CurveProblem& P, Vec& z, int pinned, double tol, int max_iterations) {
  const int N = P.size();
  Vec G;
  Mat Gz;
  for (int it = 0; it < max_iterations; ++it) {
    P.residual(z, G);
    P.jacobian(z, Gz);
    Mat M(N, N);
    M.topRows(N - 1) = Gz;
    M.row(N - 1).setZero();
    M(N - 1, pinned) = 1.0;
    Vec rhs(N);
    rhs.head(N - 1) = -G;
    rhs[N - 1] = 0.0;
    const Vec dz = Eigen::PartialPivLU<Mat>(M).solve(rhs);
    if (!dz.allFinite()) return false;
    z += dz;
    if (dz.lpNorm<Eigen::Infinity>() <= tol * std::max(1.0, z.lpNorm<Eigen::Infinity>())) return true;
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------- Hopf curves

HopfCurveProblem::HopfCurveProblem(std::shared_ptr<const System> sys, const Vec& params, int pa,
                                   int pb, bool with_l1, SpectrumTolerances tol)
    : hs_(std::move(sys), params, {pa, pb}), with_l1_(with_l1), tol_(tol) {}

Vec HopfCurveProblem::make_start(const Vec& u, double pa_value, double pb_value, double omega,
                                 const CVec& q) {
  return hs_.make_unknowns(u, Vec{{pa_value, pb_value}}, omega, q);
}

bool HopfCurveProblem::correct_at_fixed_pb(Vec& z, double tol, int max_iterations) const {
  return newton_pinned(*this, z, size() - 1, tol, max_iterations);
}

std::pair<double, double> HopfCurveProblem::parameters(const Vec& z) const {
  return {hs_.free_value(z, 0), hs_.free_value(z, 1)};
}

CurvePointData HopfCurveProblem::evaluate(const Vec& z) const {
  CurvePointData d;
  const int n = hs_.n();
  const Vec p = hs_.params_at(z);
  Mat A(n, n);
  hs_.system().jacobian(z.head(n), p, A);
  const Spectrum spec = compute_spectrum(A);
  d.eigenvalues = spec.values;
  d.kappa = hs_.kappa(z);
  d.omega = std::sqrt(std::max(d.kappa, 0.0));
  // The critical pair: the two eigenvalues nearest ±iω (±√κ when κ < 0, past BT).
  std::vector<bool> skip(n, false);
  const Complex target = d.kappa >= 0 ? Complex(0.0, d.omega) : Complex(std::sqrt(-d.kappa), 0.0);
  for (const Complex t : {target, d.kappa >= 0 ? std::conj(target) : -target}) {
    int best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      if (!skip[i] && std::abs(spec.values[i] - t) < dist) dist = std::abs(spec.values[i] - t), best = i;
    if (best >= 0) skip[best] = true;
  }
  d.n_unstable_other = count_right(spec.values, skip, spec.scale, tol_);

  CurveTest bt{PointType::BT, d.kappa};
  bt.terminal = true;
  d.tests.push_back(bt);
  if (with_l1_ && d.kappa > 0) {
    d.l1 = first_lyapunov_coefficient(hs_.system(), z.head(n), p, d.omega, hs_.eigenvector(z)).l1;
    d.tests.push_back(CurveTest{PointType::GH, d.l1});
  }
  const AxisCrossing zh = axis_crossing(spec.values, skip, false, spec.scale, tol_);
  d.tests.push_back(counted_test(PointType::ZH, zh, zero_eigenvalue_defect(spec.values, skip, spec.scale)));
  const AxisCrossing hh = axis_crossing(spec.values, skip, true, spec.scale, tol_);
  d.tests.push_back(counted_test(PointType::HH, hh, imaginary_pair_defect(spec.values, skip, spec.scale, tol_)));
  return d;
}

// ---------------------------------------------------------------- fold curves

FoldCurveProblem::FoldCurveProblem(std::shared_ptr<const System> sys, const Vec& params, int pa,
                                   int pb, SpectrumTolerances tol)
    : fs_(std::move(sys), params, {pa, pb}), tol_(tol) {}

Vec FoldCurveProblem::make_start(const Vec& u, double pa_value, double pb_value, const Vec& v) {
  return fs_.make_unknowns(u, Vec{{pa_value, pb_value}}, v);
}

bool FoldCurveProblem::correct_at_fixed_pb(Vec& z, double tol, int max_iterations) const {
  return newton_pinned(*this, z, size() - 1, tol, max_iterations);
}

std::pair<double, double> FoldCurveProblem::parameters(const Vec& z) const {
  return {fs_.free_value(z, 0), fs_.free_value(z, 1)};
}

void FoldCurveProblem::accept(const Vec& z) {
  fs_.set_reference(z);
  w_ref_ = left_null_vector(z);
}

Vec FoldCurveProblem::left_null_vector(const Vec& z) const {
  const int n = fs_.n();
  Mat A(n, n);
  fs_.system().jacobian(z.head(n), fs_.params_at(z), A);
  const CVec wc = refine_eigenvector(A.transpose(), Complex(0.0, 0.0),
                                     w_ref_.size() == n ? CVec(w_ref_.cast<Complex>()) : CVec());
  Vec w = wc.real();
  if (w.norm() < 1e-8) w = wc.imag();
  w.normalize();
  // The null vector's sign is arbitrary: keep it continuous along the curve, or the BT and
  // CP test functions would change sign where nothing happens.
  if (w_ref_.size() == n ? w.dot(w_ref_) < 0 : w.dot(fs_.vector(z)) < 0) w = -w;
  return w;
}

CurvePointData FoldCurveProblem::evaluate(const Vec& z) const {
  CurvePointData d;
  const int n = fs_.n();
  const Vec p = fs_.params_at(z);
  const Vec u = z.head(n);
  Mat A(n, n);
  fs_.system().jacobian(u, p, A);
  const Spectrum spec = compute_spectrum(A);
  d.eigenvalues = spec.values;
  std::vector<bool> skip(n, false);
  int zero = 0;
  for (int i = 1; i < n; ++i)
    if (std::abs(spec.values[i]) < std::abs(spec.values[zero])) zero = i;
  skip[zero] = true;
  d.n_unstable_other = count_right(spec.values, skip, spec.scale, tol_);

  const Vec v = fs_.vector(z).normalized();
  const Vec w = left_null_vector(z);
  d.tests.push_back(CurveTest{PointType::BT, w.dot(v)});
  Vec Bvv(n);
  fs_.system().second_derivative(u, p, v, v, Bvv);
  d.tests.push_back(CurveTest{PointType::CP, w.dot(Bvv)});
  const AxisCrossing zh = axis_crossing(spec.values, skip, true, spec.scale, tol_);
  d.tests.push_back(counted_test(PointType::ZH, zh, imaginary_pair_defect(spec.values, skip, spec.scale, tol_)));
  return d;
}

}  // namespace cont
