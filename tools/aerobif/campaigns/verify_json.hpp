// Numbers between verify's C++ and its JSON files (diagram.json read, verify.json written):
// null stands for NaN both ways, since JSON has no NaN.
#pragma once
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include <cont/types.hpp>

namespace aerobif::verify {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
inline double num_of(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }
inline cont::Vec vec_of(const nlohmann::json& a) {
  cont::Vec v(static_cast<int>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<int>(i)] = num_of(a[i]);
  return v;
}

/// |a − b| / |b|, NaN when b is zero or either is not finite.
inline double rel_diff(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || b == 0.0) return kNaN;
  return std::abs(a - b) / std::abs(b);
}

/// A relative difference for the terminal, "-" where there is none.
inline std::string fmt_rel(double r) { return std::isfinite(r) ? fmt::format("{:.2e}", r) : std::string("-"); }

}  // namespace aerobif::verify
