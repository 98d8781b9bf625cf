// Where the time of a periodic branch goes (the periodic counterpart of cont::Timings), for
// benchmarks and logs. Filled with steady_clock timers around whole phases only (a few clock
// reads per Newton iteration, nothing per Gauss point), so it is always on.
#pragma once

namespace cont::po {

/// Wall-clock seconds per phase of a periodic branch, and work counts. The phases are disjoint;
/// `rest()` is what the others leave of `total` (predictors, border rows, norms, copies, event
/// bookkeeping). `locate` overlaps them: it is the part of `total` spent locating special points,
/// whose Jacobians, solves and multipliers are counted in their phases too.
struct PeriodicTimings {
  double total = 0.0;     ///< the continuer's constructor and every advance()
  double jacobian = 0.0;  ///< collocation blocks, model f, ∂f/∂u, ∂f/∂p at every Gauss point included
  double solve = 0.0;     ///< linear solves: condensation + sparse LU + back-substitution, or the full sparse LU
  double floquet = 0.0;   ///< Floquet multipliers (with the full sparse LU also the condensation they need)
  double mesh = 0.0;      ///< mesh adaptation: error estimate, new mesh, orbit and tangent remeshed
  double locate = 0.0;    ///< overlapping: locating special points (LPC, PD, NS, BP, UZ, EP)
  long linear_solves = 0;      ///< linear systems solved (Newton iterations and tangents)
  long newton_iterations = 0;  ///< Newton iterations, located points' included
  long floquet_computations = 0;

  double rest() const { return total - jacobian - solve - floquet - mesh; }

  PeriodicTimings& operator+=(const PeriodicTimings& o) {
    total += o.total, jacobian += o.jacobian, solve += o.solve, floquet += o.floquet, mesh += o.mesh;
    locate += o.locate, linear_solves += o.linear_solves, newton_iterations += o.newton_iterations;
    floquet_computations += o.floquet_computations;
    return *this;
  }
  PeriodicTimings& operator-=(const PeriodicTimings& o) {
    total -= o.total, jacobian -= o.jacobian, solve -= o.solve, floquet -= o.floquet, mesh -= o.mesh;
    locate -= o.locate, linear_solves -= o.linear_solves, newton_iterations -= o.newton_iterations;
    floquet_computations -= o.floquet_computations;
    return *this;
  }
};

inline PeriodicTimings operator-(PeriodicTimings a, const PeriodicTimings& b) { return a -= b; }

}  // namespace cont::po
