#include "aerobif/model_adapters/builtin_hgw.hpp"

#include <fmt/format.h>
#include <set>
#include <toml++/toml.h>

#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"
#include "models/hgw/hgw_model.hpp"

namespace aerobif {
namespace {

/// Reads one [model.options] value (TOML text) into the typed Options field.
class OptionReader {
 public:
  OptionReader(const CaseSpec& spec) : spec_(spec) {}
  toml::node_view<const toml::node> parse(const std::string& name, const std::string& text) {
    key_ = "model.options." + name;
    try {  // the case reader writes strings escaped (toml_quoted); anything else is still input
      table_ = toml::parse("v = " + text);
    } catch (const toml::parse_error& e) {
      throw InputError(spec_.path, key_, fmt::format("unreadable value {} ({})", text, e.description()));
    }
    return toml::node_view<const toml::node>(table_.get("v"));
  }
  /// An integer in [lo, hi], checked before it is narrowed to int.
  int integer(const std::string& name, const std::string& text, long lo, long hi) {
    auto v = parse(name, text);
    if (!v.is_integer()) throw InputError(spec_.path, key_, "expected an integer");
    return static_cast<int>(checked_integer(static_cast<long long>(v.as_integer()->get()), lo, hi, spec_.path, key_));
  }
  bool boolean(const std::string& name, const std::string& text) {
    auto v = parse(name, text);
    if (!v.is_boolean()) throw InputError(spec_.path, key_, "expected true or false");
    return v.as_boolean()->get();
  }
  std::string string(const std::string& name, const std::string& text, std::set<std::string> allowed) {
    auto v = parse(name, text);
    if (!v.is_string()) throw InputError(spec_.path, key_, "expected a string");
    const std::string s = v.as_string()->get();
    if (!allowed.count(s)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
      throw InputError(spec_.path, key_, fmt::format("unknown value \"{}\" (expected one of {})", s, list));
    }
    return s;
  }

 private:
  const CaseSpec& spec_;
  toml::table table_;
  std::string key_;
};

}  // namespace

ModelInstance make_hgw_model(const CaseSpec& spec) {
  models::hgw::Options opt;
  OptionReader rd(spec);
  for (const auto& [name, text] : spec.model.options) {
    if (name == "preset") opt.preset = rd.string(name, text, {"hgw", "hgw20", "goland"});
    else if (name == "modes_v") opt.modes_v = rd.integer(name, text, 0, 40);  // the model's limits
    else if (name == "modes_w") opt.modes_w = rd.integer(name, text, 0, 40);
    else if (name == "modes_phi") opt.modes_phi = rd.integer(name, text, 0, 40);
    else if (name == "quadrature_points") opt.quadrature_points = rd.integer(name, text, 1, 2000);
    else if (name == "aero") opt.aero = rd.string(name, text, {"quasi_steady_theodorsen", "relative_wind", "qs0"});
    else if (name == "trim") opt.trim = rd.boolean(name, text);
    else if (name == "atmosphere") opt.atmosphere = rd.string(name, text, {"fixed", "isa"});
    else
      throw InputError(spec.path, "model.options." + name,
                       "unknown option (expected one of: aero, atmosphere, modes_phi, modes_v, "
                       "modes_w, preset, quadrature_points, trim)");
  }
  std::shared_ptr<const models::hgw::HgwModel> wing;
  try {
    wing = std::make_shared<const models::hgw::HgwModel>(opt);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw InputError(spec.path, colon == std::string::npos ? "model.options" : what.substr(0, colon),
                     colon == std::string::npos ? what : what.substr(colon + 2));
  }
  ModelInstance m;
  m.kind = "hgw";
  m.system = cont::wrap(wing);
  m.state_names = wing->state_names();
  m.param_names = wing->param_names();
  m.monitor_names = wing->monitor_names();
  m.params = wing->default_params();
  for (std::size_t i = 0; i < m.param_names.size(); ++i) m.units.emplace_back(m.param_names[i], wing->param_units()[i]);
  for (std::size_t i = 0; i < m.state_names.size(); ++i) m.units.emplace_back(m.state_names[i], wing->state_units()[i]);
  for (std::size_t i = 0; i < m.monitor_names.size(); ++i)
    m.units.emplace_back(m.monitor_names[i], wing->monitor_units()[i]);
  m.monitors = [wing](const cont::Vec& u, const cont::Vec& p, cont::Vec& out) {
    out.resize(static_cast<int>(wing->monitor_names().size()));
    wing->monitors(u, p, out);
  };
  m.check_params = [wing](const cont::Vec& p) { return wing->check_params(p); };
  m.describe_mode = [wing](const cont::CVec& v) {
    const models::hgw::Participation part = wing->participation(v);
    return std::vector<std::pair<std::string, double>>{
        {"v", part.v}, {"w", part.w}, {"phi", part.phi},
        {"share_v", part.share_v}, {"share_w", part.share_w}, {"share_phi", part.share_phi}};
  };
  m.options = {{"preset", fmt::format("\"{}\"", opt.preset)},
               {"modes_v", std::to_string(opt.modes_v)},
               {"modes_w", std::to_string(opt.modes_w)},
               {"modes_phi", std::to_string(opt.modes_phi)},
               {"quadrature_points", std::to_string(opt.quadrature_points)},
               {"aero", fmt::format("\"{}\"", opt.aero)},
               {"trim", opt.trim ? "true" : "false"},
               {"atmosphere", fmt::format("\"{}\"", opt.atmosphere)}};
  m.default_measure = "v_mid";
  return m;
}

}  // namespace aerobif
