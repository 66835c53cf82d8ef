#include "io/ptx/ptx_writer.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "io/common/atomic_file.h"
#include "io/common/text_scan.h"

namespace pcan::io {

namespace {

// Fixed-point decimal without locale or printf: the writer formats tens of millions of numbers.
char* appendFixed(char* out, double value, int decimals, std::int64_t scale) {
  const auto scaled = static_cast<std::int64_t>(std::llround(value * static_cast<double>(scale)));
  std::uint64_t magnitude = scaled < 0 ? static_cast<std::uint64_t>(-scaled) : static_cast<std::uint64_t>(scaled);
  if (scaled < 0) *out++ = '-';
  out = std::to_chars(out, out + 24, magnitude / static_cast<std::uint64_t>(scale)).ptr;
  if (decimals > 0) {
    *out++ = '.';
    std::uint64_t fraction = magnitude % static_cast<std::uint64_t>(scale);
    for (int d = decimals - 1; d >= 0; --d) {
      out[d] = static_cast<char>('0' + fraction % 10);
      fraction /= 10;
    }
    out += decimals;
  }
  return out;
}

std::string scanHeader(const core::PanoramicMap& map) {
  std::string h = std::to_string(map.cols) + "\n" + std::to_string(map.rows) + "\n";
  auto line = [&h](double a, double b, double c) {
    h += formatShortest(a) + " " + formatShortest(b) + " " + formatShortest(c) + "\n";
  };
  line(map.viewpoint.x(), map.viewpoint.y(), map.viewpoint.z());
  for (int r = 0; r < 3; ++r) line(map.axes(r, 0), map.axes(r, 1), map.axes(r, 2));
  for (int c = 0; c < 4; ++c) {  // transposed: line c is column c, the translation comes last
    const auto& m = map.registration;
    h += formatShortest(m(0, c)) + " " + formatShortest(m(1, c)) + " " + formatShortest(m(2, c)) + " " +
         formatShortest(m(3, c)) + "\n";
  }
  return h;
}

// Formats columns [colBegin, colEnd) of one map into `out`.
void formatColumns(const core::Dataset& dataset, const core::PanoramicMap& map, const Eigen::Matrix4d& toLocal,
                   std::uint32_t colBegin, std::uint32_t colEnd, int decimals, std::string& out) {
  const core::PointCloud& cloud = dataset.cloud;
  const bool colour = map.hasColour;
  std::int64_t scale = 1;
  for (int d = 0; d < decimals; ++d) scale *= 10;
  // Worst case per line: 3 coordinates of 20 characters, intensity, colours, separators.
  out.resize(std::size_t{colEnd - colBegin} * map.rows * (3 * (21 + decimals) + 32));
  char* p = out.data();
  for (std::uint32_t c = colBegin; c < colEnd; ++c) {
    for (std::uint32_t r = 0; r < map.rows; ++r) {
      const std::uint64_t pixel = std::uint64_t{r} * map.cols + c;
      const std::int32_t id = map.pointIndex[pixel];
      if (id == core::kInvalidPoint) {
        static constexpr std::string_view kInvalid = "0 0 0 0.5 0 0 0\n";
        const std::string_view text = colour ? kInvalid : kInvalid.substr(0, 9);
        p = std::copy(text.begin(), text.end(), p);
        if (!colour) *p++ = '\n';
        continue;
      }
      const Eigen::Vector3d local =
          (toLocal * cloud.globalPosition(static_cast<std::size_t>(id)).homogeneous()).head<3>();
      for (int a = 0; a < 3; ++a) {
        p = appendFixed(p, local[a], decimals, scale);
        *p++ = ' ';
      }
      p = appendFixed(p, map.intensity[pixel], 4, 10000);
      if (colour) {
        const core::Rgb8 rgb = map.colours[pixel];
        for (std::uint8_t v : {rgb.r, rgb.g, rgb.b}) {
          *p++ = ' ';
          p = std::to_chars(p, p + 4, v).ptr;
        }
      }
      *p++ = '\n';
    }
  }
  out.resize(static_cast<std::size_t>(p - out.data()));
}

}  // namespace

core::Status writePtx(const std::string& path, const core::Dataset& dataset, const PtxWriteOptions& options) {
  if (options.coordinateDecimals < 0 || options.coordinateDecimals > 9) {
    return core::makeError(core::ErrorCode::InvalidArgument, "PTX coordinate decimals must be 0..9");
  }
  std::vector<std::size_t> maps = options.maps;
  if (maps.empty()) {
    for (std::size_t m = 0; m < dataset.maps.size(); ++m) maps.push_back(m);
  }
  if (maps.empty()) return core::makeError(core::ErrorCode::InvalidArgument, "no panoramic map to write as PTX", path);
  auto writer = AtomicFileWriter::create(path);
  if (!writer) return writer.error();
  AtomicFileWriter& out = writer.value();

  constexpr std::uint32_t kColumnsPerTask = 16;
  constexpr std::uint32_t kTasksPerBatch = 32;  // formatted in parallel, then written in order
  std::vector<std::string> pieces(kTasksPerBatch);
  for (std::size_t n = 0; n < maps.size(); ++n) {
    if (maps[n] >= dataset.maps.size()) {
      return core::makeError(core::ErrorCode::InvalidArgument, "no panoramic map " + std::to_string(maps[n]), path);
    }
    const core::PanoramicMap& map = dataset.maps[maps[n]];
    if (auto s = map.validate(dataset.cloud.pointCount()); !s) return s;
    if (auto s = out.write(scanHeader(map)); !s) return s;
    const Eigen::Matrix4d toLocal = map.registration.inverse();
    for (std::uint32_t batch = 0; batch < map.cols; batch += kColumnsPerTask * kTasksPerBatch) {
      tbb::parallel_for(std::uint32_t{0}, kTasksPerBatch, [&](std::uint32_t t) {
        const std::uint32_t begin = std::min(map.cols, batch + t * kColumnsPerTask);
        const std::uint32_t end = std::min(map.cols, begin + kColumnsPerTask);
        formatColumns(dataset, map, toLocal, begin, end, options.coordinateDecimals, pieces[t]);
      });
      for (const std::string& piece : pieces) {
        if (auto s = out.write(piece); !s) return s;
      }
      const double done =
          (static_cast<double>(n) + static_cast<double>(batch) / map.cols) / static_cast<double>(maps.size());
      core::reportProgress(options.progress, done, "writing PTX");
      if (core::cancelRequested(options.progress)) {
        return core::makeError(core::ErrorCode::Cancelled, "PTX write cancelled", path);
      }
    }
  }
  return out.commit();
}

}  // namespace pcan::io
