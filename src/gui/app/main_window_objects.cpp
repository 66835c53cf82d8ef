// MainWindow's one click on an object and completion across scans (issue 15): each on a worker
// (a floor is half a second of k-d tree queries), its answer selected when it comes back, unless
// another file was opened meanwhile.
#include <QStatusBar>

#include "document/object_click.h"
#include "gui/app/main_window.h"
#include "gui/app/selection_tools.h"

namespace pcan::gui {

void MainWindow::oneClick(std::optional<std::uint32_t> seed, Qt::KeyboardModifiers keys) {
  document::Document* doc = m_session.document();
  if (!doc) return;
  if (!seed) {
    statusBar()->showMessage(tr("One click: no point there (click on a point of the object)"), 4000);
    return;
  }
  if (refusedWhileBusy(tr("One click"))) return;
  const document::OneClick kind =
      m_session.tool() == SelectionTool::WholeObject ? document::OneClick::WholeObject : document::OneClick::SmoothSurface;
  const selection::CombineMode mode = combineModeFor(keys);
  m_tasks.start<core::Result<std::vector<std::uint32_t>>>(
      tr("Selecting the object"),
      [doc, seed = *seed, kind](core::ProgressSink&) { return document::objectAt(doc->indexes(), seed, kind); },
      [this, doc, mode](core::Result<std::vector<std::uint32_t>> ids) {
        if (m_session.document() != doc) return;
        if (!ids) {
          showError(tr("One click"), QString::fromStdString(ids.error().describe()));
          return;
        }
        const std::size_t n = ids.value().size();
        doc->select({std::move(ids).value(), {}}, mode);
        statusBar()->showMessage(tr("One click: %1 points").arg(n), 4000);
      });
}

void MainWindow::completeAcrossScans() {
  document::Document* doc = m_session.document();
  if (!doc || doc->selection().points.empty()) {
    statusBar()->showMessage(tr("Complete across scans: select part of an object first (a region on a panorama)"), 5000);
    return;
  }
  if (refusedWhileBusy(tr("Complete across scans"))) return;
  const std::vector<std::uint32_t> from = doc->selection().points;
  m_tasks.start<core::Result<std::vector<std::uint32_t>>>(
      tr("Completing across scans"),
      [doc, from](core::ProgressSink&) { return document::completedAcrossScans(doc->indexes(), from); },
      [this, doc, before = from.size()](core::Result<std::vector<std::uint32_t>> ids) {
        if (m_session.document() != doc) return;
        if (!ids) {
          showError(tr("Complete across scans"), QString::fromStdString(ids.error().describe()));
          return;
        }
        const std::size_t added = ids.value().size() - before;
        // Added to the selection as it is now (the person may have changed it meanwhile).
        doc->select({std::move(ids).value(), {}}, selection::CombineMode::Add);
        statusBar()->showMessage(tr("Completed across scans: %1 points added").arg(added), 5000);
      });
}

}  // namespace pcan::gui
