// MainWindow's keys for putting the selection into groups (issue 15): labels by key, Enter for a
// new group, Delete out of every group. Each press is one call on the document.
#include <QAction>
#include <QSplitter>
#include <QStatusBar>

#include "gui/app/main_window.h"
#include "gui/panels/groups_panel.h"

namespace pcan::gui {

void MainWindow::buildAnnotatingKeys() {
  // The letters the window's own single-key shortcuts use are no label's.
  QSet<QChar> taken;
  for (const QAction* a : findChildren<QAction*>()) {
    for (const QKeySequence& k : a->shortcuts()) {
      if (k.count() != 1) continue;
      const QKeyCombination c = k[0];
      if (c.keyboardModifiers() == Qt::NoModifier && c.key() >= Qt::Key_A && c.key() <= Qt::Key_Z) {
        taken.insert(QChar(static_cast<char>(c.key())));
      }
    }
  }
  // And the fly camera's keys (W A S D, Q E), which the 3D view reads itself while flying.
  for (const char c : {'W', 'A', 'S', 'D', 'Q', 'E'}) taken.insert(QChar(c));
  m_groupsPanel->offerLabelKeys(taken);
  for (const QChar key : m_groupsPanel->labelKeys().keysOffered()) {
    for (const bool intoLast : {false, true}) {
      auto* a = new QAction(intoLast ? tr("Into the last group of the label on %1").arg(key) : tr("New group with the label on %1").arg(key), this);
      a->setObjectName(QStringLiteral("labelKey%1%2").arg(intoLast ? "Into" : "").arg(key));
      a->setProperty("labelKey", true);
      a->setShortcut(intoLast ? QKeySequence(Qt::AltModifier | Qt::Key(key.unicode())) : QKeySequence(Qt::Key(key.unicode())));
      a->setShortcutContext(Qt::WindowShortcut);
      connect(a, &QAction::triggered, this, [this, key, intoLast] { labelKeyPressed(key, intoLast); });
      addAction(a);
    }
  }
  // In the views only: the groups panel's label editor keeps its Enter, the filter its Delete.
  auto viewKey = [this](const char* name, const QString& text, QList<QKeySequence> keys, auto slot) {
    auto* a = new QAction(text, m_splitter);
    a->setObjectName(name);
    a->setShortcuts(keys);
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(a, &QAction::triggered, this, slot);
    m_splitter->addAction(a);
  };
  viewKey("newGroupKey", tr("Selection into a new group (in the views)"), {Qt::Key_Return, Qt::Key_Enter},
          [this] { m_groupsPanel->addGroupFromSelection(); });
  viewKey("removeKey", tr("Selection out of every group (in the views)"), {Qt::Key_Delete, Qt::Key_Backspace},
          [this] { action("removeFromGroups")->trigger(); });
}

void MainWindow::labelKeyPressed(QChar key, bool intoLast) {
  document::Document* doc = m_session.document();
  if (!doc || !action("addGroup")->isEnabled()) return;  // nothing open, or a save or export under way
  const std::optional<QString> label = m_groupsPanel->labelKeys().labelFor(key);
  if (!label) {
    statusBar()->showMessage(tr("No label on %1: load a label list (File menu) or type labels on groups").arg(key), 5000);
    return;
  }
  if (doc->selection().empty()) {
    // Nothing selected: the key labels the checked groups.
    const std::vector<std::uint32_t> checked = doc->annotation().selectedGroups();
    if (checked.empty()) {
      statusBar()->showMessage(tr("Select points, or check groups, before pressing a label's key"), 5000);
      return;
    }
    if (auto s = doc->annotation().setLabel(checked, label->toStdString()); !s) {
      showError(tr("Label"), QString::fromStdString(s.error().describe()));
    } else {
      statusBar()->showMessage(tr("%n group(s) labelled %1", nullptr, static_cast<int>(checked.size())).arg(*label), 4000);
    }
    return;
  }
  std::size_t refused = 0;
  auto id = intoLast ? doc->addSelectionToLastLabelled(label->toStdString(), &refused)
                     : doc->addSelectionAsNewInstance(label->toStdString(), &refused);
  if (!id) {
    showError(tr("Label %1").arg(*label), QString::fromStdString(id.error().describe()));
    return;
  }
  doc->clearSelection();
  const annotation::Group* g = doc->annotation().group(id.value());
  const QString name = g ? QString::fromStdString(g->attributes.name) : *label;
  statusBar()->showMessage(refused ? tr("Into %1; %2 points stayed in locked groups").arg(name).arg(refused)
                                   : tr("Into %1").arg(name),
                           5000);
}

}  // namespace pcan::gui
