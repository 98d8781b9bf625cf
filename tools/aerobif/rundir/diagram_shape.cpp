#include "aerobif/rundir/diagram_shape.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <vector>

#include "aerobif/input/input_error.hpp"

namespace aerobif {
using nlohmann::json;

namespace {

std::string type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "binary data";
  }
}

/// Walks a document, naming each value by its path ("branches[0].points[3].p").
class Shape {
 public:
  explicit Shape(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, path.empty() ? "-" : path, reason);
  }
  static std::string key(const std::string& path, const std::string& k) { return path.empty() ? k : path + "." + k; }
  static std::string index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

  const json& expect(const json& j, const std::string& path, bool ok, const char* what) const {
    if (!ok) fail(path, fmt::format("expected {}, got {}", what, type_name(j)));
    return j;
  }
  const json& object(const json& j, const std::string& path) const { return expect(j, path, j.is_object(), "an object"); }
  const json& array(const json& j, const std::string& path) const { return expect(j, path, j.is_array(), "an array"); }
  /// The member `k` of the object `j`: required, or nullptr when absent and optional.
  const json* member(const json& j, const std::string& path, const std::string& k, bool required = true) const {
    const auto it = j.find(k);
    if (it == j.end()) {
      if (required) fail(key(path, k), "missing");
      return nullptr;
    }
    return &*it;
  }
  const json& field(const json& j, const std::string& path, const std::string& k) const { return *member(j, path, k); }
  void string(const json& j, const std::string& path) const { expect(j, path, j.is_string(), "a string"); }
  void number(const json& j, const std::string& path) const { expect(j, path, j.is_number(), "a number"); }
  void number_or_null(const json& j, const std::string& path) const {
    expect(j, path, j.is_number() || j.is_null(), "a number or null");
  }
  void integer(const json& j, const std::string& path) const {
    expect(j, path, j.is_number_integer() || j.is_number_unsigned(), "an integer");
  }
  void optional_string(const json& j, const std::string& path, const std::string& k) const {
    if (const json* v = member(j, path, k, false)) string(*v, key(path, k));
  }
  /// An array of `n` numbers (n < 0: any length), `each` saying what they are.
  void numbers(const json& j, const std::string& path, long n, const char* each = "one per state") const {
    array(j, path);
    if (n >= 0 && static_cast<long>(j.size()) != n)
      fail(path, fmt::format("expected {} numbers ({}), got {}", n, each, j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) number(j[i], index(path, i));
  }
  std::vector<std::string> strings(const json& j, const std::string& path) const {
    array(j, path);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
      string(j[i], index(path, i));
      out.push_back(j[i].get<std::string>());
    }
    return out;
  }

 private:
  std::string file_;
};

}  // namespace

void check_diagram_shape(const json& doc, const std::string& file, const std::string& measure_given) {
  const Shape s(file);
  s.object(doc, "");
  s.string(s.field(doc, "", "parameter"), "parameter");
  const std::vector<std::string> states = s.strings(s.field(doc, "", "states"), "states");
  if (states.empty()) s.fail("states", "empty: a diagram has at least one state");
  std::vector<std::string> monitors;
  if (const json* m = s.member(doc, "", "monitors", false)) monitors = s.strings(*m, "monitors");
  const json& units = s.object(s.field(doc, "", "units"), "units");
  for (const auto& [k, v] : units.items()) s.string(v, Shape::key("units", k));
  s.optional_string(doc, "", "default_measure");
  s.optional_string(doc, "", "plot_units");
  s.optional_string(doc, "", "status");

  // The measure the plot draws, as plot_diagram.py resolves it.
  std::string measure = measure_given;
  if (measure.empty()) {
    const json* d = s.member(doc, "", "default_measure", false);
    measure = d && !d->get<std::string>().empty() ? d->get<std::string>() : states.front();
  }
  const bool is_norm = measure == "norm";
  const bool is_state = std::find(states.begin(), states.end(), measure) != states.end();
  const bool is_monitor = std::find(monitors.begin(), monitors.end(), measure) != monitors.end();
  if (!is_norm && !is_state && !is_monitor) {
    std::vector<std::string> known = states;
    known.insert(known.end(), monitors.begin(), monitors.end());
    known.push_back("norm");
    std::sort(known.begin(), known.end());
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    s.fail(measure_given.empty() ? "default_measure" : "--measure",
           fmt::format("unknown measure '{}' (known: {})", measure, list));
  }
  const long n = static_cast<long>(states.size());
  // The measure's value at an equilibrium point or the extremes of a periodic one.
  auto measured = [&](const json& pt, const std::string& path, bool periodic) {
    if (periodic) {
      s.numbers(s.field(pt, path, "min"), Shape::key(path, "min"), n);
      s.numbers(s.field(pt, path, "max"), Shape::key(path, "max"), n);
    } else {
      s.numbers(s.field(pt, path, "u"), Shape::key(path, "u"), n);
    }
    if (const json* m = s.member(pt, path, "monitors", !is_state && !is_norm)) {
      const std::string mpath = Shape::key(path, "monitors");
      s.object(*m, mpath);
      if (is_monitor) {
        const json& v = s.field(*m, mpath, measure);
        const std::string vpath = Shape::key(mpath, measure);
        if (periodic) {
          s.object(v, vpath);
          s.number_or_null(s.field(v, vpath, "min"), Shape::key(vpath, "min"));
          s.number_or_null(s.field(v, vpath, "max"), Shape::key(vpath, "max"));
        } else {
          s.number_or_null(v, vpath);
        }
      }
    }
  };
  const json& branches = s.array(s.field(doc, "", "branches"), "branches");
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const std::string bp = Shape::index("branches", b);
    const json& br = s.object(branches[b], bp);
    s.integer(s.field(br, bp, "id"), Shape::key(bp, "id"));
    std::string kind = "equilibrium";
    if (const json* k = s.member(br, bp, "kind", false)) {
      s.string(*k, Shape::key(bp, "kind"));
      kind = k->get<std::string>();
      if (kind != "equilibrium" && kind != "periodic")
        s.fail(Shape::key(bp, "kind"), fmt::format("unknown kind \"{}\" (expected \"equilibrium\" or \"periodic\")", kind));
    }
    const bool periodic = kind == "periodic";
    s.string(s.field(br, bp, "from"), Shape::key(bp, "from"));  // the plot's legend
    const json& points = s.array(s.field(br, bp, "points"), Shape::key(bp, "points"));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string pp = Shape::index(Shape::key(bp, "points"), i);
      const json& pt = s.object(points[i], pp);
      s.number(s.field(pt, pp, "p"), Shape::key(pp, "p"));
      if (const json* st = s.member(pt, pp, "stable", false))
        s.expect(*st, Shape::key(pp, "stable"), st->is_boolean() || st->is_null(), "true, false or null");
      measured(pt, pp, periodic);
    }
    if (const json* sps = s.member(br, bp, "special", false)) {
      const std::string sp_path = Shape::key(bp, "special");
      s.array(*sps, sp_path);
      for (std::size_t i = 0; i < sps->size(); ++i) {
        const std::string pp = Shape::index(sp_path, i);
        const json& sp = s.object((*sps)[i], pp);
        s.string(s.field(sp, pp, "label"), Shape::key(pp, "label"));
        s.string(s.field(sp, pp, "type"), Shape::key(pp, "type"));
        s.number(s.field(sp, pp, "p"), Shape::key(pp, "p"));
        for (const char* k : {"omega", "l1"})
          if (const json* v = s.member(sp, pp, k, false)) s.number_or_null(*v, Shape::key(pp, k));
        s.optional_string(sp, pp, "criticality");
        s.optional_string(sp, pp, "located");
        if (sp.at("type") != "EP") measured(sp, pp, periodic);
      }
    }
  }
}

void check_sweep_shape(const json& doc, const std::string& file) {
  const Shape s(file);
  s.object(doc, "");
  const std::vector<std::string> names = s.strings(s.field(doc, "", "parameters"), "parameters");
  if (names.size() != 2) s.fail("parameters", fmt::format("expected two names, got {}", names.size()));
  const json& units = s.object(s.field(doc, "", "units"), "units");
  for (const auto& [k, v] : units.items()) s.string(v, Shape::key("units", k));
  const json& ranges = s.array(s.field(doc, "", "ranges"), "ranges");
  if (ranges.size() != 2) s.fail("ranges", fmt::format("expected two ranges, got {}", ranges.size()));
  for (std::size_t i = 0; i < 2; ++i) {
    s.numbers(ranges[i], Shape::index("ranges", i), -1);
    if (ranges[i].size() != 2) s.fail(Shape::index("ranges", i), "expected [lo, hi]");
  }
  s.optional_string(doc, "", "plot_units");
  s.optional_string(doc, "", "status");
  auto curves = [&](const json& cs, const std::string& path) {
    s.array(cs, path);
    for (std::size_t c = 0; c < cs.size(); ++c) {
      const std::string cp = Shape::index(path, c);
      const json& cv = s.object(cs[c], cp);
      s.integer(s.field(cv, cp, "id"), Shape::key(cp, "id"));
      s.string(s.field(cv, cp, "type"), Shape::key(cp, "type"));
      const json& pts = s.array(s.field(cv, cp, "points"), Shape::key(cp, "points"));
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const std::string pp = Shape::index(Shape::key(cp, "points"), i);
        s.numbers(s.field(s.object(pts[i], pp), pp, "p"), Shape::key(pp, "p"), 2, "one per parameter");
      }
      const json& sps = s.array(s.field(cv, cp, "special"), Shape::key(cp, "special"));
      for (std::size_t i = 0; i < sps.size(); ++i) {
        const std::string pp = Shape::index(Shape::key(cp, "special"), i);
        const json& sp = s.object(sps[i], pp);
        s.string(s.field(sp, pp, "label"), Shape::key(pp, "label"));
        s.string(s.field(sp, pp, "type"), Shape::key(pp, "type"));
        s.numbers(s.field(sp, pp, "p"), Shape::key(pp, "p"), 2, "one per parameter");
        s.optional_string(sp, pp, "located");
      }
    }
  };
  if (const json* members = s.member(doc, "", "members", false)) {
    s.array(*members, "members");
    for (std::size_t m = 0; m < members->size(); ++m) {
      const std::string mp = Shape::index("members", m);
      const json& mb = s.object((*members)[m], mp);
      s.integer(s.field(mb, mp, "index"), Shape::key(mp, "index"));
      if (const json* set = s.member(mb, mp, "set", false)) {
        s.object(*set, Shape::key(mp, "set"));
        for (const auto& [k, v] : set->items()) s.number(v, Shape::key(Shape::key(mp, "set"), k));
      }
      curves(s.field(mb, mp, "curves"), Shape::key(mp, "curves"));
    }
  } else {
    curves(s.field(doc, "", "curves"), "curves");
  }
}

}  // namespace aerobif
