#include "simulation/normal_accuracy.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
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

}  // namespace

NormalAccuracy evaluateNormals(const core::PointCloud& cloud, std::span<const core::Vec3f> normals, const Truth& truth,
                               const std::vector<core::Array<std::uint32_t>>& pixelInstances) {
  const std::size_t n = std::min(cloud.pointCount(), normals.size());
  std::vector<float> degrees(n, -1.0f);
  std::vector<std::uint8_t> type(n, 0), flipped(n, 0);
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
    const Eigen::Vector3d e(normals[i].x, normals[i].y, normals[i].z);
    const double cosine = e.normalized().dot(t);
    degrees[i] = static_cast<float>(std::acos(std::min(1.0, std::abs(cosine))) * 180.0 / std::numbers::pi);
    type[i] = static_cast<std::uint8_t>(instance->primitive.type);
    flipped[i] = cosine < 0 ? 1 : 0;
  });
  NormalAccuracy result;
  std::vector<float> all;
  std::size_t allFlipped = 0;
  for (std::uint8_t code = 1; code <= 5; ++code) {
    std::vector<float> d;
    std::size_t f = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (type[i] != code || degrees[i] < 0) continue;
      d.push_back(degrees[i]);
      f += flipped[i];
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
