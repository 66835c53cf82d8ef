#pragma once
// GroupsPanel: the list of groups and what a person does with them (thesis 5.6.3): above the list
// "Add group" (the temporary selection into a new group), lock all, check all, uncheck all and a
// filter by label; in each row the colour (double-click recolours), name and label (click to type;
// the label completes from the labels in use and the loaded label list), primitive, sizes, toggles
// and the row's buttons. Every edit is one call on the document.

#include <QStringList>
#include <QWidget>

#include "gui/panels/label_keys.h"

class QLabel;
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
  // Labels offered beside those in use (a label list file, issue 15); they take the label keys
  // in their order.
  void setKnownLabels(QStringList labels);
  // The keys labels get (shown above the list): 1-9 and the letters not in `taken`, the window's.
  void offerLabelKeys(const QSet<QChar>& taken);
  [[nodiscard]] const LabelKeys& labelKeys() const { return m_labelKeys; }
  [[nodiscard]] QStringList completions() const;
  // Wide enough to show every column, the row buttons included, without scrolling sideways.
  [[nodiscard]] int widthForEveryColumn() const;

 public slots:
  void addGroupFromSelection();
  void lockAll();
  void checkAll(bool checked);

 signals:
  void failed(const QString& what, const QString& why);
  void told(const QString& message);  // for the status bar: points left in locked groups

 private:
  void cellClicked(const QModelIndex& proxyIndex);
  void recolour(std::uint32_t id);  // the colour dialog, from the colour box
  [[nodiscard]] std::vector<std::uint32_t> allIds() const;
  void keyLabelsInUse();  // labels typed on groups get keys too
  void showLabelKeys();

  Session& m_session;
  GroupListModel* m_model;
  QSortFilterProxyModel* m_proxy;
  QTableView* m_view;
  QLineEdit* m_filter;
  QStringList m_knownLabels;
  LabelKeys m_labelKeys;
  QLabel* m_keysShown;
};

}  // namespace pcan::gui
