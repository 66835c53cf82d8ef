#include "core/labelling.h"

#include <unordered_set>

namespace pcan::core {

const GroupRecord* Labelling::findGroup(std::uint32_t id) const {
  for (const auto& g : groups) {
    if (g.id == id) return &g;
  }
  return nullptr;
}

Status Labelling::validate(std::size_t pointCount, const std::vector<std::uint64_t>& mapPixelCounts) const {
  if (pointGroup.size() != pointCount) {
    return makeError(ErrorCode::CountMismatch, "labelling has " + std::to_string(pointGroup.size()) +
                                                   " point entries for " + std::to_string(pointCount) + " points");
  }
  std::unordered_set<std::uint32_t> ids;
  for (const auto& g : groups) {
    if (g.id == kNoGroup || !ids.insert(g.id).second) {
      return makeError(ErrorCode::InvalidValue, "group id " + std::to_string(g.id) + " is reserved or used twice");
    }
    for (const auto& px : g.invalidPixels) {
      if (px.map >= mapPixelCounts.size() || px.pixel >= mapPixelCounts[px.map]) {
        return makeError(ErrorCode::InvalidValue, "group " + std::to_string(g.id) + " names pixel " +
                                                      std::to_string(px.pixel) + " of map " + std::to_string(px.map) +
                                                      ", which does not exist");
      }
    }
  }
  for (std::size_t i = 0; i < pointGroup.size(); ++i) {
    if (pointGroup[i] != kNoGroup && !ids.contains(pointGroup[i])) {
      return makeError(ErrorCode::InvalidValue, "point " + std::to_string(i) + " is in group " +
                                                    std::to_string(pointGroup[i]) + ", which does not exist");
    }
  }
  return {};
}

}  // namespace pcan::core
