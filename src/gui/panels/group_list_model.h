#pragma once
// GroupListModel: the groups panel's rows (thesis 5.6.3, figure 5.11), a Qt model over the
// document's annotation, so thousands of groups scroll as one list view, not a widget each.
// Columns: colour, name, label, primitive (its coefficients as tooltip), points, pixels, and the
// lock / shown / checked toggles, and the row's buttons (add to, select, delete) as cells the
// panel answers clicks on. Edits go to the annotation (one undo step each; shown and checked
// are view state); its notices update the rows that changed.

#include <QAbstractTableModel>
#include <vector>

namespace pcan::annotation {
struct ChangeNotice;
}

namespace pcan::gui {

class Session;

class GroupListModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column {
    Colour, Name, Label, Primitive, Points, Pixels, Locked, Shown, Checked,
    AddTo, SelectPoints, Delete,  // buttons: the selection into the group, its points as the selection, delete it
    ColumnCount
  };

  explicit GroupListModel(Session& session, QObject* parent = nullptr);

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  [[nodiscard]] Qt::ItemFlags flags(const QModelIndex& index) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;

  [[nodiscard]] std::uint32_t groupAt(int row) const { return m_ids.at(static_cast<std::size_t>(row)); }
  [[nodiscard]] int rowOf(std::uint32_t group) const;  // -1 when there is none

 signals:
  // An edit the annotation refused (a locked group, a duplicate name): the window shows it.
  void editRefused(const QString& why);

 private:
  void reload();
  void annotationChanged(const annotation::ChangeNotice& notice);

  Session& m_session;
  std::vector<std::uint32_t> m_ids;  // in id order, as the annotation keeps them
};

}  // namespace pcan::gui
