#pragma once
// ListenerList: any number of callbacks heard in the order they subscribed, safe to change while
// it notifies (a listener may unsubscribe itself or another, or subscribe a new one, from inside
// its call: one removed is not called again; one added is heard from the next notice on).
//
// A copy starts with no listeners: the copy of a model is another model nobody listens to yet
// (listeners capture their subscriber, not the list). A move carries them along.

#include <cstddef>
#include <algorithm>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace pcan::core {

template <typename... Args>
class ListenerList {
 public:
  using Listener = std::function<void(Args...)>;

  ListenerList() = default;
  ListenerList(const ListenerList&) {}
  ListenerList& operator=(const ListenerList&) { return *this; }
  ListenerList(ListenerList&&) noexcept = default;
  ListenerList& operator=(ListenerList&&) noexcept = default;

  // A token for unsubscribe, never 0 and never reused.
  std::size_t subscribe(Listener listener) {
    m_entries.push_back({m_nextToken, std::make_shared<Listener>(std::move(listener))});
    return m_nextToken++;
  }
  void unsubscribe(std::size_t token) {
    std::erase_if(m_entries, [&](const Entry& e) { return e.token == token; });
  }
  [[nodiscard]] std::size_t size() const { return m_entries.size(); }

  void notify(Args... args) const {
    // A snapshot of who was listening; each is looked up again before its call, so one removed
    // meanwhile is skipped, and held by a shared_ptr so that removing itself does not free it.
    const std::vector<Entry> snapshot = m_entries;
    for (const Entry& e : snapshot) {
      const bool stillThere =
          std::any_of(m_entries.begin(), m_entries.end(), [&](const Entry& now) { return now.token == e.token; });
      if (stillThere) (*e.listener)(args...);
    }
  }

 private:
  struct Entry {
    std::size_t token;
    std::shared_ptr<Listener> listener;
  };
  std::vector<Entry> m_entries;
  std::size_t m_nextToken = 1;
};

}  // namespace pcan::core
