// Plane fits over the panoramic grid of scans (neighbourhood_normals.h): a point's neighbours are
// the nearest (in 3D) of the valid pixels of a (2h + 1)^2 window around its pixel, whose stride per
// axis makes the window span the minimum radius on the surface (or, where more, the pixel's local
// floor: withLocalFloor).
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "spatial/neighbourhood_normals.h"
#include "spatial/parallel_blocks.h"
#include "spatial/plane_fit.h"
#include "spatial/range_jump.h"

namespace pcan::spatial::detail {

namespace {

constexpr int kMaxStride = 32;
constexpr int kSpacingBaseline = 4;  // pixels each side: spacing measured over 8 steps averages out noise

// A map's geometry in the cloud's local frame, with its median angular steps.
struct GridView {
  const core::PanoramicMap* map;
  Eigen::Vector3f scanner;
  Eigen::Matrix3f toScan;                // global direction -> scan frame (for the elevation)
  float rowStepRad = 0, colStepRad = 0;  // colStep: azimuth step at the horizon
};

Eigen::Vector3f position(const core::PointCloud& cloud, std::int32_t id) {
  const core::Vec3f& p = cloud.positions[static_cast<std::size_t>(id)];
  return {p.x, p.y, p.z};
}

float angleBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Median angle between the beams of adjacent valid pixels along rows and along columns (the
// latter divided by cos(elevation) to give the step at the horizon).
void measureAngularSteps(const core::PointCloud& cloud, GridView& g) {
  const core::PanoramicMap& m = *g.map;
  std::vector<float> rowSteps, colSteps;
  const std::uint32_t every = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(m.pixelCount() / 20000));
  for (std::uint64_t k = 0; k < m.pixelCount(); k += every) {
    const auto r = static_cast<std::uint32_t>(k / m.cols), c = static_cast<std::uint32_t>(k % m.cols);
    const std::int32_t id = m.pointIndex[k];
    if (id == core::kInvalidPoint || r + 1 >= m.rows || c + 1 >= m.cols) continue;
    const Eigen::Vector3f d = (position(cloud, id) - g.scanner).normalized();
    const std::int32_t below = m.pointIndex[k + m.cols], right = m.pointIndex[k + 1];
    if (below != core::kInvalidPoint) rowSteps.push_back(angleBetween(d, position(cloud, below) - g.scanner));
    const float cosElevation = std::sqrt(std::max(0.0f, 1.0f - std::pow((g.toScan * d).z(), 2.0f)));
    if (right != core::kInvalidPoint && cosElevation > 0.2f) {
      colSteps.push_back(angleBetween(d, position(cloud, right) - g.scanner) / cosElevation);
    }
  }
  auto median = [](std::vector<float>& v) {
    if (v.empty()) return 0.002f;  // about 1000 x 3000 pixels over a sphere: only a fallback
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  g.rowStepRad = median(rowSteps);
  g.colStepRad = median(colSteps);
}

// The surface step between adjacent pixels along one axis at (r, c): the vector between the
// pixels kSpacingBaseline away on both sides when they lie on the same surface, divided by their
// pixel distance; none when no such pair is valid.
std::optional<Eigen::Vector3f> axisStep(const core::PointCloud& cloud, const core::PanoramicMap& m, int r, int c,
                                        int dr, int dc, float angularSpacing) {
  for (int b = kSpacingBaseline; b >= 1; b /= 2) {
    const int r1 = r - b * dr, c1 = c - b * dc, r2 = r + b * dr, c2 = c + b * dc;
    if (r1 < 0 || c1 < 0 || r2 >= static_cast<int>(m.rows) || c2 >= static_cast<int>(m.cols)) continue;
    const std::int32_t a = m.pointIndex[static_cast<std::uint64_t>(r1) * m.cols + static_cast<std::uint64_t>(c1)];
    const std::int32_t z = m.pointIndex[static_cast<std::uint64_t>(r2) * m.cols + static_cast<std::uint64_t>(c2)];
    if (a == core::kInvalidPoint || z == core::kInvalidPoint) continue;
    const Eigen::Vector3f step = (position(cloud, z) - position(cloud, a)) / static_cast<float>(2 * b);
    if (!isRangeJump(step.norm(), angularSpacing)) return step;
  }
  return std::nullopt;
}

// Surface spacing between adjacent pixels along one axis: the step's length, else from the angle.
float axisSpacing(const std::optional<Eigen::Vector3f>& step, float angularSpacing) {
  return step ? std::max(step->norm(), 0.25f * angularSpacing) : angularSpacing;
}

// Doubles `stride` along (dr, dc) until the window's end pixels (half strides away) lie at least
// kSpanShare x the minimum radius from the point, up to `cap`. Toward the poles (elevation near
// +-90 deg) all columns of a row meet at one spot: a row's pixels lie far closer together than the
// noise, which inflates the measured spacing, so the window would shrink to a sliver of nearly
// collinear points; there the column stride grows until the window's rows are whole arcs (or
// rings) around the pole. Used for columns above kWidenCos only. End pixels beyond twice the
// radius (a depth jump) or invalid ones stop it.
constexpr double kSpanShare = 0.75;
constexpr float kWidenCos = 0.5f;  // only above 60 deg of elevation, where a row's pixels crowd

int widenToSpan(const core::PointCloud& cloud, const core::PanoramicMap& m, const Eigen::Vector3f& p, int r, int c,
                int dr, int dc, int half, double minimumRadius, int stride, int cap) {
  const auto within = static_cast<float>(kSpanShare * minimumRadius);
  const auto jump = static_cast<float>(2 * minimumRadius);
  while (stride < cap) {
    float reach = -1;
    for (int side : {-1, 1}) {
      const int rr = r + side * half * stride * dr, cc = c + side * half * stride * dc;
      if (rr < 0 || cc < 0 || rr >= static_cast<int>(m.rows) || cc >= static_cast<int>(m.cols)) continue;
      const std::int32_t id = m.pointIndex[static_cast<std::uint64_t>(rr) * m.cols + static_cast<std::uint64_t>(cc)];
      if (id != core::kInvalidPoint) reach = std::max(reach, (position(cloud, id) - p).norm());
    }
    if (reach < 0 || reach >= within) return stride;  // no evidence, or wide enough
    if (reach > jump) return stride;
    stride = std::min(cap, 2 * stride);
  }
  return stride;
}

struct WindowFit {
  PlaneFit fit;
  int count = 0;
  // 0: fitted here; else refit over a k-d tree (near a pole, or the columns needed a stride beyond
  // kMaxStride), where every thinning-th column of the row suffices (see thinPoleRows).
  std::uint8_t thinning = 0;
  double centreOffset = 0;  // the point's distance to the fitted plane, metres
};

struct WindowRequest {
  int half;              // candidates: the (2 half + 1)^2 pixels of the window
  std::size_t nearest;   // of which the nearest in 3D are fitted...
  double minimumRadius;  // ...or all within this radius, if that is more; it also sets the stride
  int forcedStride;      // > 0: this stride on both axes
  bool mayFallBack;      // pixels near the poles are left to refitOverTree (not fitted here)
  double rangeNoise = 0;  // > 0: a poor centred fit also tries the windows beside the point
  double radiusPerRangeNoise = 0;  // > 0: the local floor (withLocalFloor)
};

constexpr int kMaxHalfWindow = 5;
// Beyond 75.5 deg of elevation (cos < 0.25) a row's pixels lie at under a quarter of their spacing
// at the horizon: the 7 x 7 window samples a sliver of a cap where the scan is far denser than
// the window, and its fits are noisy (5 % beyond 10 deg on a ceiling against 0.2 % for the same
// points over a k-d tree, which takes every point within the floor).
constexpr float kPoleCos = 0.25f;
// Refit rows keep every few columns where they lie under an eighth of the minimum radius apart,
// at most every 4th: the normals CPU time of a 5.8 M-point scan set grows by about 2 % instead of
// 19 % with all kept, for 0.05 % fewer of the ceiling's normals within 10 deg (0.15 % at 8).
constexpr float kMaxThinning = 4.0f;
// Edge-preserving windows (see fitBesideEdges). A centred fit is poor when its residual exceeds
// kPoorFitNoise times the range noise seen along its normal (at least kMinFacing of it: the
// noise a median residual measures is lower, from surfaces seen obliquely, and a table top seen
// from above would trip it everywhere). A shifted window replaces it when it is a clean plane
// (residual under that poor-fit level and its variance under kShiftGain times the centred one's),
// its narrower spread is at least kMinSpread times the centred one's (no sliver), and the point
// lies within kCentreResiduals of its residual widths of its plane.
constexpr double kPoorFitNoise = 1.5;
constexpr double kMinFacing = 0.3;
constexpr double kShiftGain = 0.25;
constexpr double kMinSpread = 0.1;
constexpr double kCentreResiduals = 1.5;
// Two such windows whose normals lie more than 30 degrees apart: the point sits on the crease.
constexpr float kAmbiguousCos = 0.866f;

// A pixel's window: its point, pixel and strides.
struct WindowFrame {
  core::Vec3f centre;
  int row, col, rowStride, colStride;
};

// The nearest (in 3D, to the frame's point) of the window's pixels around (row, col), fitted.
WindowFit fitAround(const core::PointCloud& cloud, const core::PanoramicMap& m, const WindowFrame& f, int row, int col,
                    const WindowRequest& w) {
  struct Candidate {
    float squaredDistance;
    std::int32_t id;
  };
  const core::Vec3f& centre = f.centre;
  std::array<Candidate, (2 * kMaxHalfWindow + 1) * (2 * kMaxHalfWindow + 1)> candidates;
  std::size_t count = 0;
  for (int dr = -w.half; dr <= w.half; ++dr) {
    const int rr = row + dr * f.rowStride;
    if (rr < 0 || rr >= static_cast<int>(m.rows)) continue;
    const std::uint64_t rowStart = static_cast<std::uint64_t>(rr) * m.cols;
    for (int dc = -w.half; dc <= w.half; ++dc) {
      const int cc = col + dc * f.colStride;
      if (cc < 0 || cc >= static_cast<int>(m.cols)) continue;
      const std::int32_t id = m.pointIndex[rowStart + static_cast<std::uint64_t>(cc)];
      if (id == core::kInvalidPoint) continue;
      const core::Vec3f& q = cloud.positions[static_cast<std::size_t>(id)];
      const float dx = q.x - centre.x, dy = q.y - centre.y, dz = q.z - centre.z;
      candidates[count++] = {dx * dx + dy * dy + dz * dz, id};
    }
  }
  float limit = std::numeric_limits<float>::infinity();
  if (count > w.nearest) {
    auto nth = candidates.begin() + static_cast<std::ptrdiff_t>(w.nearest - 1);
    std::nth_element(candidates.begin(), nth, candidates.begin() + static_cast<std::ptrdiff_t>(count),
                     [](const Candidate& a, const Candidate& b) { return a.squaredDistance < b.squaredDistance; });
    limit = std::max(nth->squaredDistance, static_cast<float>(w.minimumRadius * w.minimumRadius));
  }
  ScatterAccumulator acc(centre);
  for (std::size_t j = 0; j < count; ++j) {
    if (candidates[j].squaredDistance <= limit) acc.add(cloud.positions[static_cast<std::size_t>(candidates[j].id)]);
  }
  WindowFit out{acc.fit(), acc.count(), 0, 0};
  const Eigen::Vector3d offset = Eigen::Vector3d(centre.x, centre.y, centre.z) - acc.mean();
  out.centreOffset = std::abs(offset.dot(out.fit.normal.cast<double>()));
  return out;
}

// Beside an edge or crease the centred window also holds the other surface, and its plane bends
// over the edge. The eight windows shifted by half a window (the point on their edge or at their
// corner) include windows on the point's own side: the one with the lowest residual that still
// passes near the point replaces the centred fit, when it fits clearly better.
WindowFit fitBesideEdges(const core::PointCloud& cloud, const core::PanoramicMap& m, const WindowFrame& f,
                         const WindowFit& centred, const WindowRequest& w, double poorVariance) {
  WindowFit best = centred;
  // Only a clean plane qualifies: on a thin curved part (a leg) a one-sided window is no cleaner
  // than the centred one, only biased to one side.
  const double qualifying = std::min(kShiftGain * centred.fit.residualVariance, poorVariance);
  double bestVariance = qualifying;
  std::array<Eigen::Vector3f, 8> passing;
  std::size_t passingCount = 0;
  for (int sr = -1; sr <= 1; ++sr) {
    for (int sc = -1; sc <= 1; ++sc) {
      if (sr == 0 && sc == 0) continue;
      const WindowFit s = fitAround(cloud, m, f, f.row + sr * w.half * f.rowStride, f.col + sc * w.half * f.colStride, w);
      // A sliver (the shifted window mostly invalid or beyond a jump) fits any plane through its line.
      if (!s.fit.valid || s.count < 6 || s.fit.narrowVariance < kMinSpread * centred.fit.narrowVariance) continue;
      if (s.centreOffset > kCentreResiduals * std::sqrt(s.fit.residualVariance)) continue;
      if (s.fit.residualVariance >= qualifying) continue;
      passing[passingCount++] = s.fit.normal;
      if (s.fit.residualVariance < bestVariance) {
        best = s;
        bestVariance = s.fit.residualVariance;
      }
    }
  }
  // On the crease itself the point lies on both surfaces' planes: which one is its own is a guess,
  // so it keeps the fit across both (half-way, never the other surface's normal).
  for (std::size_t j = 0; j < passingCount; ++j) {
    if (std::abs(passing[j].dot(best.fit.normal)) < kAmbiguousCos) return centred;
  }
  return best;
}

// The floor of a pixel's window: the request's, or radiusPerRangeNoise times the range noise seen
// along the surface's normal where that is more. The request's floor comes from the median noise
// of the whole scan set, much of it seen obliquely; a surface facing the beam shows all of the
// range noise along its normal, and a window of 16 to 40 pixels within that floor left its normals
// a noise tail (issue 12: 5 % of a wall 2 m from the scanner more than 10 degrees off, far from
// any edge). The normal here is the cross product of the pixel's row and column steps (pixels
// 8 apart): a few degrees off at most, enough for the facing. Above kWidenCos of elevation a row's
// step is mostly noise, and the request's floor stays.
WindowRequest withLocalFloor(const WindowRequest& w, const Eigen::Vector3f& beamDirection,
                             const std::optional<Eigen::Vector3f>& rowStep,
                             const std::optional<Eigen::Vector3f>& colStep, float cosElevation) {
  if (w.radiusPerRangeNoise <= 0 || cosElevation < kWidenCos || !rowStep || !colStep) return w;
  const Eigen::Vector3f across = rowStep->cross(*colStep);
  const float area = across.norm();
  if (!(area > 0)) return w;
  const double facing = std::abs(across.dot(beamDirection)) / area;
  WindowRequest local = w;
  local.minimumRadius = std::max(w.minimumRadius, w.radiusPerRangeNoise * w.rangeNoise * facing);
  return local;
}

// Like k nearest neighbours, but the candidates come from the pixel window instead of a k-d tree:
// nearest in 3D, so that a surface behind or in front (a depth jump) is left out.
WindowFit fitWindow(const core::PointCloud& cloud, const GridView& g, std::size_t point, const WindowRequest& w) {
  const core::PanoramicMap& m = *g.map;
  const int r = static_cast<int>(cloud.row[point]), c = static_cast<int>(cloud.col[point]);
  const core::Vec3f& centre = cloud.positions[point];
  const Eigen::Vector3f p(centre.x, centre.y, centre.z);
  const Eigen::Vector3f beam = p - g.scanner;
  const float range = beam.norm();
  const float trueCosElevation = std::sqrt(std::max(0.0f, 1.0f - std::pow((g.toScan * beam).z() / range, 2.0f)));
  if (w.mayFallBack && trueCosElevation < kPoleCos) {
    // Columns kept at most an eighth of the minimum radius apart.
    const double spacing = std::max(1e-9, static_cast<double>(range * g.colStepRad * trueCosElevation));
    const auto thinning = static_cast<float>(std::clamp(w.minimumRadius / (8 * spacing), 1.0, double{kMaxThinning}));
    return {PlaneFit{}, 0, static_cast<std::uint8_t>(thinning), 0};
  }
  const float cosElevation = std::max(trueCosElevation, std::sqrt(0.05f));
  const float rowAngular = range * g.rowStepRad, colAngular = range * g.colStepRad * cosElevation;
  const bool adaptive = w.forcedStride == 0 && w.minimumRadius > 0;
  std::optional<Eigen::Vector3f> rowStep, colStep;
  if (adaptive) {
    rowStep = axisStep(cloud, m, r, c, 1, 0, rowAngular);
    colStep = axisStep(cloud, m, r, c, 0, 1, colAngular);
  }
  const WindowRequest local = withLocalFloor(w, beam / range, rowStep, colStep, trueCosElevation);
  auto stride = [&](int dc, const std::optional<Eigen::Vector3f>& step, float angular, int cap) {
    if (local.forcedStride > 0) return local.forcedStride;
    if (!adaptive) return 1;
    const double wanted = local.minimumRadius / (static_cast<double>(local.half) * axisSpacing(step, angular));
    const int s = std::clamp(static_cast<int>(std::lround(wanted)), 1, kMaxStride);
    if (dc == 0 || trueCosElevation >= kWidenCos) return s;
    return widenToSpan(cloud, m, p, r, c, 0, dc, local.half, local.minimumRadius, s, cap);
  };
  // Columns may spread evenly over a whole row (a ring around the pole), rows up to kMaxStride.
  const int columnCap = std::max(kMaxStride, static_cast<int>(m.cols) / (2 * local.half + 1));
  const WindowFrame frame{centre, r, c, stride(0, rowStep, rowAngular, kMaxStride),
                          stride(1, colStep, colAngular, columnCap)};
  const std::uint8_t thinning = w.mayFallBack && frame.colStride > kMaxStride ? 1 : 0;
  WindowFit fit = fitAround(cloud, m, frame, r, c, local);
  fit.thinning = thinning;
  // Range noise seen along the normal: a surface facing the beam shows all of it.
  const float facing = std::abs(fit.fit.normal.dot(beam)) / range;
  const double poor = kPoorFitNoise * w.rangeNoise * std::max(static_cast<double>(facing), kMinFacing);
  if (thinning == 0 && w.rangeNoise > 0 && fit.fit.valid && fit.fit.residualVariance > poor * poor) {
    fit = fitBesideEdges(cloud, m, frame, fit, local, poor * poor);
  }
  return fit;
}

std::vector<GridView> gridViews(const core::Dataset& dataset) {
  std::vector<GridView> views;
  for (const core::PanoramicMap& m : dataset.maps) {
    GridView g{&m, (m.viewpoint - dataset.cloud.origin).cast<float>(),
               m.registration.topLeftCorner<3, 3>().inverse().cast<float>()};
    measureAngularSteps(dataset.cloud, g);
    views.push_back(g);
  }
  return views;
}

}  // namespace

namespace {

// Plane-fit residual variances of a sample of 20 000 points: a 5 x 5 window at stride 2, wide
// enough that the fit does not absorb the noise. perBeam: divided by the squared cosine between
// normal and beam (the range noise along the beam), from fits facing the beam within 60 deg.
std::vector<double> sampleGridResiduals(const core::Dataset& dataset, bool perBeam) {
  const core::PointCloud& cloud = dataset.cloud;
  const std::vector<GridView> views = gridViews(dataset);
  std::vector<double> residuals;
  const std::size_t every = std::max<std::size_t>(1, cloud.pointCount() / 20000);
  for (std::size_t i = 0; i < cloud.pointCount(); i += every) {
    const GridView& g = views[cloud.scanIndex[i]];
    const WindowFit w = fitWindow(cloud, g, i, {2, 16, 0.0, 2, false});
    if (!w.fit.valid || w.count < 12) continue;
    if (!perBeam) {
      residuals.push_back(w.fit.residualVariance);
      continue;
    }
    const double facing = std::abs(w.fit.normal.dot((position(cloud, static_cast<std::int32_t>(i)) - g.scanner).normalized()));
    if (facing >= 0.5) residuals.push_back(w.fit.residualVariance / (facing * facing));
  }
  return residuals;
}

}  // namespace

double estimateGridNoise(const core::Dataset& dataset) {
  std::vector<double> residuals = sampleGridResiduals(dataset, false);
  return noiseFromResiduals(residuals);
}

double estimateGridRangeNoise(const core::Dataset& dataset) {
  std::vector<double> residuals = sampleGridResiduals(dataset, true);
  return noiseFromResiduals(residuals);
}

namespace {

// Of the pixels refit near a pole, those between every thinning-th column of their row take the
// fit of the column before them (within half the minimum radius), so that the k-d tree is not
// built over a cap many times denser than the rest of the scan. Returns (point, source) pairs;
// the points marked get refit = 2 (left out of the tree), their sources refit = 1.
std::vector<std::pair<std::size_t, std::size_t>> thinPoleRows(const core::Dataset& dataset, double minimumRadius,
                                                              std::vector<std::uint8_t>& refit) {
  const core::PointCloud& cloud = dataset.cloud;
  auto isKept = [&](std::size_t i) { return refit[i] != 0 && cloud.col[i] % refit[i] == 0; };
  std::vector<std::pair<std::size_t, std::size_t>> copies;
  for (std::size_t i = 0; i < refit.size(); ++i) {
    if (refit[i] <= 1 || isKept(i)) continue;
    const core::PanoramicMap& m = dataset.maps[cloud.scanIndex[i]];
    const std::uint32_t c0 = cloud.col[i] - cloud.col[i] % refit[i];
    const std::int32_t source = m.pointIndex[std::uint64_t{cloud.row[i]} * m.cols + c0];
    if (source == core::kInvalidPoint) continue;
    const auto s = static_cast<std::size_t>(source);
    if (!isKept(s)) continue;
    const core::Vec3f& a = cloud.positions[i];
    const core::Vec3f& b = cloud.positions[s];
    if (Eigen::Vector3f(a.x - b.x, a.y - b.y, a.z - b.z).norm() <= 0.5 * minimumRadius) copies.emplace_back(i, s);
  }
  for (std::uint8_t& r : refit) r = r != 0 ? 1 : 0;
  for (const auto& [i, source] : copies) refit[i] = 2;
  return copies;
}

}  // namespace

bool fitGridNormals(const core::Dataset& dataset, const GridParameters& parameters, FittedNormals& out,
                    core::ProgressSink* progress) {
  const core::PointCloud& cloud = dataset.cloud;
  const std::size_t n = cloud.pointCount();
  const std::vector<GridView> views = gridViews(dataset);
  out.normals.resize(n);
  out.curvature.resize(n);
  out.poorFit.resize(n);
  std::vector<std::uint8_t> refit(n, 0);
  std::atomic<std::size_t> refitCount{0};
  const bool done = forEachBlock(n, 4096, progress, "estimating normals", 0.0, 0.9, [&](std::size_t begin, std::size_t end) {
    std::size_t count = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const WindowFit w =
          fitWindow(cloud, views[cloud.scanIndex[i]], i,
                    {std::min(parameters.halfWindow, kMaxHalfWindow), parameters.nearest, parameters.minimumRadius, 0,
                     true, parameters.rangeNoiseM, parameters.radiusPerRangeNoise});
      out.normals[i] = {w.fit.normal.x(), w.fit.normal.y(), w.fit.normal.z()};
      out.curvature[i] = w.fit.curvature;
      out.poorFit[i] = w.fit.valid ? 0 : 1;
      refit[i] = w.thinning;
      count += w.thinning != 0 ? 1 : 0;
    }
    refitCount += count;
  });
  if (!done) return false;
  if (refitCount == 0) return true;
  const auto copies = thinPoleRows(dataset, parameters.minimumRadius, refit);
  const TreeParameters tree{static_cast<int>(parameters.nearest), 0.0, parameters.minimumRadius, 64};
  refitOverTree(cloud, refit, tree, 2 * parameters.minimumRadius, out);
  for (const auto& [i, source] : copies) {
    out.normals[i] = out.normals[source];
    out.curvature[i] = out.curvature[source];
    out.poorFit[i] = out.poorFit[source];
  }
  return true;
}

}  // namespace pcan::spatial::detail
