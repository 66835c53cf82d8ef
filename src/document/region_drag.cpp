#include "document/region_drag.h"

namespace pcan::document {

core::Result<RegionDrag> RegionDrag::start(Document& doc, std::size_t map, std::uint32_t mapPixel,
                                           selection::Similarity similarity, selection::CombineMode mode) {
  const core::Dataset& d = doc.dataset();
  if (map >= d.maps.size()) return core::makeError(core::ErrorCode::InvalidArgument, "no such panoramic map");
  if (mapPixel >= d.maps[map].pixelCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "pixel " + std::to_string(mapPixel) + " is outside the map");
  }
  auto hierarchy = doc.indexes().regionHierarchy(map, similarity);
  if (!hierarchy) return hierarchy.error();
  const std::uint32_t cols = d.maps[map].cols;
  auto growth = selection::RegionGrowth::grow(hierarchy.value(), mapPixel / cols, mapPixel % cols);
  if (!growth) return growth.error();
  return RegionDrag(doc, map, std::move(growth).value(), mode);
}

bool RegionDrag::dragTo(double threshold) {
  const std::size_t pixels = m_growth.pixels(threshold).size();
  if (pixels == m_regionPixels) return false;  // the runs nest: the same size is the same region
  m_regionPixels = pixels;
  selection::PixelSelection region = m_growth.at(threshold);
  TemporarySelection answer;
  answer.points = std::move(region.points);
  answer.pixels.reserve(region.invalidPixels.size());
  for (std::uint32_t p : region.invalidPixels) answer.pixels.push_back({static_cast<std::uint16_t>(m_map), p});
  if (m_mode == selection::CombineMode::Replace) {
    m_doc->select(std::move(answer), selection::CombineMode::Replace);  // not copied: millions of points
  } else {
    m_doc->select(combine(m_base, answer, m_mode), selection::CombineMode::Replace);
  }
  return true;
}

}  // namespace pcan::document
