#include "io/annotation/journal.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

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

// The writer's file and its queue. The queue's thread starts with the first large record.
struct JournalWriter::State {
  int fd = -1;
  std::string path;
  std::size_t records = 0;
  std::int64_t lastSyncNs = 0;

  std::mutex mutex;
  std::condition_variable wake, idle;
  std::deque<ChangeBytes> queue;  // records not yet written, in order
  bool writing = false;           // the thread holds one taken off the queue
  bool stopping = false;
  std::optional<core::Error> failed;  // of a background write: later records are not written
  std::thread thread;

  ~State() {
    if (thread.joinable()) {
      {
        std::lock_guard lock(mutex);
        stopping = true;
      }
      wake.notify_all();
      thread.join();
    }
    if (fd >= 0) {
      (void)syncNow();
      ::close(fd);
    }
  }

  // The length and checksum go in front of the payload; then one write, looped only for short
  // writes.
  core::Status writeRecord(ChangeBytes& record) {
    const std::size_t payload = record.size() - 8;
    const auto length = static_cast<std::uint32_t>(payload);
    const std::uint32_t crc = crc32(record.data() + 8, payload);
    std::memcpy(record.data(), &length, 4);
    std::memcpy(record.data() + 4, &crc, 4);
    for (std::size_t done = 0; done < record.size();) {
      const ssize_t n = ::write(fd, record.data() + done, record.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return ioError(path, "cannot append to the journal");
      done += static_cast<std::size_t>(n);
    }
    return {};
  }

  core::Status syncNow() {
    if (::fdatasync(fd) != 0) return ioError(path, "cannot sync the journal");
    lastSyncNs = nowNs();
    return {};
  }
  core::Status syncWhenDue() { return nowNs() - lastSyncNs >= 1'000'000'000 ? syncNow() : core::Status{}; }

  void run() {
    std::unique_lock lock(mutex);
    for (;;) {
      wake.wait(lock, [&] { return stopping || !queue.empty(); });
      if (queue.empty()) return;  // stopping, with everything written
      ChangeBytes record = std::move(queue.front());
      queue.pop_front();
      writing = true;
      lock.unlock();
      core::Status s = failed ? core::Status{} : writeRecord(record);
      if (s) s = syncWhenDue();
      lock.lock();
      if (!s && !failed) failed = s.error();
      writing = false;
      if (queue.empty()) idle.notify_all();
    }
  }

  void waitUntilWritten() {
    std::unique_lock lock(mutex);
    idle.wait(lock, [&] { return queue.empty() && !writing; });
  }
};

JournalWriter::JournalWriter() : m_state(std::make_unique<State>()) {}
JournalWriter::JournalWriter(JournalWriter&&) noexcept = default;
JournalWriter& JournalWriter::operator=(JournalWriter&&) noexcept = default;
JournalWriter::~JournalWriter() = default;

std::size_t JournalWriter::recordCount() const { return m_state->records; }
const std::string& JournalWriter::path() const { return m_state->path; }

core::Result<JournalWriter> JournalWriter::begin(const std::string& path, const JournalBase& base) {
  {
    auto out = AtomicFileWriter::create(path);
    if (!out) return out.error();
    if (auto s = out.value().write(header(base)); !s) return s.error();
    if (auto s = out.value().commit(); !s) return s.error();
  }
  JournalWriter w;
  w.m_state->path = path;
  w.m_state->fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (w.m_state->fd < 0) return ioError(path, "cannot open the journal for appending");
  w.m_state->lastSyncNs = nowNs();
  return w;
}

core::Result<JournalWriter> JournalWriter::resume(const std::string& path, const JournalContents& contents) {
  JournalWriter w;
  State& st = *w.m_state;
  st.path = path;
  st.fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (st.fd < 0) return ioError(path, "cannot open the journal");
  if (::ftruncate(st.fd, static_cast<off_t>(contents.validBytes)) != 0 || ::lseek(st.fd, 0, SEEK_END) < 0) {
    return ioError(path, "cannot cut the journal's torn tail");
  }
  st.records = contents.changes.size();
  if (auto s = st.syncNow(); !s) return s.error();
  return w;
}

namespace {

void encodeInto(const annotation::Change& change, bool forward, ChangeBytes& record) {
  constexpr char kUnwritten[8] = {};  // length and CRC, filled in when written
  record.assign(kUnwritten, kUnwritten + 8);
  encodeChange(change, forward, record);
}

}  // namespace

ChangeBytes JournalWriter::encodeRecord(const annotation::Change& change, bool forward) {
  ChangeBytes record;
  encodeInto(change, forward, record);
  return record;
}

core::Status JournalWriter::append(const annotation::Change& change, bool forward) {
  // A large record's buffer is new huge pages (a fault each 2 MiB), not kept for the next: at
  // 50 M points one is 600 MB.
  return append(encodeRecord(change, forward));
}

core::Status JournalWriter::append(ChangeBytes record) {
  State& st = *m_state;
  if (st.fd < 0) return core::makeError(core::ErrorCode::IoFailure, "the journal is closed", st.path);
  if (record.size() < 8 || record.size() - 8 >= kMaxRecord) {
    return core::makeError(core::ErrorCode::InvalidArgument, "a change too large to journal", st.path);
  }
  std::unique_lock lock(st.mutex);
  if (st.failed) return *st.failed;
  if (record.size() < kBackgroundBytes && st.queue.empty() && !st.writing) {
    lock.unlock();  // nothing is queued, so nothing else writes the file now
    if (auto s = st.writeRecord(record); !s) return s;
    ++st.records;
    return st.syncWhenDue();
  }
  ++st.records;
  st.queue.push_back(std::move(record));
  if (!st.thread.joinable()) st.thread = std::thread([&st] { st.run(); });
  st.wake.notify_one();
  return {};
}

core::Status JournalWriter::sync() {
  State& st = *m_state;
  if (st.fd < 0) return {};
  st.waitUntilWritten();
  {
    std::lock_guard lock(st.mutex);
    if (st.failed) return *st.failed;
  }
  return st.syncNow();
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
