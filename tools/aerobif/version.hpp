// Version string of the aerobif tools.
#pragma once
#include <string>

namespace aerobif {
/// "0.1.0" — the project version from CMake.
std::string version();
}  // namespace aerobif
