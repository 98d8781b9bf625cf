#include "aerobif/input/plot_settings.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <set>

#include "aerobif/input/input_error.hpp"

namespace aerobif {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& reason) {
  throw InputError(file, "plot." + key, reason);
}

double number(const toml::node& n, const std::string& file, const std::string& key) {
  if (auto v = n.as_floating_point(); v && std::isfinite(v->get())) return v->get();
  if (auto v = n.as_integer()) return static_cast<double>(v->get());
  fail(file, key, "expected a finite number");
}

/// [lo, hi] with lo < hi (`positive`: both > 0, for a size).
std::pair<double, double> pair_of(const toml::node& n, const std::string& file, const std::string& key,
                                  bool positive) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 2) fail(file, key, positive ? "expected [width, height]" : "expected two numbers [lo, hi]");
  const double lo = number((*a)[0], file, key + "[0]");
  const double hi = number((*a)[1], file, key + "[1]");
  if (positive && !(lo > 0 && hi > 0)) fail(file, key, "width and height must be > 0 (inches)");
  if (positive && (lo > 50 || hi > 50)) fail(file, key, "width and height are in inches: at most 50");
  if (!positive && !(lo < hi)) fail(file, key, "empty range: need lo < hi");
  return {lo, hi};
}

/// A string or an array of strings (at least one).
std::vector<std::string> strings(const toml::node& n, const std::string& file, const std::string& key) {
  if (auto s = n.as_string()) return {s->get()};
  const toml::array* a = n.as_array();
  if (!a || a->empty()) fail(file, key, "expected a string or a non-empty array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto s = (*a)[i].as_string();
    if (!s) fail(file, fmt::format("{}[{}]", key, i), "expected a string");
    out.push_back(s->get());
  }
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

}  // namespace

PlotSpec read_plot_settings(const toml::node* node, const std::string& file) {
  PlotSpec p;
  if (!node) return p;
  const toml::table* t = node->as_table();
  if (!t) throw InputError(file, "plot", "expected a table");
  static const std::set<std::string> keys{"dpi", "format", "measure", "size", "title", "units", "xlim", "ylim"};
  for (auto&& [k, v] : *t)
    if (!keys.count(std::string(k.str())))
      fail(file, std::string(k.str()), "unknown key (expected one of: dpi, format, measure, size, title, units, xlim, ylim)");
  if (auto v = t->get("measure")) {
    p.measures = strings(*v, file, "measure");
    for (const auto& m : p.measures)
      if (m.empty() || m.find(',') != std::string::npos) fail(file, "measure", fmt::format("bad measure name '{}'", m));
    p.measure = p.measures.front();
  }
  if (auto v = t->get("units")) {
    auto s = v->as_string();
    if (!s || (s->get() != "si" && s->get() != "imperial")) fail(file, "units", "expected \"si\" or \"imperial\"");
    p.units = s->get();
  }
  if (auto v = t->get("size")) p.size = pair_of(*v, file, "size", true);
  if (auto v = t->get("dpi")) {
    auto i = v->as_integer();
    if (!i || i->get() < 50 || i->get() > 2400) fail(file, "dpi", "expected an integer in [50, 2400]");
    p.dpi = static_cast<int>(i->get());
  }
  if (auto v = t->get("format")) {
    p.formats = strings(*v, file, "format");
    for (const auto& f : p.formats)
      if (f != "png" && f != "pdf" && f != "svg") fail(file, "format", fmt::format("'{}': expected png, pdf or svg", f));
  }
  if (auto v = t->get("xlim")) p.xlim = pair_of(*v, file, "xlim", false);
  if (auto v = t->get("ylim")) p.ylim = pair_of(*v, file, "ylim", false);
  if (auto v = t->get("title")) {
    auto s = v->as_string();
    if (!s) fail(file, "title", "expected a string (\"\" for none)");
    p.title = s->get();
  }
  return p;
}

void check_plot_measures(const PlotSpec& spec, const std::vector<std::string>& known, const std::string& file) {
  for (const auto& m : spec.measures)
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      std::string names;
      for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
      fail(file, "measure", fmt::format("unknown measure '{}' (known: {})", m, names));
    }
}

toml::table plot_settings_table(const PlotSpec& spec, const std::string& default_measure) {
  toml::table t;
  if (spec.measures.size() > 1) {
    toml::array a;
    for (const auto& m : spec.measures) a.push_back(m);
    t.insert("measure", a);
  } else {
    t.insert("measure", spec.measure.empty() ? default_measure : spec.measure);
  }
  t.insert("units", spec.units);
  if (spec.size) t.insert("size", toml::array{spec.size->first, spec.size->second});
  if (spec.dpi > 0) t.insert("dpi", spec.dpi);
  if (!spec.formats.empty()) {
    toml::array a;
    for (const auto& f : spec.formats) a.push_back(f);
    t.insert("format", a);
  }
  if (spec.xlim) t.insert("xlim", toml::array{spec.xlim->first, spec.xlim->second});
  if (spec.ylim) t.insert("ylim", toml::array{spec.ylim->first, spec.ylim->second});
  if (spec.title) t.insert("title", *spec.title);
  return t;
}

std::vector<std::string> plot_script_args(const std::string& run_dir, const PlotSpec& spec, bool with_measure,
                                          const std::string& units) {
  // "--key=value": a value may start with '-' (a negative limit).
  std::vector<std::string> a{run_dir};
  if (with_measure && !spec.measures.empty()) a.push_back("--measure=" + joined(spec.measures));
  a.push_back("--units=" + (units.empty() ? spec.units : units));
  if (spec.size) a.push_back(fmt::format("--size={},{}", spec.size->first, spec.size->second));
  if (spec.dpi > 0) a.push_back(fmt::format("--dpi={}", spec.dpi));
  if (!spec.formats.empty()) a.push_back("--format=" + joined(spec.formats));
  if (spec.xlim) a.push_back(fmt::format("--xlim={},{}", spec.xlim->first, spec.xlim->second));
  if (spec.ylim) a.push_back(fmt::format("--ylim={},{}", spec.ylim->first, spec.ylim->second));
  if (spec.title) a.push_back("--title=" + *spec.title);
  return a;
}

}  // namespace aerobif
