#include "models/hgw/basis.hpp"

#include "models/hgw/beam_modes.hpp"
#include "models/hgw/quadrature.hpp"

namespace models::hgw {

ModalBasis make_modal_basis(int nv, int nw, int nphi, int ng) {
  ModalBasis B;
  B.nv = nv;
  B.nw = nw;
  B.nphi = nphi;
  B.nb = std::max(nv, nw);
  B.ng = ng;
  const int nb = B.nb;
  const GaussLegendre q = gauss_legendre_unit(ng);
  B.xi = q.nodes;
  B.w = q.weights;
  B.X.resize(ng * nb);
  B.Xs.resize(ng * nb);
  B.Xss.resize(ng * nb);
  B.P.resize(ng * nphi);
  B.Ps.resize(ng * nphi);
  B.A.assign(ng * nb * nb, 0.0);
  // Inner rule for Â: the integrand X_j′X_k′ is entire, with oscillation ~ (λ_j + λ_k); this
  // many points integrate it to round-off on any [0, ξ].
  const int n_inner = 24 + 4 * nb;
  std::vector<double> dX(nb);
  for (int g = 0; g < ng; ++g) {
    const double x = B.xi[g];
    for (int j = 0; j < nb; ++j) {
      B.X[g * nb + j] = clamped_free_mode(j + 1, x, 0);
      B.Xs[g * nb + j] = clamped_free_mode(j + 1, x, 1);
      B.Xss[g * nb + j] = clamped_free_mode(j + 1, x, 2);
    }
    for (int i = 0; i < nphi; ++i) {
      B.P[g * nphi + i] = torsion_mode(i + 1, x, 0);
      B.Ps[g * nphi + i] = torsion_mode(i + 1, x, 1);
    }
    const GaussLegendre inner = gauss_legendre(n_inner, 0.0, x);
    for (int h = 0; h < n_inner; ++h) {
      for (int j = 0; j < nb; ++j) dX[j] = clamped_free_mode(j + 1, inner.nodes[h], 1);
      for (int j = 0; j < nb; ++j)
        for (int k = 0; k < nb; ++k) B.A[(g * nb + j) * nb + k] += inner.weights[h] * dX[j] * dX[k];
    }
  }
  auto gram = [&](const std::vector<double>& F, int nf, const std::vector<double>& G, int ngf) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nf, ngf);
    for (int g = 0; g < ng; ++g)
      for (int j = 0; j < nf; ++j)
        for (int k = 0; k < ngf; ++k) S(j, k) += B.w[g] * F[g * nf + j] * G[g * ngf + k];
    return S;
  };
  // Self-products are symmetrised: (w·F_j)·F_k and (w·F_k)·F_j round differently.
  auto sym = [](const Eigen::MatrixXd& S) -> Eigen::MatrixXd { return 0.5 * (S + S.transpose()); };
  B.XX = sym(gram(B.X, nb, B.X, nb));
  B.XsXs = sym(gram(B.Xs, nb, B.Xs, nb));
  B.XssXss = sym(gram(B.Xss, nb, B.Xss, nb));
  B.XP = gram(B.X, nb, B.P, nphi);
  B.PP = sym(gram(B.P, nphi, B.P, nphi));
  B.PsPs = sym(gram(B.Ps, nphi, B.Ps, nphi));
  B.X_mid.resize(nb);
  B.X_tip.resize(nb);
  B.P_tip.resize(nphi);
  for (int j = 0; j < nb; ++j) {
    B.X_mid[j] = clamped_free_mode(j + 1, 0.5, 0);
    B.X_tip[j] = clamped_free_mode(j + 1, 1.0, 0);
  }
  for (int i = 0; i < nphi; ++i) B.P_tip[i] = torsion_mode(i + 1, 1.0, 0);
  return B;
}

}  // namespace models::hgw
