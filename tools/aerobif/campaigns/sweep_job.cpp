#include "aerobif/campaigns/sweep_job.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "aerobif/input/input_error.hpp"

namespace aerobif {
namespace fs = std::filesystem;
namespace {

std::string known_params(const ModelInstance& m) {
  std::string s;
  for (const auto& n : m.param_names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Every combination of the family's values, in file order (the last name varies fastest).
std::vector<std::vector<std::pair<std::string, double>>> family_members(const SweepSpec& sw) {
  std::vector<std::vector<std::pair<std::string, double>>> out{{}};
  for (const auto& [name, values] : sw.family) {
    std::vector<std::vector<std::pair<std::string, double>>> next;
    for (const auto& prefix : out)
      for (double v : values) {
        auto s = prefix;
        s.emplace_back(name, v);
        next.push_back(std::move(s));
      }
    out = std::move(next);
  }
  return out;
}

}  // namespace

SweepJob prepare_sweep(const std::string& case_file, const std::vector<std::string>& set, const std::string& out_dir) {
  SweepJob job;
  job.spec = read_case_file(case_file, set, CaseUse::sweep);
  const CaseSpec& spec = job.spec;
  const SweepSpec& sw = spec.sweep;
  job.probe = make_model(spec);
  const ModelInstance& probe = job.probe;
  const int pa = probe.param_index(spec.continuation.parameter);
  if (pa < 0)
    throw InputError(spec.path, "continuation.parameter",
                     fmt::format("unknown parameter '{}' (known: {})", spec.continuation.parameter, known_params(probe)));
  const int pb = probe.param_index(sw.parameter);
  if (pb < 0)
    throw InputError(spec.path, "sweep.parameter",
                     fmt::format("unknown parameter '{}' (known: {})", sw.parameter, known_params(probe)));
  for (const auto& [name, values] : sw.family)
    if (probe.param_index(name) < 0)
      throw InputError(spec.path, "sweep.family." + name, fmt::format("unknown parameter (known: {})", known_params(probe)));
  const double base = probe.params[pb];
  if (base < sw.lo || base > sw.hi)
    throw InputError(spec.path, "sweep.range",
                     fmt::format("does not contain {} = {:g}, where the first diagram runs (set it in "
                                 "[model.parameters] or widen the range)", sw.parameter, base));
  std::vector<double> values{base};
  for (double s : sw.seeds)
    if (std::find(values.begin(), values.end(), s) == values.end()) values.push_back(s);

  job.family = !sw.family.empty();
  job.dir = out_dir.empty() ? fs::path("runs") / spec.name : fs::path(out_dir);
  const auto sets = family_members(sw);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    SweepMember m;
    m.index = job.family ? static_cast<int>(i) + 1 : 0;
    m.set = sets[i];
    m.spec = spec;
    m.lpc_curves = spec.periodic.enabled;  // LPC curves need cycles; the diagrams do not
    m.spec.periodic.enabled = false;
    m.model = make_model(spec);  // a fresh instance per member: systems are not thread-safe
    for (const auto& [name, v] : m.set) m.model.params[m.model.param_index(name)] = v;
    m.pa = pa;
    m.pb = pb;
    m.rel = job.family ? fmt::format("members/{}/", m.index) : "";
    m.root = job.dir / m.rel;
    for (double v : values) {
      cont::Vec p = m.model.params;
      p[pa] = spec.continuation.lo;
      p[pb] = v;
      if (const std::string bad = m.model.check_params(p); !bad.empty()) {
        const std::string name = bad.substr(0, bad.find(':'));
        const std::string reason = bad.find(':') == std::string::npos ? bad : bad.substr(bad.find(':') + 2);
        std::string key = "model.parameters." + name;
        if (name == sw.parameter) key = v == base ? "model.parameters." + name : "sweep.seeds";
        for (const auto& [fname, fv] : m.set)
          if (fname == name) key = "sweep.family." + name;
        throw InputError(spec.path, key, reason);
      }
    }
    plan_member(m, values);
    job.members.push_back(std::move(m));
  }
  job.elapsed.assign(job.members.size(), std::nan(""));
  return job;
}

}  // namespace aerobif
