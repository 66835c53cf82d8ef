#include "annotation/annotation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

namespace pcan::annotation {

namespace {

core::Error refused(std::string message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "annotation: " + std::move(message));
}

std::string groupName(std::uint32_t id) { return "Group_" + std::to_string(id); }

// The ids sorted and without repeats; selections come that way, so only other input is sorted.
std::vector<std::uint32_t> sortedUnique(std::span<const std::uint32_t> ids) {
  std::vector<std::uint32_t> out(ids.begin(), ids.end());
  if (!std::is_sorted(out.begin(), out.end())) std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<core::InvalidPixelRef> sortedUnique(std::span<const core::InvalidPixelRef> pixels) {
  std::vector<core::InvalidPixelRef> out(pixels.begin(), pixels.end());
  std::sort(out.begin(), out.end(), pixelBefore);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::size_t Change::bytes() const {
  std::size_t b = sizeof(Change) + description.size() + 12 * points.size();
  for (const GroupEdit& g : groups) b += sizeof(GroupEdit) + (g.before ? g.before->name.size() + g.before->label.size() : 0) +
                                          (g.after ? g.after->name.size() + g.after->label.size() : 0);
  for (const PixelEdit& p : pixels) b += sizeof(PixelEdit) + sizeof(core::InvalidPixelRef) * p.pixels.size();
  return b;
}

bool sameExceptView(const GroupAttributes& a, const GroupAttributes& b) {
  GroupAttributes viewOf = b;
  viewOf.visible = a.visible;
  viewOf.selected = a.selected;
  return a == viewOf;
}

core::Rgb8 defaultColour(std::uint32_t id) {
  // Hue by the golden angle, full saturation at 85 % value: neighbours in id look apart.
  const double h = std::fmod(static_cast<double>(id) * 137.50776405, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  const int sector = static_cast<int>(h);
  const double r = sector == 0 || sector == 5 ? 1 : sector == 1 || sector == 4 ? x : 0;
  const double g = sector == 1 || sector == 2 ? 1 : sector == 0 || sector == 3 ? x : 0;
  const double b = sector == 3 || sector == 4 ? 1 : sector == 2 || sector == 5 ? x : 0;
  const auto channel = [](double c) { return static_cast<std::uint8_t>(std::lround(40 + 177 * c)); };
  return {channel(r), channel(g), channel(b)};
}

Annotation::Annotation(std::size_t pointCount, std::vector<std::uint64_t> mapPixelCounts)
    : m_mapPixelCounts(std::move(mapPixelCounts)) {
  m_pointGroup.resize(pointCount);
  std::fill(m_pointGroup.begin(), m_pointGroup.end(), core::kNoGroup);
}

core::Result<Annotation> Annotation::fromLabelling(core::Labelling labelling, std::size_t pointCount,
                                                   std::vector<std::uint64_t> mapPixelCounts) {
  Annotation a(pointCount, std::move(mapPixelCounts));
  if (auto s = a.replaceAll(std::move(labelling)); !s) return s.error();
  a.m_undo.clear();  // the loaded state is where the history starts, clean
  a.m_historyBytes = 0;
  a.m_dropped = 0;
  a.m_cleanAt = 0;
  return a;
}

core::Labelling Annotation::toLabelling() const {
  core::Labelling l;
  for (const auto& [id, g] : m_groups) {
    core::GroupRecord r;
    r.id = id;
    r.name = g.attributes.name;
    r.label = g.attributes.label;
    r.colour = g.attributes.colour;
    r.isLocked = g.attributes.locked;
    r.isVisible = g.attributes.visible;
    r.isSelected = g.attributes.selected;
    r.primitive = g.attributes.primitive;
    r.invalidPixels = g.invalidPixels;
    l.groups.push_back(std::move(r));
  }
  l.pointGroup.resize(m_pointGroup.size());
  std::copy(m_pointGroup.begin(), m_pointGroup.end(), l.pointGroup.begin());
  return l;
}

const Group* Annotation::group(std::uint32_t id) const {
  const auto it = m_groups.find(id);
  return it == m_groups.end() ? nullptr : &it->second;
}

std::vector<std::uint32_t> Annotation::pointsOf(std::uint32_t id) const {
  std::vector<std::uint32_t> ids;
  const Group* g = group(id);
  if (!g) return ids;
  ids.reserve(g->pointCount);
  for (std::size_t i = 0; i < m_pointGroup.size(); ++i) {
    if (m_pointGroup[i] == id) ids.push_back(static_cast<std::uint32_t>(i));
  }
  return ids;
}

std::vector<std::string> Annotation::labelsInUse() const {
  std::set<std::string> labels;
  for (const auto& [id, g] : m_groups) {
    if (!g.attributes.label.empty()) labels.insert(g.attributes.label);
  }
  return {labels.begin(), labels.end()};
}

std::vector<std::uint32_t> Annotation::selectedGroups() const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, g] : m_groups) {
    if (g.attributes.selected) ids.push_back(id);
  }
  return ids;
}

// ---------------------------------------------------------------- checks

core::Status Annotation::checkGroups(std::span<const std::uint32_t> ids, bool mustBeUnlocked) const {
  for (std::uint32_t id : ids) {
    const Group* g = group(id);
    if (!g) return refused("no group " + std::to_string(id));
    if (mustBeUnlocked && g->attributes.locked) return refused(g->attributes.name + " is locked");
  }
  return {};
}

core::Status Annotation::checkPoints(std::span<const std::uint32_t> points) const {
  for (std::uint32_t p : points) {
    if (p >= m_pointGroup.size()) {
      return refused("point " + std::to_string(p) + " does not exist (the dataset has " +
                     std::to_string(m_pointGroup.size()) + ")");
    }
  }
  return {};
}

core::Status Annotation::checkPixels(std::span<const core::InvalidPixelRef> pixels) const {
  for (const core::InvalidPixelRef& p : pixels) {
    if (p.map >= m_mapPixelCounts.size() || p.pixel >= m_mapPixelCounts[p.map]) {
      return refused("pixel " + std::to_string(p.pixel) + " of map " + std::to_string(p.map) + " does not exist");
    }
  }
  return {};
}

// ---------------------------------------------------------------- operations

core::Result<std::uint32_t> Annotation::createGroup(std::optional<GroupAttributes> attributes) {
  if (m_nextId == core::kNoGroup) return refused("no group ids left");
  const std::uint32_t id = m_nextId;
  GroupAttributes a = attributes ? std::move(*attributes) : GroupAttributes{};
  if (a.name.empty()) a.name = groupName(id);
  if (!attributes) a.colour = defaultColour(id);
  Change c;
  c.description = "create " + a.name;
  c.groups.push_back({id, std::nullopt, std::move(a)});
  c.nextIdBefore = m_nextId;
  c.nextIdAfter = id + 1;
  commit(std::move(c));
  return id;
}

core::Status Annotation::deleteGroup(std::uint32_t id) {
  const std::array<std::uint32_t, 1> one{id};
  return deleteGroups(one);
}

core::Status Annotation::deleteGroups(std::span<const std::uint32_t> ids) {
  if (auto s = checkGroups(ids, true); !s) return s;
  const std::set<std::uint32_t> doomed(ids.begin(), ids.end());
  if (doomed.empty()) return {};
  Change c;
  c.description = doomed.size() == 1 ? "delete " + m_groups.at(*doomed.begin()).attributes.name
                                     : "delete " + std::to_string(doomed.size()) + " groups";
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  for (std::size_t i = 0; i < m_pointGroup.size(); ++i) {
    if (!doomed.contains(m_pointGroup[i])) continue;
    c.points.push_back(static_cast<std::uint32_t>(i));
    c.before.push_back(m_pointGroup[i]);
    c.after.push_back(core::kNoGroup);
  }
  for (std::uint32_t id : doomed) {
    const Group& g = m_groups.at(id);
    if (!g.invalidPixels.empty()) c.pixels.push_back({id, false, g.invalidPixels});
    c.groups.push_back({id, g.attributes, std::nullopt});
  }
  commit(std::move(c));
  return {};
}

core::Result<std::size_t> Annotation::clearAll() {
  Change c;
  c.description = "clear all groups";
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  std::size_t kept = 0;
  for (const auto& [id, g] : m_groups) {
    if (g.attributes.locked) {
      ++kept;
      continue;
    }
    if (!g.invalidPixels.empty()) c.pixels.push_back({id, false, g.invalidPixels});
    c.groups.push_back({id, g.attributes, std::nullopt});
  }
  for (std::size_t i = 0; i < m_pointGroup.size(); ++i) {
    const std::uint32_t owner = m_pointGroup[i];
    if (owner == core::kNoGroup || m_groups.at(owner).attributes.locked) continue;
    c.points.push_back(static_cast<std::uint32_t>(i));
    c.before.push_back(owner);
    c.after.push_back(core::kNoGroup);
  }
  if (!c.empty()) commit(std::move(c));
  return kept;
}

core::Status Annotation::editAttributes(std::span<const std::uint32_t> ids, std::string description,
                                        const std::function<void(GroupAttributes&)>& edit, EditKind kind) {
  if (auto s = checkGroups(ids, false); !s) return s;
  Change c;
  c.description = std::move(description);
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  for (std::uint32_t id : std::set<std::uint32_t>(ids.begin(), ids.end())) {
    const GroupAttributes& before = m_groups.at(id).attributes;
    GroupAttributes after = before;
    edit(after);
    if (after != before) c.groups.push_back({id, before, std::move(after)});
  }
  if (c.empty()) return {};
  if (kind == EditKind::Undoable) {
    commit(std::move(c));
  } else {
    ChangeNotice notice = apply(c, true, false);
    notice.viewOnly = true;
    notify(std::move(notice), c, true);
  }
  return {};
}

core::Status Annotation::rename(std::uint32_t id, std::string name) {
  if (name.empty()) return refused("a group's name cannot be empty");
  const std::array<std::uint32_t, 1> one{id};
  return editAttributes(one, "rename to " + name, [&](GroupAttributes& a) { a.name = name; });
}

core::Status Annotation::setLabel(std::span<const std::uint32_t> ids, std::string label) {
  return editAttributes(ids, label.empty() ? "remove the label" : "label " + label,
                        [&](GroupAttributes& a) { a.label = label; });
}

core::Status Annotation::setColour(std::span<const std::uint32_t> ids, core::Rgb8 colour) {
  return editAttributes(ids, "recolour", [&](GroupAttributes& a) { a.colour = colour; });
}

core::Status Annotation::setLocked(std::span<const std::uint32_t> ids, bool locked) {
  return editAttributes(ids, locked ? "lock" : "unlock", [&](GroupAttributes& a) { a.locked = locked; });
}

core::Status Annotation::setSelected(std::span<const std::uint32_t> ids, bool selected) {
  return editAttributes(
      ids, selected ? "select groups" : "deselect groups", [&](GroupAttributes& a) { a.selected = selected; },
      EditKind::ViewOnly);
}

core::Status Annotation::setVisible(std::span<const std::uint32_t> ids, bool visible) {
  return editAttributes(
      ids, visible ? "show groups" : "hide groups", [&](GroupAttributes& a) { a.visible = visible; },
      EditKind::ViewOnly);
}

core::Status Annotation::setPrimitive(std::uint32_t id, std::optional<core::Primitive> primitive) {
  const std::array<std::uint32_t, 1> one{id};
  return editAttributes(one, primitive ? "set the primitive" : "remove the primitive",
                        [&](GroupAttributes& a) { a.primitive = primitive; });
}

core::Result<AddReport> Annotation::add(std::uint32_t id, std::span<const std::uint32_t> points,
                                        std::span<const core::InvalidPixelRef> pixels) {
  const std::array<std::uint32_t, 1> one{id};
  if (auto s = checkGroups(one, true); !s) return s.error();
  if (auto s = checkPoints(points); !s) return s.error();
  if (auto s = checkPixels(pixels); !s) return s.error();
  const std::vector<std::uint32_t> unique = sortedUnique(points);
  AddReport report;
  Change c;
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  c.points.reserve(unique.size());
  c.before.reserve(unique.size());
  // Whether a point's group is locked, remembered for the last group seen: points come in runs.
  std::uint32_t lastOwner = core::kNoGroup;
  bool lastLocked = false;
  for (std::uint32_t p : unique) {
    const std::uint32_t owner = m_pointGroup[p];
    if (owner == id) {
      ++report.alreadyInGroup;
      continue;
    }
    if (owner != lastOwner) {
      lastOwner = owner;
      lastLocked = owner != core::kNoGroup && m_groups.at(owner).attributes.locked;
    }
    if (lastLocked) {
      ++report.refusedLocked;
      continue;
    }
    c.points.push_back(p);
    c.before.push_back(owner);
  }
  c.after.resize(c.points.size());
  std::fill(c.after.begin(), c.after.end(), id);
  report.added = c.points.size();
  const Group& g = m_groups.at(id);
  PixelEdit newPixels{id, true, {}};
  std::vector<core::InvalidPixelRef> wanted = sortedUnique(pixels);
  std::set_difference(wanted.begin(), wanted.end(), g.invalidPixels.begin(), g.invalidPixels.end(),
                      std::back_inserter(newPixels.pixels), pixelBefore);
  report.pixelsAdded = newPixels.pixels.size();
  if (!newPixels.pixels.empty()) c.pixels.push_back(std::move(newPixels));
  c.description = "add " + std::to_string(report.added + report.pixelsAdded) + " to " + g.attributes.name;
  if (!c.empty()) commit(std::move(c));
  return report;
}

core::Result<std::vector<std::uint32_t>> Annotation::createGroups(std::span<const NewGroup> groups,
                                                                std::string description, std::size_t* refusedLocked) {
  auto planned = planCreateGroups(groups, std::move(description), refusedLocked);
  if (!planned) return planned.error();
  std::vector<std::uint32_t> ids = createdBy(planned.value());
  if (!groups.empty()) commit(std::move(planned).value());
  return ids;
}

core::Result<Change> Annotation::planCreateGroups(std::span<const NewGroup> groups, std::string description,
                                                  std::size_t* refusedLocked) const {
  for (const NewGroup& g : groups) {
    if (auto s = checkPoints(g.points); !s) return s.error();
    if (auto s = checkPixels(g.pixels); !s) return s.error();
  }
  if (groups.size() >= core::kNoGroup - m_nextId) return refused("no group ids left");
  Change c;
  c.description = std::move(description);
  c.nextIdBefore = m_nextId;
  c.nextIdAfter = m_nextId + static_cast<std::uint32_t>(groups.size());
  std::size_t moving = 0;
  for (const NewGroup& g : groups) moving += g.points.size();
  c.points.reserve(moving);
  c.before.reserve(moving);
  c.after.reserve(moving);
  // Which points a new group has claimed already: the first claim wins.
  std::vector<std::uint8_t> claimed(m_pointGroup.size(), 0);
  std::size_t refusedCount = 0;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto id = static_cast<std::uint32_t>(m_nextId + k);
    GroupAttributes a = groups[k].attributes;
    if (a.name.empty()) a.name = groupName(id);
    c.groups.push_back({id, std::nullopt, std::move(a)});
    std::uint32_t lastOwner = core::kNoGroup;
    bool lastLocked = false;
    for (std::uint32_t p : sortedUnique(groups[k].points)) {
      if (claimed[p]) continue;
      claimed[p] = 1;
      const std::uint32_t owner = m_pointGroup[p];
      if (owner != lastOwner) {
        lastOwner = owner;
        lastLocked = owner != core::kNoGroup && m_groups.at(owner).attributes.locked;
      }
      if (lastLocked) {
        ++refusedCount;
        continue;
      }
      c.points.push_back(p);
      c.before.push_back(owner);
      c.after.push_back(id);
    }
  }
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (!groups[k].pixels.empty()) c.pixels.push_back({c.groups[k].id, true, sortedUnique(groups[k].pixels)});
  }
  if (refusedLocked) *refusedLocked = refusedCount;
  return c;
}

std::vector<std::uint32_t> createdBy(const Change& change) {
  std::vector<std::uint32_t> ids;
  for (const GroupEdit& e : change.groups) {
    if (!e.before && e.after) ids.push_back(e.id);
  }
  return ids;
}

core::Result<std::size_t> Annotation::remove(std::uint32_t id, std::span<const std::uint32_t> points,
                                             std::span<const core::InvalidPixelRef> pixels) {
  const std::array<std::uint32_t, 1> one{id};
  if (auto s = checkGroups(one, true); !s) return s.error();
  if (auto s = checkPoints(points); !s) return s.error();
  if (auto s = checkPixels(pixels); !s) return s.error();
  Change c;
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  for (std::uint32_t p : sortedUnique(points)) {
    if (m_pointGroup[p] != id) continue;
    c.points.push_back(p);
    c.before.push_back(id);
    c.after.push_back(core::kNoGroup);
  }
  const Group& g = m_groups.at(id);
  PixelEdit gone{id, false, {}};
  std::vector<core::InvalidPixelRef> wanted = sortedUnique(pixels);
  std::set_intersection(g.invalidPixels.begin(), g.invalidPixels.end(), wanted.begin(), wanted.end(),
                        std::back_inserter(gone.pixels), pixelBefore);
  const std::size_t removed = c.points.size() + gone.pixels.size();
  if (!gone.pixels.empty()) c.pixels.push_back(std::move(gone));
  c.description = "remove " + std::to_string(removed) + " from " + g.attributes.name;
  if (!c.empty()) commit(std::move(c));
  return removed;
}

core::Result<std::size_t> Annotation::removeFromGroups(std::span<const std::uint32_t> points,
                                                       std::span<const core::InvalidPixelRef> pixels,
                                                       std::size_t* refusedLocked) {
  if (auto s = checkPoints(points); !s) return s.error();
  if (auto s = checkPixels(pixels); !s) return s.error();
  Change c;
  c.nextIdBefore = c.nextIdAfter = m_nextId;
  std::size_t refusedCount = 0;
  for (std::uint32_t p : sortedUnique(points)) {
    const std::uint32_t owner = m_pointGroup[p];
    if (owner == core::kNoGroup) continue;
    if (m_groups.at(owner).attributes.locked) {
      ++refusedCount;
      continue;
    }
    c.points.push_back(p);
    c.before.push_back(owner);
    c.after.push_back(core::kNoGroup);
  }
  std::size_t removed = c.points.size();
  const std::vector<core::InvalidPixelRef> wanted = sortedUnique(pixels);
  for (const auto& [id, g] : m_groups) {
    if (g.attributes.locked || g.invalidPixels.empty()) continue;
    PixelEdit gone{id, false, {}};
    std::set_intersection(g.invalidPixels.begin(), g.invalidPixels.end(), wanted.begin(), wanted.end(),
                          std::back_inserter(gone.pixels), pixelBefore);
    removed += gone.pixels.size();
    if (!gone.pixels.empty()) c.pixels.push_back(std::move(gone));
  }
  if (refusedLocked) *refusedLocked = refusedCount;
  c.description = "remove " + std::to_string(removed) + " from their groups";
  if (!c.empty()) commit(std::move(c));
  return removed;
}

core::Result<std::uint32_t> Annotation::unite(std::span<const std::uint32_t> ids) {
  const std::set<std::uint32_t> sources(ids.begin(), ids.end());
  if (sources.size() < 2) return refused("a union needs at least two groups");
  if (auto s = checkGroups(ids, true); !s) return s.error();
  if (m_nextId == core::kNoGroup) return refused("no group ids left");
  const std::uint32_t id = m_nextId;
  Change c;
  c.nextIdBefore = m_nextId;
  c.nextIdAfter = id + 1;
  GroupAttributes a;
  a.name = groupName(id);
  a.colour = defaultColour(id);
  std::set<std::string> labels;
  std::vector<core::InvalidPixelRef> pixels;
  for (std::uint32_t s : sources) {
    const Group& g = m_groups.at(s);
    if (!g.attributes.label.empty()) labels.insert(g.attributes.label);
    pixels.insert(pixels.end(), g.invalidPixels.begin(), g.invalidPixels.end());
  }
  for (const std::string& l : labels) a.label += (a.label.empty() ? "" : " + ") + l;
  c.description = "unite " + std::to_string(sources.size()) + " groups into " + a.name;
  c.groups.push_back({id, std::nullopt, a});
  for (std::size_t i = 0; i < m_pointGroup.size(); ++i) {
    if (!sources.contains(m_pointGroup[i])) continue;
    c.points.push_back(static_cast<std::uint32_t>(i));
    c.before.push_back(m_pointGroup[i]);
    c.after.push_back(id);
  }
  for (std::uint32_t s : sources) {
    const Group& g = m_groups.at(s);
    if (!g.invalidPixels.empty()) c.pixels.push_back({s, false, g.invalidPixels});
    c.groups.push_back({s, g.attributes, std::nullopt});
  }
  std::vector<core::InvalidPixelRef> merged = sortedUnique(pixels);
  if (!merged.empty()) c.pixels.push_back({id, true, std::move(merged)});
  commit(std::move(c));
  return id;
}

core::Status Annotation::replaceAll(core::Labelling labelling) {
  if (auto s = labelling.validate(m_pointGroup.size(), m_mapPixelCounts); !s) return s;
  if (labelling.pointGroup.size() != m_pointGroup.size()) {
    return refused("the annotation has " + std::to_string(labelling.pointGroup.size()) +
                   " points, the dataset " + std::to_string(m_pointGroup.size()));
  }
  Change c;
  c.description = "replace the annotation";
  c.nextIdBefore = m_nextId;
  std::uint32_t next = 1;
  std::map<std::uint32_t, const core::GroupRecord*> incoming;
  for (const core::GroupRecord& r : labelling.groups) {
    incoming[r.id] = &r;
    next = std::max(next, r.id == core::kNoGroup - 1 ? core::kNoGroup : r.id + 1);
  }
  c.nextIdAfter = std::max(next, m_nextId);  // ids are never reused, so undo stays unambiguous
  for (const auto& [id, g] : m_groups) {
    if (!g.invalidPixels.empty()) c.pixels.push_back({id, false, g.invalidPixels});
  }
  std::set<std::uint32_t> ids;
  for (const auto& [id, g] : m_groups) ids.insert(id);
  for (const auto& [id, r] : incoming) ids.insert(id);
  for (std::uint32_t id : ids) {
    GroupEdit e{id, std::nullopt, std::nullopt};
    if (const Group* g = group(id)) e.before = g->attributes;
    if (const auto it = incoming.find(id); it != incoming.end()) {
      const core::GroupRecord& r = *it->second;
      e.after = GroupAttributes{r.name.empty() ? groupName(id) : r.name, r.label, r.colour, r.isLocked, r.isVisible,
                                r.isSelected, r.primitive};
    }
    c.groups.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < m_pointGroup.size(); ++i) {
    if (m_pointGroup[i] == labelling.pointGroup[i]) continue;
    c.points.push_back(static_cast<std::uint32_t>(i));
    c.before.push_back(m_pointGroup[i]);
    c.after.push_back(labelling.pointGroup[i]);
  }
  for (const auto& [id, r] : incoming) {
    std::vector<core::InvalidPixelRef> pixels = sortedUnique(r->invalidPixels);
    if (!pixels.empty()) c.pixels.push_back({id, true, std::move(pixels)});
  }
  commit(std::move(c));
  return {};
}

}  // namespace pcan::annotation
