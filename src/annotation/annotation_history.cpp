// Applying Changes (forward and backward), the undo and redo stacks, and notifications.
#include <algorithm>
#include <iterator>
#include <unordered_map>

#include "annotation/annotation.h"

namespace pcan::annotation {

namespace {

core::Error refused(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "annotation: " + std::move(message));
}

}  // namespace

Change inverted(Change c) {
  for (GroupEdit& e : c.groups) std::swap(e.before, e.after);
  c.before.swap(c.after);
  std::reverse(c.pixels.begin(), c.pixels.end());
  for (PixelEdit& e : c.pixels) e.added = !e.added;
  std::swap(c.nextIdBefore, c.nextIdAfter);
  c.description = "undo " + c.description;
  return c;
}

ChangeNotice Annotation::apply(const Change& c, bool forward, bool keepView) {
  ChangeNotice notice;
  // 1. The groups of the target state get its attributes (created first where they are new), so
  //    that points and pixels can move into them. A group that stays keeps its view flags: view
  //    state is not undone.
  for (const GroupEdit& e : c.groups) {
    if (const auto& target = forward ? e.after : e.before) {
      const auto it = m_groups.find(e.id);
      GroupAttributes next = *target;
      if (keepView && it != m_groups.end() && (forward ? e.before : e.after)) {
        next.visible = it->second.attributes.visible;
        next.selected = it->second.attributes.selected;
      }
      m_groups[e.id].attributes = std::move(next);
      notice.groups.push_back(e.id);
    }
  }
  // 2. Points, with each group's count changed once a run.
  if (!c.points.empty()) {
    const auto& to = forward ? c.after : c.before;
    const auto& from = forward ? c.before : c.after;
    std::unordered_map<std::uint32_t, std::int64_t> counts;
    std::uint32_t lastFrom = core::kNoGroup, lastTo = core::kNoGroup;
    std::int64_t runFrom = 0, runTo = 0;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      m_pointGroup[c.points[i]] = to[i];
      if (from[i] != lastFrom) {
        counts[lastFrom] -= runFrom;
        lastFrom = from[i];
        runFrom = 0;
      }
      if (to[i] != lastTo) {
        counts[lastTo] += runTo;
        lastTo = to[i];
        runTo = 0;
      }
      ++runFrom;
      ++runTo;
    }
    counts[lastFrom] -= runFrom;
    counts[lastTo] += runTo;
    for (const auto& [id, delta] : counts) {
      if (const auto it = m_groups.find(id); it != m_groups.end() && delta != 0) {
        it->second.pointCount = static_cast<std::size_t>(static_cast<std::int64_t>(it->second.pointCount) + delta);
        notice.groups.push_back(id);
      }
    }
    notice.membership = true;
  }
  // 3. Pixels, in order (backward: in reverse, adding what was removed and the other way round).
  const auto applyPixels = [&](const PixelEdit& e) {
    std::vector<core::InvalidPixelRef>& list = m_groups[e.group].invalidPixels;
    std::vector<core::InvalidPixelRef> out;
    out.reserve(list.size() + e.pixels.size());
    if (e.added == forward) {
      std::set_union(list.begin(), list.end(), e.pixels.begin(), e.pixels.end(), std::back_inserter(out), pixelBefore);
    } else {
      std::set_difference(list.begin(), list.end(), e.pixels.begin(), e.pixels.end(), std::back_inserter(out),
                          pixelBefore);
    }
    list.swap(out);
    notice.groups.push_back(e.group);
  };
  if (forward) {
    std::for_each(c.pixels.begin(), c.pixels.end(), applyPixels);
  } else {
    std::for_each(c.pixels.rbegin(), c.pixels.rend(), applyPixels);
  }
  // 4. Groups the target state does not have go, now empty.
  for (const GroupEdit& e : c.groups) {
    if (!(forward ? e.after : e.before)) m_groups.erase(e.id);
  }
  m_nextId = forward ? c.nextIdAfter : c.nextIdBefore;
  std::sort(notice.groups.begin(), notice.groups.end());
  notice.groups.erase(std::unique(notice.groups.begin(), notice.groups.end()), notice.groups.end());
  return notice;
}

void Annotation::commit(Change change) {
  ChangeNotice notice = apply(change, true, true);
  for (const Change& dropped : m_redo) m_historyBytes -= dropped.bytes();
  m_redo.clear();
  // The redo branch held the saved state: it cannot be reached any more.
  if (m_cleanAt && *m_cleanAt > historyPosition()) m_cleanAt.reset();
  m_historyBytes += change.bytes();
  m_undo.push_back(std::move(change));
  trimHistory();
  notify(std::move(notice), m_undo.back(), true);
}

void Annotation::trimHistory() {
  while (m_historyBytes > m_historyLimit && m_undo.size() > 1) {
    m_historyBytes -= m_undo.front().bytes();
    m_undo.pop_front();
    ++m_dropped;
  }
}

core::Status Annotation::undo() {
  if (m_undo.empty()) return refused("nothing to undo");
  m_redo.push_back(std::move(m_undo.back()));
  m_undo.pop_back();
  ChangeNotice notice = apply(m_redo.back(), false, true);
  notice.undo = true;
  notify(std::move(notice), m_redo.back(), false);
  return {};
}

core::Status Annotation::redo() {
  if (m_redo.empty()) return refused("nothing to redo");
  m_undo.push_back(std::move(m_redo.back()));
  m_redo.pop_back();
  ChangeNotice notice = apply(m_undo.back(), true, true);
  notice.redo = true;
  notify(std::move(notice), m_undo.back(), true);
  return {};
}

// A change from outside must fit the current state exactly: what it says was there is there.
core::Status Annotation::checkChange(const Change& c) const {
  if (c.nextIdBefore != m_nextId) return refused("the change was made on another state (next group id)");
  if (c.points.size() != c.before.size() || c.points.size() != c.after.size()) {
    return refused("the change's point lists differ in length");
  }
  std::map<std::uint32_t, bool> exists;  // at the end of the change
  for (const GroupEdit& e : c.groups) {
    const Group* g = group(e.id);
    // View flags aside: an undo journaled as its inverse names the view state of its time.
    if ((g != nullptr) != e.before.has_value() || (g && !sameExceptView(g->attributes, *e.before))) {
      return refused("the change does not fit group " + std::to_string(e.id));
    }
    if (e.id == core::kNoGroup) return refused("a group id must not be 0xFFFFFFFF");
    exists[e.id] = e.after.has_value();
  }
  // Remembered for the last id asked: a change's points come in runs of one group.
  std::uint32_t lastAsked = core::kNoGroup;
  bool lastExists = false;
  const auto existsAfter = [&](std::uint32_t id) {
    if (id == lastAsked) return lastExists;
    const auto it = exists.find(id);
    lastAsked = id;
    lastExists = it != exists.end() ? it->second : group(id) != nullptr;
    return lastExists;
  };
  if (auto s = checkPoints(c.points); !s) return s;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    if (m_pointGroup[c.points[i]] != c.before[i]) return refused("the change does not fit point " + std::to_string(c.points[i]));
    if (c.after[i] != core::kNoGroup && !existsAfter(c.after[i])) return refused("the change moves points into no group");
  }
  for (const PixelEdit& e : c.pixels) {
    if (auto s = checkPixels(e.pixels); !s) return s;
    if (!std::is_sorted(e.pixels.begin(), e.pixels.end(), pixelBefore)) return refused("the change's pixels are unsorted");
    const Group* g = group(e.group);
    const bool willExist = g != nullptr || existsAfter(e.group);
    if (!willExist) return refused("the change edits pixels of no group");
  }
  for (const GroupEdit& e : c.groups) {
    // A group the change deletes must end with no points.
    if (e.after) continue;
    std::size_t left = group(e.id)->pointCount;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      left -= c.before[i] == e.id;
      left += c.after[i] == e.id;
    }
    if (left != 0) return refused("the change deletes group " + std::to_string(e.id) + " with points in it");
  }
  return {};
}

core::Status Annotation::applyChange(Change change) {
  if (auto s = checkChange(change); !s) return s;
  const bool viewOnly = change.points.empty() && change.pixels.empty() && !change.groups.empty() &&
                        std::all_of(change.groups.begin(), change.groups.end(), [](const GroupEdit& e) {
                          return e.before && e.after && sameExceptView(*e.before, *e.after);
                        });
  if (!viewOnly) {
    commit(std::move(change));
    return {};
  }
  ChangeNotice notice = apply(change, true, false);  // as setVisible did it: no undo step
  notice.viewOnly = true;
  notify(std::move(notice), change, true);
  return {};
}

core::Status Annotation::commitPlanned(Change change, std::uint64_t plannedAt) {
  if (plannedAt != m_changes) return refused("the annotation changed after \"" + change.description + "\" was planned");
  if (!change.empty()) commit(std::move(change));
  return {};
}

void Annotation::notify(ChangeNotice notice, const Change& change, bool forward) {
  notice.change = &change;
  notice.forward = forward;
  if (!notice.viewOnly) ++m_changes;
  m_listeners.notify(notice);
}

}  // namespace pcan::annotation
