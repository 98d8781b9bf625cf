#include "aerobif/rundir/output_files.hpp"

#include <cmath>
#include <ctime>

#include <fmt/format.h>

namespace aerobif {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json vec_json(const cont::Vec& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(number_or_null(v[i]));
  return a;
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
