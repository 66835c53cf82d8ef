#include "segmentation/result_groups.h"

#include <algorithm>
#include <cctype>

namespace pcan::segmentation {

std::vector<std::uint32_t> pointsInScope(const annotation::Annotation& a, SegmentScope scope) {
  std::vector<std::uint32_t> ids;
  const auto groups = a.pointGroups();
  // Whether a group's points are in scope, remembered for the last group seen: points come in runs.
  std::uint32_t last = core::kNoGroup;
  bool lastIn = scope != SegmentScope::SelectedGroups;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i] != last) {
      last = groups[i];
      const annotation::Group* g = last == core::kNoGroup ? nullptr : a.group(last);
      lastIn = scope == SegmentScope::All ||
               (scope == SegmentScope::AllButLocked && !(g && g->attributes.locked)) ||
               (scope == SegmentScope::SelectedGroups && g && g->attributes.selected);
    }
    if (lastIn) ids.push_back(static_cast<std::uint32_t>(i));
  }
  return ids;
}

core::Result<std::vector<std::uint32_t>> addPlaneGroups(annotation::Annotation& a, const PlaneDetection& detection,
                                                        std::size_t* refusedLocked) {
  // Plane_<k> counts on from the planes an earlier segmentation left.
  std::size_t k = 0;
  for (const auto& [id, g] : a.groups()) k += g.attributes.name.starts_with("Plane_");
  std::vector<annotation::NewGroup> groups;
  for (const DetectedPlane& p : detection.planes) {
    annotation::NewGroup g;
    g.attributes.name = "Plane_" + std::to_string(++k);
    g.attributes.colour = annotation::defaultColour(a.nextGroupId() + static_cast<std::uint32_t>(groups.size()));
    core::Primitive plane;
    plane.type = core::PrimitiveType::Plane;
    plane.parameters = {p.normal.x(), p.normal.y(), p.normal.z(), p.offset};
    g.attributes.primitive = plane;
    g.points = p.inliers;
    groups.push_back(std::move(g));
  }
  return a.createGroups(groups, "segment " + std::to_string(groups.size()) + " planes", refusedLocked);
}

core::Result<std::uint32_t> acceptFit(annotation::Annotation& a, const FitReport& report, core::PrimitiveType type,
                                      std::size_t* refusedLocked) {
  const ShapeFit* fit = report.fit(type);
  if (!fit || !fit->found) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "no " + std::string(core::primitiveTypeName(type)) + " was found to accept");
  }
  std::string name(core::primitiveTypeName(type));
  name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
  std::size_t k = 0;
  for (const auto& [id, g] : a.groups()) k += g.attributes.name.starts_with(name + "_");
  annotation::NewGroup g;
  g.attributes.name = name + "_" + std::to_string(k + 1);
  g.attributes.colour = annotation::defaultColour(a.nextGroupId());
  g.attributes.primitive = fit->primitive;
  g.points = fit->inliers;
  auto ids = a.createGroups(std::span(&g, 1), "accept the " + std::string(core::primitiveTypeName(type)) + " fit",
                            refusedLocked);
  if (!ids) return ids.error();
  return ids.value().front();
}

}  // namespace pcan::segmentation
