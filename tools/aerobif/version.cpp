#include "aerobif/version.hpp"

namespace aerobif {
std::string version() { return AEROBIF_VERSION; }
}  // namespace aerobif
