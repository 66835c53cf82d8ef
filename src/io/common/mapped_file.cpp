#include "io/common/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <utility>

namespace pcan::io {

using core::ErrorCode;
using core::makeError;

namespace {

std::size_t pagedAbove = std::size_t{256} << 20;

// The pages that [begin, end) touches (outward) or holds whole (inward), as madvise takes them.
std::pair<std::uintptr_t, std::uintptr_t> pagesOf(const char* begin, const char* end, bool whole) {
  static const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto b = reinterpret_cast<std::uintptr_t>(begin), e = reinterpret_cast<std::uintptr_t>(end);
  return whole ? std::pair((b + page - 1) / page * page, e / page * page) : std::pair(b / page * page, e);
}

}  // namespace

void MappedFile::setPagedAbove(std::size_t bytes) {
  pagedAbove = bytes;
}

core::Result<MappedFile> MappedFile::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return makeError(ErrorCode::IoFailure, std::string("cannot open: ") + std::strerror(errno), path);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return makeError(ErrorCode::IoFailure, "not a regular file", path);
  }
  MappedFile file;
  file.m_path = path;
  file.m_size = static_cast<std::size_t>(st.st_size);
  if (file.m_size > 0) {
    file.m_paged = file.m_size > pagedAbove;
    const int populate = file.m_paged ? 0 : MAP_POPULATE;
    void* p = ::mmap(nullptr, file.m_size, PROT_READ, MAP_PRIVATE | populate, fd, 0);
    if (p == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      return makeError(ErrorCode::IoFailure, std::string("cannot map: ") + std::strerror(err), path);
    }
    ::madvise(p, file.m_size, MADV_SEQUENTIAL);
    file.m_data = static_cast<const char*>(p);
  }
  ::close(fd);
  return file;
}

bool MappedFile::isPaged() const {
  return m_paged;
}

void MappedFile::giveBack(std::size_t offset, std::size_t length) const {
  if (offset >= m_size || !isPaged()) return;
  const auto [first, last] = pagesOf(m_data + offset, m_data + offset + std::min(length, m_size - offset), true);
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

void MappedFile::populate(std::size_t offset, std::size_t length) const {
  if (offset >= m_size || !isPaged()) return;
  const auto [first, last] = pagesOf(m_data + offset, m_data + offset + std::min(length, m_size - offset), false);
  ::madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_READ);  // a failure only costs faults
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : m_data(std::exchange(other.m_data, nullptr)),
      m_size(std::exchange(other.m_size, 0)),
      m_paged(std::exchange(other.m_paged, false)),
      m_path(std::move(other.m_path)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    release();
    m_data = std::exchange(other.m_data, nullptr);
    m_size = std::exchange(other.m_size, 0);
    m_paged = std::exchange(other.m_paged, false);
    m_path = std::move(other.m_path);
  }
  return *this;
}

MappedFile::~MappedFile() {
  release();
}

void MappedFile::release() {
  if (m_data) ::munmap(const_cast<char*>(m_data), m_size);
  m_data = nullptr;
  m_size = 0;
}

}  // namespace pcan::io
