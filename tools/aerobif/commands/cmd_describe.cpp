// `aerobif describe`: see cmd_describe.hpp. The description is built once as JSON; the text form
// prints that document as tables.
#include "aerobif/commands/cmd_describe.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/run_directory.hpp"
#include "models/hgw/descriptions.hpp"
#include "models/hgw/parameters.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// A number for the text tables: shortest round-trip, "-" when not finite.
std::string num(const json& v) {
  if (v.is_number()) return shortest(v.get<double>());
  if (v.is_null()) return "-";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

/// A --set value (TOML text) as a TOML node; bad input naming the key when it does not parse.
toml::table parse_value(const std::string& key, const std::string& text) {
  try {
    return toml::parse("v = " + text);
  } catch (const toml::parse_error& e) {
    throw InputError("--set", key, fmt::format("unreadable value {} ({}; strings need quotes: '\"goland\"')", text,
                                               e.description()));
  }
}

/// The case of a bare built-in model name: its default options, --set applied (model.options.KEY
/// and bare parameter names only: there is no file to hold other tables).
CaseSpec builtin_case(const std::string& name, const std::vector<std::string>& set) {
  CaseSpec spec;
  spec.path = name;
  spec.name = name;
  spec.model.builtin = name;
  spec.has_continuation = false;
  for (const std::string& s : set) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set", s, "expected NAME=VALUE");
    std::string key = s.substr(0, eq);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    const std::string value = s.substr(eq + 1);
    const toml::table t = parse_value(key, value);
    if (key.rfind("model.options.", 0) == 0) {
      spec.model.options.emplace_back(key.substr(14), value);
    } else if (key.find('.') == std::string::npos) {
      const toml::node* v = t.get("v");
      if (!v->is_number()) throw InputError("--set", key, "expected a number");
      spec.model.parameters.emplace_back(key, v->value_or(0.0));
      spec.set_parameters.push_back(key);
    } else {
      throw InputError("--set", key, "describing a built-in model takes a parameter or model.options.KEY only");
    }
  }
  return spec;
}

/// What a state of the wing is: "q_v2" -> "out-of-plane bending, mode 2 (modal coordinate)".
std::string hgw_state_meaning(const std::string& name) {
  const bool rate = name.rfind("dq_", 0) == 0;
  std::string rest = name.substr(rate ? 3 : 2);
  std::string field, mode;
  for (const char* f : {"phi", "v", "w"})
    if (rest.rfind(f, 0) == 0) {
      field = f;
      mode = rest.substr(std::string(f).size());
      break;
    }
  const std::string what = field == "v" ? "out-of-plane bending" : field == "w" ? "in-plane bending" : "torsion";
  const std::string shape = field == "phi" ? "sine mode, tip value 1" : "clamped-free mode, tip value 2";
  return fmt::format("{} mode {} ({}): {}", what, mode, shape, rate ? "rate of the modal coordinate" : "modal coordinate");
}

json describe_model(const CaseSpec& spec, const ModelInstance& m) {
  json d;
  d["model"] = m.kind;
  const bool hgw = m.kind == "hgw";
  // Defaults: the wing's preset (before the case's values); a user model's are the case's own.
  cont::Vec defaults = m.params;
  if (hgw) {
    std::string preset = "hgw";
    for (const auto& [k, v] : m.options)
      if (k == "preset") preset = toml::parse("v = " + v).get("v")->value_or(std::string("hgw"));
    defaults = models::hgw::preset_parameters(preset);
  }
  json params = json::array();
  for (std::size_t i = 0; i < m.param_names.size(); ++i) {
    const int k = static_cast<int>(i);
    json p = {{"name", m.param_names[i]}, {"unit", m.unit_of(m.param_names[i])},
              {"value", number_or_null(m.params[k])}, {"default", number_or_null(defaults[k])}};
    if (hgw) {
      const auto& info = models::hgw::parameter_info();
      const auto it = std::find_if(info.begin(), info.end(), [&](const auto& x) { return x.name == m.param_names[i]; });
      if (it != info.end()) p["meaning"] = it->meaning, p["range"] = it->range;
    } else {
      p["meaning"] = "parameter of the case's equations";
      p["range"] = "any finite number";
    }
    params.push_back(std::move(p));
  }
  d["parameters"] = std::move(params);
  json options = json::array();
  if (hgw)
    for (const auto& info : models::hgw::option_info()) {
      json o = {{"name", info.name}, {"type", info.type}, {"values", info.values}, {"default", info.fallback},
                {"meaning", info.meaning}};
      for (const auto& [k, v] : m.options)
        if (k == info.name) o["value"] = v;
      options.push_back(std::move(o));
    }
  d["options"] = std::move(options);
  json states = json::array();
  for (const auto& s : m.state_names) {
    json st = {{"name", s}, {"unit", m.unit_of(s)}};
    st["meaning"] = hgw ? hgw_state_meaning(s) : "state of the case's equations";
    states.push_back(std::move(st));
  }
  d["states"] = std::move(states);
  json monitors = json::array();
  for (const auto& name : m.monitor_names) {
    json mo = {{"name", name}, {"unit", m.unit_of(name)}};
    if (hgw)
      for (const auto& info : models::hgw::monitor_info())
        if (info.name == name) mo["meaning"] = info.meaning;
    for (const auto& um : spec.model.monitors)  // a user model's [model.monitors]: its expression
      if (um.name == name) {
        mo["expression"] = um.expression;
        mo["meaning"] = name + " = " + um.expression;
      }
    monitors.push_back(std::move(mo));
  }
  d["monitors"] = std::move(monitors);
  d["participation_groups"] = participation_groups(m);
  d["default_measure"] = spec.plot.measure.empty() ? m.default_measure : spec.plot.measure;
  if (!hgw) {
    json eqs = json::object();
    for (const auto& [s, e] : spec.model.equations) eqs[s] = e;
    d["equations"] = std::move(eqs);
  }
  return d;
}

json describe_settings(const CaseSpec& spec) {
  json out;
  const ContinuationSpec& c = spec.continuation;
  const cont::Settings& s = c.settings;
  json start = json::object();
  for (const auto& [k, v] : c.start) start[k] = v;
  out["continuation"] = {{"parameter", c.parameter}, {"range", {c.lo, c.hi}}, {"start", start}, {"ds", s.ds},
                         {"ds_min", s.ds_min},        {"ds_max", s.ds_max},   {"max_points", s.max_points},
                         {"tolerance", s.tolerance},  {"at", s.at}};
  // Which way the runs go: given (direction or the sign of ds), else the default.
  out["continuation"]["direction"] = c.direction < 0 ? "down" : c.direction > 0 ? "up" : "not given: up from the start, both ways from --from";
  const PeriodicSpec& per = spec.periodic;
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json("per run, from the branch's scale"); };
  const auto range = per.range.value_or(std::make_pair(c.lo, c.hi));
  out["periodic"] = {{"enabled", per.enabled}, {"ntst", per.ntst},  {"ncol", per.ncol},
                     {"max_points", per.max_points}, {"range", {range.first, range.second}},
                     {"ds", opt(per.ds)}, {"ds_min", opt(per.ds_min)}, {"ds_max", opt(per.ds_max)},
                     {"direction", per.direction < 0   ? "down"
                                   : per.direction > 0 ? "up"
                                                       : "both ways from --from; from a Hopf point where the cycles are"}};
  if (spec.sweep.present) {
    const SweepSpec& sw = spec.sweep;
    json fam = json::object();
    for (const auto& [k, v] : sw.family) fam[k] = v;
    out["sweep"] = {{"parameter", sw.parameter}, {"range", {sw.lo, sw.hi}}, {"seeds", sw.seeds}, {"family", fam},
                    {"ds", sw.curve.ds}, {"ds_min", sw.curve.ds_min}, {"ds_max", sw.curve.ds_max},
                    {"max_points", sw.curve.max_points}, {"tolerance", sw.curve.tolerance}};
  }
  return out;
}

void print_text(const json& d) {
  if (d.contains("case_file"))
    fmt::print("case {} ({}): model {}\n", d["case"].get<std::string>(), d["case_file"].get<std::string>(),
               d["model"].get<std::string>());
  else
    fmt::print("model {}\n", d["model"].get<std::string>());
  if (d.contains("equations")) {
    fmt::print("\nequations (d(state)/dt):\n");
    for (const auto& [s, e] : d["equations"].items()) fmt::print("  {}' = {}\n", s, e.get<std::string>());
  }
  fmt::print("\nparameters ([model.parameters]):\n  {:<12} {:<8} {:>18} {:>18}  {:<36} {}\n", "name", "unit", "value",
             "default", "range", "meaning");
  for (const json& p : d["parameters"])
    fmt::print("  {:<12} {:<8} {:>18} {:>18}  {:<36} {}\n", p["name"].get<std::string>(), p["unit"].get<std::string>(),
               num(p["value"]), num(p["default"]), p.value("range", ""), p.value("meaning", ""));
  if (!d["options"].empty()) {
    fmt::print("\noptions ([model.options], not continuable):\n  {:<18} {:<26} {:<26} {}\n", "name", "value", "default",
               "values: meaning");
    for (const json& o : d["options"])
      fmt::print("  {:<18} {:<26} {:<26} {}: {}\n", o["name"].get<std::string>(), o.value("value", "-"),
                 o["default"].get<std::string>(), o["values"].get<std::string>(), o["meaning"].get<std::string>());
  }
  fmt::print("\nstates ({}):\n", d["states"].size());
  for (const json& s : d["states"])
    fmt::print("  {:<12} {:<8} {}\n", s["name"].get<std::string>(), s["unit"].get<std::string>(),
               s.value("meaning", ""));
  fmt::print("\nmonitors ({}):\n", d["monitors"].size());
  for (const json& s : d["monitors"])
    fmt::print("  {:<12} {:<8} {}\n", s["name"].get<std::string>(), s["unit"].get<std::string>(),
               s.value("meaning", ""));
  std::string groups;
  for (const json& g : d["participation_groups"]) groups += (groups.empty() ? "" : ", ") + g.get<std::string>();
  fmt::print("\nparticipation groups (special_points.csv share_*): {}\n", groups);
  fmt::print("default plot measure: {}\n", d["default_measure"].get<std::string>());
  if (d.contains("settings")) {
    for (const auto& [table, values] : d["settings"].items()) {
      fmt::print("\n[{}]\n", table == "periodic" ? "continuation.periodic" : table);
      for (const auto& [k, v] : values.items()) {
        std::string text;
        if (v.is_array()) {
          for (const json& x : v) text += (text.empty() ? "" : ", ") + num(x);
          text = "[" + text + "]";
        } else if (v.is_object()) {
          for (const auto& [sk, sv] : v.items()) text += (text.empty() ? "" : ", ") + sk + " = " + num(sv);
          text = text.empty() ? (k == "start" ? "{} (every state 0)" : "{}") : "{ " + text + " }";
        } else {
          text = num(v);
        }
        fmt::print("  {:<12} = {}\n", k, text);
      }
    }
  }
}

}  // namespace

CLI::App* add_describe_command(CLI::App& app, DescribeOptions& o) {
  auto* ds = app.add_subcommand("describe", "Describe a model (parameters with meaning, unit, default and range; "
                                            "options; states; monitors) or a case file (its resolved model and "
                                            "continuation settings)");
  ds->add_option("target", o.target, "a built-in model (hgw) or a case file (TOML)")->required();
  ds->add_option("--set", o.set, "override NAME=VALUE: a parameter or a dotted key (e.g. model.options.modes_v=2)");
  ds->add_flag("--json", o.json, "print one JSON document instead of tables");
  return ds;
}

int run_describe(const DescribeOptions& opt) {
  const std::vector<std::string> builtins{"hgw"};
  const bool is_builtin = std::find(builtins.begin(), builtins.end(), opt.target) != builtins.end();
  json d;
  CaseSpec spec;
  if (is_builtin && !fs::exists(opt.target)) {
    spec = builtin_case(opt.target, opt.set);
  } else {
    if (!fs::exists(opt.target))
      throw InputError(opt.target, "-", "no such file, and not a built-in model (known: hgw)");
    // A flow-solver case ([cfd]) has no model: say so rather than call [cfd] an unknown key.
    try {
      const toml::table root = toml::parse_file(opt.target);
      if (root.contains("cfd") && !root.contains("model"))
        throw InputError(opt.target, "cfd", "a flow-solver case has no model to describe (its keys: docs/case-file.md, [cfd])");
    } catch (const toml::parse_error&) {
      // read_case_file reports it, with line and column
    }
    spec = read_case_file(opt.target, opt.set, CaseUse::flutter);  // [continuation] optional, read if present
    d["case"] = spec.name;
    d["case_file"] = spec.path;
  }
  const ModelInstance model = make_model(spec);
  if (const std::string bad = model.check_params(model.params); !bad.empty()) {
    const auto colon = bad.find(':');
    throw InputError(spec.path, "model.parameters." + bad.substr(0, colon),
                     colon == std::string::npos ? bad : bad.substr(colon + 2));
  }
  d.update(describe_model(spec, model));
  if (spec.has_continuation) d["settings"] = describe_settings(spec);
  if (opt.json) fmt::print("{}\n", d.dump(1));
  else print_text(d);
  return exit_ok;
}

}  // namespace aerobif
