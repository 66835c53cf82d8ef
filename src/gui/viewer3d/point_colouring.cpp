#include "gui/viewer3d/point_colouring.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace pcan::gui {

namespace {

constexpr core::Rgb8 kGrey{170, 170, 170};

std::uint8_t byte(float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

// The 1st and 99th percentiles of a sample of at most 100 000 finite values.
RampRange percentiles(std::size_t n, const auto& valueOf) {
  std::vector<float> sample;
  const std::size_t step = std::max<std::size_t>(1, n / 100000);
  for (std::size_t i = 0; i < n; i += step) {
    if (const float v = valueOf(i); std::isfinite(v)) sample.push_back(v);
  }
  if (sample.empty()) return {};
  auto at = [&](double q) {
    auto it = sample.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(sample.size() - 1));
    std::nth_element(sample.begin(), it, sample.end());
    return *it;
  };
  RampRange r{at(0.01), at(0.99)};
  if (!(r.high > r.low)) r.high = r.low + 1;
  return r;
}

std::vector<core::Rgb8> ramped(std::size_t n, const auto& valueOf, RampRange* rangeOut) {
  const RampRange r = percentiles(n, valueOf);
  if (rangeOut) *rangeOut = r;
  std::vector<core::Rgb8> out(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& block) {
    for (std::size_t i = block.begin(); i != block.end(); ++i) {
      const float v = valueOf(i);
      out[i] = std::isfinite(v) ? rampColour((v - r.low) / (r.high - r.low)) : kGrey;
    }
  });
  return out;
}

}  // namespace

bool available(ColourMode mode, const core::PointCloud& cloud) {
  switch (mode) {
    case ColourMode::Own: return cloud.hasColours() || cloud.hasIntensity();
    case ColourMode::Intensity: return cloud.hasIntensity();
    case ColourMode::Normal: return cloud.hasNormals();
    case ColourMode::Height: return true;
    case ColourMode::Curvature: return cloud.hasCurvature();
  }
  return false;
}

std::string nameOf(ColourMode mode) {
  switch (mode) {
    case ColourMode::Own: return "Own colour";
    case ColourMode::Intensity: return "Intensity";
    case ColourMode::Normal: return "Normal";
    case ColourMode::Height: return "Height";
    case ColourMode::Curvature: return "Curvature";
  }
  return {};
}

core::Rgb8 rampColour(float t) {
  t = std::clamp(t, 0.0f, 1.0f) * 4;
  const int k = std::min(static_cast<int>(t), 3);
  const float f = t - static_cast<float>(k);
  static constexpr float kStops[5][3] = {{0.1f, 0.2f, 0.9f}, {0.0f, 0.8f, 0.9f}, {0.1f, 0.8f, 0.2f},
                                         {0.95f, 0.85f, 0.1f}, {0.9f, 0.15f, 0.1f}};
  return {byte(kStops[k][0] + f * (kStops[k + 1][0] - kStops[k][0])),
          byte(kStops[k][1] + f * (kStops[k + 1][1] - kStops[k][1])),
          byte(kStops[k][2] + f * (kStops[k + 1][2] - kStops[k][2]))};
}

std::vector<core::Rgb8> pointColours(const core::PointCloud& cloud, ColourMode mode, RampRange* range) {
  const std::size_t n = cloud.pointCount();
  if (!available(mode, cloud)) return std::vector<core::Rgb8>(n, kGrey);
  switch (mode) {
    case ColourMode::Own:
      if (cloud.hasColours()) return {cloud.colours.begin(), cloud.colours.end()};
      [[fallthrough]];  // intensity as grey
    case ColourMode::Intensity: {
      const RampRange r = percentiles(n, [&](std::size_t i) { return cloud.intensity[i]; });
      if (range) *range = r;
      std::vector<core::Rgb8> out(n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t g = byte((cloud.intensity[i] - r.low) / (r.high - r.low));
        out[i] = {g, g, g};
      }
      return out;
    }
    case ColourMode::Normal: {
      std::vector<core::Rgb8> out(n);
      for (std::size_t i = 0; i < n; ++i) {
        const core::Vec3f& v = cloud.normals[i];
        out[i] = {byte(0.5f + 0.5f * v.x), byte(0.5f + 0.5f * v.y), byte(0.5f + 0.5f * v.z)};
      }
      return out;
    }
    case ColourMode::Height: {
      const float z0 = static_cast<float>(cloud.origin.z());
      std::vector<core::Rgb8> out = ramped(n, [&](std::size_t i) { return cloud.positions[i].z; }, range);
      if (range) range->low += z0, range->high += z0;
      return out;
    }
    case ColourMode::Curvature:
      return ramped(n, [&](std::size_t i) { return cloud.curvature[i]; }, range);
  }
  return std::vector<core::Rgb8>(n, kGrey);
}

}  // namespace pcan::gui
