#include "aerobif/input/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/input/toml_set.hpp"

namespace aerobif {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw InputError(file_, key, reason);
  }
  void only_keys(const toml::table& t, const std::string& where,
                 const std::set<std::string>& allowed) const {
    for (auto&& [k, v] : t)
      if (!allowed.count(std::string(k.str()))) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(join(where, std::string(k.str())), fmt::format("unknown key (expected one of: {})", list));
      }
  }
  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
  double number(const toml::node& n, const std::string& key) const {
    if (auto v = n.as_floating_point()) return check_finite(v->get(), key);
    if (auto v = n.as_integer()) return static_cast<double>(v->get());
    fail(key, fmt::format("expected a number, got {}", type_name(n)));
  }
  double check_finite(double v, const std::string& key) const {
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  /// An integer in [lo, hi], range-checked before it is narrowed (a TOML integer is 64-bit).
  long integer(const toml::node& n, const std::string& key, long lo, long hi) const {
    if (auto v = n.as_integer()) return checked_integer(static_cast<long long>(v->get()), lo, hi, file_, key);
    if (auto v = n.as_floating_point(); v && std::isfinite(v->get()) && std::floor(v->get()) == v->get())
      return checked_integer(v->get(), lo, hi, file_, key);
    fail(key, fmt::format("expected an integer, got {}", type_name(n)));
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    if (auto v = n.as_boolean()) return v->get();
    fail(key, fmt::format("expected true or false, got {}", type_name(n)));
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (auto v = n.as_string()) return v->get();
    fail(key, fmt::format("expected a string, got {}", type_name(n)));
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    if (auto t = n.as_table()) return *t;
    fail(key, fmt::format("expected a table, got {}", type_name(n)));
  }
  const toml::array& array(const toml::node& n, const std::string& key) const {
    if (auto a = n.as_array()) return *a;
    fail(key, fmt::format("expected an array, got {}", type_name(n)));
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

void apply_override(toml::table& root, const std::string& text, CaseSpec& spec) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", text, "expected NAME=VALUE");
  std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  std::vector<std::string> path;
  if (name.find('.') == std::string::npos) {
    path = {"model", "parameters", name};
    spec.set_parameters.push_back(name);
    // A user-defined model has exactly the parameters its file declares: --set cannot add one.
    const toml::node* builtin = root.at_path("model.builtin").node();
    const toml::node* declared = root.at_path("model.parameters").node();
    const bool known = declared && declared->is_table() && declared->as_table()->contains(name);
    if (!builtin && !known)
      throw InputError("--set", name,
                       "unknown parameter (use a dotted key such as continuation.ds for settings)");
  } else {
    std::stringstream ss(name);
    for (std::string part; std::getline(ss, part, '.');) path.push_back(part);
  }
  assign_dotted_key(root, path, name, value);
}

ModelSpec read_model(const Reader& r, const toml::table& root) {
  ModelSpec m;
  const toml::node* node = root.get("model");
  if (!node) r.fail("model", "missing table [model]");
  const toml::table& t = r.table(*node, "model");
  if (auto b = t.get("builtin")) {
    m.builtin = r.string(*b, "model.builtin");
    r.only_keys(t, "model", {"builtin", "parameters", "options"});
  } else {
    r.only_keys(t, "model", {"states", "parameters", "equations", "options", "monitors", "units"});
    const toml::node* states = t.get("states");
    if (!states) r.fail("model.states", "missing (or give model.builtin)");
    const toml::array& a = r.array(*states, "model.states");
    if (a.empty()) r.fail("model.states", "must list at least one state");
    for (std::size_t i = 0; i < a.size(); ++i)
      m.states.push_back(r.string(a[i], fmt::format("model.states[{}]", i)));
    const toml::node* eqs = t.get("equations");
    if (!eqs) r.fail("model.equations", "missing table [model.equations]");
    for (auto&& [k, v] : r.table(*eqs, "model.equations"))
      m.equations.emplace_back(std::string(k.str()),
                               r.string(v, "model.equations." + std::string(k.str())));
    if (t.get("options")) r.fail("model.options", "options apply to built-in models only");
    if (auto mons = t.get("monitors"))
      for (auto&& [k, v] : r.table(*mons, "model.monitors")) {
        const std::string key = "model.monitors." + std::string(k.str());
        ModelSpec::Monitor mon{.name = std::string(k.str()), .expression = "", .unit = "", .key = key};
        if (const toml::table* mt = v.as_table()) {  // { expression = "...", unit = "..." }
          r.only_keys(*mt, key, {"expression", "unit"});
          const toml::node* e = mt->get("expression");
          if (!e) r.fail(key + ".expression", "missing (a monitor is an expression of the states and parameters)");
          mon.key = key + ".expression";
          mon.expression = r.string(*e, mon.key);
          if (auto u = mt->get("unit")) {
            mon.unit = r.string(*u, key + ".unit");
            if (mon.unit.empty()) r.fail(key + ".unit", "empty unit (write \"-\" for a dimensionless quantity)");
          }
        } else {
          mon.expression = r.string(v, key);
        }
        m.monitors.push_back(std::move(mon));
      }
    if (auto units = t.get("units"))
      for (auto&& [k, v] : r.table(*units, "model.units"))
        m.units.emplace_back(std::string(k.str()), r.string(v, "model.units." + std::string(k.str())));
  }
  if (auto p = t.get("parameters"))
    for (auto&& [k, v] : r.table(*p, "model.parameters"))
      m.parameters.emplace_back(std::string(k.str()),
                                r.number(v, "model.parameters." + std::string(k.str())));
  if (auto o = t.get("options"))
    for (auto&& [k, v] : r.table(*o, "model.options")) {
      std::ostringstream os;
      if (v.is_string()) os << toml_quoted(v.as_string()->get());
      else if (v.is_table() || v.is_array()) r.fail("model.options." + std::string(k.str()), "expected a number, boolean or string");
      else v.visit([&](auto&& x) { os << x; });
      m.options.emplace_back(std::string(k.str()), os.str());
    }
  return m;
}

/// `direction` ("up" | "down") and the sign of `ds` in table `t` (named `where`): +1, −1, or 0 when
/// neither is given. A negative ds means down (AUTO's DS < 0); the two must agree. `ds` itself,
/// if given, is returned through `ds` as its magnitude.
int read_direction(const Reader& r, const toml::table& t, const std::string& where, std::optional<double>& ds) {
  int dir = 0;
  if (auto v = t.get("ds")) {
    ds = r.number(*v, where + ".ds");
    if (*ds == 0) r.fail(where + ".ds", "must not be 0 (negative: continue downwards)");
    dir = *ds < 0 ? -1 : 0;
    ds = std::abs(*ds);
  }
  if (auto v = t.get("direction")) {
    const std::string d = r.string(*v, where + ".direction");
    if (d != "up" && d != "down")
      r.fail(where + ".direction", fmt::format("unknown value \"{}\" (expected \"up\" or \"down\")", d));
    if (d == "up" && dir < 0)
      r.fail(where + ".direction", "\"up\" contradicts the negative ds (give one of them)");
    dir = d == "up" ? 1 : -1;
  }
  return dir;
}

/// [continuation.periodic] ds, ds_min, ds_max: each > 0 (ds may be negative: direction "down") and,
/// among those given, ds_min ≤ |ds| ≤ ds_max (the defaults, made per run, yield to the limits given here).
void read_periodic_steps(const Reader& r, const toml::table& pt, PeriodicSpec& per) {
  auto positive = [&](const char* key, std::optional<double>& out) {
    if (auto v = pt.get(key)) {
      const std::string name = std::string("continuation.periodic.") + key;
      out = r.number(*v, name);
      if (!(*out > 0)) r.fail(name, "must be > 0");
    }
  };
  per.direction = read_direction(r, pt, "continuation.periodic", per.ds);
  positive("ds_min", per.ds_min);
  positive("ds_max", per.ds_max);
  if (per.ds_min && per.ds_max && !(*per.ds_min <= *per.ds_max))
    r.fail("continuation.periodic.ds_min", "must not exceed ds_max");
  if (per.ds && per.ds_min && !(*per.ds_min <= *per.ds))
    r.fail("continuation.periodic.ds", fmt::format("must not be below ds_min = {:g}", *per.ds_min));
  if (per.ds && per.ds_max && !(*per.ds <= *per.ds_max))
    r.fail("continuation.periodic.ds", fmt::format("must not exceed ds_max = {:g}", *per.ds_max));
}

ContinuationSpec read_continuation(const Reader& r, const toml::table& root, PeriodicSpec& per) {
  ContinuationSpec c;
  const toml::node* node = root.get("continuation");
  if (!node) r.fail("continuation", "missing table [continuation]");
  const toml::table& t = r.table(*node, "continuation");
  r.only_keys(t, "continuation",
              {"parameter", "range", "start", "ds", "ds_min", "ds_max", "max_points", "tolerance",
               "at", "direction", "periodic"});
  const toml::node* par = t.get("parameter");
  if (!par) r.fail("continuation.parameter", "missing: name the free parameter");
  c.parameter = r.string(*par, "continuation.parameter");
  const toml::node* range = t.get("range");
  if (!range) r.fail("continuation.range", "missing: give [lo, hi]");
  const toml::array& ra = r.array(*range, "continuation.range");
  if (ra.size() != 2) r.fail("continuation.range", "expected two numbers [lo, hi]");
  c.lo = r.number(ra[0], "continuation.range[0]");
  c.hi = r.number(ra[1], "continuation.range[1]");
  if (!(c.lo < c.hi)) r.fail("continuation.range", "empty range: need lo < hi");
  if (auto s = t.get("start"))
    for (auto&& [k, v] : r.table(*s, "continuation.start"))
      c.start.emplace_back(std::string(k.str()),
                           r.number(v, "continuation.start." + std::string(k.str())));
  cont::Settings& st = c.settings;
  st.p_min = c.lo;
  st.p_max = c.hi;
  // Step defaults scale with the range, so that a run over [6, 25] m/s and one over [0, 1]
  // both take a few hundred points at most.
  const double width = c.hi - c.lo;
  st.ds = 0.01 * width;
  st.ds_max = 0.05 * width;
  st.ds_min = 1e-9 * std::max(1.0, width);
  auto positive = [&](const char* key, double& out) {
    if (auto v = t.get(key)) {
      out = r.number(*v, std::string("continuation.") + key);
      if (!(out > 0)) r.fail(std::string("continuation.") + key, "must be > 0");
    }
  };
  std::optional<double> ds;
  c.direction = read_direction(r, t, "continuation", ds);
  if (ds) st.ds = *ds;
  positive("ds_min", st.ds_min);
  positive("ds_max", st.ds_max);
  positive("tolerance", st.tolerance);
  if (!(st.ds_min <= st.ds_max)) r.fail("continuation.ds_min", "must not exceed ds_max");
  if (!(st.ds_min <= st.ds && st.ds <= st.ds_max))
    r.fail("continuation.ds", fmt::format("must lie in [ds_min, ds_max] = [{:g}, {:g}]", st.ds_min, st.ds_max));
  if (auto v = t.get("max_points")) {
    st.max_points = static_cast<int>(r.integer(*v, "continuation.max_points", 2, 10000000));
  }
  if (auto v = t.get("at")) {
    const toml::array& a = r.array(*v, "continuation.at");
    for (std::size_t i = 0; i < a.size(); ++i)
      st.at.push_back(r.number(a[i], fmt::format("continuation.at[{}]", i)));
  }
  if (auto p = t.get("periodic")) {
    const toml::table& pt = r.table(*p, "continuation.periodic");
    r.only_keys(pt, "continuation.periodic",
                {"enabled", "ntst", "ncol", "max_points", "range", "ds", "ds_min", "ds_max", "direction"});
    if (auto v = pt.get("enabled")) per.enabled = r.boolean(*v, "continuation.periodic.enabled");
    auto count = [&](const char* key, int& out, int lo, int hi) {
      if (auto v = pt.get(key)) {
        out = static_cast<int>(r.integer(*v, std::string("continuation.periodic.") + key, lo, hi));
      }
    };
    count("ntst", per.ntst, 2, 100000);
    count("ncol", per.ncol, 1, 7);
    count("max_points", per.max_points, 2, 10000000);
    if (auto v = pt.get("range")) {
      const toml::array& a = r.array(*v, "continuation.periodic.range");
      if (a.size() != 2) r.fail("continuation.periodic.range", "expected two numbers [lo, hi]");
      const double lo = r.number(a[0], "continuation.periodic.range[0]");
      const double hi = r.number(a[1], "continuation.periodic.range[1]");
      if (!(lo < hi)) r.fail("continuation.periodic.range", "empty range: need lo < hi");
      per.range = std::make_pair(lo, hi);
    }
    read_periodic_steps(r, pt, per);
  }
  return c;
}

// ---- [optimize] (aerobif optimize) -------------------------------------------------------------
OptimizeSpec read_optimize(const Reader& r, const toml::table& root, bool required) {
  OptimizeSpec o;
  const toml::node* node = root.get("optimize");
  if (!node) {
    if (required) r.fail("optimize", "missing table [optimize] (at least [optimize.design])");
    return o;
  }
  o.present = true;
  const toml::table& t = r.table(*node, "optimize");
  r.only_keys(t, "optimize", {"objective", "method", "cost", "v_required", "supercritical", "l1_max",
                              "max_evaluations", "tolerance", "l1_fd_step", "design"});
  auto choice = [&](const char* key, std::string& out, std::initializer_list<const char*> allowed) {
    const toml::node* v = t.get(key);
    if (!v) return;
    const std::string k = std::string("optimize.") + key;
    out = r.string(*v, k);
    std::string list;
    for (const char* a : allowed) {
      if (out == a) return;
      list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", a);
    }
    r.fail(k, fmt::format("unknown value \"{}\" (expected one of {})", out, list));
  };
  choice("objective", o.objective, {"max_flutter", "min_cost"});
  choice("method", o.method, {"bobyqa", "cobyla", "ipopt"});

  const toml::node* design = t.get("design");
  if (!design) r.fail("optimize.design", "missing table [optimize.design] (NAME = { bounds = [lo, hi], start = x })");
  const toml::table& dt = r.table(*design, "optimize.design");
  if (dt.empty()) r.fail("optimize.design", "empty: give at least one design parameter");
  for (auto&& [k, v] : dt) {
    DesignVariable d;
    d.name = std::string(k.str());
    const std::string key = "optimize.design." + d.name;
    const toml::table& e = r.table(v, key);
    r.only_keys(e, key, {"bounds", "start"});
    const toml::node* b = e.get("bounds");
    if (!b) r.fail(key + ".bounds", "missing: give [lo, hi]");
    const toml::array& ba = r.array(*b, key + ".bounds");
    if (ba.size() != 2) r.fail(key + ".bounds", "expected two numbers [lo, hi]");
    d.lo = r.number(ba[0], key + ".bounds[0]");
    d.hi = r.number(ba[1], key + ".bounds[1]");
    if (!(d.lo < d.hi)) r.fail(key + ".bounds", "empty range: need lo < hi");
    if (auto s = e.get("start")) {
      d.start = r.number(*s, key + ".start");
      if (*d.start < d.lo || *d.start > d.hi)
        r.fail(key + ".start", fmt::format("{:g} lies outside the bounds [{:g}, {:g}]", *d.start, d.lo, d.hi));
    }
    o.design.push_back(std::move(d));
  }
  auto is_design = [&](const std::string& name) {
    for (const auto& d : o.design)
      if (d.name == name) return true;
    return false;
  };

  if (auto v = t.get("cost")) {
    if (o.objective != "min_cost") r.fail("optimize.cost", "applies to objective = \"min_cost\" only");
    if (v->is_table()) {  // weights: the weighted sum of the design parameters
      for (auto&& [k, w] : *v->as_table()) {
        const std::string name(k.str()), key = "optimize.cost." + name;
        if (!is_design(name)) r.fail(key, "not a design parameter (list it in [optimize.design])");
        o.cost += fmt::format("{}({:.17g})*({})", o.cost.empty() ? "" : " + ", r.number(w, key), name);
      }
      if (o.cost.empty()) r.fail("optimize.cost", "empty table: give NAME = weight");
    } else if (v->is_string()) {
      o.cost = v->as_string()->get();
    } else {
      r.fail("optimize.cost", fmt::format("expected an expression (a string) or a table of weights, got {}",
                                          Reader::type_name(*v)));
    }
  } else if (o.objective == "min_cost") {
    r.fail("optimize.cost", "missing: objective \"min_cost\" needs a cost (an expression or a table of weights)");
  }
  if (auto v = t.get("v_required")) {
    if (o.objective != "min_cost")
      r.fail("optimize.v_required", "applies to objective = \"min_cost\" only (max_flutter maximises it)");
    o.v_required = r.number(*v, "optimize.v_required");
  } else if (o.objective == "min_cost") {
    r.fail("optimize.v_required", "missing: objective \"min_cost\" needs the required flutter value");
  }
  if (auto v = t.get("supercritical")) o.supercritical = r.boolean(*v, "optimize.supercritical");
  if (auto v = t.get("l1_max")) {
    if (!o.supercritical) r.fail("optimize.l1_max", "applies with supercritical = true only");
    o.l1_max = r.number(*v, "optimize.l1_max");
  }
  if (auto v = t.get("max_evaluations")) {
    o.max_evaluations = static_cast<int>(r.integer(*v, "optimize.max_evaluations", 1, 1000000));
  }
  if (auto v = t.get("tolerance")) {
    o.tolerance = r.number(*v, "optimize.tolerance");
    if (!(o.tolerance > 0 && o.tolerance < 1)) r.fail("optimize.tolerance", "must lie in (0, 1)");
  }
  if (auto v = t.get("l1_fd_step")) {
    o.l1_fd_step = r.number(*v, "optimize.l1_fd_step");
    if (!(o.l1_fd_step > 0 && o.l1_fd_step <= 0.1)) r.fail("optimize.l1_fd_step", "must lie in (0, 0.1]");
  }
  return o;
}
// ---- end [optimize] -----------------------------------------------------------------------------

// ---- [simulate] (aerobif simulate) -------------------------------------------------------------
SimulateSpec read_simulate(const Reader& r, const toml::table& root, bool required) {
  SimulateSpec sim;
  const toml::node* node = root.get("simulate");
  if (!node) {
    if (required)
      r.fail("simulate", "missing table [simulate] (at least t_end, or --set simulate.t_end=VALUE)");
    return sim;
  }
  sim.present = true;
  const toml::table& t = r.table(*node, "simulate");
  r.only_keys(t, "simulate",
              {"t_end", "dt_output", "initial", "perturb", "rtol", "atol", "method", "max_step", "max_steps"});
  auto positive = [&](const char* key, double& out) {
    if (auto v = t.get(key)) {
      out = r.number(*v, std::string("simulate.") + key);
      if (!(out > 0)) r.fail(std::string("simulate.") + key, "must be > 0");
      return true;
    }
    return false;
  };
  if (!positive("t_end", sim.t_end) && required)
    r.fail("simulate.t_end", "missing: give the final time (or --set simulate.t_end=VALUE)");
  // Time is a double: at t = 1e12 it resolves steps only to 1e-4 (t·2^-52), and the models'
  // dynamics (seconds for the built-in ones) would be lost in round-off long before t_end.
  if (sim.t_end > 1e12)
    r.fail("simulate.t_end", fmt::format("{:g} is too long to integrate: at most 1e12 (at t = 1e12 time itself "
                                         "resolves steps only to 1e-4)", sim.t_end));
  if (positive("dt_output", sim.dt_output) && sim.t_end > 0) {
    if (sim.dt_output > sim.t_end) r.fail("simulate.dt_output", "must not exceed t_end");
    if (sim.t_end / sim.dt_output > 1e8)
      r.fail("simulate.dt_output", fmt::format("too small: t_end/dt_output = {:.3g} samples (at most 1e8)",
                                               sim.t_end / sim.dt_output));
  }
  if (auto v = t.get("initial"))
    for (auto&& [k, x] : r.table(*v, "simulate.initial"))
      sim.initial.emplace_back(std::string(k.str()), r.number(x, "simulate.initial." + std::string(k.str())));
  if (auto v = t.get("perturb")) sim.perturb = r.number(*v, "simulate.perturb");
  if (required && sim.initial.empty() && !sim.perturb)
    r.fail("simulate", "give initial (a table: state = value) or perturb (a number: start from the "
                       "equilibrium plus this perturbation)");
  if (positive("rtol", sim.rtol) && (sim.rtol < 1e-14 || sim.rtol > 0.1))
    r.fail("simulate.rtol", "must lie in [1e-14, 0.1]");
  positive("atol", sim.atol);
  if (auto v = t.get("method")) {
    sim.method = r.string(*v, "simulate.method");
    if (sim.method != "bdf" && sim.method != "adams")
      r.fail("simulate.method", fmt::format("unknown method \"{}\" (expected \"bdf\" or \"adams\")", sim.method));
  }
  positive("max_step", sim.max_step);
  if (auto v = t.get("max_steps")) {
    sim.max_steps = r.integer(*v, "simulate.max_steps", 1, 1'000'000'000'000L);
  }
  return sim;
}
// ---- end [simulate] -----------------------------------------------------------------------------

// ---- [flutter] (aerobif flutter) ---------------------------------------------------------------
FlutterSpec read_flutter(const Reader& r, const toml::table& root) {
  FlutterSpec fl;
  const toml::node* node = root.get("flutter");
  if (!node) return fl;
  fl.present = true;
  const toml::table& t = r.table(*node, "flutter");
  r.only_keys(t, "flutter", {"range", "points", "k_range"});
  auto pair = [&](const char* key) -> std::optional<std::pair<double, double>> {
    const toml::node* v = t.get(key);
    if (!v) return std::nullopt;
    const std::string k = std::string("flutter.") + key;
    const toml::array& a = r.array(*v, k);
    if (a.size() != 2) r.fail(k, "expected two numbers [lo, hi]");
    const double lo = r.number(a[0], k + "[0]"), hi = r.number(a[1], k + "[1]");
    if (!(lo > 0)) r.fail(k, "lower end must be > 0");
    if (!(lo < hi)) r.fail(k, "empty range: need lo < hi");
    return std::pair{lo, hi};
  };
  fl.range = pair("range");
  fl.k_range = pair("k_range");
  if (auto v = t.get("points")) {
    fl.points = static_cast<int>(r.integer(*v, "flutter.points", 2, 100000));
  }
  return fl;
}
// ---- end [flutter] -----------------------------------------------------------------------------

// ---- [sweep] (aerobif sweep) -------------------------------------------------------------------
SweepSpec read_sweep(const Reader& r, const toml::table& root, const ContinuationSpec& c, bool required) {
  SweepSpec sw;
  const toml::node* node = root.get("sweep");
  if (!node) {
    if (required) r.fail("sweep", "missing table [sweep] (at least parameter and range)");
    return sw;
  }
  sw.present = true;
  const toml::table& t = r.table(*node, "sweep");
  r.only_keys(t, "sweep", {"parameter", "range", "seeds", "family", "ds", "ds_min", "ds_max", "max_points", "tolerance"});
  const toml::node* par = t.get("parameter");
  if (!par) r.fail("sweep.parameter", "missing: name the second parameter");
  sw.parameter = r.string(*par, "sweep.parameter");
  if (sw.parameter == c.parameter)
    r.fail("sweep.parameter", fmt::format("must differ from continuation.parameter ('{}')", c.parameter));
  const toml::node* range = t.get("range");
  if (!range) r.fail("sweep.range", "missing: give [lo, hi] of the second parameter");
  const toml::array& ra = r.array(*range, "sweep.range");
  if (ra.size() != 2) r.fail("sweep.range", "expected two numbers [lo, hi]");
  sw.lo = r.number(ra[0], "sweep.range[0]");
  sw.hi = r.number(ra[1], "sweep.range[1]");
  if (!(sw.lo < sw.hi)) r.fail("sweep.range", "empty range: need lo < hi");
  if (auto v = t.get("seeds")) {
    const toml::array& a = r.array(*v, "sweep.seeds");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string key = fmt::format("sweep.seeds[{}]", i);
      const double x = r.number(a[i], key);
      if (x < sw.lo || x > sw.hi) r.fail(key, fmt::format("{:g} lies outside sweep.range [{:g}, {:g}]", x, sw.lo, sw.hi));
      sw.seeds.push_back(x);
    }
  }
  if (auto v = t.get("family")) {
    const toml::table& ft = r.table(*v, "sweep.family");
    if (ft.empty()) r.fail("sweep.family", "empty: give NAME = [values] (a model parameter and its values)");
    for (auto&& [k, vals] : ft) {
      const std::string name(k.str()), key = "sweep.family." + name;
      if (name == sw.parameter || name == c.parameter)
        r.fail(key, "is a parameter of the sweep itself (choose another model parameter)");
      const toml::array& a = r.array(vals, key);
      if (a.empty()) r.fail(key, "needs at least one value");
      std::vector<double> xs;
      for (std::size_t i = 0; i < a.size(); ++i) xs.push_back(r.number(a[i], fmt::format("{}[{}]", key, i)));
      sw.family.emplace_back(name, std::move(xs));
    }
  }
  // Step defaults scale with the larger of the two ranges (the curve's arclength is measured in
  // (u, p_a, p_b, ...), and its parameter part spans about that much).
  cont::CurveSettings& cs = sw.curve;
  const double width = std::max(c.hi - c.lo, sw.hi - sw.lo);
  cs.ds = 0.01 * width;
  cs.ds_max = 0.02 * width;
  cs.ds_min = 1e-9 * std::max(1.0, width);
  cs.max_points = 400;
  cs.pa_min = c.lo, cs.pa_max = c.hi, cs.pb_min = sw.lo, cs.pb_max = sw.hi;
  auto positive = [&](const char* key, double& out) {
    if (auto v = t.get(key)) {
      out = r.number(*v, std::string("sweep.") + key);
      if (!(out > 0)) r.fail(std::string("sweep.") + key, "must be > 0");
    }
  };
  positive("ds", cs.ds);
  positive("ds_min", cs.ds_min);
  positive("ds_max", cs.ds_max);
  positive("tolerance", cs.tolerance);
  // A default step yields to the limits the file gives.
  if (!t.get("ds")) cs.ds = std::clamp(cs.ds, std::min(cs.ds_min, cs.ds_max), cs.ds_max);
  if (!(cs.ds_min <= cs.ds_max)) r.fail("sweep.ds_min", "must not exceed ds_max");
  if (!(cs.ds_min <= cs.ds && cs.ds <= cs.ds_max))
    r.fail("sweep.ds", fmt::format("must lie in [ds_min, ds_max] = [{:g}, {:g}]", cs.ds_min, cs.ds_max));
  if (auto v = t.get("max_points")) {
    cs.max_points = static_cast<int>(r.integer(*v, "sweep.max_points", 2, 10000000));
  }
  return sw;
}
// ---- end [sweep] -------------------------------------------------------------------------------

}  // namespace

CaseSpec read_case_file(const std::string& path, const std::vector<std::string>& overrides,
                        CaseUse use) {
  CaseSpec spec;
  spec.path = path;
  check_input_file(path, path, "-");  // a FIFO or a device is refused before it is opened
  spec.name = case_name(path);
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, fmt::format("line {}, column {}", e.source().begin.line, e.source().begin.column),
                     fmt::format("malformed TOML: {}", e.description()));
  }
  for (const std::string& o : overrides) apply_override(root, o, spec);
  const Reader r(path);
  r.only_keys(root, "", {"model", "continuation", "plot", "simulate", "flutter", "sweep", "optimize"});
  spec.model = read_model(r, root);
  spec.has_continuation = use == CaseUse::diagram || use == CaseUse::sweep || root.get("continuation") != nullptr;
  if (spec.has_continuation) spec.continuation = read_continuation(r, root, spec.periodic);
  spec.plot = read_plot_settings(root.get("plot"), path);  // [plot]: input/plot_settings.cpp
  spec.simulate = read_simulate(r, root, use == CaseUse::simulate);
  spec.flutter = read_flutter(r, root);  // [flutter]
  if (spec.has_continuation) spec.sweep = read_sweep(r, root, spec.continuation, use == CaseUse::sweep);  // [sweep]
  spec.optimize = read_optimize(r, root, use == CaseUse::optimize);  // [optimize]
  return spec;
}

}  // namespace aerobif
