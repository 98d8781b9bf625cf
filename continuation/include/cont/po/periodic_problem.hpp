// The periodic-orbit boundary-value problem and its Newton corrector:
//   u' = T f(u, p) on [0, 1] by collocation, u(0) = u(1),
//   ∫₀¹ u·u̇_ref dt = 0                        (integral phase condition against the previous orbit),
//   ∫₀¹ (u − u_pred)·u_t dt + (T − T_pred) T_t + (p − p_pred) p_t = 0   (pseudo-arclength),
// with (u_t, T_t, p_t) the unit tangent (AUTO's IPS = 2 formulation).
#pragma once
#include <memory>
#include <string>

#include "cont/po/condensed_solver.hpp"
#include "cont/po/floquet.hpp"
#include "cont/po/sparse_lu_solver.hpp"
#include "cont/po/timings.hpp"
#include "cont/system.hpp"

namespace cont::po {

/// How the collocation Newton systems (corrector steps and tangents) are solved.
enum class LinearSolver {
  condensed,  ///< condensation of the interior nodes per interval + sparse LU of the mesh-point system (AUTO)
  sparse_lu,  ///< one sparse LU (COLAMD) of the whole uncondensed system (COCO, BifurcationKit)
};

struct CorrectorSettings {
  double tolerance = 1e-9;  ///< |Δy|∞ ≤ tolerance·max(1, |y|∞)
  int max_iterations = 12;
  LinearSolver linear_solver = LinearSolver::condensed;
};

/// The linearisation at the last Newton iterate, kept for the tangent and the multipliers: the
/// condensed blocks (condensed route) or the interval blocks (sparse_lu route).
struct Linearization {
  LinearSolver route = LinearSolver::condensed;
  std::vector<IntervalBlocks> blocks;
  std::vector<CondensedInterval> condensed;
};

struct CorrectorResult {
  bool converged = false;
  int iterations = 0;
  std::string reason;
};

class PeriodicProblem {
 public:
  PeriodicProblem(std::shared_ptr<const System> system, Vec params, int free, int ncol);
  int n() const { return system_->dim(); }
  int free() const { return free_; }
  const CollocationScheme& scheme() const { return scheme_; }
  const System& system() const { return *system_; }
  /// All parameters with the free one set to p.
  const Vec& params_at(double p) const;

  /// Collocation equations linearised at o, with r = −residual (or r = 0 if homogeneous).
  std::vector<IntervalBlocks> linearize(const Orbit& o, bool homogeneous = false) const;

  /// Newton: o (the predictor on entry) is corrected on the plane through `plane` normal to
  /// `tangent`, with the phase fixed against `reference`.
  /// `last`, if given, receives the linearisation of the last iteration (at the converged orbit
  /// up to one Newton step, i.e. to the tolerance): reusable for the tangent.
  CorrectorResult correct(Orbit& o, const Orbit& reference, const Orbit& plane, const Orbit& tangent,
                          const CorrectorSettings& s, Linearization* last = nullptr) const;

  /// At a solution o: the unit tangent oriented like `previous` (in the weighted norm) and the
  /// Floquet multipliers, from one linearisation. False if the bordered system is singular.
  /// `linearization`: from `correct`, with its route (else computed here, solved by `route`).
  bool tangent_and_floquet(const Orbit& o, const Orbit& reference, const Orbit& previous,
                           Orbit& tangent, FloquetResult& floquet,
                           const Linearization* linearization = nullptr,
                           LinearSolver route = LinearSolver::condensed) const;

  /// ∫|u|² + T² + p² for an orbit-shaped vector (the norm of the arclength).
  double norm2(const Orbit& v) const;
  double dot(const Orbit& a, const Orbit& b) const;

  /// Time and work of every correct / tangent_and_floquet call so far (total stays 0: the
  /// continuer measures wall time and takes differences of these around its steps).
  const PeriodicTimings& timings() const { return timings_; }

 private:
  BorderRow phase_row(const Orbit& o, const Orbit& reference) const;
  std::shared_ptr<const System> system_;
  Vec params_;
  int free_;
  CollocationScheme scheme_;
  mutable Vec scratch_;
  mutable CondensedSolver solver_;
  mutable SparseLuSolver sparse_;
  mutable PeriodicTimings timings_;
};

/// o + s·t (U, T, p), on o's mesh.
Orbit axpy(const Orbit& o, double s, const Orbit& t);

}  // namespace cont::po
