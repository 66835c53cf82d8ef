#include "io/annotation/journal.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "annotation/fingerprint.h"
#include "io/annotation/change_codec.h"
#include "io/common/atomic_file.h"
#include "io/common/byte_reader.h"
#include "io/common/mapped_file.h"

namespace pcan::io {

namespace {

constexpr char kMagic[9] = "PCANJRNL";
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 4 + 8 + 4;  // ... and the header's CRC
constexpr std::uint32_t kMaxRecord = 1u << 31;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// CRC-32 (IEEE 802.3), zlib's.
std::uint32_t crc32(const void* data, std::size_t size) {
  return static_cast<std::uint32_t>(::crc32_z(0, static_cast<const Bytef*>(data), size));  // z: any size
}

core::Error ioError(const std::string& path, const std::string& what) {
  return core::makeError(core::ErrorCode::IoFailure, what + ": " + std::strerror(errno), path);
}

std::string header(const JournalBase& base) {
  std::string h(kMagic, 8);
  const auto put = [&](const auto& v) { h.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(kVersion);
  put(std::uint32_t{0});
  put(base.pointCount);
  put(base.mapCount);
  put(base.fingerprint);
  put(crc32(h.data(), h.size()));
  return h;
}

}  // namespace

JournalBase journalBaseOf(const annotation::Annotation& saved) {
  return {saved.pointCount(), static_cast<std::uint32_t>(saved.mapPixelCounts().size()),
          annotation::fingerprint(saved)};
}

core::Result<JournalWriter> JournalWriter::begin(const std::string& path, const JournalBase& base) {
  {
    auto out = AtomicFileWriter::create(path);
    if (!out) return out.error();
    if (auto s = out.value().write(header(base)); !s) return s.error();
    if (auto s = out.value().commit(); !s) return s.error();
  }
  JournalWriter w;
  w.m_path = path;
  w.m_fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (w.m_fd < 0) return ioError(path, "cannot open the journal for appending");
  w.m_lastSyncNs = nowNs();
  return w;
}

core::Result<JournalWriter> JournalWriter::resume(const std::string& path, const JournalContents& contents) {
  JournalWriter w;
  w.m_path = path;
  w.m_fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (w.m_fd < 0) return ioError(path, "cannot open the journal");
  if (::ftruncate(w.m_fd, static_cast<off_t>(contents.validBytes)) != 0 ||
      ::lseek(w.m_fd, 0, SEEK_END) < 0) {
    return ioError(path, "cannot cut the journal's torn tail");
  }
  w.m_records = contents.changes.size();
  w.m_lastSyncNs = nowNs();
  if (auto s = w.sync(); !s) return s.error();
  return w;
}

JournalWriter::JournalWriter(JournalWriter&& o) noexcept
    : m_fd(std::exchange(o.m_fd, -1)), m_path(std::move(o.m_path)), m_records(o.m_records),
      m_lastSyncNs(o.m_lastSyncNs) {}

JournalWriter& JournalWriter::operator=(JournalWriter&& o) noexcept {
  if (this != &o) {
    if (m_fd >= 0) {
      (void)sync();
      ::close(m_fd);
    }
    m_fd = std::exchange(o.m_fd, -1);
    m_path = std::move(o.m_path);
    m_records = o.m_records;
    m_lastSyncNs = o.m_lastSyncNs;
  }
  return *this;
}

JournalWriter::~JournalWriter() {
  if (m_fd < 0) return;
  (void)sync();
  ::close(m_fd);
}

core::Status JournalWriter::append(const annotation::Change& change, bool forward) {
  if (m_fd < 0) return core::makeError(core::ErrorCode::IoFailure, "the journal is closed", m_path);
  m_buffer.assign(8, '\0');  // length and CRC, filled in below
  encodeChange(forward ? change : annotation::inverted(change), m_buffer);
  const std::size_t payload = m_buffer.size() - 8;
  if (payload >= kMaxRecord) return core::makeError(core::ErrorCode::InvalidArgument, "a change too large to journal", m_path);
  const auto length = static_cast<std::uint32_t>(payload);
  const std::uint32_t crc = crc32(m_buffer.data() + 8, payload);
  std::memcpy(m_buffer.data(), &length, 4);
  std::memcpy(m_buffer.data() + 4, &crc, 4);
  // One write per record, looped only for short writes: the record reaches the kernel before the
  // next operation runs, so a killed process loses nothing appended.
  for (std::size_t done = 0; done < m_buffer.size();) {
    const ssize_t n = ::write(m_fd, m_buffer.data() + done, m_buffer.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return ioError(m_path, "cannot append to the journal");
    done += static_cast<std::size_t>(n);
  }
  ++m_records;
  if (nowNs() - m_lastSyncNs >= 1'000'000'000) return sync();
  return {};
}

core::Status JournalWriter::sync() {
  if (m_fd < 0) return {};
  if (::fdatasync(m_fd) != 0) return ioError(m_path, "cannot sync the journal");
  m_lastSyncNs = nowNs();
  return {};
}

core::Result<JournalContents> parseJournal(const char* data, std::size_t size, const std::string& name) {
  ByteReader in(data, size, name);
  JournalContents j;
  std::uint32_t version = 0, headerCrc = 0;
  if (auto s = in.readPreamble(kMagic, kVersion, version); !s) return s.error();
  if (auto s = in.read(j.base.pointCount, "point count"); !s) return s.error();
  if (auto s = in.read(j.base.mapCount, "map count"); !s) return s.error();
  if (auto s = in.read(j.base.fingerprint, "fingerprint"); !s) return s.error();
  const std::size_t covered = in.offset();
  if (auto s = in.read(headerCrc, "header checksum"); !s) return s.error();
  if (crc32(data, covered) != headerCrc) {
    return core::makeByteError(core::ErrorCode::Malformed, "the journal's header is damaged (checksum)", name, covered);
  }
  j.validBytes = kHeaderBytes;
  for (std::size_t at = kHeaderBytes; at < size;) {
    const auto drop = [&](std::string why) {
      j.droppedBytes = size - at;
      j.dropReason = "byte " + std::to_string(at) + ": " + std::move(why);
    };
    if (size - at < 8) {
      drop("a torn record header");
      break;
    }
    std::uint32_t length = 0, crc = 0;
    std::memcpy(&length, data + at, 4);
    std::memcpy(&crc, data + at + 4, 4);
    if (length > size - at - 8) {
      drop("a torn record (" + std::to_string(length) + " bytes announced, " + std::to_string(size - at - 8) +
           " there)");
      break;
    }
    const char* payload = data + at + 8;
    if (crc32(payload, length) != crc) {
      drop("a damaged record (checksum)");
      break;
    }
    ByteReader record(payload, length, name);
    annotation::Change change;
    if (auto s = decodeChange(record, change); !s || record.remaining() != 0) {
      drop(s ? "a record with bytes left over" : "an unreadable record: " + s.error().message);
      break;
    }
    j.changes.push_back(std::move(change));
    at += 8 + std::size_t{length};
    j.validBytes = at;
  }
  return j;
}

core::Result<JournalContents> readJournal(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return parseJournal(file.value().data(), file.value().size(), path);
}

core::Result<std::size_t> replayJournal(annotation::Annotation& annotation, const JournalContents& journal,
                                        const std::optional<JournalBase>& expected) {
  const JournalBase here = expected ? *expected : journalBaseOf(annotation);
  if (here.pointCount != journal.base.pointCount || here.mapCount != journal.base.mapCount) {
    return core::makeError(core::ErrorCode::CountMismatch,
                           "the journal is for " + std::to_string(journal.base.pointCount) + " points and " +
                               std::to_string(journal.base.mapCount) + " maps, the annotation has " +
                               std::to_string(here.pointCount) + " and " + std::to_string(here.mapCount));
  }
  if (here.fingerprint != journal.base.fingerprint) {
    return core::makeError(core::ErrorCode::CountMismatch,
                           "the journal starts from another saved state than the annotation files hold");
  }
  std::size_t applied = 0;
  for (const annotation::Change& c : journal.changes) {
    if (auto s = annotation.applyChange(c); !s) {
      return core::makeError(core::ErrorCode::Malformed, "journal record " + std::to_string(applied + 1) +
                                                             " does not fit: " + s.error().message);
    }
    ++applied;
  }
  return applied;
}

}  // namespace pcan::io
