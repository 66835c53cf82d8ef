#include "gui/panels/group_list_model.h"

#include <QColor>
#include <QLocale>

#include "gui/app/session.h"

namespace pcan::gui {

namespace {

QString primitiveTooltip(const core::Primitive& p) {
  static const char* kNames[6][8] = {
      {},
      {"n.x", "n.y", "n.z", "d"},
      {"c.x", "c.y", "c.z", "r"},
      {"p.x", "p.y", "p.z", "a.x", "a.y", "a.z", "r"},
      {"apex.x", "apex.y", "apex.z", "a.x", "a.y", "a.z", "half angle"},
      {"c.x", "c.y", "c.z", "a.x", "a.y", "a.z", "minor r", "major r"}};
  QStringList parts;
  const int n = core::primitiveParameterCount(p.type);
  for (int i = 0; i < n; ++i) {
    parts << QStringLiteral("%1 = %2").arg(kNames[static_cast<int>(p.type)][i]).arg(p.parameters[static_cast<std::size_t>(i)], 0, 'g', 6);
  }
  return parts.join('\n');
}

}  // namespace

GroupListModel::GroupListModel(Session& session, QObject* parent) : QAbstractTableModel(parent), m_session(session) {
  connect(&session, &Session::documentReplaced, this, &GroupListModel::reload);
  connect(&session, &Session::annotationChanged, this, &GroupListModel::annotationChanged);
  reload();
}

void GroupListModel::reload() {
  beginResetModel();
  m_ids.clear();
  if (const document::Document* doc = m_session.document()) {
    for (const auto& [id, g] : doc->annotation().groups()) m_ids.push_back(id);
  }
  endResetModel();
}

void GroupListModel::annotationChanged(const annotation::ChangeNotice& notice) {
  const auto& groups = m_session.document()->annotation().groups();
  bool sameRows = groups.size() == m_ids.size();
  for (std::size_t i = 0; sameRows && i < m_ids.size(); ++i) sameRows = groups.contains(m_ids[i]);
  if (!sameRows) {
    reload();  // created or deleted: the list's rows change (the view keeps its scroll position)
    return;
  }
  for (std::uint32_t id : notice.groups) {
    if (const int row = rowOf(id); row >= 0) emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
  }
}

int GroupListModel::rowOf(std::uint32_t group) const {
  const auto it = std::lower_bound(m_ids.begin(), m_ids.end(), group);
  return it != m_ids.end() && *it == group ? static_cast<int>(it - m_ids.begin()) : -1;
}

int GroupListModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(m_ids.size());
}

int GroupListModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant GroupListModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* kHeaders[ColumnCount] = {"", "Name", "Label", "Primitive", "Points", "Pixels", "Lock", "Show", "Sel", "", "", ""};
  return section >= 0 && section < ColumnCount ? QString(kHeaders[section]) : QVariant();
}

Qt::ItemFlags GroupListModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
  switch (index.column()) {
    case Name:
    case Label: return f | Qt::ItemIsEditable;
    case Locked:
    case Shown:
    case Checked: return f | Qt::ItemIsUserCheckable;
    default: return f;
  }
}

QVariant GroupListModel::data(const QModelIndex& index, int role) const {
  const document::Document* doc = m_session.document();
  if (!doc || !index.isValid() || index.row() >= rowCount()) return {};
  const std::uint32_t id = groupAt(index.row());
  const annotation::Group* g = doc->annotation().group(id);
  if (!g) return {};
  const annotation::GroupAttributes& a = g->attributes;
  auto checkState = [](bool on) { return on ? Qt::Checked : Qt::Unchecked; };
  switch (index.column()) {
    case Colour:
      if (role == Qt::DecorationRole || role == Qt::BackgroundRole) return QColor(a.colour.r, a.colour.g, a.colour.b);
      if (role == Qt::ToolTipRole) return tr("Double-click to recolour");
      break;
    case Name:
      if (role == Qt::DisplayRole || role == Qt::EditRole) return QString::fromStdString(a.name);
      break;
    case Label:
      if (role == Qt::DisplayRole || role == Qt::EditRole) return QString::fromStdString(a.label);
      break;
    case Primitive:
      if (!a.primitive) break;
      if (role == Qt::DisplayRole) return QString::fromUtf8(core::primitiveTypeName(a.primitive->type).data());
      if (role == Qt::ToolTipRole) return primitiveTooltip(*a.primitive);
      break;
    case Points:
      if (role == Qt::DisplayRole) return QLocale().toString(static_cast<qulonglong>(g->pointCount));
      if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
      break;
    case Pixels:
      // Pixels: the group's points each have one, plus the invalid pixels it holds.
      if (role == Qt::DisplayRole) {
        return QLocale().toString(static_cast<qulonglong>(doc->dataset().maps.empty() ? 0 : g->pointCount + g->invalidPixels.size()));
      }
      if (role == Qt::TextAlignmentRole) return int(Qt::AlignRight | Qt::AlignVCenter);
      break;
    case Locked:
      if (role == Qt::CheckStateRole) return checkState(a.locked);
      break;
    case Shown:
      if (role == Qt::CheckStateRole) return checkState(a.visible);
      break;
    case Checked:
      if (role == Qt::CheckStateRole) return checkState(a.selected);
      if (role == Qt::ToolTipRole) return tr("Checked groups are what Union, Lock all and labelling several act on");
      break;
    case AddTo:
      if (role == Qt::DisplayRole) return QStringLiteral("+");
      if (role == Qt::ToolTipRole) return tr("Add the selection to this group");
      break;
    case SelectPoints:
      if (role == Qt::DisplayRole) return QStringLiteral("\u25CE");
      if (role == Qt::ToolTipRole) return tr("Select this group's points");
      break;
    case Delete:
      if (role == Qt::DisplayRole) return QStringLiteral("\u2715");
      if (role == Qt::ToolTipRole) return tr("Delete this group (its points stay, in no group)");
      break;
    default: break;
  }
  return {};
}

bool GroupListModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  document::Document* doc = m_session.document();
  if (!doc || !index.isValid()) return false;
  const std::uint32_t id = groupAt(index.row());
  const std::uint32_t ids[1] = {id};
  core::Status s;
  const bool on = value.toInt() == Qt::Checked;
  switch (index.column()) {
    case Name:
      if (role != Qt::EditRole || value.toString().trimmed() == data(index, Qt::EditRole).toString()) return false;
      s = doc->annotation().rename(id, value.toString().trimmed().toStdString());
      break;
    case Label:
      if (role != Qt::EditRole || value.toString().trimmed() == data(index, Qt::EditRole).toString()) return false;
      s = doc->annotation().setLabel(ids, value.toString().trimmed().toStdString());
      break;
    case Locked:
      if (role != Qt::CheckStateRole) return false;
      s = doc->annotation().setLocked(ids, on);
      break;
    case Shown:
      if (role != Qt::CheckStateRole) return false;
      s = doc->annotation().setVisible(ids, on);
      break;
    case Checked:
      if (role != Qt::CheckStateRole) return false;
      s = doc->annotation().setSelected(ids, on);
      break;
    default: return false;
  }
  if (!s) {
    emit editRefused(QString::fromStdString(s.error().describe()));
    return false;
  }
  return true;
}

}  // namespace pcan::gui
