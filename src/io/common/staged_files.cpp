#include "io/common/staged_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "io/common/temporary_files.h"

namespace pcan::io {

namespace {

std::atomic<unsigned> g_counter{0};

std::string folderOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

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
  std::set<std::string> folders;
  {
    const InterruptHold held;  // the renames happen all or, before an interrupt, none
    for (std::size_t k = 0; k < m_entries.size(); ++k) {
      const Entry e = m_entries[k];
      if (std::rename(e.staged.c_str(), e.final.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        m_entries.erase(m_entries.begin(), m_entries.begin() + static_cast<std::ptrdiff_t>(k));
        return core::makeError(core::ErrorCode::IoFailure,
                               "cannot rename " + e.staged + " over it: " + why + " (" + std::to_string(k) +
                                   " files of the set were replaced)",
                               e.final);
      }
      forgetTemporary(e.token);
      folders.insert(folderOf(e.final));
    }
    m_entries.clear();
  }
  for (const std::string& f : folders) {  // make the renames durable
    const int dir = ::open(f.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }
  return {};
}

}  // namespace pcan::io
