#pragma once
// The annotation journal (issue 5; docs/formats.md, "Journal"): every change of the annotation,
// appended beside the saved GLF/SLF as it happens, so that after a crash the work since the last
// save is replayed on top of it.
//
// A journal starts from one saved state, named by its fingerprint (annotation/fingerprint.h), and
// is begun anew at every save. Each record is one forward Change (an undo is written as the
// inverted change), with its length and CRC-32; a record torn by a crash, or damaged, fails its
// check and is dropped with everything after it, never misread. JournalWriter::append writes a
// small record to the file at once (a killed process loses nothing it appended) and a large one on
// its own thread; records are fsynced when a second has passed since the last fsync, and sync()
// fsyncs now (the document does when it closes).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "annotation/annotation.h"
#include "annotation/change.h"
#include "io/annotation/change_codec.h"
#include "core/error.h"

namespace pcan::io {

struct JournalBase {
  std::uint64_t pointCount = 0;
  std::uint32_t mapCount = 0;
  std::uint64_t fingerprint = 0;  // of the saved state the journal starts from
  friend bool operator==(const JournalBase&, const JournalBase&) = default;
};

[[nodiscard]] JournalBase journalBaseOf(const annotation::Annotation& saved);

struct JournalContents {
  JournalBase base;
  std::vector<annotation::Change> changes;
  std::uint64_t validBytes = 0;    // header and whole records
  std::uint64_t droppedBytes = 0;  // a torn or damaged tail
  std::string dropReason;          // empty when nothing was dropped
};

class JournalWriter {
 public:
  // Creates (or replaces, atomically) the journal at `path`, empty, starting from `base`.
  [[nodiscard]] static core::Result<JournalWriter> begin(const std::string& path, const JournalBase& base);
  // Goes on appending to a journal read by readJournal (after a recovery), its torn tail cut off.
  [[nodiscard]] static core::Result<JournalWriter> resume(const std::string& path, const JournalContents& contents);
  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&& other) noexcept;
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  ~JournalWriter();  // writes what is queued and fsyncs

  // The record's bytes are taken now, on the caller's thread. A record under kBackgroundBytes with
  // none queued before it is written at once: a killed process loses none of those. A larger one
  // (a step over tens of thousands of points) is checksummed and written on the writer's own
  // thread, so that the caller (the window's thread) does not wait for it; later records queue
  // behind it, in order. A failed background write is returned by the next append or sync, and
  // the records after it are not written.
  core::Status append(const annotation::Change& change, bool forward = true);
  // A record encoded beforehand, on any thread (by the worker that planned a large change), so
  // that appending it costs the caller nothing.
  [[nodiscard]] static ChangeBytes encodeRecord(const annotation::Change& change, bool forward = true);
  core::Status append(ChangeBytes record);
  // Waits until every record appended is written, then fsyncs.
  core::Status sync();
  [[nodiscard]] std::size_t recordCount() const;
  [[nodiscard]] const std::string& path() const;

  static constexpr std::size_t kBackgroundBytes = std::size_t{1} << 20;

 private:
  struct State;
  JournalWriter();
  std::unique_ptr<State> m_state;
};

// A journal's records up to the first that is torn or damaged. A file that is not a journal, or
// whose header is damaged, is an error naming the file and byte offset.
[[nodiscard]] core::Result<JournalContents> readJournal(const std::string& path);
[[nodiscard]] core::Result<JournalContents> parseJournal(const char* data, std::size_t size, const std::string& name);

// Applies the journal's changes to `annotation`, which must be the state it starts from (same
// point and map counts, same fingerprint: journalBaseOf(annotation), or `expected` where the
// journal's base names more than the annotation, such as the input it annotates). Returns how many
// were applied; on an error the annotation keeps the changes applied before it.
[[nodiscard]] core::Result<std::size_t> replayJournal(annotation::Annotation& annotation,
                                                      const JournalContents& journal,
                                                      const std::optional<JournalBase>& expected = std::nullopt);

}  // namespace pcan::io
