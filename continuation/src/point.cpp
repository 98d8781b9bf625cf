#include "cont/point.hpp"

#include <fmt/format.h>

namespace cont {

std::string_view to_string(PointType type) {
  switch (type) {
    case PointType::EP: return "EP";
    case PointType::UZ: return "UZ";
    case PointType::LP: return "LP";
    case PointType::HB: return "HB";
    case PointType::BP: return "BP";
    case PointType::LPC: return "LPC";
    case PointType::PD: return "PD";
    case PointType::NS: return "NS";
    case PointType::BT: return "BT";
    case PointType::CP: return "CP";
    case PointType::GH: return "GH";
    case PointType::ZH: return "ZH";
    case PointType::HH: return "HH";
  }
  return "?";
}

std::string_view to_string(Located located) {
  return located == Located::converged ? "converged" : "guess";
}

std::vector<const SpecialPoint*> Branch::special_points(PointType type) const {
  std::vector<const SpecialPoint*> out;
  for (const auto& sp : special)
    if (sp.type == type) out.push_back(&sp);
  return out;
}

std::pair<std::string, int> Labeler::next(PointType type) {
  const int k = ++count_[type];
  return {fmt::format("{}{}", to_string(type), k), k};
}

void Labeler::reserve(PointType type, int ordinal) {
  count_[type] = std::max(count_[type], ordinal);
}

}  // namespace cont
