#include "gui/panels/label_keys.h"

#include <algorithm>

namespace pcan::gui {

LabelKeys::LabelKeys(const QSet<QChar>& taken) {
  for (char c = '1'; c <= '9'; ++c) m_offered.push_back(QChar(c));
  for (char c = 'A'; c <= 'Z'; ++c) {
    if (!taken.contains(QChar(c))) m_offered.push_back(QChar(c));
  }
}

void LabelKeys::setList(const QStringList& labels) {
  QStringList order = labels;
  for (const LabelKey& k : m_keys) order << k.label;
  order << m_withoutKey;
  m_keys.clear();
  m_withoutKey.clear();
  order.removeDuplicates();
  add(order);
}

bool LabelKeys::add(const QStringList& labels) {
  bool added = false;
  for (const QString& label : labels) {
    if (label.isEmpty() || m_withoutKey.contains(label) ||
        std::any_of(m_keys.begin(), m_keys.end(), [&](const LabelKey& k) { return k.label == label; })) {
      continue;
    }
    if (m_keys.size() < m_offered.size()) {
      m_keys.push_back({m_offered[m_keys.size()], label});
      added = true;
    } else {
      m_withoutKey << label;
    }
  }
  return added;
}

std::optional<QString> LabelKeys::labelFor(QChar key) const {
  const QChar upper = key.toUpper();
  for (const LabelKey& k : m_keys) {
    if (k.key == upper) return k.label;
  }
  return std::nullopt;
}

}  // namespace pcan::gui
