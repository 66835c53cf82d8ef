#include "simulation/scan_simulator.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "simulation/random.h"

namespace pcan::simulation {

core::Status ScanSettings::validate() const {
  auto bad = [](const std::string& what) { return core::makeError(core::ErrorCode::InvalidArgument, what); };
  if (rows < 2 || cols < 2 || std::uint64_t{rows} * cols > (std::uint64_t{1} << 31)) {
    return bad("scan grid must be at least 2 x 2 and at most 2^31 pixels, got " + std::to_string(rows) + " x " +
               std::to_string(cols));
  }
  if (!(elevationMinRad < elevationMaxRad) || elevationMinRad < -1.5708 || elevationMaxRad > 1.5708) {
    return bad("elevation range must be increasing within -90..90 degrees");
  }
  if (!(rangeNoiseM >= 0 && rangeNoiseM < 1)) return bad("range noise must be in [0, 1) m");
  if (!(maxRangeM > 0)) return bad("maximum range must be positive");
  return {};
}

Eigen::Matrix4d registrationOf(const ScannerPose& pose) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.topRightCorner<3, 1>() = pose.position;
  return m;
}

namespace {

// What one ray saw, before point ids are known.
struct PixelSample {
  Eigen::Vector3f local;  // scan frame, metres
  std::uint32_t surface;  // index into scene.surfaces(), or kNoInstance
  float cosIncidence;
};

Eigen::Vector3d beamDirection(const ScanSettings& s, std::uint32_t row, std::uint32_t col) {
  const double elevation = s.elevationMinRad + (s.elevationMaxRad - s.elevationMinRad) * row / (s.rows - 1);
  const double azimuth = 2.0 * std::numbers::pi * (col + 0.5) / s.cols;
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

void castScan(const Scene& scene, const ScannerPose& pose, std::uint64_t scanNumber, const ScanSettings& s,
              core::Array<PixelSample>& samples, std::atomic<std::uint64_t>& columnsDone, std::uint64_t columnsTotal,
              std::atomic<bool>& cancelled) {
  const Eigen::Matrix3d rotation = registrationOf(pose).topLeftCorner<3, 3>();
  tbb::parallel_for(std::uint32_t{0}, s.cols, [&](std::uint32_t col) {
    if (cancelled.load(std::memory_order_relaxed)) return;
    for (std::uint32_t row = 0; row < s.rows; ++row) {
      const std::uint64_t k = std::uint64_t{col} * s.rows + row;
      const Eigen::Vector3d local = beamDirection(s, row, col);
      const Ray ray{pose.position, rotation * local};
      PixelSample& out = samples[k];
      out.surface = kNoInstance;
      const auto hit = scene.castRay(ray, s.maxRangeM);
      if (!hit) continue;
      const double cosIncidence = -hit->normal.dot(ray.direction);
      if (cosIncidence < s.minIncidenceCos) continue;
      const double range = hit->distance + s.rangeNoiseM * standardNormal(hashKey(s.seed, scanNumber, k));
      out.local = (local * range).cast<float>();
      out.surface = hit->surface;
      out.cosIncidence = static_cast<float>(cosIncidence);
    }
    const std::uint64_t done = columnsDone.fetch_add(1) + 1;
    if (s.progress && done % 64 == 0) {
      core::reportProgress(s.progress, 0.9 * static_cast<double>(done) / static_cast<double>(columnsTotal),
                           "casting rays");
      if (core::cancelRequested(s.progress)) cancelled = true;
    }
  });
}

std::uint8_t jitterChannel(std::uint8_t value, std::uint64_t key, float shade) {
  const double v = value * shade + 4.0 * (2.0 * uniform01(key) - 1.0);
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0l, 255l));
}

}  // namespace

core::Result<SimulatedScans> simulateScans(const Scene& scene, const std::vector<ScannerPose>& poses,
                                           const ScanSettings& s) {
  if (auto st = s.validate(); !st) return st.error();
  if (poses.empty() || poses.size() > 0xFFFF) {
    return core::makeError(core::ErrorCode::InvalidArgument, "simulation needs 1 to 65535 scanner poses");
  }
  const std::uint64_t pixels = std::uint64_t{s.rows} * s.cols;
  SimulatedScans result;
  core::Dataset& dataset = result.dataset;
  core::PointCloud& cloud = dataset.cloud;
  dataset.sourceFormat = "simulation";
  cloud.origin = poses.front().position.array().round().matrix();

  core::Array<PixelSample> samples(pixels);  // reused for every scan
  std::atomic<std::uint64_t> columnsDone{0};
  std::atomic<bool> cancelled{false};
  for (std::size_t scan = 0; scan < poses.size(); ++scan) {
    castScan(scene, poses[scan], scan, s, samples, columnsDone, std::uint64_t{s.cols} * poses.size(), cancelled);
    if (cancelled) return core::makeError(core::ErrorCode::Cancelled, "simulation cancelled");

    core::PanoramicMap map;
    map.name = "simulated scan " + std::to_string(scan);
    map.rows = s.rows;
    map.cols = s.cols;
    map.registration = registrationOf(poses[scan]);
    map.viewpoint = poses[scan].position;
    map.axes = map.registration.topLeftCorner<3, 3>().transpose();  // rows: the scan's axes
    map.hasColour = true;
    map.allocatePixels();
    auto& truth = result.pixelInstances.emplace_back(pixels);

    // Point ids in emission order: a prefix count of valid pixels.
    const std::size_t first = cloud.pointCount();
    std::size_t valid = 0;
    for (std::uint64_t k = 0; k < pixels; ++k) valid += samples[k].surface != kNoInstance;
    cloud.resize(first + valid);
    if (first == 0) {
      cloud.colours.resize(valid);
      cloud.intensity.resize(valid);
      cloud.scanIndex.resize(valid);
      cloud.row.resize(valid);
      cloud.col.resize(valid);
    }
    const Eigen::Matrix3f rotation = map.registration.topLeftCorner<3, 3>().cast<float>();
    const Eigen::Vector3f shift = (poses[scan].position - cloud.origin).cast<float>();
    std::size_t next = first;
    for (std::uint64_t k = 0; k < pixels; ++k) {
      const PixelSample& sample = samples[k];
      const auto row = static_cast<std::uint32_t>(k % s.rows), col = static_cast<std::uint32_t>(k / s.rows);
      const std::uint64_t pixel = std::uint64_t{row} * s.cols + col;
      if (sample.surface == kNoInstance) {
        truth[k] = kNoInstance;
        map.pointIndex[pixel] = core::kInvalidPoint;
        map.colours[pixel] = {0, 0, 0};
        map.intensity[pixel] = 0.5f;  // what Leica writes for a missing return, and readPtx keeps
        continue;
      }
      const SceneSurface& surface = scene.surfaces()[sample.surface];
      const std::uint64_t key = hashKey(s.seed, 0x100 + scan, k);
      const float shade = 0.75f + 0.25f * sample.cosIncidence;
      const core::Rgb8 colour{jitterChannel(surface.colour.r, key, shade),
                              jitterChannel(surface.colour.g, key + 1, shade),
                              jitterChannel(surface.colour.b, key + 2, shade)};
      const float intensity = std::clamp(surface.reflectivity * (0.2f + 0.8f * sample.cosIncidence), 0.0f, 1.0f);
      const Eigen::Vector3f p = rotation * sample.local + shift;
      truth[k] = surface.instanceId;
      map.pointIndex[pixel] = static_cast<std::int32_t>(next);
      map.colours[pixel] = colour;
      map.intensity[pixel] = intensity;
      cloud.positions[next] = {p.x(), p.y(), p.z()};
      cloud.colours[next] = colour;
      cloud.intensity[next] = intensity;
      cloud.scanIndex[next] = static_cast<std::uint16_t>(scan);
      cloud.row[next] = row;
      cloud.col[next] = col;
      ++next;
    }
    dataset.maps.push_back(std::move(map));
  }
  core::reportProgress(s.progress, 1.0, "casting rays");
  return result;
}

}  // namespace pcan::simulation
