#include "document/document_paths.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace pcan::document {

namespace fs = std::filesystem;

namespace {

std::uint64_t mix(std::uint64_t h, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ull;  // FNV-1a
  return h;
}

std::string absoluteOf(const std::string& path) {
  std::error_code ec;
  const fs::path a = fs::absolute(path, ec);
  return ec ? path : a.lexically_normal().string();
}

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

PacketPaths PacketPaths::of(const std::string& pcfOrGlf) {
  const fs::path p(pcfOrGlf);
  const auto with = [&](const char* extension) { return fs::path(p).replace_extension(extension).string(); };
  return {with(".pcf"), with(".glf"), with(".slf"), with(".journal")};
}

std::optional<PacketPaths> packetOf(const std::vector<std::string>& inputs) {
  if (inputs.size() != 1) return std::nullopt;
  const std::string e = lowerExtension(inputs[0]);
  if (e != ".pcf" && e != ".glf") return std::nullopt;
  return PacketPaths::of(inputs[0]);
}

std::string defaultStateFolder() {
  if (const char* state = std::getenv("XDG_STATE_HOME"); state && *state) {
    return (fs::path(state) / "pointcloudannotator").string();
  }
  const char* home = std::getenv("HOME");
  return (fs::path(home && *home ? home : "/tmp") / ".local" / "state" / "pointcloudannotator").string();
}

std::uint64_t inputKey(const std::vector<std::string>& inputs) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::string& input : inputs) {
    const std::string path = absoluteOf(input);
    h = mix(h, path.data(), path.size() + 1);
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(input, ec);
    if (!ec) h = mix(h, &size, sizeof size);
    const auto time = fs::last_write_time(input, ec);
    if (!ec) {
      const auto ticks = time.time_since_epoch().count();
      h = mix(h, &ticks, sizeof ticks);
    }
  }
  return h;
}

std::string journalPathFor(const std::vector<std::string>& inputs, const std::string& stateFolder,
                           JournalPlace place) {
  const std::string first = inputs.empty() ? std::string("untitled") : inputs.front();
  const fs::path folder = fs::path(absoluteOf(first)).parent_path();
  if (place == JournalPlace::BesideWhenWritable && ::access(folder.c_str(), W_OK | X_OK) == 0) return first + ".journal";
  std::uint64_t h = 14695981039346656037ull;
  for (const std::string& input : inputs) {
    const std::string path = absoluteOf(input);
    h = mix(h, path.data(), path.size() + 1);
  }
  char name[64];
  std::snprintf(name, sizeof name, "%016llx.journal", static_cast<unsigned long long>(h));
  return (fs::path(stateFolder) / (fs::path(first).filename().string() + "." + name)).string();
}

}  // namespace pcan::document
