// bench_annotator: how many actions an oracle annotator needs to label every object of simulated
// rooms with each tool set (issue 18; docs/performance.md, "Annotation efficiency").
//
//   bench_annotator [--seeds 1,2,3] [--sets a,b,c] [--rows 400] [--cols 800] [--scans 3]
//                   [--max-actions 10] [--objects N] [--png FILE] [--folder DIR]
//
// For each room seed (1 is the room `pcannotate simulate` makes; any other seed furnishes the same
// room otherwise, simulation::makeRefurnishedRoom) and tool set: the room's scans are
// simulated, written as PTX and opened as a document; annotator/oracle_annotator.h labels its
// objects, largest first, through annotator/annotator_tools.h; then a table row (objects, mIoU of
// the final groups, actions in all and per object, by kind), the ten objects that took most actions
// or ended worst, and with --png the mIoU against actions of every row, drawn into FILE.
// Deterministic: the simulation is seeded and the oracle has no randomness.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "annotator/oracle_annotator.h"
#include "annotator/simulated_room.h"
#include "io/image/png_writer.h"

namespace {

using namespace pcan;
using annotator::ToolSet;

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

struct Row {
  std::uint64_t seed;
  ToolSet set;
  annotator::RoomRecord record;
  double seconds;
};

// mIoU (0..1, up) against actions (right) of every row, a colour a tool set and a dash a room.
bool drawCurves(const std::string& path, const std::vector<Row>& rows) {
  constexpr int W = 900, H = 500, L = 60, B = 40, R = 20, T = 20;
  std::vector<std::uint8_t> rgb(std::size_t{W} * H * 3, 255);
  const auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= W || y >= H) return;
    std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<std::ptrdiff_t>(y) * W + x) * 3);
  };
  int most = 1;
  for (const Row& r : rows) most = std::max(most, r.record.curve.empty() ? 1 : r.record.curve.back().first);
  const auto px = [&](double actions) { return L + static_cast<int>((W - L - R) * actions / most); };
  const auto py = [&](double miou) { return H - B - static_cast<int>((H - B - T) * miou); };
  for (int x = L; x < W - R; ++x) put(x, H - B, {0, 0, 0});
  for (int y = T; y <= H - B; ++y) put(L, y, {0, 0, 0});
  for (double g : {0.25, 0.5, 0.75, 0.95, 1.0})
    for (int x = L; x < W - R; x += 3)
      put(x, py(g), g == 0.95 ? std::array<std::uint8_t, 3>{200, 0, 0} : std::array<std::uint8_t, 3>{190, 190, 190});
  for (int a = 0; a <= most; a += std::max(1, most / 10))
    for (int y = H - B; y < H - B + 6; ++y) put(px(a), y, {0, 0, 0});
  const std::array<std::array<std::uint8_t, 3>, 3> colours{{{220, 120, 0}, {0, 120, 220}, {0, 160, 60}}};
  for (const Row& r : rows) {
    const auto c = colours[static_cast<std::size_t>(r.set)];
    int lx = px(0), ly = py(0);
    for (const auto& [actions, miou] : r.record.curve) {
      const int x = px(actions), y = py(miou);
      const int steps = std::max({1, std::abs(x - lx), std::abs(y - ly)});
      for (int s = 0; s <= steps; ++s) {
        const int qx = lx + (x - lx) * s / steps, qy = ly + (y - ly) * s / steps;
        put(qx, qy, c);
        put(qx, qy + 1, c);
      }
      lx = x, ly = y;
    }
  }
  return io::writePng(path, W, H, rgb).ok();
}

}  // namespace

int main(int argc, char** argv) {
  std::string seeds = "1,2,3", sets = "a,b,c", png, folder = "/tmp/pcan-annotator";
  annotator::RoomSettings room;
  room.rows = 400;
  room.cols = 800;
  annotator::OracleSettings oracle;
  std::size_t objectLimit = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--seeds")
      seeds = next();
    else if (a == "--sets")
      sets = next();
    else if (a == "--rows")
      room.rows = static_cast<std::uint32_t>(std::stoul(next()));
    else if (a == "--cols")
      room.cols = static_cast<std::uint32_t>(std::stoul(next()));
    else if (a == "--scans")
      room.scans = std::stoi(next());
    else if (a == "--max-actions")
      oracle.maxActions = std::stoi(next());
    else if (a == "--objects")
      objectLimit = std::stoul(next());
    else if (a == "--png")
      png = next();
    else if (a == "--folder")
      folder = next();
    else {
      std::fprintf(stderr,
                   "usage: bench_annotator [--seeds 1,2,3] [--sets a,b,c] [--rows R] [--cols C] [--scans S] "
                   "[--max-actions N] [--objects N] [--png FILE] [--folder DIR]\n");
      return 2;
    }
  }
  std::vector<Row> rows;
  for (const std::string& seedText : split(seeds)) {
    for (const std::string& setText : split(sets)) {
      const ToolSet set = setText == "a"   ? ToolSet::Thesis
                          : setText == "b" ? ToolSet::WithoutSegmentation
                                           : ToolSet::Everything;
      const auto start = std::chrono::steady_clock::now();
      room.seed = std::stoull(seedText);
      room.refurnished = room.seed != 1;  // room 1 is the sample room; the others are furnished otherwise
      room.folder = folder + "/seed-" + seedText + "-" + setText;
      std::filesystem::remove_all(room.folder);
      auto opened = annotator::openSimulatedRoom(room);
      if (!opened) {
        std::fprintf(stderr, "bench_annotator: %s\n", opened.error().describe().c_str());
        return 1;
      }
      annotator::SimulatedRoom& r = opened.value();
      if (objectLimit > 0 && r.objects.size() > objectLimit) r.objects.resize(objectLimit);
      annotator::AnnotatorTools tools(*r.document, set);
      auto record = annotator::annotateRoom(r, tools, oracle);
      if (!record) {
        std::fprintf(stderr, "bench_annotator: %s\n", record.error().describe().c_str());
        return 1;
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      rows.push_back({room.seed, set, std::move(record.value()), seconds});
      const Row& row = rows.back();
      std::fprintf(stderr, "room %s, %s: %zu objects, mIoU %.3f, %d actions, %.0f s\n", seedText.c_str(),
                   annotator::toolSetName(set), row.record.objects.size(), row.record.meanIou(),
                   row.record.totalActions(), seconds);
      std::filesystem::remove_all(room.folder);
    }
  }

  std::printf("| room | tool set | objects | mIoU | objects at 0.95 | actions | per object |");
  for (std::size_t k = 0; k < annotator::kActionKinds; ++k)
    std::printf(" %s |", annotator::actionName(static_cast<annotator::ActionKind>(k)));
  std::printf(" tools' time (s) | run (s) |\n|---|---|---:|---:|---:|---:|---:|");
  for (std::size_t k = 0; k < annotator::kActionKinds; ++k) std::printf("---:|");
  std::printf("---:|---:|\n");
  for (const Row& r : rows) {
    std::array<int, annotator::kActionKinds> byKind{};
    byKind[static_cast<std::size_t>(annotator::ActionKind::DetectPlanes)] = r.record.roomActions;
    std::size_t reached = 0;
    for (const auto& o : r.record.objects) {
      for (auto kind : o.actions) ++byKind[static_cast<std::size_t>(kind)];
      reached += o.finalIou >= 0.95;
    }
    const std::size_t n = r.record.objects.size();
    std::printf("| %llu | %s | %zu | %.3f | %zu | %d | %.2f |", static_cast<unsigned long long>(r.seed),
                annotator::toolSetName(r.set), n, r.record.meanIou(), reached, r.record.totalActions(),
                n ? static_cast<double>(r.record.totalActions()) / static_cast<double>(n) : 0.0);
    for (int c : byKind) std::printf(" %d |", c);
    std::printf(" %.1f | %.0f |\n", r.record.computeSeconds, r.seconds);
  }
  for (const Row& r : rows) {
    std::vector<const annotator::ObjectRecord*> worst;
    for (const auto& o : r.record.objects) worst.push_back(&o);
    std::stable_sort(worst.begin(), worst.end(), [](const auto* a, const auto* b) {
      const bool aShort = a->finalIou < 0.95, bShort = b->finalIou < 0.95;
      if (aShort != bShort) return aShort;
      return aShort ? a->finalIou < b->finalIou : a->cost > b->cost;
    });
    std::printf(
        "\nRoom %llu, %s: the ten hardest objects\n\n| object | points | actions | IoU at its label | missed | others "
        "| others from | its group's IoU at the end | tools' time (ms) | actions in order (IoU after each) |\n"
        "|---|---:|---:|---:|---:|---:|---|---:|---:|---|\n",
        static_cast<unsigned long long>(r.seed), annotator::toolSetName(r.set));
    for (std::size_t k = 0; k < std::min<std::size_t>(10, worst.size()); ++k) {
      const auto& o = *worst[k];
      std::string steps;
      for (std::size_t s = 0; s < o.actions.size(); ++s) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.2f", s ? ", " : "", annotator::actionName(o.actions[s]), o.iouAfter[s]);
        steps += buf;
      }
      std::printf("| %s | %zu | %d | %.3f | %.1f %% | %.1f %% | %s | %.3f | %.0f | %s |\n", o.name.c_str(), o.points,
                  o.cost, o.iou, 100 * o.missing, 100 * o.extra, o.extraFrom.empty() ? "-" : o.extraFrom.c_str(),
                  o.finalIou, 1000 * o.seconds, steps.c_str());
    }
  }
  if (!png.empty() && !drawCurves(png, rows)) {
    std::fprintf(stderr, "bench_annotator: cannot write %s\n", png.c_str());
    return 1;
  }
  return 0;
}
