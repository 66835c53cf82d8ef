#pragma once
// AnnotatorTools: the hands of the oracle annotator (issue 18). Every action is one a person can
// perform in the window, described by what the person does (the point or pixel clicked, the
// sphere placed, the outline drawn on a view, the threshold a drag is released at, the label key)
// and carried out through the document exactly as the window calls it. No action takes a list of
// points: whatever knows the truth can only point and draw, and the tools decide what is selected.
// Each performed action is counted by kind and its compute time kept.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "document/document.h"
#include "document/object_click.h"
#include "selection/camera.h"
#include "selection/combine.h"
#include "selection/region_hierarchy.h"

namespace pcan::annotator {

enum class ToolSet {
  Thesis,               // (a) point, pixel, sphere, frustum (rectangle), region growing, union; groups named by hand
  WithoutSegmentation,  // (b) and lasso, brush, completion across scans, label keys
  Everything,           // (c) and one-click, plane detection, shape fit-and-accept
};
[[nodiscard]] const char* toolSetName(ToolSet set);

enum class ActionKind {
  PointClick,    // one point seen in a view
  PixelClick,    // one pixel of a panorama
  Sphere,        // placed on a point, its radius dragged
  Rectangle,     // a screen rectangle through every depth (the thesis's frustum)
  Lasso,         // an outline on a view, what it shows
  Brush,         // a stroke on a view, what it shows within its radius
  RegionGrow,    // press on a pixel, drag, release at a threshold
  OneClick,      // a click on an object (smooth surface or whole object)
  Complete,      // the selection completed across scans
  GroupClick,    // a group picked (in the view or the list): its points selected
  DetectPlanes,  // global plane detection: each plane a group (once a room)
  FitShape,      // each shape fitted to the selection, the recommended one accepted: its inliers selected
  CameraMove,    // the view moved to where the next outline is drawn
  Label,         // a label key: the selection becomes a new labelled group
  NameGroup,     // without label keys: a new group, then its label typed in (two actions)
  Undo,          // the last change to the groups taken back (Ctrl+Z)
};
inline constexpr std::size_t kActionKinds = 16;
[[nodiscard]] const char* actionName(ActionKind kind);
// What the action costs a person: 1, NameGroup 2.
[[nodiscard]] int actionCost(ActionKind kind);

struct Action {
  ActionKind kind = ActionKind::PointClick;
  selection::CombineMode mode = selection::CombineMode::Add;
  std::uint32_t point = 0;  // PointClick, OneClick, GroupClick, Sphere (its centre)
  document::OneClick oneClick = document::OneClick::WholeObject;
  std::size_t map = 0;      // PixelClick, RegionGrow
  std::uint32_t pixel = 0;  // row * cols + col
  selection::Similarity similarity = selection::Similarity::Normal;
  double threshold = 0;                  // RegionGrow: degrees or RGB units
  double radius = 0;                     // Sphere, metres
  selection::Camera camera;              // Rectangle, Lasso, Brush
  std::vector<Eigen::Vector2d> outline;  // Rectangle: two corners; Lasso: the polygon; Brush: the path
  double brushPx = 0;                    // Brush: its radius in pixels
  std::string label;                     // Label, NameGroup
};

class AnnotatorTools {
 public:
  AnnotatorTools(document::Document& doc, ToolSet set) : m_doc(&doc), m_set(set) {}

  [[nodiscard]] ToolSet toolSet() const { return m_set; }
  [[nodiscard]] bool allows(ActionKind kind) const;
  // What a person sees: the cloud, its panoramas, the highlighted selection, the groups.
  [[nodiscard]] const core::Dataset& dataset() const { return m_doc->dataset(); }
  [[nodiscard]] const std::vector<std::uint32_t>& selection() const { return m_doc->selection().points; }
  [[nodiscard]] const annotation::Annotation& annotation() const { return m_doc->annotation(); }

  // The selection the action would leave, the document left as it was: the oracle's judgement of
  // which tool fits where (a person's, taken as perfect). Not counted.
  [[nodiscard]] core::Result<std::vector<std::uint32_t>> preview(const Action& action);
  // Performs it: counted (and a camera move before an outline on another view), timed.
  [[nodiscard]] core::Status perform(const Action& action);

  // The group the last Label or NameGroup made.
  [[nodiscard]] std::uint32_t lastGroup() const { return m_lastGroup; }
  [[nodiscard]] const std::array<int, kActionKinds>& counts() const { return m_counts; }
  [[nodiscard]] int actions() const;                                        // the sum of the costs
  [[nodiscard]] double computeSeconds() const { return m_seconds; }         // of the performed actions
  [[nodiscard]] double previewSeconds() const { return m_previewSeconds; }  // of the oracle's trials

 private:
  core::Status run(const Action& action);
  document::Document* m_doc;
  ToolSet m_set;
  std::array<int, kActionKinds> m_counts{};
  double m_seconds = 0, m_previewSeconds = 0;
  std::uint32_t m_lastGroup = core::kNoGroup;
  bool m_hasView = false;
  selection::Camera m_view;  // where the last outline was drawn
};

}  // namespace pcan::annotator
