// models/hgw/descriptions.hpp: the description tables name exactly the model's parameters,
// monitors and options, with the model's units (they feed `aerobif describe` and the docs).
#include <doctest/doctest.h>
#include <map>
#include <string>

#include "models/hgw/descriptions.hpp"
#include "models/hgw/hgw_model.hpp"
#include "models/hgw/parameters.hpp"

namespace hgw = models::hgw;

TEST_SUITE("hgw-descriptions") {

TEST_CASE("hgw descriptions: one entry per parameter in order with the model's unit") {
  const auto& info = hgw::parameter_info();
  REQUIRE(info.size() == hgw::parameter_names().size());
  for (std::size_t i = 0; i < info.size(); ++i) {
    CAPTURE(info[i].name);
    CHECK(info[i].name == hgw::parameter_names()[i]);
    CHECK(info[i].unit == hgw::parameter_units()[i]);
    CHECK(!info[i].meaning.empty());
    CHECK(!info[i].range.empty());
  }
}

TEST_CASE("hgw descriptions: one entry per monitor in order with the model's unit") {
  const hgw::HgwModel wing({.modes_v = 1, .modes_w = 1, .modes_phi = 1});
  const auto& info = hgw::monitor_info();
  REQUIRE(info.size() == wing.monitor_names().size());
  for (std::size_t i = 0; i < info.size(); ++i) {
    CHECK(info[i].name == wing.monitor_names()[i]);
    CHECK(info[i].unit == wing.monitor_units()[i]);
  }
}

TEST_CASE("hgw descriptions: the options' defaults are those of models::hgw::Options") {
  const hgw::Options o;
  std::map<std::string, std::string> defaults;
  for (const auto& opt : hgw::option_info()) defaults[opt.name] = opt.fallback;
  CHECK(defaults.size() == 8);
  CHECK(defaults["preset"] == "\"" + o.preset + "\"");
  CHECK(defaults["modes_v"] == std::to_string(o.modes_v));
  CHECK(defaults["modes_w"] == std::to_string(o.modes_w));
  CHECK(defaults["modes_phi"] == std::to_string(o.modes_phi));
  CHECK(defaults["quadrature_points"] == std::to_string(o.quadrature_points));
  CHECK(defaults["aero"] == "\"" + o.aero + "\"");
  CHECK(defaults["trim"] == (o.trim ? "true" : "false"));
  CHECK(defaults["atmosphere"] == "\"" + o.atmosphere + "\"");
}

}  // TEST_SUITE
