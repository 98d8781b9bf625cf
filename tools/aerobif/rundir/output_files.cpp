#include "aerobif/rundir/output_files.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include <fmt/format.h>

#include "aerobif/input/input_check.hpp"

namespace aerobif {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json vec_json(const cont::Vec& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(number_or_null(v[i]));
  return a;
}

void put_integrate_stats(nlohmann::json& integration, const cont::IntegrateStats& stats) {
  integration["steps"] = stats.steps;
  integration["rhs_evals"] = stats.rhs_evals;
  integration["jacobian_evals"] = stats.jacobian_evals;
  integration["error_test_failures"] = stats.error_test_failures;
  integration["nonlinear_failures"] = stats.nonlinear_failures;
}

std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

namespace {

std::string toml_key(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  return bare ? k : toml_quoted(k);
}

std::string toml_value(const toml::node& n);

std::string toml_array(const toml::array& a) {
  std::string s = "[";
  for (std::size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + toml_value(*a.get(i));
  return s + "]";
}

std::string toml_inline(const toml::table& t) {
  std::string s = "{";
  bool first = true;
  for (const auto& [k, v] : t) {
    s += (first ? " " : ", ") + toml_key(std::string(k.str())) + " = " + toml_value(v);
    first = false;
  }
  return s + (first ? "}" : " }");
}

std::string toml_value(const toml::node& n) {
  if (const auto* s = n.as_string()) return toml_quoted(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = n.as_floating_point()) {
    std::string text = shortest(f->get());
    if (text.find_first_of(".eni") == std::string::npos) text += ".0";  // a float stays a float
    return text;
  }
  if (const auto* a = n.as_array()) return toml_array(*a);
  if (const auto* t = n.as_table()) return toml_inline(*t);
  std::ostringstream os;  // dates and times: toml++'s own text
  n.visit([&](const auto& x) { os << x; });
  return os.str();
}

void toml_section(const toml::table& t, const std::string& path, std::string& out) {
  // An inline table (start = { x = 1.0 }) stays on its key's line; other tables become sections.
  for (const auto& [k, v] : t)
    if (!v.is_table() || v.as_table()->is_inline())
      out += toml_key(std::string(k.str())) + " = " + toml_value(v) + "\n";
  for (const auto& [k, v] : t) {
    if (!v.is_table() || v.as_table()->is_inline()) continue;
    const std::string sub = path.empty() ? toml_key(std::string(k.str())) : path + "." + toml_key(std::string(k.str()));
    if (!out.empty()) out += "\n";
    out += "[" + sub + "]\n";
    toml_section(*v.as_table(), sub, out);
  }
}

}  // namespace

std::string toml_text(const toml::table& t) {
  std::string out;
  toml_section(t, "", out);
  return out;
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string jacobian_not_finite(const cont::Mat& J, const cont::Vec& u, const std::vector<std::string>& states) {
  auto name = [&](int i) {
    return i < static_cast<int>(states.size()) ? states[static_cast<std::size_t>(i)] : fmt::format("u{}", i + 1);
  };
  for (int j = 0; j < J.cols(); ++j)
    for (int i = 0; i < J.rows(); ++i)
      if (!std::isfinite(J(i, j))) {
        std::string at;
        for (int k = 0; k < u.size(); ++k) at += fmt::format("{}{} = {:.10g}", k ? ", " : "", name(k), u[k]);
        return fmt::format("the Jacobian is not finite at the equilibrium {} (d({}')/d{} = {}): an infinite derivative "
                           "there (as of x^0.5 at x = 0) leaves no eigenvalues to judge the equilibrium by",
                           at, name(i), name(j), J(i, j));
      }
  return "";
}

}  // namespace aerobif
