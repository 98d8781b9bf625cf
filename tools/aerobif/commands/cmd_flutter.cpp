// `aerobif flutter`: see cmd_flutter.hpp. The parameters are the case's [model.parameters] with
// --set applied; the HGW model is rebuilt from the resolved [model.options].
#include "aerobif/commands/cmd_flutter.hpp"
#include "aerobif/rundir/output_files.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <toml++/toml.h>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/version.hpp"
#include "models/hgw/linear_flutter.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
namespace hgw = models::hgw;

constexpr double kFt = 0.3048;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json participation_json(const hgw::Participation& p) {
  return {{"v", p.v}, {"w", p.w}, {"phi", p.phi}, {"share_v", p.share_v}, {"share_w", p.share_w},
          {"share_phi", p.share_phi}};
}

/// The HGW options of the case, from the resolved [model.options] (TOML value texts).
hgw::Options hgw_options(const ModelInstance& model) {
  hgw::Options o;
  for (const auto& [name, text] : model.options) {
    const toml::table t = toml::parse("v = " + text);
    const toml::node* v = t.get("v");
    if (name == "preset") o.preset = v->value_or(std::string());
    else if (name == "modes_v") o.modes_v = static_cast<int>(v->value_or(int64_t{0}));
    else if (name == "modes_w") o.modes_w = static_cast<int>(v->value_or(int64_t{0}));
    else if (name == "modes_phi") o.modes_phi = static_cast<int>(v->value_or(int64_t{0}));
    else if (name == "quadrature_points") o.quadrature_points = static_cast<int>(v->value_or(int64_t{0}));
    else if (name == "aero") o.aero = v->value_or(std::string());
    else if (name == "trim") o.trim = v->value_or(false);
    else if (name == "atmosphere") o.atmosphere = v->value_or(std::string());
  }
  return o;
}

json crossing_json(const hgw::FlutterPoint& c, const hgw::Sweep& s) {
  json j = {{"V", c.V}, {"V_ft_s", c.V / kFt}, {"omega", c.omega}, {"f_hz", c.omega / (2 * std::numbers::pi)},
            {"k", c.k}, {"mode", c.mode + 1}, {"direction", c.direction > 0 ? "destabilising" : "restabilising"},
            {"participation", participation_json(c.participation)}};
  if (c.mode >= 0) j["mode_dominant"] = s.modes[static_cast<std::size_t>(c.mode)].dominant;
  return j;
}

/// The resolved [model.options] as typed JSON ("modes_v": 2, "trim": false, "aero": "qs0"): each
/// option's TOML value text read back as its TOML type.
json options_json(const ModelInstance& model) {
  json out = json::object();
  for (const auto& [name, text] : model.options) {
    const toml::table t = toml::parse("v = " + text);
    const toml::node* v = t.get("v");
    if (const auto* s = v->as_string()) out[name] = s->get();
    else if (const auto* i = v->as_integer()) out[name] = i->get();
    else if (const auto* f = v->as_floating_point()) out[name] = number_or_null(f->get());
    else if (const auto* b = v->as_boolean()) out[name] = b->get();
    else out[name] = text;  // not written by the case reader (numbers, booleans, strings only)
  }
  return out;
}

}  // namespace

int run_flutter(const FlutterOptions& opt) {
  const CaseSpec spec = read_case_file(opt.case_file, opt.set, CaseUse::flutter);
  if (opt.method != "state_space" && opt.method != "k")
    throw InputError("--method", opt.method, "expected \"state_space\" or \"k\"");
  if (!opt.units.empty() && opt.units != "si" && opt.units != "imperial")
    throw InputError("--units", opt.units, "expected \"si\" or \"imperial\"");
  const ModelInstance model = make_model(spec);
  if (model.kind != "hgw")
    throw InputError(spec.path, "model.builtin", "aerobif flutter needs the built-in HGW model (builtin = \"hgw\")");
  if (const std::string bad = model.check_params(model.params); !bad.empty()) {
    const auto colon = bad.find(':');
    throw InputError(spec.path, "model.parameters." + bad.substr(0, colon),
                     colon == std::string::npos ? bad : bad.substr(colon + 2));
  }
  const hgw::HgwModel wing(hgw_options(model));
  const Eigen::VectorXd p = model.params;
  const FlutterSpec& fl = spec.flutter;
  const bool kmethod = opt.method == "k";
  std::pair<double, double> range{0, 0};
  if (!kmethod) {
    if (fl.range) {
      range = *fl.range;
    } else if (spec.has_continuation && spec.continuation.parameter == "V") {
      range = {spec.continuation.lo, spec.continuation.hi};
      if (!(range.first > 0))
        throw InputError(spec.path, "flutter.range", "missing: the continuation range starts at V <= 0; give [V_lo, V_hi]");
    } else {
      throw InputError(spec.path, "flutter.range", "missing: give [V_lo, V_hi] (no continuation in V to default to)");
    }
  }
  const std::pair<double, double> k_range = fl.k_range.value_or(std::pair{0.05, 3.0});
  const std::string units = !opt.units.empty() ? opt.units : spec.plot.units;

  hgw::Sweep sweep;
  if (kmethod) {
    std::vector<double> ks(static_cast<std::size_t>(fl.points));
    for (int i = 0; i < fl.points; ++i)  // geometric spacing: as fine in V at both ends
      ks[static_cast<std::size_t>(i)] = k_range.first * std::pow(k_range.second / k_range.first, double(i) / (fl.points - 1));
    sweep = hgw::k_method_sweep(wing, p, ks, true);
  } else {
    sweep = hgw::state_space_sweep(wing, p, hgw::linspace(range.first, range.second, fl.points),
                                   hgw::newton_equilibria(wing, p));
  }

  // The input is sound: from here on results are written.
  const fs::path dir = opt.out_dir.empty() ? fs::path("runs") / (spec.name + "-flutter") : fs::path(opt.out_dir);
  const RunDirectoryLock lock(dir, {{"vg.csv", "flutter.json", "vg.png", "vg.svg", "vf.png", "vf.svg"}, {}},
                              opt.force, "--out", joined_command(opt.argv));
  {
    // vg.csv in long form: one row per (mode, sweep point), modes one after another, each in
    // increasing V. k = omega b / V (the k-method's sweep variable; for state space computed).
    const double b = p[model.param_index("b")];
    std::ostringstream csv;
    csv << "V,mode,g,f_hz,omega,k,dominant\n";
    for (std::size_t i = 0; i < sweep.modes.size(); ++i) {
      const auto& md = sweep.modes[i];
      for (std::size_t j = 0; j < sweep.abscissa.size(); ++j) {
        const double k = kmethod ? sweep.abscissa[j] : md.omega[j] * b / md.V[j];
        csv << fmt::format("{},{},{},{},{},{},{}\n", md.V[j], i + 1, md.g[j], md.omega[j] / (2 * std::numbers::pi),
                           md.omega[j], k, md.dominant);
      }
    }
    write_atomically(dir / "vg.csv", csv.str());
  }
  json doc;
  doc["case"] = spec.name;
  doc["case_file"] = spec.path;
  doc["method"] = kmethod ? "k" : "state_space";
  doc["description"] = kmethod ? "Theodorsen k-method, full C(k), linear beam (v and phi fields)"
                               : "eigenvalues of the state-space Jacobian about the equilibrium at each V";
  doc["damping_convention"] = "g = 2 Re(lambda)/|lambda| (NASTRAN g = 2 zeta); g > 0 unstable";
  doc["units"] = units;
  doc["points"] = fl.points;
  if (kmethod) doc["k_range"] = {k_range.first, k_range.second};
  else doc["range"] = {range.first, range.second};
  doc["model_options"] = options_json(model);
  doc["parameters"] = json::object();
  for (std::size_t i = 0; i < model.param_names.size(); ++i) doc["parameters"][model.param_names[i]] = p[static_cast<int>(i)];
  doc["found"] = sweep.flutter.found;
  if (sweep.flutter.found) {
    doc["V_F"] = sweep.flutter.V;
    doc["V_F_ft_s"] = sweep.flutter.V / kFt;
    doc["omega_F"] = sweep.flutter.omega;
    doc["f_F_hz"] = sweep.flutter.omega / (2 * std::numbers::pi);
    doc["k_F"] = sweep.flutter.k;
    doc["flutter"] = crossing_json(sweep.flutter, sweep);
  } else {
    doc["V_F"] = nullptr;
    doc["omega_F"] = nullptr;
  }
  doc["crossings"] = json::array();
  for (const auto& c : sweep.crossings) doc["crossings"].push_back(crossing_json(c, sweep));
  doc["modes"] = json::array();
  for (std::size_t i = 0; i < sweep.modes.size(); ++i) {
    const auto& md = sweep.modes[i];
    double gmin = INFINITY, gmax = -INFINITY;
    for (double g : md.g)
      if (std::isfinite(g)) gmin = std::min(gmin, g), gmax = std::max(gmax, g);
    doc["modes"].push_back({{"mode", i + 1}, {"dominant", md.dominant},
                            {"participation", participation_json(md.participation)},
                            {"omega_first", num(md.omega.front())}, {"omega_last", num(md.omega.back())},
                            {"g_min", num(gmin)}, {"g_max", num(gmax)}});
  }
  doc["aerobif_version"] = version();
  doc["aerobif_commit"] = git_commit();
  write_atomically(dir / "flutter.json", doc.dump(1));

  if (!opt.quiet) {
    if (sweep.flutter.found)
      fmt::print("flutter of {} ({}): V_F = {:.7g} m/s ({:.6g} ft/s), omega_F = {:.6g} rad/s ({:.5g} Hz), k = {:.4g}, "
                 "mode {} ({}-dominant) -> {}\n",
                 spec.name, doc["method"].get<std::string>(), sweep.flutter.V, sweep.flutter.V / kFt,
                 sweep.flutter.omega, sweep.flutter.omega / (2 * std::numbers::pi), sweep.flutter.k,
                 sweep.flutter.mode + 1, sweep.modes[static_cast<std::size_t>(sweep.flutter.mode)].dominant,
                 dir.string());
    else
      fmt::print("flutter of {} ({}): no flutter in the range -> {}\n", spec.name, doc["method"].get<std::string>(),
                 dir.string());
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_vg.py", plot_script_args(dir.string(), spec.plot, false, units));
    if (!warn.empty())
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
    else if (!opt.quiet)
      fmt::print("  plot: {}, {}\n", (dir / "vg.png").string(), (dir / "vf.png").string());
  }
  return 0;
}

}  // namespace aerobif
