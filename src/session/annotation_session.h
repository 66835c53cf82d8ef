#pragma once
// AnnotationSession: one dataset and its annotation on disk, as the GUI and `pcannotate annotate`
// work on them (issue 5: nothing ever lost).
//
// Files: a packet `room.pcf` (with its PMFs) is annotated by `room.glf` + `room.slf` beside it,
// and journaled to `room.journal`. Opening loads the packet and the annotation (an empty one when
// there is none yet) and reads the journal: one with records that start from the loaded state is
// work a crashed session did not save, offered by recoverable() and taken by recover(). Once
// journaling starts, every change is appended as it happens; save() writes GLF and SLF (each
// atomically) and begins a new, empty journal from the saved state.

#include <optional>
#include <string>

#include "annotation/annotation.h"
#include "annotation/export_plan.h"
#include "core/dataset.h"
#include "core/error.h"
#include "io/annotation/journal.h"
#include "io/dataset_io.h"

namespace pcan::session {

struct AnnotationPaths {
  std::string pcf, glf, slf, journal;
  // From the packet's PCF (or its GLF): the other files share its folder and stem.
  [[nodiscard]] static AnnotationPaths of(const std::string& packetOrGlf);
};

class AnnotationSession {
 public:
  [[nodiscard]] static core::Result<AnnotationSession> open(const std::string& packet, const io::LoadOptions& load = {});
  AnnotationSession(AnnotationSession&&) noexcept;
  AnnotationSession& operator=(AnnotationSession&&) noexcept;
  ~AnnotationSession();

  [[nodiscard]] const AnnotationPaths& paths() const { return m_paths; }
  [[nodiscard]] const core::Dataset& dataset() const { return m_dataset; }
  [[nodiscard]] annotation::Annotation& annotation() { return *m_annotation; }
  [[nodiscard]] const annotation::Annotation& annotation() const { return *m_annotation; }

  // Operations a journal left unsaved, when it starts from the loaded annotation.
  [[nodiscard]] std::size_t recoverable() const { return m_pending ? m_pending->changes.size() : 0; }
  // Why the journal beside the annotation cannot be recovered (another starting state, damaged
  // header); empty when it can or there is none.
  [[nodiscard]] const std::string& journalProblem() const { return m_journalProblem; }
  // Replays them and goes on journaling after them. Returns how many.
  [[nodiscard]] core::Result<std::size_t> recover();
  // Starts journaling every change; a journal with unsaved operations is refused unless
  // discardUnsaved (they are lost: the caller asked).
  [[nodiscard]] core::Status startJournal(bool discardUnsaved = false);
  // Replaces the annotation by another GLF + SLF pair (one undo step); a pair that does not fit
  // the dataset is refused with the reader's error and the annotation left as it was.
  [[nodiscard]] core::Status import(const std::string& glf, const std::string& slf);
  // Export As: the annotation as it stands in `format` (io/annotation/label_exports.h) at `path`,
  // remembered; Export: again where and how the last export went (an error before the first).
  [[nodiscard]] core::Status exportAs(const std::string& format, const std::string& path,
                                      const annotation::ExportOptions& options = {});
  [[nodiscard]] core::Status exportAgain();
  // GLF + SLF, then a new journal from the saved state.
  [[nodiscard]] core::Status save();
  [[nodiscard]] bool modified() const { return m_modified; }
  // Fsyncs the journal (on idle).
  core::Status syncJournal();

 private:
  AnnotationSession() = default;
  void attachJournal();

  AnnotationPaths m_paths;
  core::Dataset m_dataset;
  std::unique_ptr<annotation::Annotation> m_annotation;  // stable address for the journal's sink
  std::optional<io::JournalContents> m_pending;
  std::string m_journalProblem;
  std::optional<io::JournalWriter> m_journal;
  core::Status m_journalError;
  bool m_modified = false;
  struct LastExport {
    std::string format, path;
    annotation::ExportOptions options;
  };
  std::optional<LastExport> m_lastExport;
};

}  // namespace pcan::session
