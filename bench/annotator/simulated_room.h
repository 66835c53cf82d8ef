#pragma once
// A simulated furnished room opened as a person opens it (its scans written as PTX, then
// Document::open: normals estimated, indexes built on demand), and its truth: which object each
// point of the document belongs to. The truth is for the oracle's eyes (what to click, when to
// stop) and for scoring; the tools never see it (annotator_tools.h).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "document/document.h"

namespace pcan::annotator {

struct TrueObject {
  std::string name;                   // "chair 2", "wall 3", "table 1"
  std::string className;              // the semantic label a person gives it: "chair", "wall", "table"
  std::vector<std::uint32_t> points;  // the document's point ids, sorted
};

struct SimulatedRoom {
  std::uint64_t seed = 1;
  std::unique_ptr<document::Document> document;
  std::vector<TrueObject> objects;          // largest first (the order a person would take them in)
  std::vector<std::int32_t> objectOfPoint;  // index into objects, -1 for points of no object
};

struct RoomSettings {
  std::uint64_t seed = 1;
  bool refurnished = false;  // makeRefurnishedRoom(seed) instead of makeFurnishedRoom(seed)
  int scans = 3;
  std::uint32_t rows = 500, cols = 1000;  // per scan; `pcannotate simulate` makes 1000 x 2000
  std::size_t smallestObject = 1;         // objects with fewer points are left out (the tests: specks)
  std::string folder;                     // where the PTX goes (removed by the caller)
};

// Simulates makeFurnishedRoom(seed) (or makeRefurnishedRoom) from furnishedRoomScanners(scans, seed), writes the scans
// as one PTX in settings.folder and opens it.
[[nodiscard]] core::Result<SimulatedRoom> openSimulatedRoom(const RoomSettings& settings);

}  // namespace pcan::annotator
