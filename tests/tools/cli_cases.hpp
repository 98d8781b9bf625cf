// Case files the command tests share, and a helper to edit one.
#pragma once
#include <doctest/doctest.h>
#include <string>

namespace clitest {

/// The Brusselator (a = 1): a supercritical Hopf point at b = 1 + a² = 2 with omega = a, stable
/// LCOs for b > 2. [continuation] is its last table, so keys can be appended to it.
inline const std::string kBrusselatorCase = R"([model]
states = ["x", "y"]
[model.parameters]
a = 1.0
b = 1.0
[model.equations]
x = "a - (b + 1)*x + x^2*y"
y = "b*x - x^2*y"
[continuation]
parameter = "b"
range     = [1.0, 3.0]
start     = { x = 1.0, y = 1.0 }
)";

/// `text` with its first `from` replaced by `to` (which must be there).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace clitest
