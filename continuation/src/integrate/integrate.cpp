// cont::integrate: CVODE (SUNDIALS 6) driven to uniform output times. See integrate.hpp.
#include "cont/integrate/integrate.hpp"

#include <cmath>
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <memory>
#include <nvector/nvector_serial.h>
#include <stdexcept>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace cont {

std::string_view to_string(Method m) { return m == Method::bdf ? "bdf" : "adams"; }

std::string_view to_string(IntegrateStatus s) {
  switch (s) {
    case IntegrateStatus::complete: return "complete";
    case IntegrateStatus::stopped: return "stopped";
    case IntegrateStatus::too_much_work: return "too_much_work";
    case IntegrateStatus::non_finite: return "non_finite";
    case IntegrateStatus::solver_failure: return "solver_failure";
  }
  return "?";
}

std::vector<double> output_times(const IntegrateOptions& o) {
  const double span = o.t_end - o.t0;
  const double dt = o.dt_output > 0 ? o.dt_output : span / 2000.0;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / dt - 1e-9)));
  std::vector<double> t(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k < n; ++k) t[static_cast<std::size_t>(k)] = o.t0 + static_cast<double>(k) * dt;
  t.back() = o.t_end;
  return t;
}

Observer Trajectory::recorder() {
  return [this](double time, CVecRef u) {
    t.push_back(time);
    this->u.emplace_back(u);
    return true;
  };
}

std::vector<double> Trajectory::component(int i) const {
  std::vector<double> x(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) x[k] = u[k][i];
  return x;
}

namespace {

/// What the C callbacks need; they never let an exception escape into CVODE.
struct CallbackData {
  const System* sys = nullptr;
  const Vec* params = nullptr;
  int n = 0;
  long non_finite_evals = 0;  ///< since the last delivered sample
  double non_finite_t = 0.0;
  std::string exception;      ///< what a model threw, if it did
  std::string cvode_error;    ///< CVODE's last error message
};

int rhs_callback(realtype, N_Vector y, N_Vector ydot, void* user) {
  auto& d = *static_cast<CallbackData*>(user);
  const Eigen::Map<const Vec> u(N_VGetArrayPointer(y), d.n);
  Eigen::Map<Vec> f(N_VGetArrayPointer(ydot), d.n);
  if (!u.allFinite()) {
    ++d.non_finite_evals;
    return 1;  // recoverable: CVODE retries with a smaller step
  }
  try {
    d.sys->rhs(u, *d.params, f);
  } catch (const std::exception& e) {
    d.exception = e.what();
    return -1;
  }
  if (!f.allFinite()) {
    ++d.non_finite_evals;
    return 1;
  }
  return 0;
}

int jacobian_callback(realtype, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
                      N_Vector) {
  auto& d = *static_cast<CallbackData*>(user);
  const Eigen::Map<const Vec> u(N_VGetArrayPointer(y), d.n);
  Eigen::Map<Mat> jac(SM_DATA_D(J), d.n, d.n);  // column-major, leading dimension n
  try {
    d.sys->jacobian(u, *d.params, jac);
  } catch (const std::exception& e) {
    d.exception = e.what();
    return -1;
  }
  if (!jac.allFinite()) {
    ++d.non_finite_evals;
    return 1;
  }
  return 0;
}

void error_callback(int code, const char*, const char* function, char* msg, void* user) {
  if (code == CV_WARNING) return;
  auto& d = *static_cast<CallbackData*>(user);
  d.cvode_error = fmt::format("CVODE {}: {}", function, msg);
}

/// Owns the SUNDIALS objects of one run.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("CVODE set-up failed in {} (flag {})", what, flag));
}

}  // namespace

IntegrateResult integrate(const System& sys, const Vec& u0, const Vec& params,
                          const IntegrateOptions& opt, const Observer& observer) {
  const int n = sys.dim();
  if (u0.size() != n) throw std::invalid_argument("integrate: initial state has the wrong size");
  if (params.size() != sys.n_params())
    throw std::invalid_argument("integrate: parameter vector has the wrong size");
  if (!(opt.t_end > opt.t0)) throw std::invalid_argument("integrate: need t_end > t0");
  if (!(opt.rtol > 0) || !(opt.atol > 0)) throw std::invalid_argument("integrate: need rtol, atol > 0");
  if (opt.dt_output < 0 || opt.max_step < 0 || opt.initial_step < 0 || opt.max_steps < 1)
    throw std::invalid_argument("integrate: dt_output, max_step, initial_step must be >= 0, max_steps >= 1");

  IntegrateResult res;
  res.jacobian = sys.jacobian_kind();
  res.t_reached = res.t_last_sample = opt.t0;
  res.u_final = u0;
  auto deliver = [&](double t, const Vec& u) {
    ++res.samples;
    res.t_last_sample = res.t_reached = t;
    return !observer || observer(t, u);
  };
  if (!u0.allFinite()) {
    res.status = IntegrateStatus::non_finite;
    res.message = "the initial state is not finite";
    return res;
  }
  if (!deliver(opt.t0, u0)) {
    res.status = IntegrateStatus::stopped;
    res.message = "stopped by the observer";
    return res;
  }

  CallbackData data{.sys = &sys, .params = &params, .n = n};
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  cv.y = N_VNew_Serial(n, cv.ctx);
  if (!cv.y) throw std::runtime_error("CVODE: cannot allocate the state vector");
  Eigen::Map<Vec> y(N_VGetArrayPointer(cv.y), n);
  y = u0;
  cv.mem = CVodeCreate(opt.method == Method::bdf ? CV_BDF : CV_ADAMS, cv.ctx);
  if (!cv.mem) throw std::runtime_error("CVODE: CVodeCreate failed");
  check(CVodeSetErrHandlerFn(cv.mem, error_callback, &data), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv.mem, rhs_callback, opt.t0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &data), "CVodeSetUserData");
  check(CVodeSStolerances(cv.mem, opt.rtol, opt.atol), "CVodeSStolerances");
  check(CVodeSetStopTime(cv.mem, opt.t_end), "CVodeSetStopTime");
  if (opt.max_step > 0) check(CVodeSetMaxStep(cv.mem, opt.max_step), "CVodeSetMaxStep");
  if (opt.initial_step > 0) check(CVodeSetInitStep(cv.mem, opt.initial_step), "CVodeSetInitStep");
  if (opt.method == Method::bdf) {
    cv.A = SUNDenseMatrix(n, n, cv.ctx);
    cv.LS = SUNLinSol_Dense(cv.y, cv.A, cv.ctx);
    if (!cv.A || !cv.LS) throw std::runtime_error("CVODE: cannot create the dense linear solver");
    check(CVodeSetLinearSolver(cv.mem, cv.LS, cv.A), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(cv.mem, jacobian_callback), "CVodeSetJacFn");
  } else {
    cv.NLS = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx);
    if (!cv.NLS) throw std::runtime_error("CVODE: cannot create the fixed-point solver");
    check(CVodeSetNonlinearSolver(cv.mem, cv.NLS), "CVodeSetNonlinearSolver");
  }

  auto read_stats = [&] {
    IntegrateStats& s = res.stats;
    long v = 0;
    CVodeGetNumSteps(cv.mem, &s.steps);
    CVodeGetNumRhsEvals(cv.mem, &s.rhs_evals);
    CVodeGetNumErrTestFails(cv.mem, &s.error_test_failures);
    CVodeGetNumNonlinSolvConvFails(cv.mem, &s.nonlinear_failures);
    if (opt.method == Method::bdf && CVodeGetNumJacEvals(cv.mem, &v) == CV_SUCCESS) s.jacobian_evals = v;
    realtype h = 0;
    CVodeGetLastStep(cv.mem, &h);
    s.last_step = h;
  };

  const std::vector<double> times = output_times(opt);
  for (std::size_t k = 1; k < times.size(); ++k) {
    long steps = 0;
    CVodeGetNumSteps(cv.mem, &steps);
    const long budget = opt.max_steps - steps;
    if (budget <= 0) {
      res.status = IntegrateStatus::too_much_work;
      res.message = fmt::format("step budget of {} steps exhausted", opt.max_steps);
      break;
    }
    CVodeSetMaxNumSteps(cv.mem, budget);
    realtype t = 0;
    data.non_finite_evals = 0;
    const int flag = CVode(cv.mem, times[k], cv.y, &t, CV_NORMAL);
    if (flag < 0) {
      res.t_reached = t;
      res.u_final = y;
      if (!data.exception.empty()) {
        res.status = IntegrateStatus::solver_failure;
        res.message = "the model threw: " + data.exception;
      } else if (flag == CV_TOO_MUCH_WORK) {
        res.status = IntegrateStatus::too_much_work;
        res.message = fmt::format("step budget of {} steps exhausted", opt.max_steps);
      } else if (data.non_finite_evals > 0) {
        res.status = IntegrateStatus::non_finite;
        res.message = fmt::format("f(u, p) or its Jacobian is not finite near t = {:.10g} ({})", t,
                                  data.cvode_error.empty() ? fmt::format("flag {}", flag) : data.cvode_error);
      } else {
        res.status = IntegrateStatus::solver_failure;
        res.message = data.cvode_error.empty() ? fmt::format("CVODE failed (flag {})", flag) : data.cvode_error;
      }
      break;
    }
    const double tk = k + 1 == times.size() ? opt.t_end : times[k];  // t == tk up to round-off
    res.u_final = y;
    if (!y.allFinite()) {
      res.status = IntegrateStatus::non_finite;
      res.message = fmt::format("the state is not finite at t = {:.10g}", tk);
      res.t_reached = tk;
      break;
    }
    if (!deliver(tk, res.u_final)) {
      res.status = IntegrateStatus::stopped;
      res.message = "stopped by the observer";
      break;
    }
  }
  read_stats();
  return res;
}

}  // namespace cont
