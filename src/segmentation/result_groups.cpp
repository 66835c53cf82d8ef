#include "segmentation/result_groups.h"

#include <algorithm>
#include <cctype>

namespace pcan::segmentation {

core::Array<std::uint32_t> pointsInScope(const annotation::Annotation& a, SegmentScope scope) {
  const auto groups = a.pointGroups();
  core::Array<std::uint32_t> ids;
  ids.resize(groups.size());  // the most there can be; pages past the last written are never touched
  std::size_t count = 0;
  // Whether a group's points are in scope, remembered for the last group seen: points come in runs.
  std::uint32_t last = core::kNoGroup;
  bool lastIn = scope != SegmentScope::SelectedGroups;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i] != last) {
      last = groups[i];
      const annotation::Group* g = last == core::kNoGroup ? nullptr : a.group(last);
      lastIn = scope == SegmentScope::All ||
               (scope == SegmentScope::Unlabelled && !(g && (g->attributes.locked || !g->attributes.label.empty()))) ||
               (scope == SegmentScope::AllButLocked && !(g && g->attributes.locked)) ||
               (scope == SegmentScope::SelectedGroups && g && g->attributes.selected);
    }
    if (lastIn) ids[count++] = static_cast<std::uint32_t>(i);
  }
  ids.resize(count);
  return ids;
}

namespace {

// Those of `points` not in a locked group: what a new group can take.
std::vector<std::uint32_t> movablePoints(const annotation::Annotation& a, const std::vector<std::uint32_t>& points) {
  std::vector<std::uint32_t> movable;
  movable.reserve(points.size());
  const auto groups = a.pointGroups();
  for (std::uint32_t p : points) {
    const std::uint32_t g = p < groups.size() ? groups[p] : core::kNoGroup;
    if (g == core::kNoGroup || !a.group(g)->attributes.locked) movable.push_back(p);
  }
  return movable;
}

// The label every one of `points` has through its group, or "" when any is in no group, in an
// unlabelled group, or the labels differ.
std::string sharedLabel(const annotation::Annotation& a, const std::vector<std::uint32_t>& points) {
  const auto groups = a.pointGroups();
  std::string label;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t g = groups[points[i]];
    if (g == core::kNoGroup) return {};
    const std::string& l = a.group(g)->attributes.label;
    if (l.empty() || (i > 0 && l != label)) return {};
    label = l;
  }
  return label;
}

core::Error notFound(core::PrimitiveType type) {
  return core::makeError(core::ErrorCode::InvalidArgument,
                         "no " + std::string(core::primitiveTypeName(type)) + " was found to accept");
}

}  // namespace

core::Result<PlaneGroups> addPlaneGroups(annotation::Annotation& a, const PlaneDetection& detection) {
  auto planned = planPlaneGroups(a, detection);
  if (!planned) return planned.error();
  return commitPlaneGroups(a, std::move(planned).value());
}

core::Result<PlannedPlaneGroups> planPlaneGroups(const annotation::Annotation& a, const PlaneDetection& detection) {
  // Plane_<k> counts on from the planes an earlier segmentation left.
  std::size_t k = 0;
  for (const auto& [id, g] : a.groups()) k += g.attributes.name.starts_with("Plane_");
  PlannedPlaneGroups planned;
  planned.plannedAt = a.changeCount();
  PlaneGroups& result = planned.groups;
  std::vector<annotation::NewGroup> groups;
  std::vector<std::uint8_t> taken(a.pointCount(), 0);  // by an earlier (larger) plane of this batch
  for (std::size_t p = 0; p < detection.planes.size(); ++p) {
    const DetectedPlane& plane = detection.planes[p];
    annotation::NewGroup g;
    g.points = movablePoints(a, plane.inliers);
    result.refusedLocked += plane.inliers.size() - g.points.size();
    std::erase_if(g.points, [&](std::uint32_t i) { return i >= taken.size() || taken[i] != 0; });
    if (g.points.empty()) {
      ++result.droppedPlanes;
      continue;
    }
    for (std::uint32_t i : g.points) taken[i] = 1;
    g.attributes.name = "Plane_" + std::to_string(++k);
    g.attributes.colour = annotation::defaultColour(a.nextGroupId() + static_cast<std::uint32_t>(groups.size()));
    core::Primitive primitive;
    primitive.type = core::PrimitiveType::Plane;
    primitive.parameters = {plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.offset};
    g.attributes.primitive = primitive;
    groups.push_back(std::move(g));
    result.planes.push_back(p);
  }
  if (groups.empty()) return planned;
  auto change = a.planCreateGroups(groups, "segment " + std::to_string(groups.size()) + " planes");
  if (!change) return change.error();
  planned.change = std::move(change).value();
  return planned;
}

core::Result<PlaneGroups> commitPlaneGroups(annotation::Annotation& a, PlannedPlaneGroups planned) {
  PlaneGroups result = std::move(planned.groups);
  std::vector<std::uint32_t> heldPoints;
  for (const auto& [id, g] : a.groups()) {
    if (g.pointCount > 0) heldPoints.push_back(id);
  }
  result.groups = annotation::createdBy(planned.change);
  if (auto s = a.commitPlanned(std::move(planned.change), planned.plannedAt); !s) return s.error();
  for (std::uint32_t id : heldPoints) {
    if (a.group(id)->pointCount == 0) result.emptied.push_back(id);
  }
  return result;
}

core::Result<std::uint32_t> acceptFit(annotation::Annotation& a, const FitReport& report, core::PrimitiveType type,
                                      std::size_t* refusedLocked) {
  const ShapeFit* fit = report.fit(type);
  if (!fit || !fit->found) return notFound(type);
  annotation::NewGroup g;
  g.points = movablePoints(a, fit->inliers);
  if (refusedLocked) *refusedLocked = fit->inliers.size() - g.points.size();
  if (g.points.empty()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "every inlier of the " + std::string(core::primitiveTypeName(type)) +
                               " fit is in a locked group: nothing to accept");
  }
  std::string name(core::primitiveTypeName(type));
  name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
  std::size_t k = 0;
  for (const auto& [id, group] : a.groups()) k += group.attributes.name.starts_with(name + "_");
  g.attributes.name = name + "_" + std::to_string(k + 1);
  g.attributes.label = sharedLabel(a, g.points);
  g.attributes.colour = annotation::defaultColour(a.nextGroupId());
  g.attributes.primitive = fit->primitive;
  auto ids = a.createGroups(std::span(&g, 1), "accept the " + std::string(core::primitiveTypeName(type)) + " fit");
  if (!ids) return ids.error();
  return ids.value().front();
}

core::Status acceptFitInPlace(annotation::Annotation& a, std::uint32_t id, const FitReport& report,
                              core::PrimitiveType type) {
  const ShapeFit* fit = report.fit(type);
  if (!fit || !fit->found) return notFound(type);
  const annotation::Group* g = a.group(id);
  if (!g) return core::makeError(core::ErrorCode::InvalidArgument, "no group " + std::to_string(id));
  if (g->attributes.locked) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "group " + std::to_string(id) + " (" + g->attributes.name + ") is locked: unlock it to give it a shape");
  }
  return a.setPrimitive(id, fit->primitive);
}

}  // namespace pcan::segmentation
