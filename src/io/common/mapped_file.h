#pragma once
// MappedFile: a whole file mapped read-only into memory, the input of every reader.
// Mapping instead of read() avoids copying the bytes into freshly faulted heap pages, which on our
// VMs costs more than parsing a binary file. An empty file maps to an empty span.
//
// A small file is mapped populated (one system call maps every page); a large one page by page as
// the reader touches it, and a reader that goes through it once gives back what it has read
// (giveBack): otherwise a 4 GB file's pages count in the process's resident memory beside the
// cloud made of them (issue 16: 6.5 GiB at the peak of loading a 3.1 GiB cloud).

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
  // A large file, mapped page by page: populate() and giveBack() act only on such a file.
  [[nodiscard]] bool isPaged() const;
  // Files larger than this many bytes (256 MiB unless set) are paged; tests set it low to read
  // small files the way large ones are read. Not thread-safe: set before opening files.
  static void setPagedAbove(std::size_t bytes);
  // Drops the whole pages of [offset, offset + length) from the process's memory; reading them
  // again maps them again from the file (the mapping is private and never written).
  void giveBack(std::size_t offset, std::size_t length) const;
  // Maps the pages of [offset, offset + length) in one call, before a reader goes through them (a
  // large file is not populated at open): a fault a page costs a third of a binary load.
  void populate(std::size_t offset, std::size_t length) const;

 private:
  MappedFile() = default;
  void release();

  const char* m_data = nullptr;
  std::size_t m_size = 0;
  bool m_paged = false;
  std::string m_path;
};

}  // namespace pcan::io
