#pragma once
// Annotation: the live, undoable group state of one dataset (issue 5; thesis 5.5.1 and 6.3).
//
// Rules, checked by every operation before it changes anything (a refused operation changes
// nothing and leaves no undo step):
// - a valid point belongs to at most one group: adding points to a group takes them out of their
//   unlocked groups; points of a locked group are never moved (the add reports how many it
//   refused); a locked group itself accepts no points and loses none, and cannot be deleted;
// - invalid pixels are exempt (thesis): a pixel may be in several groups.
// Every operation is one Change (change.h) on the undo stack, however many groups it touches;
// undo and redo apply it backward and forward, any number of steps, the oldest dropped once the
// history outgrows its memory limit.
// - View state (which groups are shown, and checked in the group list) is not an edit: setVisible
//   and setSelected change it at once, are heard and journaled like any change and are saved
//   (GLF has the flags), but make no undo step, do not end the redo branch and leave isClean()
//   as it was; undo and redo of edits keep the view state as it is now.
// - isClean(): the state is the one last marked clean (saved), by the position in the history, so
//   undoing back to the saved state is clean and redoing again is not.
// Listeners (any number) hear every change of the state, with the Change itself. Not
// thread-safe: the document changes it on one thread and gives workers a toLabelling() copy.

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "annotation/change.h"
#include "annotation/group.h"
#include "core/array.h"
#include "core/error.h"
#include "core/labelling.h"
#include "core/listener_list.h"

namespace pcan::annotation {

// A group to create with its points, for results that make many groups at once (a segmentation).
struct NewGroup {
  GroupAttributes attributes;  // an empty name becomes "Group_<id>"
  std::vector<std::uint32_t> points;
  std::vector<core::InvalidPixelRef> pixels;  // invalid pixels (any order)
};

struct AddReport {
  std::size_t added = 0;            // moved into the group (from no group or an unlocked one)
  std::size_t alreadyInGroup = 0;
  std::size_t refusedLocked = 0;    // in a locked group: left there
  std::size_t pixelsAdded = 0;
};

// What a listener hears after each operation, undo or redo: enough for a view to re-upload only
// the points that changed, and for a journal to record the step.
struct ChangeNotice {
  bool membership = false;                 // some point changed group
  std::vector<std::uint32_t> groups;       // groups created, deleted or edited (attributes, pixels, counts)
  bool undo = false, redo = false;
  bool viewOnly = false;                   // visibility or group-list checks only: no undo step
  // The step as applied: forward (an operation, a redo) or backward (an undo). Valid during the
  // notification only.
  const Change* change = nullptr;
  bool forward = true;
  // The points whose group changed, each once, in no particular order.
  [[nodiscard]] std::span<const std::uint32_t> points() const {
    return change ? std::span<const std::uint32_t>(change->points.data(), change->points.size())
                  : std::span<const std::uint32_t>();
  }
};

class Annotation {
 public:
  // pointCount: the dataset's valid points; mapPixelCounts: rows * cols of each panoramic map.
  Annotation(std::size_t pointCount, std::vector<std::uint64_t> mapPixelCounts);
  // The state of GLF + SLF files (io/packet/labelling_files.h); checked against the dataset.
  [[nodiscard]] static core::Result<Annotation> fromLabelling(core::Labelling labelling, std::size_t pointCount,
                                                              std::vector<std::uint64_t> mapPixelCounts);
  [[nodiscard]] core::Labelling toLabelling() const;

  // --- queries
  [[nodiscard]] std::size_t pointCount() const { return m_pointGroup.size(); }
  [[nodiscard]] const std::vector<std::uint64_t>& mapPixelCounts() const { return m_mapPixelCounts; }
  // The group of every point, kNoGroup for none: what the views colour by.
  [[nodiscard]] std::span<const std::uint32_t> pointGroups() const { return {m_pointGroup.data(), m_pointGroup.size()}; }
  [[nodiscard]] const std::map<std::uint32_t, Group>& groups() const { return m_groups; }
  [[nodiscard]] const Group* group(std::uint32_t id) const;
  [[nodiscard]] std::vector<std::uint32_t> pointsOf(std::uint32_t id) const;  // sorted; one pass over the points
  [[nodiscard]] std::vector<std::string> labelsInUse() const;                  // sorted, for reuse
  [[nodiscard]] std::vector<std::uint32_t> selectedGroups() const;
  [[nodiscard]] std::uint32_t nextGroupId() const { return m_nextId; }  // ids are never reused

  // --- operations (each one undo step; an error changes nothing)
  [[nodiscard]] core::Result<std::uint32_t> createGroup(std::optional<GroupAttributes> attributes = {});
  [[nodiscard]] core::Status deleteGroup(std::uint32_t id);
  // Several at once, one step; none is deleted when one is locked or missing.
  [[nodiscard]] core::Status deleteGroups(std::span<const std::uint32_t> ids);
  // Deletes every unlocked group; returns how many locked ones stayed.
  [[nodiscard]] core::Result<std::size_t> clearAll();
  [[nodiscard]] core::Status rename(std::uint32_t id, std::string name);
  [[nodiscard]] core::Status setLabel(std::span<const std::uint32_t> ids, std::string label);
  [[nodiscard]] core::Status setColour(std::span<const std::uint32_t> ids, core::Rgb8 colour);
  [[nodiscard]] core::Status setLocked(std::span<const std::uint32_t> ids, bool locked);
  // View state: no undo step (see above).
  [[nodiscard]] core::Status setSelected(std::span<const std::uint32_t> ids, bool selected);
  [[nodiscard]] core::Status setVisible(std::span<const std::uint32_t> ids, bool visible);
  [[nodiscard]] core::Status setPrimitive(std::uint32_t id, std::optional<core::Primitive> primitive);
  // The temporary selection into group `id`: point ids (any order, duplicates allowed) and invalid
  // pixels.
  [[nodiscard]] core::Result<AddReport> add(std::uint32_t id, std::span<const std::uint32_t> points,
                                            std::span<const core::InvalidPixelRef> pixels = {});
  // New groups holding their points (taken from unlocked groups; points of locked groups are
  // refused and counted; a point listed twice goes to the first group listing it), all one undo
  // step described as `description`. Returns the new ids in order.
  [[nodiscard]] core::Result<std::vector<std::uint32_t>> createGroups(std::span<const NewGroup> groups,
                                                                      std::string description,
                                                                      std::size_t* refusedLocked = nullptr);
  // The step createGroups would make, not made: it only reads, so it may run on a worker while
  // nothing edits the annotation; commitPlanned then makes it (one undo step).
  [[nodiscard]] core::Result<Change> planCreateGroups(std::span<const NewGroup> groups, std::string description,
                                                      std::size_t* refusedLocked = nullptr) const;
  // Out of group `id` into no group (those not in it are ignored); returns points + pixels removed.
  [[nodiscard]] core::Result<std::size_t> remove(std::uint32_t id, std::span<const std::uint32_t> points,
                                                 std::span<const core::InvalidPixelRef> pixels = {});
  // Out of every unlocked group that holds them, one step (points of locked groups stay, counted
  // in *refusedLocked); returns points + pixels removed.
  [[nodiscard]] core::Result<std::size_t> removeFromGroups(std::span<const std::uint32_t> points,
                                                           std::span<const core::InvalidPixelRef> pixels = {},
                                                           std::size_t* refusedLocked = nullptr);
  // A new group holding the points and pixels of `ids` (at least two, none locked), which are
  // deleted; its label names the sources' labels ("chair + table"), no primitive.
  [[nodiscard]] core::Result<std::uint32_t> unite(std::span<const std::uint32_t> ids);
  // Replaces the whole state (an import); checked like fromLabelling.
  [[nodiscard]] core::Status replaceAll(core::Labelling labelling);
  // A change made elsewhere (a journal's record, a segmentation's result), checked first.
  [[nodiscard]] core::Status applyChange(Change change);
  // A change a plan of this annotation made (planCreateGroups) when changeCount() was
  // `plannedAt`: made as it is when nothing changed since (it fits: no check over its millions of
  // points), refused otherwise.
  [[nodiscard]] core::Status commitPlanned(Change change, std::uint64_t plannedAt);

  // --- history
  [[nodiscard]] bool canUndo() const { return !m_undo.empty(); }
  [[nodiscard]] bool canRedo() const { return !m_redo.empty(); }
  [[nodiscard]] const std::deque<Change>& undoSteps() const { return m_undo; }  // oldest first
  [[nodiscard]] const std::deque<Change>& redoSteps() const { return m_redo; }  // the next redo last
  core::Status undo();
  core::Status redo();
  void setHistoryLimit(std::size_t bytes) { m_historyLimit = bytes; }
  // The saved state is here; isClean() until the next edit, undo or redo moves away from it.
  void markClean() { m_cleanAt = historyPosition(); }
  [[nodiscard]] bool isClean() const { return m_cleanAt == historyPosition(); }
  // How many edits, undos and redos were applied so far (view state aside): unchanged means
  // the annotation is as it was (a save on a worker checks it before marking the work saved).
  [[nodiscard]] std::uint64_t changeCount() const { return m_changes; }

  // --- notifications: every change (operation, undo, redo, view state) after it is made. A
  // listener may unsubscribe itself or another while it is called (core/listener_list.h).
  using Listener = std::function<void(const ChangeNotice&)>;
  // A listener must not edit the annotation from inside its call.
  std::size_t subscribe(Listener listener) { return m_listeners.subscribe(std::move(listener)); }
  void unsubscribe(std::size_t token) { m_listeners.unsubscribe(token); }

  friend bool operator==(const Annotation& a, const Annotation& b) { return a.toLabelling() == b.toLabelling(); }

 private:
  [[nodiscard]] core::Status checkGroups(std::span<const std::uint32_t> ids, bool mustBeUnlocked) const;
  [[nodiscard]] core::Status checkPoints(std::span<const std::uint32_t> points) const;
  [[nodiscard]] core::Status checkPixels(std::span<const core::InvalidPixelRef> pixels) const;
  [[nodiscard]] core::Status checkChange(const Change& change) const;
  enum class EditKind { Undoable, ViewOnly };
  core::Status editAttributes(std::span<const std::uint32_t> ids, std::string description,
                              const std::function<void(GroupAttributes&)>& edit, EditKind kind = EditKind::Undoable);
  // Applies `change` (forward: to its after state) and returns what listeners hear. keepView:
  // groups that exist before and after keep their current view flags.
  ChangeNotice apply(const Change& change, bool forward, bool keepView);
  void commit(Change change);  // applies it, onto the undo stack, redo cleared, heard
  void notify(ChangeNotice notice, const Change& change, bool forward);
  void trimHistory();
  // Steps done since the history began, dropped ones included: where isClean() is measured.
  [[nodiscard]] std::size_t historyPosition() const { return m_dropped + m_undo.size(); }

  core::Array<std::uint32_t> m_pointGroup;
  std::vector<std::uint64_t> m_mapPixelCounts;
  std::map<std::uint32_t, Group> m_groups;
  std::uint32_t m_nextId = 1;
  std::deque<Change> m_undo, m_redo;
  std::size_t m_historyBytes = 0, m_historyLimit = std::size_t{1} << 30;
  std::size_t m_dropped = 0;                        // steps trimmed off the oldest end
  std::uint64_t m_changes = 0;
  std::optional<std::size_t> m_cleanAt = 0;         // nullopt: the saved state cannot be reached
  core::ListenerList<const ChangeNotice&> m_listeners;
};

// The ids of the groups `change` creates, in order.
[[nodiscard]] std::vector<std::uint32_t> createdBy(const Change& change);

// Whether two attribute sets agree but for the view flags (visible, selected).
[[nodiscard]] bool sameExceptView(const GroupAttributes& a, const GroupAttributes& b);

// A distinct colour for group `id` (hues spaced by the golden angle).
[[nodiscard]] core::Rgb8 defaultColour(std::uint32_t id);

}  // namespace pcan::annotation
