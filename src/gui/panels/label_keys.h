#pragma once
// LabelKeys: labels by key (issue 15, as point_labeler and SAnE do it). Each label gets a key,
// 1 to 9 first, then the letters the window's own shortcuts leave free, in the order the labels
// came: a loaded label list's order, then labels as they are typed on groups. A label keeps its
// key for the session (a key that moved under a person's fingers would label the wrong thing);
// loading another list starts again from it.

#include <QChar>
#include <QSet>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

namespace pcan::gui {

struct LabelKey {
  QChar key;  // '1'..'9' or an upper-case letter
  QString label;
};

class LabelKeys {
 public:
  // Every key a label may get: 1-9, then A-Z less `taken` (compared upper-case).
  explicit LabelKeys(const QSet<QChar>& taken = {});
  [[nodiscard]] const std::vector<QChar>& keysOffered() const { return m_offered; }
  // A label list's order, then the labels that had keys and are not in it.
  void setList(const QStringList& labels);
  // Labels in use that have no key yet get the next free ones (empty labels none). Whether any did.
  bool add(const QStringList& labels);
  [[nodiscard]] const std::vector<LabelKey>& keys() const { return m_keys; }
  [[nodiscard]] std::optional<QString> labelFor(QChar key) const;
  // Labels beyond the keys offered (they have none).
  [[nodiscard]] const QStringList& withoutKey() const { return m_withoutKey; }

 private:
  std::vector<QChar> m_offered;
  std::vector<LabelKey> m_keys;
  QStringList m_withoutKey;
};

}  // namespace pcan::gui
