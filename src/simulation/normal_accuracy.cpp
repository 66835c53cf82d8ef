#include "simulation/normal_accuracy.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "core/primitive_geometry.h"

namespace pcan::simulation {

namespace {

NormalErrorStats summarise(std::string name, std::vector<float>& degrees, std::size_t flipped) {
  NormalErrorStats s;
  s.name = std::move(name);
  s.points = degrees.size();
  if (degrees.empty()) return s;
  double sum = 0;
  for (float d : degrees) sum += d;
  s.meanDeg = sum / static_cast<double>(degrees.size());
  auto at = [&](double q) {
    auto it = degrees.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(degrees.size() - 1));
    std::nth_element(degrees.begin(), it, degrees.end());
    return static_cast<double>(*it);
  };
  s.medianDeg = at(0.5);
  s.p90Deg = at(0.9);
  s.wronglyFlipped = static_cast<double>(flipped) / static_cast<double>(degrees.size());
  return s;
}

// Per point: the angle to the true normal in degrees (-1 where the pixel has no truth), its
// instance and whether it faces away from its scanner.
struct PointErrors {
  std::vector<float> degrees;
  std::vector<const TruthInstance*> instance;
  std::vector<std::uint8_t> flipped;
};

PointErrors measurePointErrors(const core::PointCloud& cloud, std::span<const core::Vec3f> normals, const Truth& truth,
                               const std::vector<core::Array<std::uint32_t>>& pixelInstances) {
  const std::size_t n = std::min(cloud.pointCount(), normals.size());
  PointErrors e{std::vector<float>(n, -1.0f), std::vector<const TruthInstance*>(n, nullptr),
                std::vector<std::uint8_t>(n, 0)};
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const std::size_t scan = cloud.hasScanGrid() ? cloud.scanIndex[i] : 0;
    if (scan >= truth.scans.size() || scan >= pixelInstances.size()) return;
    const TruthScan& ts = truth.scans[scan];
    const std::uint64_t k = std::uint64_t{cloud.col[i]} * ts.rows + cloud.row[i];
    if (k >= pixelInstances[scan].size()) return;
    const TruthInstance* instance = truth.find(pixelInstances[scan][k]);
    if (!instance) return;
    const Eigen::Vector3d p = cloud.globalPosition(i);
    Eigen::Vector3d t = core::primitiveNormalAt(instance->primitive, p);
    if (t.dot(ts.position - p) < 0) t = -t;  // the side the scanner saw
    const Eigen::Vector3d estimated(normals[i].x, normals[i].y, normals[i].z);
    const double cosine = estimated.normalized().dot(t);
    e.degrees[i] = static_cast<float>(std::acos(std::min(1.0, std::abs(cosine))) * 180.0 / std::numbers::pi);
    e.instance[i] = instance;
    e.flipped[i] = cosine < 0 ? 1 : 0;
  });
  return e;
}

}  // namespace

NormalAccuracy evaluateNormals(const core::PointCloud& cloud, std::span<const core::Vec3f> normals, const Truth& truth,
                               const std::vector<core::Array<std::uint32_t>>& pixelInstances) {
  const PointErrors e = measurePointErrors(cloud, normals, truth, pixelInstances);
  NormalAccuracy result;
  std::vector<float> all;
  std::size_t allFlipped = 0;
  for (std::uint8_t code = 1; code <= 5; ++code) {
    std::vector<float> d;
    std::size_t f = 0;
    for (std::size_t i = 0; i < e.degrees.size(); ++i) {
      if (!e.instance[i] || static_cast<std::uint8_t>(e.instance[i]->primitive.type) != code) continue;
      d.push_back(e.degrees[i]);
      f += e.flipped[i];
    }
    if (d.empty()) continue;
    all.insert(all.end(), d.begin(), d.end());
    allFlipped += f;
    const auto pt = core::primitiveTypeFromCode(code);
    result.byPrimitive.push_back(summarise(std::string(core::primitiveTypeName(*pt)), d, f));
  }
  result.all = summarise("all", all, allFlipped);
  return result;
}

std::vector<SurfaceNormalStats> evaluateNormalsBySurface(const core::PointCloud& cloud,
                                                         std::span<const core::Vec3f> normals, const Truth& truth,
                                                         const std::vector<core::Array<std::uint32_t>>& pixelInstances) {
  const PointErrors e = measurePointErrors(cloud, normals, truth, pixelInstances);
  std::map<std::uint32_t, std::vector<float>> byInstance;
  for (std::size_t i = 0; i < e.degrees.size(); ++i) {
    if (e.instance[i]) byInstance[e.instance[i]->instance].push_back(e.degrees[i]);
  }
  std::vector<SurfaceNormalStats> result;
  for (auto& [instance, degrees] : byInstance) {
    SurfaceNormalStats s;
    s.instance = instance;
    s.points = degrees.size();
    const auto count = static_cast<double>(degrees.size());
    s.within10Deg = static_cast<double>(std::count_if(degrees.begin(), degrees.end(), [](float d) { return d <= 10; })) / count;
    s.beyond60Deg = static_cast<double>(std::count_if(degrees.begin(), degrees.end(), [](float d) { return d > 60; })) / count;
    s.medianDeg = summarise("", degrees, 0).medianDeg;
    result.push_back(s);
  }
  return result;
}

core::Result<TruthSet> readTruthSet(const std::string& folder) {
  auto truth = readTruthJson(folder + "/truth.json");
  if (!truth) return truth.error();
  TruthSet set{std::move(truth.value()), {}};
  for (const TruthScan& s : set.truth.scans) {
    auto ids = readPixelTruth(folder + "/" + s.truthFile, std::uint64_t{s.rows} * s.cols);
    if (!ids) return ids.error();
    set.pixelInstances.push_back(std::move(ids.value()));
  }
  return set;
}

}  // namespace pcan::simulation
