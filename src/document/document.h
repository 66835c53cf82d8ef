#pragma once
// Document: one piece of work a person has open (issue 13), the one core object the window and
// `pcannotate annotate` drive. It owns the dataset, its annotation with the undo history, the
// journal, the temporary selection and the spatial indexes; every action of a person is one call
// on it (docs/architecture.md, "What the window calls").
//
// - Open: a PLY, a set of PTX files, or a packet (its PCF, or its GLF), with an optional GLF + SLF
//   pair to load onto an input that is not a packet; anything else gets an empty annotation.
//   Normals are estimated when the input has none (progress and cancel through the options).
// - Save: a packet saves its GLF + SLF in place; another input needs Save As the first time,
//   which writes a packet (PCF, PMFs, GLF, SLF, replaced together), where Save writes after.
// - Journal: every input is journaled, not only packets (document_paths.h says where), from the
//   moment startJournal() or recover() is called; a failed append does not stop saving.
// - modified(): the annotation is not in its saved state (Annotation::isClean: undoing back to it
//   is unmodified).
//
// Threads: a Document lives on one thread (the window's); every call is made there. Long work
// runs on workers over what does not change (sharedDataset(), an annotation's toLabelling()
// copy) and comes back as an edit applied on the owner's thread (annotation().applyChange or
// createGroups). The indexes are the exception: IndexCache may be queried from any thread.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "annotation/annotation.h"
#include "annotation/export_plan.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/listener_list.h"
#include "document/dataset_loading.h"
#include "document/document_paths.h"
#include "document/index_cache.h"
#include "document/temporary_selection.h"
#include "io/annotation/journal.h"

namespace pcan::document {

struct OpenOptions {
  LoadOptions load;       // progress and cancel; normals when missing by default
  std::string glf, slf;       // an annotation to load onto an input that is not a packet (both or neither)
  std::string stateFolder;    // journals of inputs in folders we cannot write; empty: defaultStateFolder()
  JournalPlace journalPlace = JournalPlace::BesideWhenWritable;  // for inputs that are not a packet
};

class Document {
 public:
  struct PendingSave {
    PacketPaths to;
    bool saveAs = false;                       // with the geometry (PCF, PMFs), and Save goes there after
    std::shared_ptr<const core::Dataset> dataset;
    core::Labelling labelling;                 // the annotation as it was taken
    io::JournalBase base;                      // the empty journal the saved state starts
    std::uint64_t changeCount = 0;             // the annotation's, when taken
    std::vector<std::string> inputs;           // a Save As never writes over these
    bool written = false;
    // Steps applied after it was taken (none, when the window blocked edits as it should): the
    // new journal gets them if finishSave finds any, so they stay recoverable.
    std::vector<std::pair<annotation::Change, bool>> editedSince;
  };

  [[nodiscard]] static core::Result<std::unique_ptr<Document>> open(const std::vector<std::string>& inputs,
                                                                    const OpenOptions& options = {});
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;
  ~Document();

  // --- what is open
  [[nodiscard]] const std::vector<std::string>& inputs() const { return m_inputs; }
  [[nodiscard]] const core::Dataset& dataset() const { return *m_dataset; }
  [[nodiscard]] std::shared_ptr<const core::Dataset> sharedDataset() const { return m_dataset; }
  // Where Save writes; nullopt until a Save As when the input is not a packet.
  [[nodiscard]] const std::optional<PacketPaths>& packet() const { return m_packet; }
  [[nodiscard]] IndexCache& indexes() { return *m_indexes; }

  // --- the annotation: edits through it are journaled and heard by its listeners
  [[nodiscard]] annotation::Annotation& annotation() { return m_annotation; }
  [[nodiscard]] const annotation::Annotation& annotation() const { return m_annotation; }
  [[nodiscard]] bool modified() const { return !m_annotation.isClean(); }

  // --- the temporary selection, and what a person does with it
  [[nodiscard]] const TemporarySelection& selection() const { return m_selection; }
  // A tool's answer (sorted, unique) met with the selection; heard by selection listeners. Taken
  // by value: a replacing answer moved in is not copied (13 M points of a rectangle at 100 M).
  void select(TemporarySelection result, selection::CombineMode mode);
  // The selection replaced by these points (sorted, unique) in the memory it has: a drag's answer
  // on every move (fresh memory for 13 M points cost 0.2 s of new pages at 100 M).
  void replaceSelection(std::span<const std::uint32_t> points);
  void clearSelection();
  // Into group `id` (one undo step).
  [[nodiscard]] core::Result<annotation::AddReport> addSelectionTo(std::uint32_t id);
  // Into a new group, one undo step: an empty name becomes "Group_<id>", the label may be empty,
  // the colour is the id's default one. Points of locked groups stay there (counted).
  [[nodiscard]] core::Result<std::uint32_t> addSelectionToNewGroup(std::string name = {}, std::string label = {},
                                                                   std::size_t* refusedLocked = nullptr);
  // Labels by key (issue 15; point_labeler, SAnE): the selection into a new group labelled
  // `label` and named after it with its instance number ("chair 2": two chairs are two groups).
  [[nodiscard]] core::Result<std::uint32_t> addSelectionAsNewInstance(const std::string& label,
                                                                      std::size_t* refusedLocked = nullptr);
  // The selection into the group labelled `label` made last (the highest id); into a new instance
  // when no group has that label yet. Returns the group's id.
  [[nodiscard]] core::Result<std::uint32_t> addSelectionToLastLabelled(const std::string& label,
                                                                       std::size_t* refusedLocked = nullptr);
  // Out of every unlocked group it touches, one undo step; returns points + pixels removed.
  [[nodiscard]] core::Result<std::size_t> removeSelectionFromGroups(std::size_t* refusedLocked = nullptr);
  using SelectionListener = std::function<void(const TemporarySelection&)>;
  std::size_t subscribeSelection(SelectionListener l) { return m_selectionListeners.subscribe(std::move(l)); }
  void unsubscribeSelection(std::size_t token) { m_selectionListeners.unsubscribe(token); }

  // --- journal and recovery
  [[nodiscard]] const std::string& journalPath() const { return m_journalPath; }
  // Operations a crashed session left in the journal, unsaved, that start from the loaded state.
  [[nodiscard]] std::size_t recoverable() const { return m_pending ? m_pending->changes.size() : 0; }
  // Why the journal found cannot be recovered (another starting state, damaged header); empty if none.
  [[nodiscard]] const std::string& journalProblem() const { return m_journalProblem; }
  // Replays them and goes on journaling after them; returns how many. The document is then modified.
  [[nodiscard]] core::Result<std::size_t> recover();
  // Starts journaling; unsaved operations of an earlier session are refused unless discardUnsaved.
  [[nodiscard]] core::Status startJournal(bool discardUnsaved = false);
  [[nodiscard]] bool journaling() const { return m_journal.has_value(); }
  // Empty while every change is journaled; else what was lost from the journal and why (the work
  // itself is in memory and saves as usual; the next save starts a new journal).
  [[nodiscard]] const std::string& journalWarning() const { return m_journalWarning; }
  core::Status syncJournal();  // fsync now (on idle)
  // The journal record of the next change the annotation commits, when it is `description`,
  // encoded beforehand (io::JournalWriter::encodeRecord, by the worker that planned a change of
  // millions of points), so that it is not encoded again on the document's thread. Forgotten
  // after that change, or by forgetPreparedRecord when the commit was refused.
  void journalNextChangeAs(std::string description, io::ChangeBytes record);
  void forgetPreparedRecord();
  // The person discards the unsaved work (closing without saving): the journal goes, so that no
  // later open offers it back. The document is not journaled after this.
  core::Status discardJournal();

  // --- files
  // In place: an error naming Save As when the input is not a packet yet.
  [[nodiscard]] core::Status save();
  // A packet at `pcf` (with PMFs, GLF and SLF) that Save writes to from now on. Refused over an input.
  [[nodiscard]] core::Status saveAs(const std::string& pcf);
  // Saving on a worker (the window): prepareSave() on the document's thread takes what is saved
  // (Save when `saveAsPcf` is empty, else Save As there); writeSave() writes and commits the files
  // on any thread, reading only what was taken; finishSave() on the document's thread marks the
  // work saved and moves the journal to the saved state. The document must not be edited in
  // between (the window blocks edits meanwhile); if it was, finishSave() says so: the files are
  // whole, and the work stays modified. save() and saveAs() are the three in a row.
  [[nodiscard]] core::Result<std::shared_ptr<PendingSave>> prepareSave(const std::string& saveAsPcf = {});
  [[nodiscard]] static core::Status writeSave(PendingSave& save);
  [[nodiscard]] core::Status finishSave(PendingSave& save);
  // Replaces the annotation by a GLF + SLF pair, one undo step; a pair that does not fit is refused.
  [[nodiscard]] core::Status importLabelling(const std::string& glf, const std::string& slf);
  // Export As: the annotation in `format` (io/annotation/label_exports.h) at `path`, remembered;
  // Export: again where and how the last one went.
  [[nodiscard]] core::Status exportAs(const std::string& format, const std::string& path,
                                      const annotation::ExportOptions& options = {});
  [[nodiscard]] core::Status exportAgain();

 private:
  Document(std::vector<std::string> inputs, std::shared_ptr<const core::Dataset> dataset,
           annotation::Annotation annotation);
  [[nodiscard]] io::JournalBase journalBase() const;
  void readJournalFound();
  [[nodiscard]] core::Status beginJournal();
  void journalChange(const annotation::ChangeNotice& notice);
  [[nodiscard]] core::Status moveJournalTo(const PacketPaths& to);
  [[nodiscard]] core::Status saveNow(const std::string& saveAsPcf);  // prepare, write, finish

  std::vector<std::string> m_inputs;
  std::shared_ptr<const core::Dataset> m_dataset;
  std::unique_ptr<IndexCache> m_indexes;
  annotation::Annotation m_annotation;
  std::optional<PacketPaths> m_packet;
  std::uint64_t m_inputKey = 0;  // the input's identity, mixed into the journal's base (not for packets)

  TemporarySelection m_selection;
  core::ListenerList<const TemporarySelection&> m_selectionListeners;

  std::string m_journalPath, m_journalProblem, m_journalWarning;
  std::optional<io::JournalContents> m_pending;
  std::optional<io::JournalWriter> m_journal;
  struct PreparedRecord {
    std::string description;
    io::ChangeBytes record;
  };
  std::optional<PreparedRecord> m_nextRecord;
  std::weak_ptr<PendingSave> m_saving;

  struct LastExport {
    std::string format, path;
    annotation::ExportOptions options;
  };
  std::optional<LastExport> m_lastExport;
};

}  // namespace pcan::document
