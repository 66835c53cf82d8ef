#pragma once
// Helpers of the command-line tests: run the real pcannotate binary as a user does, and a packet
// of the sample scan in a temporary folder.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/labelling.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "support/test_support.h"

namespace pcan::cli {

struct RunResult {
  int status;
  std::string output;  // stdout and stderr together
};

inline RunResult run(const std::string& args) {
  const std::string command = std::string(PCAN_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int raw = ::pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

// The sample scan as a packet, and the ids `select` prints for a tool, as a sorted list.
struct PacketFixture {
  test::TempDir dir;
  std::string pcf = dir.path("room.pcf");
  PacketFixture() {
    const auto r = run("convert -q " + std::string(PCAN_SAMPLE_PTX) + " -o " + pcf);
    if (r.status != 0) std::fprintf(stderr, "PacketFixture: %s\n", r.output.c_str());
  }
  [[nodiscard]] std::vector<std::uint32_t> select(const std::string& tool) const {
    std::vector<std::uint32_t> ids;
    std::istringstream out(run("select " + tool + " -q " + pcf).output);
    for (std::uint32_t id; out >> id;) ids.push_back(id);
    return ids;
  }
  [[nodiscard]] std::string script(const std::string& name, const std::string& text) const {
    test::writeBytes(dir.path(name), text);
    return dir.path(name);
  }
  // The packet's saved annotation (an empty one when it cannot be read).
  [[nodiscard]] core::Labelling saved(const std::string& stem = "room") const {
    auto d = io::readPacket(dir.path(stem + ".pcf"));
    if (!d) return {};
    std::vector<std::uint64_t> pixels;
    for (const auto& m : d.value().maps) pixels.push_back(m.pixelCount());
    auto l = io::readLabelling(dir.path(stem + ".glf"), dir.path(stem + ".slf"), d.value().cloud.pointCount(), pixels);
    return l.ok() ? l.value() : core::Labelling{};
  }
};

inline std::vector<std::uint32_t> membersOf(const core::Labelling& l, std::uint32_t group) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < l.pointGroup.size(); ++i) {
    if (l.pointGroup[i] == group) ids.push_back(i);
  }
  return ids;
}

}  // namespace pcan::cli
