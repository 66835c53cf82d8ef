#include "annotator/simulated_room.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "io/ptx/ptx_writer.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"

namespace pcan::annotator {

core::Result<SimulatedRoom> openSimulatedRoom(const RoomSettings& settings) {
  const simulation::Scene scene = settings.refurnished ? simulation::makeRefurnishedRoom(settings.seed)
                                                       : simulation::makeFurnishedRoom(settings.seed);
  simulation::ScanSettings scan;
  scan.rows = settings.rows;
  scan.cols = settings.cols;
  scan.seed = settings.seed;
  auto simulated =
      simulation::simulateScans(scene, simulation::furnishedRoomScanners(settings.scans, settings.seed), scan);
  if (!simulated) return simulated.error();
  std::filesystem::create_directories(settings.folder);
  const std::string ptx = (std::filesystem::path(settings.folder) / "room.ptx").string();
  if (auto s = io::writePtx(ptx, simulated.value().dataset); !s) return s.error();
  document::OpenOptions open;
  open.stateFolder = settings.folder;  // the journal stays with the scratch files
  auto doc = document::Document::open({ptx}, open);
  if (!doc) return doc.error();

  SimulatedRoom room;
  room.seed = settings.seed;
  room.document = std::move(doc.value());
  // Each point's instance from its scan's pixel (the simulator's emission order, col * rows + row),
  // then the object the instance belongs to.
  std::map<std::uint32_t, std::pair<std::string, std::string>> objectOfInstance;  // name, class
  for (const auto& surface : scene.surfaces())
    objectOfInstance[surface.instanceId] = {surface.objectName, surface.className};
  const core::PointCloud& cloud = room.document->dataset().cloud;
  std::map<std::string, std::size_t> indexOf;
  std::vector<TrueObject> objects;
  std::vector<std::int32_t> of(cloud.pointCount(), -1);
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    const auto& pixels = simulated.value().pixelInstances[cloud.scanIndex[i]];
    const std::uint32_t instance = pixels[std::size_t{cloud.col[i]} * settings.rows + cloud.row[i]];
    const auto found = objectOfInstance.find(instance);
    if (found == objectOfInstance.end()) continue;
    auto [at, added] = indexOf.try_emplace(found->second.first, objects.size());
    if (added) objects.push_back({found->second.first, found->second.second, {}});
    objects[at->second].points.push_back(i);
    of[i] = static_cast<std::int32_t>(at->second);
  }
  // Largest first; specks of a few points (a leg seen through a gap) are left to nobody.
  std::vector<std::size_t> order(objects.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return objects[a].points.size() > objects[b].points.size(); });
  std::vector<std::int32_t> newIndex(objects.size(), -1);
  for (std::size_t k : order) {
    if (objects[k].points.size() < settings.smallestObject) continue;
    newIndex[k] = static_cast<std::int32_t>(room.objects.size());
    room.objects.push_back(std::move(objects[k]));
  }
  room.objectOfPoint.resize(of.size());
  for (std::size_t i = 0; i < of.size(); ++i)
    room.objectOfPoint[i] = of[i] < 0 ? -1 : newIndex[static_cast<std::size_t>(of[i])];
  return room;
}

}  // namespace pcan::annotator
