#pragma once
// AtomicFileWriter: every writer's only way to put bytes on disk.
//
// Bytes go to a uniquely named temporary file in the target's folder (same filesystem); commit()
// flushes, fsyncs and closes it, checking each step, then renames it over the target and fsyncs the
// folder. Until commit() succeeds the target is never opened, so a failed or interrupted save
// leaves the previous file intact; the destructor of an uncommitted writer deletes the temporary,
// and so does an interrupt (io/common/temporary_files.h).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace pcan::io {

class AtomicFileWriter {
 public:
  [[nodiscard]] static core::Result<AtomicFileWriter> create(const std::string& targetPath);

  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&&) = delete;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();

  // Buffered; the first failure is remembered and returned by every later call and by commit().
  core::Status write(const void* bytes, std::size_t count);
  core::Status write(const std::string& text) { return write(text.data(), text.size()); }
  template <typename T>
  core::Status writeValue(const T& value) {
    return write(&value, sizeof(T));
  }
  [[nodiscard]] std::size_t bytesWritten() const { return m_written; }

  core::Status commit();

  [[nodiscard]] const std::string& targetPath() const { return m_target; }

 private:
  AtomicFileWriter() = default;
  core::Status flushBuffer();
  core::Status fail(const std::string& what);
  void discard();

  int m_fd = -1;
  std::string m_target;
  std::string m_tempPath;
  std::vector<char> m_buffer;
  std::size_t m_used = 0;
  std::size_t m_written = 0;
  int m_token = -1;  // in the interrupt cleanup's registry (io/common/temporary_files.h)
  bool m_committed = false;
  std::optional<core::Error> m_error;
};

}  // namespace pcan::io
