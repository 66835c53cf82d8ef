// MainWindow's part of the segmentation panel (issue 15): shapes fitted to the checked groups on a
// worker, their inliers shown, their error coloured, a fit accepted as a group (one undo step).
#include <QDockWidget>
#include <QStatusBar>
#include <algorithm>

#include "gui/app/main_window.h"
#include "gui/panels/segmentation_panel.h"
#include "gui/viewer3d/point_view.h"
#include "segmentation/result_groups.h"

namespace pcan::gui {

void MainWindow::fitShapes() {
  document::Document* doc = m_session.document();
  if (!doc) return;
  m_segmentationDock->show();
  m_segmentationDock->raise();
  const std::vector<std::uint32_t> checked = doc->annotation().selectedGroups();
  if (checked.empty()) {
    showError(tr("Fit shapes"), tr("No group is checked: check the groups to fit in the groups panel (the Sel column)."));
    return;
  }
  if (refusedWhileBusy(tr("Fit shapes"))) return;
  // The checked groups' points (one pass over the points), taken now: the fit reads a copy.
  std::vector<std::uint32_t> points;
  const std::span<const std::uint32_t> groupOf = doc->annotation().pointGroups();
  for (std::uint32_t p = 0; p < groupOf.size(); ++p) {
    if (std::binary_search(checked.begin(), checked.end(), groupOf[p])) points.push_back(p);
  }
  if (points.empty()) {
    showError(tr("Fit shapes"), tr("The checked groups hold no points."));
    return;
  }
  m_pointView->clearValues();
  m_segmentationPanel->setBusy(true);
  m_tasks.start<core::Result<segmentation::FitReport>>(
      tr("Fitting shapes to %1 points").arg(points.size()),
      [dataset = doc->sharedDataset(), points](core::ProgressSink& progress) {
        return segmentation::fitShapes(dataset->cloud, points, {}, &progress);
      },
      [this, doc](core::Result<segmentation::FitReport> report) {
        m_segmentationPanel->setBusy(false);
        if (m_session.document() != doc) return;
        if (!report) {
          if (report.error().code != core::ErrorCode::Cancelled) {
            showError(tr("Fit shapes"), QString::fromStdString(report.error().describe()));
          }
          return;
        }
        m_segmentationPanel->setReport(std::move(report).value());
      });
}

void MainWindow::visualiseFit(std::optional<core::PrimitiveType> type) {
  document::Document* doc = m_session.document();
  const auto& report = m_segmentationPanel->report();
  if (!doc || !report || !type) return;
  const segmentation::ShapeFit* fit = report->fit(*type);
  if (!fit || !fit->found) return;
  doc->select({fit->inliers, {}}, selection::CombineMode::Replace);
  statusBar()->showMessage(tr("%1 inliers of the %2 selected").arg(fit->inliers.size()).arg(QString::fromUtf8(core::primitiveTypeName(*type).data())), 5000);
}

void MainWindow::showFitError(std::optional<core::PrimitiveType> type) {
  const auto& report = m_segmentationPanel->report();
  if (!report) return;
  const std::vector<float>* distances = nullptr;
  QString name;
  if (type) {
    const segmentation::ShapeFit* fit = report->fit(*type);
    if (!fit || !fit->found) return;
    distances = &fit->distances;
    name = tr("%1 distance, m").arg(QString::fromUtf8(core::primitiveTypeName(*type).data()));
  } else {
    if (!report->quadric.found) return;
    distances = &report->quadric.distances;
    name = tr("quadric distance, m");
  }
  // Blue on the shape, red at twice epsilon and beyond (epsilon: the inliers' band).
  m_pointView->showValues(report->selection, *distances, static_cast<float>(2 * report->epsilonM), name);
  statusBar()->showMessage(tr("Showing the fit's error; View > Colour points by goes back"), 5000);
}

void MainWindow::acceptFit(core::PrimitiveType type) {
  document::Document* doc = m_session.document();
  const auto& report = m_segmentationPanel->report();
  if (!doc || !report) return;
  std::size_t refused = 0;
  auto id = segmentation::acceptFit(doc->annotation(), *report, type, &refused);
  if (!id) {
    showError(tr("Accept"), QString::fromStdString(id.error().describe()));
    return;
  }
  m_pointView->clearValues();
  statusBar()->showMessage(refused ? tr("A %1 group; %2 points stayed in locked groups").arg(QString::fromUtf8(core::primitiveTypeName(type).data())).arg(refused)
                                   : tr("A %1 group").arg(QString::fromUtf8(core::primitiveTypeName(type).data())),
                           5000);
}

}  // namespace pcan::gui
