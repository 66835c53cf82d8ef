#pragma once
// GroupsPanel: the list of groups and what a person does with them (thesis 5.6.3): above the list
// "Add group" (the temporary selection into a new group), lock all, check all, uncheck all and a
// filter by label; in each row the colour (double-click recolours), name and label (click to type;
// the label completes from the labels in use and the loaded label list), primitive, sizes, toggles
// and the row's buttons. Every edit is one call on the document.

#include <QStringList>
#include <QWidget>

class QLineEdit;
class QSortFilterProxyModel;
class QTableView;

namespace pcan::gui {

class GroupListModel;
class Session;

class GroupsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit GroupsPanel(Session& session, QWidget* parent = nullptr);

  [[nodiscard]] GroupListModel& model() { return *m_model; }
  [[nodiscard]] QTableView& view() { return *m_view; }
  // Labels offered beside those in use (a label list file, issue 15).
  void setKnownLabels(QStringList labels) { m_knownLabels = std::move(labels); }
  [[nodiscard]] QStringList completions() const;
  // Wide enough to show every column, the row buttons included, without scrolling sideways.
  [[nodiscard]] int widthForEveryColumn() const;

 public slots:
  void addGroupFromSelection();
  void lockAll();
  void checkAll(bool checked);

 signals:
  void failed(const QString& what, const QString& why);

 private:
  void cellClicked(const QModelIndex& proxyIndex);
  void recolour(std::uint32_t id);  // the colour dialog, from the colour box
  [[nodiscard]] std::vector<std::uint32_t> allIds() const;

  Session& m_session;
  GroupListModel* m_model;
  QSortFilterProxyModel* m_proxy;
  QTableView* m_view;
  QLineEdit* m_filter;
  QStringList m_knownLabels;
};

}  // namespace pcan::gui
