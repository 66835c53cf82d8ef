#include "gui/panels/groups_panel.h"

#include <QColorDialog>
#include <QCompleter>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSortFilterProxyModel>
#include <QStringListModel>
#include <QStyledItemDelegate>
#include <QTableView>
#include <QVBoxLayout>
#include <algorithm>

#include "gui/app/session.h"
#include "gui/panels/group_list_model.h"

namespace pcan::gui {

namespace {

// The label cell's editor: a line edit that completes from the labels in use and the known list.
class LabelDelegate : public QStyledItemDelegate {
 public:
  LabelDelegate(const GroupsPanel& panel, QObject* parent) : QStyledItemDelegate(parent), m_panel(panel) {}
  QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem&, const QModelIndex&) const override {
    auto* edit = new QLineEdit(parent);
    auto* completer = new QCompleter(m_panel.completions(), edit);
    completer->setCaseSensitivity(Qt::CaseInsensitive);
    completer->setFilterMode(Qt::MatchContains);
    edit->setCompleter(completer);
    return edit;
  }

 private:
  const GroupsPanel& m_panel;
};

}  // namespace

GroupsPanel::GroupsPanel(Session& session, QWidget* parent)
    : QWidget(parent), m_session(session), m_model(new GroupListModel(session, this)) {
  m_proxy = new QSortFilterProxyModel(this);
  m_proxy->setSourceModel(m_model);
  m_proxy->setFilterKeyColumn(GroupListModel::Label);
  m_proxy->setFilterCaseSensitivity(Qt::CaseInsensitive);

  auto* add = new QPushButton(tr("Add group"));
  add->setObjectName("addGroup");
  add->setToolTip(tr("The selection into a new group (Ctrl+G)"));
  auto* lock = new QPushButton(tr("Lock all"));
  auto* check = new QPushButton(tr("Check all"));
  auto* uncheck = new QPushButton(tr("Uncheck all"));
  m_filter = new QLineEdit;
  m_filter->setPlaceholderText(tr("Filter by label"));
  m_filter->setClearButtonEnabled(true);
  connect(add, &QPushButton::clicked, this, &GroupsPanel::addGroupFromSelection);
  connect(lock, &QPushButton::clicked, this, &GroupsPanel::lockAll);
  connect(check, &QPushButton::clicked, this, [this] { checkAll(true); });
  connect(uncheck, &QPushButton::clicked, this, [this] { checkAll(false); });
  connect(m_filter, &QLineEdit::textChanged, m_proxy, &QSortFilterProxyModel::setFilterFixedString);

  m_view = new QTableView;
  m_view->setModel(m_proxy);
  m_view->setItemDelegateForColumn(GroupListModel::Label, new LabelDelegate(*this, m_view));
  m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_view->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::SelectedClicked |
                          QAbstractItemView::EditKeyPressed);
  m_view->verticalHeader()->hide();
  m_view->verticalHeader()->setDefaultSectionSize(22);
  m_view->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_view->horizontalHeader()->setSectionResizeMode(GroupListModel::Name, QHeaderView::Interactive);
  m_view->horizontalHeader()->setSectionResizeMode(GroupListModel::Label, QHeaderView::Interactive);
  m_view->horizontalHeader()->resizeSection(GroupListModel::Name, 90);
  m_view->horizontalHeader()->resizeSection(GroupListModel::Label, 80);
  m_view->setWordWrap(false);
  connect(m_view, &QTableView::clicked, this, &GroupsPanel::cellClicked);
  connect(m_model, &GroupListModel::editRefused, this, [this](const QString& why) { emit failed(tr("Edit refused"), why); });

  m_keysShown = new QLabel;
  m_keysShown->setObjectName("labelKeys");
  m_keysShown->setWordWrap(true);
  m_keysShown->setTextFormat(Qt::RichText);
  m_keysShown->setToolTip(tr("A label's key makes the selection a new group with that label (a new instance); "
                             "Alt and the key add it to the last group of that label; with nothing selected, "
                             "the key labels the checked groups."));
  m_keysShown->hide();
  connect(&m_session, &Session::annotationChanged, this, [this] { keyLabelsInUse(); });
  connect(&m_session, &Session::documentReplaced, this, [this] { keyLabelsInUse(); });

  auto* buttons = new QHBoxLayout;
  for (QPushButton* b : {add, lock, check, uncheck}) buttons->addWidget(b);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(buttons);
  layout->addWidget(m_keysShown);
  layout->addWidget(m_filter);
  layout->addWidget(m_view);
}

void GroupsPanel::setKnownLabels(QStringList labels) {
  m_knownLabels = std::move(labels);
  m_labelKeys.setList(m_knownLabels);
  keyLabelsInUse();
  showLabelKeys();
}

void GroupsPanel::offerLabelKeys(const QSet<QChar>& taken) {
  const std::vector<LabelKey> had = m_labelKeys.keys();
  m_labelKeys = LabelKeys(taken);
  QStringList order;
  for (const LabelKey& k : had) order << k.label;
  m_labelKeys.add(order);
  showLabelKeys();
}

void GroupsPanel::keyLabelsInUse() {
  const document::Document* doc = m_session.document();
  if (!doc) return;
  QStringList inUse;
  for (const std::string& l : doc->annotation().labelsInUse()) inUse << QString::fromStdString(l);
  if (m_labelKeys.add(inUse)) showLabelKeys();
}

void GroupsPanel::showLabelKeys() {
  QStringList shown;
  for (const LabelKey& k : m_labelKeys.keys()) {
    shown << QStringLiteral("<b>%1</b>&nbsp;%2").arg(k.key, k.label.toHtmlEscaped().replace(' ', "&nbsp;"));
  }
  m_keysShown->setText(tr("Label keys: %1").arg(shown.join(QStringLiteral(" &nbsp; "))));
  m_keysShown->setVisible(!shown.isEmpty());
}

int GroupsPanel::widthForEveryColumn() const {
  const QHeaderView* header = m_view->horizontalHeader();
  int columns = 0;
  for (int c = 0; c < header->count(); ++c) columns += std::max(header->sectionSize(c), header->sectionSizeHint(c));
  // The vertical scroll bar a long list shows, the frames, the margins, and numbers of millions
  // in the point and pixel columns (their headers are narrower).
  const int numbers = 2 * m_view->fontMetrics().horizontalAdvance(QStringLiteral("0,000,000")) -
                      header->sectionSizeHint(GroupListModel::Points) - header->sectionSizeHint(GroupListModel::Pixels);
  return columns + std::max(numbers, 0) + m_view->verticalScrollBar()->sizeHint().width() + 2 * m_view->frameWidth() +
         layout()->contentsMargins().left() + layout()->contentsMargins().right();
}

QStringList GroupsPanel::completions() const {
  QStringList labels = m_knownLabels;
  if (const document::Document* doc = m_session.document()) {
    for (const std::string& l : doc->annotation().labelsInUse()) labels << QString::fromStdString(l);
  }
  labels.removeDuplicates();
  labels.sort(Qt::CaseInsensitive);
  return labels;
}

std::vector<std::uint32_t> GroupsPanel::allIds() const {
  std::vector<std::uint32_t> ids;
  for (int r = 0; r < m_model->rowCount(); ++r) ids.push_back(m_model->groupAt(r));
  return ids;
}

void GroupsPanel::addGroupFromSelection() {
  document::Document* doc = m_session.document();
  if (!doc) return;
  if (doc->selection().empty()) {
    emit failed(tr("Add group"), tr("Nothing is selected: select points first (the Selection menu's tools)."));
    return;
  }
  std::size_t refused = 0;
  auto id = doc->addSelectionToNewGroup({}, {}, &refused);
  if (!id) {
    emit failed(tr("Add group"), QString::fromStdString(id.error().describe()));
    return;
  }
  doc->clearSelection();
  if (refused) emit told(tr("%1 points stayed in locked groups").arg(refused));
  if (const int row = m_model->rowOf(id.value()); row >= 0) {
    m_view->scrollTo(m_proxy->mapFromSource(m_model->index(row, GroupListModel::Name)));
  }
}

void GroupsPanel::lockAll() {
  if (document::Document* doc = m_session.document()) (void)doc->annotation().setLocked(allIds(), true);
}

void GroupsPanel::checkAll(bool checked) {
  if (document::Document* doc = m_session.document()) (void)doc->annotation().setSelected(allIds(), checked);
}

void GroupsPanel::cellClicked(const QModelIndex& proxyIndex) {
  document::Document* doc = m_session.document();
  const QModelIndex index = m_proxy->mapToSource(proxyIndex);
  if (!doc || !index.isValid()) return;
  const std::uint32_t id = m_model->groupAt(index.row());
  switch (index.column()) {
    case GroupListModel::AddTo: {
      if (doc->selection().empty()) {
        emit failed(tr("Add to group"), tr("Nothing is selected."));
        return;
      }
      if (auto r = doc->addSelectionTo(id); !r) {
        emit failed(tr("Add to group"), QString::fromStdString(r.error().describe()));
      } else {
        doc->clearSelection();
        if (r.value().refusedLocked) emit told(tr("%1 points stayed in locked groups").arg(r.value().refusedLocked));
      }
      break;
    }
    case GroupListModel::SelectPoints: {
      document::TemporarySelection s;
      s.points = doc->annotation().pointsOf(id);
      if (const annotation::Group* g = doc->annotation().group(id)) s.pixels = g->invalidPixels;
      doc->select(s, selection::CombineMode::Replace);
      break;
    }
    case GroupListModel::Colour: recolour(id); break;
    case GroupListModel::Delete: {
      const std::uint32_t ids[1] = {id};
      if (auto r = doc->annotation().deleteGroups(ids); !r) {
        emit failed(tr("Delete group"), QString::fromStdString(r.error().describe()));
      }
      break;
    }
    default: break;
  }
}

void GroupsPanel::recolour(std::uint32_t id) {
  document::Document* doc = m_session.document();
  const annotation::Group* g = doc ? doc->annotation().group(id) : nullptr;
  if (!g) return;
  const core::Rgb8 c = g->attributes.colour;
  const QColor chosen = QColorDialog::getColor(QColor(c.r, c.g, c.b), this, tr("Group colour"));
  if (!chosen.isValid()) return;
  const std::uint32_t ids[1] = {id};
  const core::Rgb8 rgb{static_cast<std::uint8_t>(chosen.red()), static_cast<std::uint8_t>(chosen.green()),
                       static_cast<std::uint8_t>(chosen.blue())};
  if (auto r = doc->annotation().setColour(ids, rgb); !r) emit failed(tr("Recolour"), QString::fromStdString(r.error().describe()));
}

}  // namespace pcan::gui
