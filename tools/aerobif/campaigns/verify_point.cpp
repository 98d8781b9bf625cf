#include "aerobif/campaigns/verify_point.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "aerobif/campaigns/equilibrium.hpp"
#include "aerobif/input/input_error.hpp"

namespace aerobif::verify {
namespace {
using nlohmann::json;

double parse_number(const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(key, text, "expected a number");
}

}  // namespace

const char* mode_name(Mode mode) {
  return mode == Mode::orbit ? "orbit" : mode == Mode::orbit_unstable ? "orbit_unstable"
       : mode == Mode::orbit_unknown ? "orbit_unknown_stability"
       : mode == Mode::equilibrium ? "equilibrium" : "branch_periodic";
}

VerifyPoint find_label(const Context& c, const std::string& label) {
  const std::string where = c.diagram_path.string();
  VerifyPoint pt;
  pt.key = label;
  try {
    const json& branches = c.doc.at("branches");
    std::vector<std::string> known;
    for (const json& br : branches)
      for (const json& sp : br.at("special")) {
        known.push_back(sp.value("label", ""));
        if (!pt.special && sp.value("label", "") == label) {
          pt.special = &sp;
          pt.branch = &br;
        }
      }
    if (!pt.special) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where, label, fmt::format("no such label (labels: {})", list.empty() ? "none" : list));
    }
    pt.p = pt.special->at("p").get<double>();
    pt.what = label;
    if (pt.branch->value("kind", "equilibrium") == "periodic") {
      pt.orbit = orbit_of(*pt.special, c.names.n, where);
      const std::optional<bool> st = stability_of(*pt.special);
      pt.mode = !st ? Mode::orbit_unknown : *st ? Mode::orbit : Mode::orbit_unstable;
    } else {
      pt.u_guess = vec_of(pt.special->at("u"));
      pt.mode = Mode::equilibrium;
    }
  } catch (const json::exception& e) {
    throw InputError(where, "-", fmt::format("unexpected content: {}", e.what()));
  }
  return pt;
}

VerifyPoint find_branch_point(const Context& c, int branch_id, const std::string& p_text) {
  const std::string where = c.diagram_path.string();
  const int n = c.names.n;
  VerifyPoint pt;
  pt.key = "--p";
  try {
    const json& branches = c.doc.at("branches");
    for (const json& br : branches)
      if (br.at("id").get<int>() == branch_id) pt.branch = &br;
    if (!pt.branch) {
      std::string ids;
      for (const json& br : branches) ids += (ids.empty() ? "" : ", ") + std::to_string(br.at("id").get<int>());
      throw InputError(where, "--branch", fmt::format("no branch {} (branches: {})", branch_id, ids));
    }
    const double p = parse_number("--p", p_text);
    pt.p = p;
    const std::vector<double> ps = p_list(*pt.branch);
    const std::vector<int> found = brackets_of(ps, p);
    if (found.empty()) {
      const auto [lo, hi] = std::minmax_element(ps.begin(), ps.end());
      throw InputError(where, "--p",
                       ps.empty() ? fmt::format("branch {} has no points", branch_id)
                                  : fmt::format("{} = {} lies outside branch {} ({} from {:.10g} to {:.10g})", c.pname,
                                                p_text, branch_id, c.pname, *lo, *hi));
    }
    pt.what = fmt::format("branch {} at {} = {}", branch_id, c.pname, p_text);
    const json& pts = pt.branch->at("points");
    if (pt.branch->value("kind", "equilibrium") == "periodic") {
      pt.mode = Mode::branch_periodic;
      // The equilibrium at p: Newton from the nearest point of the equilibrium branch the LCO
      // branch comes from (its HB), else of any equilibrium branch, else zeros.
      const std::string from = pt.branch->value("from", "");
      const json* eq_branch = nullptr;
      for (const json& br : branches)
        if (br.value("kind", "") != "periodic")
          for (const json& sp : br.at("special"))
            if (sp.value("label", "") == from) eq_branch = &br;
      double best = INFINITY;
      for (const json& br : branches) {
        if (br.value("kind", "") == "periodic" || (eq_branch && &br != eq_branch)) continue;
        for (const json& q : br.at("points"))
          if (std::abs(num_of(q.at("p")) - p) < best) {
            best = std::abs(num_of(q.at("p")) - p);
            pt.u_guess = vec_of(q.at("u"));
          }
      }
      if (pt.u_guess.size() != n) pt.u_guess = cont::Vec::Zero(n);
    } else {
      pt.mode = Mode::equilibrium;
      const int i = found.front();
      const double a = ps[static_cast<std::size_t>(i)], b = ps[static_cast<std::size_t>(i + 1)];
      const double s = (p - a) / (b - a);
      const cont::Vec ua = vec_of(pts[static_cast<std::size_t>(i)].at("u"));
      const cont::Vec ub = vec_of(pts[static_cast<std::size_t>(i + 1)].at("u"));
      if (ua.size() != n || ub.size() != n)
        throw InputError(where, "--p", fmt::format("the branch points around {} = {} have {} and {} states, the model {}",
                                                   c.pname, p_text, ua.size(), ub.size(), n));
      pt.u_guess = (1 - s) * ua + s * ub;
    }
  } catch (const json::exception& e) {
    throw InputError(where, "-", fmt::format("unexpected content: {}", e.what()));
  }
  return pt;
}

cont::Vec equilibrium_at(const Context& c, const VerifyPoint& pt, const SampledOrbit* sampled, std::string& note) {
  const int n = c.names.n;
  cont::Vec u_eq;
  cont::Vec u = pt.u_guess.size() == n ? pt.u_guess : sampled ? sampled->mean : cont::Vec::Zero(n);
  const std::string why = find_equilibrium(*c.model.system, c.params, u);
  if (why.empty()) u_eq = u;
  else if (pt.mode == Mode::equilibrium || pt.mode == Mode::branch_periodic)
    throw InputError(c.diagram_path.string(), pt.key, fmt::format("no equilibrium found by Newton at {}: {}", param_text(c, pt.p), why));
  else
    note = fmt::format("no equilibrium found by Newton from the orbit mean ({}): the mean is used as centre", why);
  if (!why.empty()) u_eq = sampled->mean;
  return u_eq;
}

}  // namespace aerobif::verify
