#pragma once
// SegmentationPanel (thesis 5.6.3, figure 5.11 c; issue 15): plane detection's parameters with
// Reset to the defaults the data gives (thesis table 5.1: epsilon and cluster epsilon 1 % of the
// cloud's bounding box diagonal, 1 % of its points, probability 5 %), Detect planes; Fit shapes
// to the checked groups, and for each of plane, sphere, cylinder, cone, torus and the quadric its
// coverage and error (its coefficients as tooltip), the recommended one marked, with Visualise,
// Show error, Accept and Copy. The panel asks; the window runs the work on a worker and gives the
// answer back (setReport), and every edit is a call on the document.

#include <QWidget>
#include <optional>

#include "segmentation/plane_detection.h"
#include "segmentation/shape_fitting.h"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace pcan::gui {

class Session;

class SegmentationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SegmentationPanel(Session& session, QWidget* parent = nullptr);

  // The plane detection's parameters as shown.
  [[nodiscard]] segmentation::PlaneDetectionOptions planeOptions() const;
  // Back to what the open cloud gives (thesis table 5.1).
  void resetToDefaults();
  // A fit's answer to show (none: cleared), and the one shown.
  void setReport(std::optional<segmentation::FitReport> report);
  [[nodiscard]] const std::optional<segmentation::FitReport>& report() const { return m_report; }
  void setBusy(bool busy);  // a detection or a fit runs: its buttons wait

 signals:
  void detectPlanesRequested();
  void fitRequested();
  // For the row of `type` (nullopt: the quadric).
  void visualiseRequested(std::optional<core::PrimitiveType> type);
  void showErrorRequested(std::optional<core::PrimitiveType> type);
  void acceptRequested(core::PrimitiveType type);

 private:
  void fillDefaults();
  Session& m_session;
  QDoubleSpinBox *m_epsilon, *m_clusterEpsilon, *m_normalAngle, *m_probability;
  QSpinBox* m_minPoints;
  QPushButton *m_detect, *m_fit;
  QLabel* m_summary;
  QTableWidget* m_table;
  std::optional<segmentation::FitReport> m_report;
};

// A primitive's coefficients as a person reads them ("centre (x, y, z) m, radius r m").
[[nodiscard]] QString coefficientsText(const core::Primitive& primitive);

}  // namespace pcan::gui
