// PTX reader: docs/formats.md, "PTX". Three passes over a memory-mapped file: count lines per chunk
// (parallel), walk the scan headers (sequential, they are tiny), parse point lines (parallel, each
// line's point number known from the chunk's first line), then compact valid points per scan.
#include "io/ptx/ptx_reader.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include "io/common/mapped_file.h"
#include "io/common/parallel_lines.h"
#include "io/common/text_scan.h"

namespace pcan::io {

using core::ErrorCode;

namespace {

constexpr std::uint64_t kHeaderLines = 10;
constexpr std::uint64_t kMaxGridSide = 1u << 20;  // a million columns is no real scanner

struct ScanHeader {
  std::uint32_t cols = 0, rows = 0;
  Eigen::Vector3d position;
  Eigen::Matrix3d axes;
  Eigen::Matrix4d registration;
  std::uint64_t firstPointLine = 0;  // line ordinal of point 0
  std::uint64_t presentLines = 0;    // point lines in the file: cols x rows, or fewer with `partial`
  int valuesPerLine = 0;             // 3, 4, 6 or 7
};

struct ScanPixels {  // per point line, in file order, before compaction
  core::Array<core::Vec3f> position;
  core::Array<std::uint8_t> isValid;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string path, const PtxReadOptions& options, std::size_t firstMap)
      : m_data(data), m_size(size), m_path(std::move(path)), m_options(options), m_firstMap(firstMap) {}

  // Appends this file's scans to `dataset`; `originSet` tells whether the dataset's origin is fixed.
  core::Status read(core::Dataset& dataset, bool& originSet);

 private:
  core::Error lineError(ErrorCode code, std::string msg, const char* at) const {
    return core::makeLineError(code, std::move(msg), m_path, lineNumberAt(m_data, at));
  }
  const char* lineStart(std::uint64_t ordinal) const { return findLine(m_chunks, ordinal); }
  const char* lineEnd(const char* p) const {
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(m_data + m_size - p));
    return nl ? static_cast<const char*>(nl) : m_data + m_size;
  }
  core::Result<ScanHeader> parseHeader(std::uint64_t firstLine, std::uint64_t totalLines) const;
  core::Status parsePoints(const ScanHeader& h, const Eigen::Vector3d& origin, core::PanoramicMap& map,
                           ScanPixels& pixels, std::size_t scanNumber, std::size_t scanTotal);
  std::optional<Eigen::Vector3d> firstValidPoint(const ScanHeader& h) const;
  const char* nextLine(const char* p) const;
  int detectValuesPerLine(const ScanHeader& h) const;

  const char* m_data;
  std::size_t m_size;
  std::string m_path;
  PtxReadOptions m_options;
  std::size_t m_firstMap;
  std::vector<LineChunk> m_chunks;
};

core::Result<ScanHeader> Reader::parseHeader(std::uint64_t firstLine, std::uint64_t totalLines) const {
  ScanHeader h;
  if (firstLine + kHeaderLines > totalLines) {
    const char* at = lineStart(firstLine);
    return lineError(ErrorCode::Truncated,
                     "scan header needs 10 lines but only " + std::to_string(totalLines - firstLine) + " remain",
                     at ? at : m_data + m_size);
  }
  auto readInts = [&](std::uint64_t ordinal, std::uint64_t& out, const char* what) -> core::Status {
    const char* p = lineStart(ordinal);
    const char* e = lineEnd(p);
    const char* q = parseNumber(p, e, out);
    if (!q || skipBlanks(q, e) != e) {
      return lineError(ErrorCode::Malformed,
                       std::string("expected the number of ") + what + ", found '" + std::string(tokenAt(p, e)) + "'",
                       p);
    }
    return {};
  };
  auto readDoubles = [&](std::uint64_t ordinal, double* out, int count, const char* what) -> core::Status {
    const char* p = lineStart(ordinal);
    const char* e = lineEnd(p);
    const char* lineBegin = p;
    for (int k = 0; k < count; ++k) {
      const char* q = parseNumber(p, e, out[k]);
      if (!q || !std::isfinite(out[k])) {
        const auto token = tokenAt(p, e);
        return lineError(ErrorCode::Malformed,
                         std::string("expected ") + std::to_string(count) + " numbers (" + what + "), found " +
                             (token.empty() ? "only " + std::to_string(k) : "'" + std::string(token) + "'"),
                         lineBegin);
      }
      p = q;
    }
    if (skipBlanks(p, e) != e) {
      return lineError(ErrorCode::Malformed,
                       std::string("expected ") + std::to_string(count) + " numbers (" + what + "), found more",
                       lineBegin);
    }
    return {};
  };

  std::uint64_t cols = 0, rows = 0;
  if (auto s = readInts(firstLine, cols, "columns"); !s) return s.error();
  if (auto s = readInts(firstLine + 1, rows, "rows"); !s) return s.error();
  if (cols == 0 || rows == 0 || cols > kMaxGridSide || rows > kMaxGridSide) {
    return lineError(ErrorCode::InvalidValue,
                     "scan size " + std::to_string(cols) + " columns x " + std::to_string(rows) +
                         " rows is not plausible (each must be 1.." + std::to_string(kMaxGridSide) + ")",
                     lineStart(firstLine));
  }
  double v[4];
  if (auto s = readDoubles(firstLine + 2, v, 3, "scanner position"); !s) return s.error();
  h.position = {v[0], v[1], v[2]};
  for (int a = 0; a < 3; ++a) {
    if (auto s = readDoubles(firstLine + 3 + static_cast<std::uint64_t>(a), v, 3, "scanner axis"); !s) return s.error();
    h.axes.row(a) = Eigen::RowVector3d(v[0], v[1], v[2]);
  }
  for (int r = 0; r < 4; ++r) {
    if (auto s = readDoubles(firstLine + 6 + static_cast<std::uint64_t>(r), v, 4, "registration matrix row"); !s) {
      return s.error();
    }
    // The file lists the matrix transposed (translation in the last line): line r is column r.
    h.registration.col(r) = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
  }
  const std::uint64_t points = cols * rows;
  const std::uint64_t body = firstLine + kHeaderLines;
  h.presentLines = std::min(points, totalLines - body);
  // A partial scan still gets its whole grid of pixels: one far larger than its lines is a header
  // gone wrong, not a file cut short, and is refused even with `partial`.
  const bool readable = m_options.partial && points <= 16 * h.presentLines + 65536;
  if (points > totalLines - body && !readable) {
    return lineError(ErrorCode::CountMismatch,
                     "scan declares " + std::to_string(cols) + " columns x " + std::to_string(rows) +
                         " rows = " + std::to_string(points) + " points but only " + std::to_string(totalLines - body) +
                         " lines follow (--partial reads those)",
                     lineStart(firstLine));
  }
  h.cols = static_cast<std::uint32_t>(cols);
  h.rows = static_cast<std::uint32_t>(rows);
  h.firstPointLine = body;
  return h;
}

// Values on a line, up to 8 (enough to tell every layout apart).
int countValues(const char* p, const char* e) {
  int n = 0;
  while (n < 8) {
    p = skipBlanks(p, e);
    if (p >= e) break;
    while (p < e && !isBlankChar(*p)) ++p;
    ++n;
  }
  return n;
}

bool startsWithZeroPoint(const char* p, const char* e) {
  double xyz[3];
  for (double& v : xyz) {
    p = parseNumber(p, e, v);
    if (!p) return false;
  }
  return xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0;
}

const char* Reader::nextLine(const char* p) const {
  // Start of the next non-blank line after the one at p, or nullptr at the end of the file.
  const char* end = m_data + m_size;
  p = lineEnd(p);
  while (p < end) {
    ++p;
    const char* e = lineEnd(p);
    if (skipBlanks(p, e) != e) return p;
    p = e;
  }
  return nullptr;
}

int Reader::detectValuesPerLine(const ScanHeader& h) const {
  // The first line that is not a short invalid "0 0 0 [i]" line tells the layout; a scan made only
  // of such lines takes the widest one.
  const std::uint64_t points = std::uint64_t{h.cols} * h.rows;
  int widest = 3;
  const char* p = lineStart(h.firstPointLine);
  for (std::uint64_t k = 0; k < points && p; ++k, p = nextLine(p)) {
    const char* e = lineEnd(p);
    const int n = countValues(p, e);
    if (n >= 6) return n;
    widest = std::max(widest, n);
    if (!startsWithZeroPoint(p, e)) return n;
  }
  return widest;
}

std::optional<Eigen::Vector3d> Reader::firstValidPoint(const ScanHeader& h) const {
  const std::uint64_t points = std::uint64_t{h.cols} * h.rows;
  const char* p = lineStart(h.firstPointLine);
  for (std::uint64_t k = 0; k < points && p; ++k, p = nextLine(p)) {
    const char* e = lineEnd(p);
    double xyz[3];
    const char* q = p;
    bool ok = true;
    for (double& v : xyz) {
      q = q ? parseNumber(q, e, v) : nullptr;
      ok = ok && q && std::isfinite(v);
    }
    if (ok && !(xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0)) {
      return (h.registration * Eigen::Vector4d(xyz[0], xyz[1], xyz[2], 1.0)).head<3>();
    }
  }
  return std::nullopt;
}

core::Status Reader::parsePoints(const ScanHeader& h, const Eigen::Vector3d& origin, core::PanoramicMap& map,
                                 ScanPixels& pixels, std::size_t scanNumber, std::size_t scanTotal) {
  const std::uint64_t points = std::uint64_t{h.cols} * h.rows;
  const std::uint64_t first = h.firstPointLine;
  const std::uint64_t last = first + h.presentLines;
  const int layout = h.valuesPerLine;
  const bool hasIntensity = layout == 4 || layout == 7;
  const bool hasColour = layout >= 6;
  pixels.position.resize(points);
  pixels.isValid.resize(points);
  // The pixels a partial file lacks (issue 17: as PotreeConverter reads them) are invalid.
  for (std::uint64_t k = h.presentLines; k < points; ++k) {
    const std::uint64_t pixel = (k % h.rows) * h.cols + k / h.rows;
    pixels.isValid[k] = 0;
    map.intensity[pixel] = 0;
    map.colours[pixel] = {0, 0, 0};
  }
  const Eigen::Matrix4d& m = h.registration;
  const bool dropNonFinite = m_options.dropNonFinite;
  core::ProgressRange progress(m_options.progress, static_cast<double>(scanNumber) / static_cast<double>(scanTotal),
                               static_cast<double>(scanNumber + 1) / static_cast<double>(scanTotal));
  return parseLinesInParallel(
      m_chunks, first, last, m_options.progress ? &progress : nullptr, "parsing PTX points", m_path,
      [&](std::uint64_t ordinal, const char* p, const char* e) -> core::Status {
        const std::uint64_t k = ordinal - first;
        const std::uint64_t pixel = (k % h.rows) * h.cols + k / h.rows;
        double v[7] = {0, 0, 0, 0, 0, 0, 0};
        const char* q = p;
        int got = 0;
        for (; got < layout; ++got) {
          const char* next = parseNumber(q, e, v[got]);
          if (!next) break;
          q = next;
        }
        const bool isZero = got >= 3 && v[0] == 0 && v[1] == 0 && v[2] == 0;
        if (got < layout && !(isZero && skipBlanks(q, e) == e)) {
          const auto token = tokenAt(q, e);
          return lineError(token.empty() ? ErrorCode::CountMismatch : ErrorCode::Malformed,
                           token.empty() ? "point line has " + std::to_string(got) + " values, expected " +
                                               std::to_string(layout) + " like the scan's first point"
                                         : "expected a number, found '" + std::string(token) + "'",
                           p);
        }
        if (skipBlanks(q, e) != e) {
          return lineError(
              ErrorCode::CountMismatch,
              "point line has more than the " + std::to_string(layout) + " values of the scan's first point", p);
        }
        bool valid = !isZero;
        const bool finite = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
        if (!finite) {
          if (!dropNonFinite) {
            return lineError(
                ErrorCode::InvalidValue,
                "point has a non-finite coordinate (use --drop-invalid to make such points invalid pixels)", p);
          }
          valid = false;
        }
        const int colourAt = hasIntensity ? 4 : 3;
        map.intensity[pixel] = hasIntensity ? static_cast<float>(v[3]) : 0.0f;
        if (hasColour) {
          for (int ch = 0; ch < 3; ++ch) {
            const double x = v[colourAt + ch];
            if (!(x >= 0 && x <= 255)) {
              return lineError(ErrorCode::InvalidValue, "colour value " + formatShortest(x) + " is outside 0..255", p);
            }
          }
          map.colours[pixel] = {static_cast<std::uint8_t>(v[colourAt]), static_cast<std::uint8_t>(v[colourAt + 1]),
                                static_cast<std::uint8_t>(v[colourAt + 2])};
        } else {
          map.colours[pixel] = {0, 0, 0};
        }
        pixels.isValid[k] = valid ? 1 : 0;
        if (valid) {
          const Eigen::Vector3d g = (m * Eigen::Vector4d(v[0], v[1], v[2], 1.0)).head<3>() - origin;
          const core::Vec3f offset{static_cast<float>(g.x()), static_cast<float>(g.y()), static_cast<float>(g.z())};
          if (!std::isfinite(offset.x) || !std::isfinite(offset.y) || !std::isfinite(offset.z)) {
            if (!dropNonFinite) {
              return lineError(ErrorCode::InvalidValue,
                               "point lies too far from the origin to be stored (use --drop-invalid to make such "
                               "points invalid pixels)",
                               p);
            }
            pixels.isValid[k] = 0;
          }
          pixels.position[k] = offset;
        }
        return {};
      });
}

// Moves the valid points of one scan (file order) into the cloud and links pixels to them.
// More points than the 32-bit ids hold are refused (kMaxPoints), naming the file and the scan.
core::Status appendValidPoints(const ScanHeader& h, const ScanPixels& pixels, core::PanoramicMap& map,
                               std::uint16_t mapId, bool hasIntensity, bool hasColour, core::PointCloud& cloud,
                               const std::string& path) {
  const std::uint64_t points = std::uint64_t{h.cols} * h.rows;
  constexpr std::uint64_t kBlock = 1 << 16;
  const std::size_t blocks = static_cast<std::size_t>((points + kBlock - 1) / kBlock);
  std::vector<std::size_t> offsets(blocks + 1, 0);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t n = 0;
    for (std::uint64_t k = b * kBlock; k < std::min(points, (b + 1) * kBlock); ++k) n += pixels.isValid[k];
    offsets[b + 1] = n;
  });
  for (std::size_t b = 0; b < blocks; ++b) offsets[b + 1] += offsets[b];
  const std::size_t base = cloud.pointCount();
  const std::size_t total = base + offsets[blocks];
  if (total > core::kMaxPoints) {
    return core::makeError(ErrorCode::InvalidValue,
                           "scan " + std::to_string(mapId) + " brings the points to " + std::to_string(total) +
                               ", more than the " + std::to_string(core::kMaxPoints) + " a dataset can hold",
                           path);
  }
  // Explicit: an attribute of a still empty cloud counts as absent, so resize() would skip it.
  cloud.positions.resize(total);
  if (hasIntensity) cloud.intensity.resize(total);
  if (hasColour) cloud.colours.resize(total);
  cloud.scanIndex.resize(total);
  cloud.row.resize(total);
  cloud.col.resize(total);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t id = base + offsets[b];
    for (std::uint64_t k = b * kBlock; k < std::min(points, (b + 1) * kBlock); ++k) {
      const auto r = static_cast<std::uint32_t>(k % h.rows);
      const auto c = static_cast<std::uint32_t>(k / h.rows);
      const std::size_t pixel = std::size_t{r} * h.cols + c;
      if (!pixels.isValid[k]) {
        map.pointIndex[pixel] = core::kInvalidPoint;
        continue;
      }
      cloud.positions[id] = pixels.position[k];
      if (hasIntensity) cloud.intensity[id] = map.intensity[pixel];
      if (hasColour) cloud.colours[id] = map.colours[pixel];
      cloud.scanIndex[id] = mapId;
      cloud.row[id] = r;
      cloud.col[id] = c;
      map.pointIndex[pixel] = static_cast<std::int32_t>(id);
      ++id;
    }
  });
  return {};
}

core::Status Reader::read(core::Dataset& dataset, bool& originSet) {
  m_chunks = indexLines(m_data, m_data + m_size, 256);
  const std::uint64_t totalLines = m_chunks.empty() ? 0 : m_chunks.back().firstLine + m_chunks.back().lineCount;
  if (totalLines == 0) return core::makeError(ErrorCode::Truncated, "file is empty", m_path);

  std::vector<ScanHeader> headers;
  for (std::uint64_t line = 0; line < totalLines;) {
    auto h = parseHeader(line, totalLines);
    if (!h) return h.error();
    const int values = detectValuesPerLine(h.value());
    if (values != 3 && values != 4 && values != 6 && values != 7) {
      return lineError(ErrorCode::Malformed,
                       "point line has " + std::string(values >= 8 ? "8 or more" : std::to_string(values)) +
                           " values; PTX points are x y z, x y z i, x y z r g b or x y z i r g b",
                       lineStart(h.value().firstPointLine));
    }
    h.value().valuesPerLine = values;
    const std::uint64_t declared = std::uint64_t{h.value().cols} * h.value().rows;
    if (h.value().presentLines < declared) {
      dataset.notes.push_back("scan " + std::to_string(m_firstMap + headers.size()) + " declares " + std::to_string(declared) +
                              " points, the file holds " + std::to_string(h.value().presentLines) +
                              ": read with --partial, the rest invalid pixels");
    }
    line = h.value().firstPointLine + h.value().presentLines;
    headers.push_back(std::move(h.value()));
  }
  auto& cloud = dataset.cloud;
  if (m_firstMap + headers.size() > 65535) {
    return core::makeError(ErrorCode::InvalidValue, "more than 65535 scans", m_path);
  }
  // Colour and intensity arrays exist for the whole cloud once any scan has them.
  bool anyIntensity = cloud.hasIntensity(), anyColour = cloud.hasColours();
  for (const auto& h : headers) {
    anyIntensity |= h.valuesPerLine == 4 || h.valuesPerLine == 7;
    anyColour |= h.valuesPerLine >= 6;
  }
  if (anyIntensity && !cloud.hasIntensity()) cloud.intensity.assign(cloud.pointCount(), 0.0f);
  if (anyColour && !cloud.hasColours()) cloud.colours.assign(cloud.pointCount(), core::Rgb8{0, 0, 0});
  if (!cloud.hasScanGrid()) {
    cloud.scanIndex.assign(cloud.pointCount(), 0);
    cloud.row.assign(cloud.pointCount(), 0);
    cloud.col.assign(cloud.pointCount(), 0);
  }

  ScanPixels pixels;  // reused across scans: fresh pages cost more than parsing
  for (std::size_t s = 0; s < headers.size(); ++s) {
    const ScanHeader& h = headers[s];
    if (!originSet) {
      if (auto p = firstValidPoint(h)) {
        cloud.origin = p->array().round().matrix();
        originSet = true;
      }
    }
    core::PanoramicMap map;
    map.name = m_path;
    if (headers.size() > 1) map.name.append("#").append(std::to_string(s));
    map.rows = h.rows;
    map.cols = h.cols;
    map.registration = h.registration;
    map.viewpoint = h.position;
    map.axes = h.axes;
    map.hasColour = h.valuesPerLine >= 6;
    map.allocatePixels();
    if (auto st = parsePoints(h, cloud.origin, map, pixels, s, headers.size()); !st) return st;
    if (auto st = appendValidPoints(h, pixels, map, static_cast<std::uint16_t>(m_firstMap + s), anyIntensity,
                                    anyColour, cloud, m_path);
        !st) {
      return st;
    }
    dataset.maps.push_back(std::move(map));
  }
  return {};
}

}  // namespace

core::Result<core::Dataset> readPtxBuffer(const char* data, std::size_t size, const std::string& name,
                                          const PtxReadOptions& options) {
  core::Dataset dataset;
  bool originSet = false;
  if (auto s = Reader(data, size, name, options, 0).read(dataset, originSet); !s) return s.error();
  dataset.sourceFormat = "ptx";
  return dataset;
}

core::Result<core::Dataset> readPtx(const std::vector<std::string>& paths, const PtxReadOptions& options) {
  core::Dataset dataset;
  bool originSet = false;
  for (const auto& path : paths) {
    auto file = MappedFile::open(path);
    if (!file) return file.error();
    Reader reader(file.value().data(), file.value().size(), path, options, dataset.maps.size());
    if (auto s = reader.read(dataset, originSet); !s) return s.error();
  }
  dataset.sourceFormat = "ptx";
  return dataset;
}

}  // namespace pcan::io
