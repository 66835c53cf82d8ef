#pragma once
// MappedFile: a whole file mapped read-only into memory, the input of every reader.
// Mapping instead of read() avoids copying the bytes into freshly faulted heap pages, which on our
// VMs costs more than parsing a binary file. An empty file maps to an empty span.

#include <cstddef>
#include <string>

#include "core/error.h"

namespace pcan::io {

class MappedFile {
 public:
  [[nodiscard]] static core::Result<MappedFile> open(const std::string& path);

  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  [[nodiscard]] const char* data() const { return m_data; }
  [[nodiscard]] std::size_t size() const { return m_size; }
  [[nodiscard]] const char* end() const { return m_data + m_size; }
  [[nodiscard]] const std::string& path() const { return m_path; }

 private:
  MappedFile() = default;
  void release();

  const char* m_data = nullptr;
  std::size_t m_size = 0;
  std::string m_path;
};

}  // namespace pcan::io
