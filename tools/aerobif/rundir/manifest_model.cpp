#include "aerobif/rundir/manifest_model.hpp"

namespace aerobif {

void add_user_monitors_and_units(toml::table& model, const ModelSpec& spec) {
  if (!spec.monitors.empty()) {
    toml::table monitors;
    for (const auto& m : spec.monitors) {
      if (m.unit.empty()) {
        monitors.insert(m.name, m.expression);
      } else {
        toml::table one;
        one.insert("expression", m.expression);
        one.insert("unit", m.unit);
        one.is_inline(true);
        monitors.insert(m.name, std::move(one));
      }
    }
    model.insert("monitors", std::move(monitors));
  }
  if (!spec.units.empty()) {
    toml::table units;
    for (const auto& [name, unit] : spec.units) units.insert(name, unit);
    model.insert("units", std::move(units));
  }
}

}  // namespace aerobif
