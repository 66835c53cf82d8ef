#pragma once
// StagedFileSet: several files replaced together, so that readers never see some new and some
// old (a PTX set and its truth files; a packet's PCF, PMFs, GLF and SLF). Each new file is written
// (atomically, by any writer) to the staged path stage() gives, beside its final path; commit()
// then renames them all over their final paths with interrupts held back (InterruptHold), so an
// interrupt lands before the set changes or after all of it has. Staged files not committed are
// deleted by the destructor, or by the interrupt handler (io/common/temporary_files.h).
//
// A crash (kill -9, power loss) cannot be held back. So before its first rename, commit() writes
// a commit record (".<name>.commit" beside the set's key file: the one named by nameRecordAfter,
// else the first staged; fsynced, and every staged file is complete by then), listing each staged
// file and its final path, and removes it after the last rename. A crash between two renames
// leaves the record, and finishCommit() on the key path then makes the renames left (the staged
// files are still there), so the set ends whole and new; without a record the set is whole and
// old (staged leftovers are never read). A reader of the set calls finishCommit first.
//
// Not thread-safe: one thread stages and commits.

#include <string>
#include <vector>

#include "core/error.h"

namespace pcan::io {

class StagedFileSet {
 public:
  StagedFileSet() = default;
  StagedFileSet(const StagedFileSet&) = delete;
  StagedFileSet& operator=(const StagedFileSet&) = delete;
  ~StagedFileSet();

  // Where to write the new content of `finalPath`: ".<name>.staged.<pid>.<k>" in its folder.
  [[nodiscard]] std::string stage(const std::string& finalPath);
  // The file the commit record is named after, that a reader knows (a packet's PCF).
  void nameRecordAfter(std::string keyPath) { m_recordKey = std::move(keyPath); }
  // Every staged file over its final path; then the set is empty.
  [[nodiscard]] core::Status commit();

  // The renames a crashed commit left, if a commit record is named after `keyPath`; returns how
  // many files it renamed (0: there was no unfinished commit).
  [[nodiscard]] static core::Result<std::size_t> finishCommit(const std::string& keyPath);
  // Tests: called once the commit record is written (0) and after each rename of commit() with
  // how many are done (to crash there).
  static void setRenameObserverForTests(void (*observer)(std::size_t renamed));

 private:
  struct Entry {
    std::string staged, final;
    int token = -1;
  };
  std::vector<Entry> m_entries;
  std::string m_recordKey;
};

}  // namespace pcan::io
