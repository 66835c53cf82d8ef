#include "annotator/annotator_tools.h"

#include <chrono>

#include "document/plane_detection_job.h"
#include "document/region_drag.h"
#include "document/screen_drag.h"
#include "document/sphere_drag.h"
#include "segmentation/shape_fitting.h"

namespace pcan::annotator {

const char* toolSetName(ToolSet set) {
  switch (set) {
    case ToolSet::Thesis:
      return "(a) the thesis's tools";
    case ToolSet::WithoutSegmentation:
      return "(b) ours without segmentation";
    case ToolSet::Everything:
      return "(c) everything";
  }
  return "?";
}

const char* actionName(ActionKind kind) {
  static const char* names[kActionKinds] = {
      "point",    "pixel",       "sphere",        "rectangle", "lasso",  "brush",     "region grow", "one-click",
      "complete", "group click", "detect planes", "fit shape", "camera", "label key", "name group",  "undo"};
  return names[static_cast<std::size_t>(kind)];
}

int actionCost(ActionKind kind) {
  return kind == ActionKind::NameGroup ? 2 : 1;
}

bool AnnotatorTools::allows(ActionKind kind) const {
  switch (kind) {
    case ActionKind::PointClick:
    case ActionKind::PixelClick:
    case ActionKind::Sphere:
    case ActionKind::Rectangle:
    case ActionKind::RegionGrow:
    case ActionKind::GroupClick:
    case ActionKind::CameraMove:
    case ActionKind::Undo:
      return true;
    case ActionKind::NameGroup:
      return m_set == ToolSet::Thesis;
    case ActionKind::Lasso:
    case ActionKind::Brush:
    case ActionKind::Complete:
    case ActionKind::Label:
      return m_set != ToolSet::Thesis;
    case ActionKind::OneClick:
    case ActionKind::DetectPlanes:
    case ActionKind::FitShape:
      return m_set == ToolSet::Everything;
  }
  return false;
}

int AnnotatorTools::actions() const {
  int total = 0;
  for (std::size_t k = 0; k < kActionKinds; ++k) total += m_counts[k] * actionCost(static_cast<ActionKind>(k));
  return total;
}

namespace {

bool sameCamera(const selection::Camera& a, const selection::Camera& b) {
  return a.view == b.view && a.projection == b.projection && a.width == b.width && a.height == b.height;
}

core::Status selected(document::Document& doc, core::Result<std::vector<std::uint32_t>> points,
                      selection::CombineMode mode) {
  if (!points) return points.error();
  doc.select(document::TemporarySelection{std::move(points.value()), {}}, mode);
  return {};
}

}  // namespace

core::Status AnnotatorTools::run(const Action& a) {
  if (!allows(a.kind)) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           std::string("the tool set has no ") + actionName(a.kind) + " tool");
  }
  document::Document& doc = *m_doc;
  const core::Dataset& d = doc.dataset();
  switch (a.kind) {
    case ActionKind::PointClick:
      if (a.point >= d.cloud.pointCount()) return core::makeError(core::ErrorCode::InvalidArgument, "no such point");
      doc.select(document::TemporarySelection{{a.point}, {}}, a.mode);
      return {};
    case ActionKind::PixelClick: {
      if (a.map >= d.maps.size() || a.pixel >= d.maps[a.map].pixelCount())
        return core::makeError(core::ErrorCode::InvalidArgument, "no such pixel");
      const std::int32_t point = d.maps[a.map].pointIndex[a.pixel];
      if (point < 0) return {};  // an invalid pixel: nothing a point group can take
      doc.select(document::TemporarySelection{{static_cast<std::uint32_t>(point)}, {}}, a.mode);
      return {};
    }
    case ActionKind::OneClick:
      return selected(doc, document::objectAt(doc.indexes(), a.point, a.oneClick), a.mode);
    case ActionKind::Complete:
      return selected(doc, document::completedAcrossScans(doc.indexes(), doc.selection().points),
                      selection::CombineMode::Replace);
    case ActionKind::Sphere: {
      if (a.point >= d.cloud.pointCount()) return core::makeError(core::ErrorCode::InvalidArgument, "no such point");
      document::SphereDrag sphere(doc, d.cloud.globalPosition(a.point), a.radius, a.mode);
      return {};
    }
    case ActionKind::RegionGrow: {
      auto drag = document::RegionDrag::start(doc, a.map, a.pixel, a.similarity, a.mode);
      if (!drag) return drag.error();
      drag.value().dragTo(a.threshold);
      return {};
    }
    case ActionKind::GroupClick: {
      if (a.point >= d.cloud.pointCount()) return core::makeError(core::ErrorCode::InvalidArgument, "no such point");
      const std::uint32_t group = doc.annotation().pointGroups()[a.point];
      if (group == core::kNoGroup) return core::makeError(core::ErrorCode::InvalidArgument, "the point is in no group");
      doc.select(document::TemporarySelection{doc.annotation().pointsOf(group), {}}, a.mode);
      return {};
    }
    case ActionKind::DetectPlanes: {
      document::PlaneDetectionJob job(doc, segmentation::SegmentScope::Unlabelled, {});
      auto planes = job.apply(doc);
      if (!planes) return planes.error();
      return {};
    }
    case ActionKind::FitShape: {
      const std::vector<std::uint32_t> selected = doc.selection().points;
      auto report = segmentation::fitShapes(d.cloud, selected);
      if (!report) return report.error();
      if (!report.value().recommended)
        return core::makeError(core::ErrorCode::InvalidArgument, "no shape is recommended for the selection");
      doc.select(document::TemporarySelection{report.value().fit(*report.value().recommended)->inliers, {}},
                 selection::CombineMode::Replace);
      return {};
    }
    case ActionKind::Rectangle:
    case ActionKind::Lasso:
    case ActionKind::Brush: {
      selection::ViewOptions view;
      view.visibleOnly = a.kind != ActionKind::Rectangle;
      auto drag = document::ScreenDrag::start(doc, a.camera, view, a.mode);
      if (!drag) return drag.error();
      if (a.kind == ActionKind::Rectangle) {
        if (a.outline.size() != 2)
          return core::makeError(core::ErrorCode::InvalidArgument, "a rectangle has two corners");
        drag.value().rectangle(a.outline[0].x(), a.outline[0].y(), a.outline[1].x(), a.outline[1].y());
      } else if (a.kind == ActionKind::Lasso) {
        drag.value().lasso(a.outline);
      } else {
        drag.value().brush(a.outline, a.brushPx);
      }
      return {};
    }
    case ActionKind::CameraMove:
      return {};
    case ActionKind::Undo:
      if (!doc.annotation().canUndo()) return core::makeError(core::ErrorCode::InvalidArgument, "nothing to undo");
      return doc.annotation().undo();
    case ActionKind::Label:
    case ActionKind::NameGroup: {
      auto group = doc.addSelectionAsNewInstance(a.label);
      if (!group) return group.error();
      m_lastGroup = group.value();
      doc.clearSelection();
      return {};
    }
  }
  return {};
}

core::Result<std::vector<std::uint32_t>> AnnotatorTools::preview(const Action& action) {
  if (action.kind == ActionKind::Label || action.kind == ActionKind::NameGroup ||
      action.kind == ActionKind::DetectPlanes || action.kind == ActionKind::Undo)
    return core::makeError(core::ErrorCode::InvalidArgument, "it changes the groups: perform it");
  const document::TemporarySelection before = m_doc->selection();
  const auto start = std::chrono::steady_clock::now();
  const core::Status s = run(action);
  m_previewSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<std::uint32_t> after = m_doc->selection().points;
  m_doc->select(before, selection::CombineMode::Replace);  // as it was: the harness's, not a tool's
  if (!s) return s.error();
  return after;
}

core::Status AnnotatorTools::perform(const Action& action) {
  const auto start = std::chrono::steady_clock::now();
  const core::Status s = run(action);
  m_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!s) return s;
  ++m_counts[static_cast<std::size_t>(action.kind)];
  if (action.kind == ActionKind::Rectangle || action.kind == ActionKind::Lasso || action.kind == ActionKind::Brush) {
    if (!m_hasView || !sameCamera(m_view, action.camera)) ++m_counts[static_cast<std::size_t>(ActionKind::CameraMove)];
    m_hasView = true;
    m_view = action.camera;
  }
  return {};
}

}  // namespace pcan::annotator
