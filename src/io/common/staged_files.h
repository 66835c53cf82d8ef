#pragma once
// StagedFileSet: several files replaced together, so that readers never see some new and some
// old (a PTX set and its truth files; a packet's PCF, PMFs, GLF and SLF). Each new file is written
// (atomically, by any writer) to the staged path stage() gives, beside its final path; commit()
// then renames them all over their final paths with interrupts held back (InterruptHold), so an
// interrupt lands before the set changes or after all of it has. Staged files not committed are
// deleted by the destructor, or by the interrupt handler (io/common/temporary_files.h).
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
  // Every staged file over its final path; then the set is empty.
  [[nodiscard]] core::Status commit();

 private:
  struct Entry {
    std::string staged, final;
    int token = -1;
  };
  std::vector<Entry> m_entries;
};

}  // namespace pcan::io
