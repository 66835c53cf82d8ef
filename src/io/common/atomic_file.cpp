#include "io/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include "io/common/temporary_files.h"

namespace pcan::io {

using core::ErrorCode;
using core::makeError;

namespace {
constexpr std::size_t kBufferBytes = 1 << 20;

std::string folderOf(const std::string& path) {
  std::filesystem::path p(path);
  auto parent = p.parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}
}  // namespace

core::Result<AtomicFileWriter> AtomicFileWriter::create(const std::string& targetPath) {
  std::filesystem::path target(targetPath);
  std::string tempName = target.filename().string();
  tempName.insert(0, 1, '.');
  tempName.append(".tmp.XXXXXX");
  std::string pattern = (std::filesystem::path(folderOf(targetPath)) / tempName).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) {
    return makeError(ErrorCode::IoFailure,
                     std::string("cannot create a temporary file beside it: ") + std::strerror(errno), targetPath);
  }
  // mkstemp makes the file 0600; give it the old file's mode, or an ordinary 0644 for a new one.
  struct stat old {};
  ::fchmod(fd, ::stat(targetPath.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0644);
  AtomicFileWriter writer;
  writer.m_fd = fd;
  writer.m_target = targetPath;
  writer.m_tempPath = pattern;
  writer.m_token = registerTemporary(pattern);
  writer.m_buffer.resize(kBufferBytes);
  return writer;
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept
    : m_fd(std::exchange(other.m_fd, -1)),
      m_target(std::move(other.m_target)),
      m_tempPath(std::move(other.m_tempPath)),
      m_buffer(std::move(other.m_buffer)),
      m_used(std::exchange(other.m_used, 0)),
      m_written(std::exchange(other.m_written, 0)),
      m_token(std::exchange(other.m_token, -1)),
      m_committed(std::exchange(other.m_committed, true)),
      m_error(std::move(other.m_error)) {}

AtomicFileWriter::~AtomicFileWriter() {
  if (!m_committed) discard();
}

void AtomicFileWriter::discard() {
  if (m_fd >= 0) ::close(m_fd);
  m_fd = -1;
  if (!m_tempPath.empty()) ::unlink(m_tempPath.c_str());
  m_tempPath.clear();
  forgetTemporary(std::exchange(m_token, -1));
}

core::Status AtomicFileWriter::fail(const std::string& what) {
  if (!m_error) {
    m_error = makeError(ErrorCode::IoFailure, what + ": " + std::strerror(errno) + " (file left unchanged)", m_target);
  }
  discard();
  return *m_error;
}

core::Status AtomicFileWriter::flushBuffer() {
  std::size_t done = 0;
  while (done < m_used) {
    const ssize_t n = ::write(m_fd, m_buffer.data() + done, m_used - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write failed after " + std::to_string(m_written) + " bytes");
    }
    done += static_cast<std::size_t>(n);
    m_written += static_cast<std::size_t>(n);
  }
  m_used = 0;
  return {};
}

core::Status AtomicFileWriter::write(const void* bytes, std::size_t count) {
  if (m_error) return *m_error;
  if (m_fd < 0) return makeError(ErrorCode::IoFailure, "writer already closed", m_target);
  const char* src = static_cast<const char*>(bytes);
  while (count > 0) {
    const std::size_t room = m_buffer.size() - m_used;
    const std::size_t take = count < room ? count : room;
    std::memcpy(m_buffer.data() + m_used, src, take);
    m_used += take;
    src += take;
    count -= take;
    if (m_used == m_buffer.size()) {
      if (auto s = flushBuffer(); !s) return s;
    }
  }
  return {};
}

core::Status AtomicFileWriter::commit() {
  if (m_error) return *m_error;
  if (m_fd < 0) return makeError(ErrorCode::IoFailure, "writer already closed", m_target);
  if (auto s = flushBuffer(); !s) return s;
  if (::fsync(m_fd) != 0) return fail("fsync failed");
  const int fd = std::exchange(m_fd, -1);
  if (::close(fd) != 0) return fail("close failed");
  if (std::rename(m_tempPath.c_str(), m_target.c_str()) != 0) return fail("rename over the target failed");
  m_committed = true;
  m_tempPath.clear();
  forgetTemporary(std::exchange(m_token, -1));
  // Make the rename itself durable.
  const int dir = ::open(folderOf(m_target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return {};
}

}  // namespace pcan::io
