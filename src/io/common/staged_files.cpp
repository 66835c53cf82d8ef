#include "io/common/staged_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "io/common/atomic_file.h"
#include "io/common/temporary_files.h"

namespace pcan::io {

namespace {

std::atomic<unsigned> g_counter{0};
void (*g_renameObserver)(std::size_t) = nullptr;

std::string folderOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string commitRecordOf(const std::string& firstFinalPath) {
  const std::filesystem::path target(firstFinalPath);
  return (std::filesystem::path(folderOf(firstFinalPath)) / ("." + target.filename().string() + ".commit")).string();
}

// The record's lines: "STAGED\tFINAL", names relative to the record's folder (staged files lie
// beside their finals, finals may lie in other folders: then absolute).
std::string relativeTo(const std::string& folder, const std::string& path) {
  std::error_code ec;
  const std::filesystem::path rel = std::filesystem::relative(path, folder, ec);
  return ec || rel.empty() ? std::filesystem::absolute(path, ec).string() : rel.string();
}

void syncFolder(const std::string& f) {
  const int dir = ::open(f.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

void StagedFileSet::setRenameObserverForTests(void (*observer)(std::size_t)) { g_renameObserver = observer; }

StagedFileSet::~StagedFileSet() {
  for (const Entry& e : m_entries) {
    ::unlink(e.staged.c_str());
    forgetTemporary(e.token);
  }
}

std::string StagedFileSet::stage(const std::string& finalPath) {
  const std::filesystem::path target(finalPath);
  const std::string name = "." + target.filename().string() + ".staged." + std::to_string(::getpid()) + "." +
                           std::to_string(g_counter.fetch_add(1));
  Entry e;
  e.staged = (std::filesystem::path(folderOf(finalPath)) / name).string();
  e.final = finalPath;
  e.token = registerTemporary(e.staged);
  m_entries.push_back(e);
  return e.staged;
}

core::Status StagedFileSet::commit() {
  if (m_entries.empty()) return {};
  const std::string record = commitRecordOf(m_recordKey.empty() ? m_entries.front().final : m_recordKey);
  const std::string recordFolder = folderOf(record);
  // An interrupt waits from the record's first byte to its removal: the set changes all or, before
  // an interrupt, none, and leaves no record behind.
  const InterruptHold held;
  if (m_entries.size() > 1) {  // one rename is atomic by itself
    auto w = AtomicFileWriter::create(record);
    if (!w) return w.error();
    for (const Entry& e : m_entries) {
      const std::string line = relativeTo(recordFolder, e.staged) + "\t" + relativeTo(recordFolder, e.final) + "\n";
      if (auto s = w.value().write(line); !s) return s;
    }
    if (auto s = w.value().commit(); !s) return s;
  }
  if (g_renameObserver) g_renameObserver(0);
  std::set<std::string> folders;
  for (std::size_t k = 0; k < m_entries.size(); ++k) {
    const Entry e = m_entries[k];
    if (std::rename(e.staged.c_str(), e.final.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      m_entries.erase(m_entries.begin(), m_entries.begin() + static_cast<std::ptrdiff_t>(k));
      if (k == 0) std::remove(record.c_str());  // nothing replaced: the old set stands, nothing to finish
      return core::makeError(core::ErrorCode::IoFailure,
                             "cannot rename " + e.staged + " over it: " + why + " (" + std::to_string(k) +
                                 " files of the set were replaced)",
                             e.final);
    }
    forgetTemporary(e.token);
    folders.insert(folderOf(e.final));
    if (g_renameObserver) g_renameObserver(k + 1);
  }
  m_entries.clear();
  for (const std::string& f : folders) syncFolder(f);  // make the renames durable
  std::remove(record.c_str());  // the set is whole: nothing left to finish
  syncFolder(recordFolder);
  return {};
}

core::Result<std::size_t> StagedFileSet::finishCommit(const std::string& keyPath) {
  const std::string record = commitRecordOf(keyPath);
  std::FILE* f = std::fopen(record.c_str(), "r");
  if (!f) return std::size_t{0};
  const std::filesystem::path folder(folderOf(record));
  std::vector<std::pair<std::string, std::string>> renames;
  char line[8192];
  while (std::fgets(line, sizeof line, f)) {
    std::string text(line);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    const std::size_t tab = text.find('\t');
    if (tab == std::string::npos) {
      std::fclose(f);
      return core::makeError(core::ErrorCode::Malformed, "a commit record line without a tab: " + text, record);
    }
    const auto resolve = [&](const std::string& p) { return std::filesystem::path(p).is_absolute() ? p : (folder / p).string(); };
    renames.emplace_back(resolve(text.substr(0, tab)), resolve(text.substr(tab + 1)));
  }
  std::fclose(f);
  std::size_t done = 0;
  std::set<std::string> folders;
  for (const auto& [staged, final] : renames) {
    if (::access(staged.c_str(), F_OK) != 0) continue;  // renamed before the crash
    if (std::rename(staged.c_str(), final.c_str()) != 0) {
      return core::makeError(core::ErrorCode::IoFailure,
                             "cannot finish an interrupted save: renaming " + staged + " failed: " + std::strerror(errno),
                             final);
    }
    ++done;
    folders.insert(folderOf(final));
  }
  for (const std::string& f2 : folders) syncFolder(f2);
  std::remove(record.c_str());
  syncFolder(folder.string());
  return done;
}

}  // namespace pcan::io
