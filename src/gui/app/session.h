#pragma once
// Session: the window's hold on the open document, or on none. It turns the document's plain
// callbacks into Qt signals (no Qt type enters the core), and every view and panel listens to
// the same signals, delivered directly in the same event: a change shows in the 3D view, every
// panorama and the groups panel in one frame.

#include <QObject>
#include <memory>

#include "document/document.h"
#include "gui/app/group_colours.h"

namespace pcan::gui {

// What the left mouse button does in the views (issue 15; Ctrl held, it moves the camera as usual).
enum class SelectionTool {
  Camera,     // moves the camera (the panoramas: pans)
  Point,      // a click picks the point under it in 3D, the pixel under it in a panorama
  Rectangle,  // a drag on the 3D view selects the points inside (a click: as Point)
  Lasso,      // a free-hand drag on the 3D view, or a polygon of clicks closed by a double click
  Brush,      // a drag paints the points within a screen radius of the mouse's path
  Sphere,     // a click on a point places the selection sphere there (Alt+Ctrl drag, Alt+D wheel move it)
  SmoothSurface,  // one click (3D or panorama): the smooth surface under it
  WholeObject,    // one click: the whole object under it, its supporting planes set aside
  GrowColour, // a press on a panorama seeds a region grown by colour, the drag sets its threshold
  GrowNormal, // the same by the angle between normals
};

[[nodiscard]] constexpr bool isGrowing(SelectionTool tool) {
  return tool == SelectionTool::GrowColour || tool == SelectionTool::GrowNormal;
}
[[nodiscard]] constexpr bool isOneClick(SelectionTool tool) {
  return tool == SelectionTool::SmoothSurface || tool == SelectionTool::WholeObject;
}
// The tools that draw a shape on the 3D view.
[[nodiscard]] constexpr bool drawsShape(SelectionTool tool) {
  return tool == SelectionTool::Rectangle || tool == SelectionTool::Lasso || tool == SelectionTool::Brush;
}

class Session : public QObject {
  Q_OBJECT
 public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;

  [[nodiscard]] document::Document* document() const { return m_document.get(); }
  // The selection as it was before the last selectionChanged (views redraw only the difference).
  [[nodiscard]] const document::TemporarySelection& previousSelection() const { return m_previousSelection; }
  // Takes the new document (or none) and says so; the old one is closed after the views let go.
  void replace(std::unique_ptr<document::Document> document);
  [[nodiscard]] SelectionTool tool() const { return m_tool; }
  void setTool(SelectionTool tool);
  [[nodiscard]] const GroupColours& groupColours() const { return m_groupColours; }
  void setGroupColours(GroupColours colours);
  // After a save (which marks the annotation clean without an edit): says modifiedChanged if it did.
  void refreshModified();

 signals:
  void documentReplaced();
  // During the signal only: the notice's change pointer is valid then.
  void annotationChanged(const pcan::annotation::ChangeNotice& notice);
  void selectionChanged();
  void modifiedChanged(bool modified);
  void groupColoursChanged();
  void toolChanged();

 private:
  std::unique_ptr<document::Document> m_document;
  std::size_t m_annotationToken = 0, m_selectionToken = 0;
  document::TemporarySelection m_previousSelection, m_currentSelection;
  bool m_modified = false;
  GroupColours m_groupColours;
  SelectionTool m_tool = SelectionTool::Camera;
};

}  // namespace pcan::gui
