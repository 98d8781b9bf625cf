// What the HGW model's parameters, options, states and monitors mean, as data: the one source of
// `aerobif describe` for the wing and of the tables in docs/wing-model.md. Names and units are
// those of parameters.hpp and hgw_model.hpp (tests/hgw/test_descriptions.cpp holds them equal).
#pragma once
#include <string>
#include <vector>

namespace models::hgw {

/// One continuable parameter of [model.parameters].
struct ParameterInfo {
  std::string name;     ///< as in parameter_names()
  std::string unit;     ///< as in parameter_units() (ASCII)
  std::string meaning;  ///< one line
  std::string range;    ///< what check_parameters() admits, e.g. "(0, 1e4]"; "any" when unchecked
};
/// In parameter_names() order.
const std::vector<ParameterInfo>& parameter_info();

/// One option of [model.options] (not continuable).
struct OptionInfo {
  std::string name;
  std::string type;     ///< "string", "integer", "boolean"
  std::string values;   ///< the admissible values or range
  std::string fallback; ///< the default, as TOML text
  std::string meaning;
};
/// In the order of Options' fields.
const std::vector<OptionInfo>& option_info();

/// One monitor (a physical output computed from the state).
struct MonitorInfo {
  std::string name, unit, meaning;
};
/// In monitor_names() order.
const std::vector<MonitorInfo>& monitor_info();

}  // namespace models::hgw
