// Lagrange's equations of the Ritz-reduced HGW (hgw-model.md §b), templated on the scalar.
//
//   M(q) q̈ = Q(q, q̇) − h(q, q̇) − ∂U/∂q − C q̇,
//
// assembled by spanwise Gauss quadrature and solved by LDLᵀ at every call. With the kinetic
// energy written as T = ∫ [½m(v̇² + ẇ²) − m e v̇φ̇ + ½I_ζv̇′² + ½I_ηẇ′² + ½I_ξω² + ½m u̇²] ds,
// ω = φ̇ + v̇′w′ (this is exactly ½I_ξφ̇² + I_ξ(φ̇v̇′w′ + ½v̇′²w′²) of §a) and
// u̇ = −Σ_k a_k q̇_k, a_k(s) = Σ_j q_j A_jk(s), Lagrange's d/dt ∂T/∂q̇ − ∂T/∂q becomes
//   axial:     M += m∫aaᵀ,             h += m∫a (ȧᵀq̇)            (ȧᵀq̇ = ∫₀ˢ(v̇′² + ẇ′²)dσ)
//   torsional: M += I_ξ∫ggᵀ,            h_k += I_ξ∫[g_k v̇′ẇ′ + ω ∂(ω)/∂q_k-terms]
// with g = ∂ω/∂q̇ (Φ_i on φ, X_j′w′ on v, 0 on w); the ∂ω/∂q terms give
//   h_vj += I_ξ∫ω X_j′ẇ′,  h_wj −= I_ξ∫ω v̇′X_j′.
// These equal M q̈ + Ṁq̇ − ½∂_q(q̇ᵀMq̇) of §b without forming ∂M/∂q.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "models/hgw/aerodynamics.hpp"
#include "models/hgw/basis.hpp"
#include "models/hgw/ldlt.hpp"
#include "models/hgw/parameters.hpp"
#include "models/hgw/structure.hpp"

namespace models::hgw {

/// Scratch for one scalar type (kept between calls to avoid allocation).
template <class S>
struct Workspace {
  std::vector<S> M, r, a, ad;
  void resize(int n, int nbend) {
    M.resize(n * n);
    r.resize(n);
    a.resize(nbend);
    ad.resize(nbend);
  }
};

/// Parameter-dependent constants, rebuilt only when p changes.
struct ParamCache {
  Eigen::VectorXd p;      ///< key
  Resolved R{};
  Eigen::MatrixXd M_lin;  ///< constant part of M(q): structure + added mass of the variant
  Eigen::MatrixXd C;      ///< modal structural damping (zero matrix if ζ = 0)
  bool damped = false;
};

/// q̈ from (q, q̇). q and qd have n = nv + nw + nphi entries ordered (v, w, φ).
template <class S>
void accelerations(const ModalBasis& B, AeroVariant aero, const ParamCache& pc, const S* q,
                   const S* qd, Workspace<S>& ws, S* qdd) {
  const Resolved& R = pc.R;
  const int nv = B.nv, nw = B.nw, np = B.nphi, nb = B.nb;
  const int ow = nv, op = nv + nw, n = nv + nw + np, nbend = nv + nw;
  ws.resize(n, nbend);
  S* M = ws.M.data();
  S* r = ws.r.data();
  S* a = ws.a.data();
  S* ad = ws.ad.data();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) M[i * n + j] = pc.M_lin(i, j);
    r[i] = S(0.0);
  }
  if (pc.damped)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) r[i] -= pc.C(i, j) * qd[j];

  const double L = R.L, iL = 1.0 / L, iL2 = iL * iL;
  for (int g = 0; g < B.ng; ++g) {
    const double* X = &B.X[g * nb];
    const double* Xs = &B.Xs[g * nb];
    const double* Xss = &B.Xss[g * nb];
    const double* P = &B.P[g * np];
    const double* Ps = &B.Ps[g * np];
    const double W = B.w[g] * L;  // ds = L dξ
    // Fields (physical derivatives).
    S v1(0.0), v2(0.0), vd(0.0), vd1(0.0), w1(0.0), w2(0.0), wd(0.0), wd1(0.0);
    S ph(0.0), ph1(0.0), phd(0.0);
    for (int j = 0; j < nv; ++j) {
      v1 += Xs[j] * q[j];
      v2 += Xss[j] * q[j];
      vd += X[j] * qd[j];
      vd1 += Xs[j] * qd[j];
    }
    for (int j = 0; j < nw; ++j) {
      w1 += Xs[j] * q[ow + j];
      w2 += Xss[j] * q[ow + j];
      wd += X[j] * qd[ow + j];
      wd1 += Xs[j] * qd[ow + j];
    }
    for (int i = 0; i < np; ++i) {
      ph += P[i] * q[op + i];
      ph1 += Ps[i] * q[op + i];
      phd += P[i] * qd[op + i];
    }
    v1 = v1 * iL;
    v2 = v2 * iL2;
    vd1 = vd1 * iL;
    w1 = w1 * iL;
    w2 = w2 * iL2;
    wd1 = wd1 * iL;
    ph1 = ph1 * iL;

    // Strain: r −= ∂U/∂q.
    const StrainPartials<S> u = strain_partials(R.D_zeta, R.D_eta, R.D_xi, v1, v2, w1, w2, ph, ph1);
    {
      const S cv1 = (W * iL) * u.v1, cv2 = (W * iL2) * u.v2;
      const S cw1 = (W * iL) * u.w1, cw2 = (W * iL2) * u.w2;
      const S cp = W * u.ph, cp1 = (W * iL) * u.ph1;
      for (int j = 0; j < nv; ++j) r[j] -= cv1 * Xs[j] + cv2 * Xss[j];
      for (int j = 0; j < nw; ++j) r[ow + j] -= cw1 * Xs[j] + cw2 * Xss[j];
      for (int i = 0; i < np; ++i) r[op + i] -= cp * P[i] + cp1 * Ps[i];
    }

    // Torsional inertia ½I_ξω², ω = φ̇ + v̇′w′.
    {
      const double IW = R.I_xi * W;
      const S om = phd + vd1 * w1;
      const S res = vd1 * wd1;  // ω̇ − (φ̈ + v̈′w′)
      const S cvv = (IW * iL2) * w1 * w1;
      const S cvp = (IW * iL) * w1;
      for (int j = 0; j < nv; ++j) {
        for (int k = 0; k <= j; ++k) M[j * n + k] += cvv * (Xs[j] * Xs[k]);
        const S cj = cvp * Xs[j];
        for (int i = 0; i < np; ++i) M[(op + i) * n + j] += cj * P[i];
      }
      const S hv = (IW * iL) * (w1 * res + om * wd1);
      const S hw = (IW * iL) * (om * vd1);
      const S hp = IW * res;
      for (int j = 0; j < nv; ++j) r[j] -= hv * Xs[j];
      for (int j = 0; j < nw; ++j) r[ow + j] += hw * Xs[j];
      for (int i = 0; i < np; ++i) r[op + i] -= hp * P[i];
    }

    // Axial inertia ½m u̇², u̇ = −Σ a_k q̇_k over the bending coordinates (v block, then w).
    {
      const double* A = &B.A[g * nb * nb];
      for (int k = 0; k < nv; ++k) {
        S s(0.0), sd(0.0);
        for (int j = 0; j < nv; ++j) {
          s += A[j * nb + k] * q[j];
          sd += A[j * nb + k] * qd[j];
        }
        a[k] = s * iL;
        ad[k] = sd * iL;
      }
      for (int k = 0; k < nw; ++k) {
        S s(0.0), sd(0.0);
        for (int j = 0; j < nw; ++j) {
          s += A[j * nb + k] * q[ow + j];
          sd += A[j * nb + k] * qd[ow + j];
        }
        a[nv + k] = s * iL;
        ad[nv + k] = sd * iL;
      }
      S sdd(0.0);  // ȧᵀq̇ = ∫₀ˢ(v̇′² + ẇ′²)dσ
      for (int k = 0; k < nbend; ++k) sdd += ad[k] * qd[k];
      const double mW = R.m * W;
      for (int k = 0; k < nbend; ++k) {
        const S ak = mW * a[k];
        for (int l = 0; l <= k; ++l) M[k * n + l] += ak * a[l];
        r[k] -= ak * sdd;
      }
    }

    // Aerodynamic generalized forces Q.
    if (R.rho != 0.0) {
      const StripLoad<S> f = strip_load(aero, R, vd, wd, ph, phd);
      const S fv = W * f.Fv, fw = W * f.Fw, fm = W * f.M;
      for (int j = 0; j < nv; ++j) r[j] += fv * X[j];
      for (int j = 0; j < nw; ++j) r[ow + j] += fw * X[j];
      for (int i = 0; i < np; ++i) r[op + i] += fm * P[i];
    }
  }
  ldlt_solve_in_place(M, n, r);
  for (int i = 0; i < n; ++i) qdd[i] = r[i];
}

}  // namespace models::hgw
