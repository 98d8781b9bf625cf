#include "aerobif/campaigns/simulate_start.hpp"

#include <fmt/format.h>

#include "aerobif/campaigns/equilibrium.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_files.hpp"  // jacobian_not_finite

namespace aerobif {
namespace {

/// [simulate].initial as a full state vector, or an empty vector when not given.
cont::Vec initial_table(const CaseSpec& spec, const ModelInstance& model) {
  const auto& given = spec.simulate.initial;
  if (given.empty()) return {};
  const int n = static_cast<int>(model.state_names.size());
  cont::Vec u = cont::Vec::Zero(n);
  for (const auto& [name, value] : given) {
    const int k = model.state_index(name);
    if (k < 0) throw InputError(spec.path, "simulate.initial." + name, "unknown state");
    u[k] = value;
  }
  if (static_cast<int>(given.size()) != n) {
    std::string missing;
    for (const auto& s : model.state_names) {
      bool found = false;
      for (const auto& [name, v] : given) found = found || name == s;
      if (!found) missing += (missing.empty() ? "" : ", ") + s;
    }
    throw InputError(spec.path, "simulate.initial",
                     fmt::format("partial table: give every state or none (missing: {})", missing));
  }
  return u;
}

}  // namespace

Start initial_state(const CaseSpec& spec, const ModelInstance& model) {
  Start s;
  const cont::Vec table = initial_table(spec, model);
  if (!spec.simulate.perturb) {
    s.u0 = table;
    return s;
  }
  const cont::System& sys = *model.system;
  const int n = sys.dim();
  cont::Vec u = table.size() ? table : cont::Vec::Zero(n);
  const std::string why = find_equilibrium(sys, model.params, u, &s.newton_iterations);
  if (!why.empty())
    throw InputError(spec.path, "simulate.perturb",
                     fmt::format("no equilibrium found by Newton from {}: {}",
                                 table.size() ? "simulate.initial" : "the zero state", why));
  cont::Mat J(n, n);
  sys.jacobian(u, model.params, J);
  if (const std::string bad = jacobian_not_finite(J, u, model.state_names); !bad.empty())
    throw InputError(spec.path, "simulate.perturb", bad + " (start from simulate.initial without perturb)");
  // Rightmost eigenvalue; for a complex pair, the eigenvector rotated so that its largest
  // component is real, then its real part (leading_mode).
  const Leading lead = leading_mode(J);
  s.from_equilibrium = true;
  s.equilibrium = u;
  s.direction = lead.d;
  s.eigenvalue = lead.lambda;
  s.u0 = u + *spec.simulate.perturb * lead.d;
  return s;
}

}  // namespace aerobif
