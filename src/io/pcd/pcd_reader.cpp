#include "io/pcd/pcd_reader.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "io/common/mapped_file.h"
#include "io/common/whole_metre_origin.h"
#include "io/common/text_scan.h"
#include "io/pcd/lzf.h"
#include "io/pcd/pcd_header.h"

namespace pcan::io {

namespace {

using core::ErrorCode;
using pcd::Encoding;
using pcd::Field;
using pcd::Header;

// Calls fn with a loader of one value of this type and size as double: the switch stays outside
// the loops over points.
template <typename Fn>
void withLoader(const Field& f, Fn&& fn) {
  const auto as = [&]<typename T>(T*) {
    fn([](const std::uint8_t* p) {
      T v;
      std::memcpy(&v, p, sizeof v);
      return static_cast<double>(v);
    });
  };
  if (f.type == 'F') {
    f.size == 4 ? as(static_cast<float*>(nullptr)) : as(static_cast<double*>(nullptr));
  } else if (f.type == 'U') {
    switch (f.size) {
      case 1:
        as(static_cast<std::uint8_t*>(nullptr));
        break;
      case 2:
        as(static_cast<std::uint16_t*>(nullptr));
        break;
      case 4:
        as(static_cast<std::uint32_t*>(nullptr));
        break;
      default:
        as(static_cast<std::uint64_t*>(nullptr));
        break;
    }
  } else {
    switch (f.size) {
      case 1:
        as(static_cast<std::int8_t*>(nullptr));
        break;
      case 2:
        as(static_cast<std::int16_t*>(nullptr));
        break;
      case 4:
        as(static_cast<std::int32_t*>(nullptr));
        break;
      default:
        as(static_cast<std::int64_t*>(nullptr));
        break;
    }
  }
}

core::ScalarType scalarTypeOf(const Field& f) {
  using core::ScalarType;
  if (f.type == 'F') return f.size == 4 ? ScalarType::Float32 : ScalarType::Float64;
  const bool u = f.type == 'U';
  switch (f.size) {
    case 1:
      return u ? ScalarType::UInt8 : ScalarType::Int8;
    case 2:
      return u ? ScalarType::UInt16 : ScalarType::Int16;
    case 4:
      return u ? ScalarType::UInt32 : ScalarType::Int32;
    default:
      return ScalarType::Float64;  // 64-bit integers: no such type here, exact below 2^53
  }
}

// Where each field's values lie: value e of point i at base + i * stride + e * size.
struct Column {
  const std::uint8_t* base;
  std::size_t stride;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string path) : m_data(data), m_size(size), m_path(std::move(path)) {}

  core::Status read(core::Dataset& dataset) {
    auto header = pcd::parseHeader(m_data, m_size, m_path);
    if (!header) return header.error();
    m_h = std::move(header).value();
    if (auto s = locateColumns(); !s) return s;
    return decode(dataset);
  }

 private:
  core::Error byteError(ErrorCode code, std::string message, std::size_t at) const {
    return core::makeByteError(code, std::move(message), m_path, at);
  }

  const Field* field(const char* a, const char* b = nullptr) const {
    int i = m_h.find(a);
    if (i < 0 && b) i = m_h.find(b);
    return i < 0 ? nullptr : &m_h.fields[static_cast<std::size_t>(i)];
  }

  core::Status locateColumns() {
    const std::size_t body = std::min(m_h.bodyOffset, m_size);
    const std::size_t left = m_size - body;
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(m_data);
    m_columns.resize(m_h.fields.size());
    switch (m_h.encoding) {
      case Encoding::Binary: {
        if (m_h.points > left / m_h.rowBytes) {
          return byteError(ErrorCode::Truncated,
                           "the header promises " + std::to_string(m_h.points) + " points of " +
                               std::to_string(m_h.rowBytes) + " bytes, the file holds " +
                               std::to_string(left / m_h.rowBytes) + " after the header",
                           body + left / m_h.rowBytes * m_h.rowBytes);
        }
        const std::size_t trailing = left - m_h.points * m_h.rowBytes;
        if (trailing >= m_h.rowBytes) {  // a whole point more than POINTS: a wrong count, not padding
          return byteError(ErrorCode::CountMismatch,
                           std::to_string(trailing) + " bytes follow the last of the " + std::to_string(m_h.points) +
                               " points the header declares",
                           body + m_h.points * m_h.rowBytes);
        }
        if (trailing > 0) m_notes.push_back("ignored " + std::to_string(trailing) + " bytes after the last point");
        for (std::size_t f = 0; f < m_h.fields.size(); ++f)
          m_columns[f] = {bytes + body + m_h.fields[f].offset, m_h.rowBytes};
        return {};
      }
      case Encoding::BinaryCompressed:
        return decompress(bytes, body, left);
      case Encoding::Ascii:
        return parseAscii(body);
    }
    return {};
  }

  // PCL's binary_compressed: two uint32 sizes, then LZF of every field's values one field after
  // another (all x, then all y, ...).
  core::Status decompress(const std::uint8_t* bytes, std::size_t body, std::size_t left) {
    std::uint32_t compressed = 0, uncompressed = 0;
    if (left < 8) return byteError(ErrorCode::Truncated, "the compressed body's two sizes are cut off", body);
    std::memcpy(&compressed, bytes + body, 4);
    std::memcpy(&uncompressed, bytes + body + 4, 4);
    if (compressed > left - 8) {
      return byteError(ErrorCode::Truncated,
                       "the compressed body is " + std::to_string(compressed) + " bytes, the file holds " +
                           std::to_string(left - 8) + " after its sizes",
                       body);
    }
    if (static_cast<double>(uncompressed) != static_cast<double>(m_h.points) * static_cast<double>(m_h.rowBytes)) {
      return byteError(ErrorCode::CountMismatch,
                       "the body decompresses to " + std::to_string(uncompressed) + " bytes, " +
                           std::to_string(m_h.points) + " points of " + std::to_string(m_h.rowBytes) + " bytes need " +
                           std::to_string(m_h.points * m_h.rowBytes),
                       body + 4);
    }
    // LZF cannot expand 2 bytes to more than 264: a bigger claim is a lie, refused before allocating.
    if (uncompressed / 132 > compressed + 1) {
      return byteError(ErrorCode::InvalidValue,
                       std::to_string(compressed) + " compressed bytes cannot hold " + std::to_string(uncompressed),
                       body);
    }
    m_buffer.resize(uncompressed);
    if (auto failed = lzfDecompress(bytes + body + 8, compressed, m_buffer.data(), m_buffer.size())) {
      return byteError(ErrorCode::Malformed, "the compressed body is corrupt: " + failed->message,
                       body + 8 + failed->inputOffset);
    }
    if (left - 8 - compressed > 0) {
      m_notes.push_back("ignored " + std::to_string(left - 8 - compressed) + " bytes after the compressed body");
    }
    for (std::size_t f = 0; f < m_h.fields.size(); ++f) {
      m_columns[f] = {m_buffer.data() + m_h.points * m_h.fields[f].offset, m_h.fields[f].bytes()};
    }
    return {};
  }

  // Ascii: each line's values stored as the binary row of their declared types (a float field
  // rounds as PCL's reader rounds it), then decoded as a binary body.
  core::Status parseAscii(std::size_t body) {
    std::size_t values = 0;
    for (const Field& f : m_h.fields) values += f.count;
    const std::size_t left = m_size - body;
    // Each value takes a character at least: a larger count is refused before anything is allocated
    // (the parse below names the line where a smaller lie runs out).
    if (static_cast<double>(m_h.points) * static_cast<double>(values) > static_cast<double>(left) + 1) {
      return core::makeLineError(ErrorCode::Truncated,
                                 "the header promises " + std::to_string(m_h.points) + " points of " +
                                     std::to_string(values) + " values, more than the " + std::to_string(left) +
                                     " bytes after it can hold",
                                 m_path, m_h.dataLine);
    }
    m_buffer.resize(m_h.points * m_h.rowBytes);
    std::uint64_t point = 0, lastLine = m_h.dataLine;
    const std::string_view text(m_data + body, left);
    auto status = forEachLine(text, [&](std::string_view line, std::uint64_t number) -> core::Status {
      const std::uint64_t fileLine = m_h.dataLine + number;
      const char* p = line.data();
      const char* end = line.data() + line.size();
      if (skipBlanks(p, end) == end) return {};
      lastLine = fileLine;
      if (point == m_h.points) {
        return core::makeLineError(ErrorCode::CountMismatch,
                                   "more points than the header's POINTS " + std::to_string(m_h.points), m_path,
                                   fileLine);
      }
      std::uint8_t* row = m_buffer.data() + point * m_h.rowBytes;
      for (const Field& f : m_h.fields) {
        for (std::uint32_t e = 0; e < f.count; ++e) {
          const char* next = parseValue(p, end, f, row + f.offset + std::size_t{e} * f.size);
          if (!next) {
            const std::string_view token = tokenAt(p, end);
            return core::makeLineError(ErrorCode::Malformed,
                                       token.empty() ? "the line ends before field '" + f.name + "'"
                                                     : "'" + std::string(token) + "' is not a value of field '" +
                                                           f.name + "' (TYPE " + std::string(1, f.type) + ", SIZE " +
                                                           std::to_string(f.size) + ")",
                                       m_path, fileLine);
          }
          p = next;
        }
      }
      if (skipBlanks(p, end) != end) {
        return core::makeLineError(ErrorCode::CountMismatch,
                                   "more values on the line than the " + std::to_string(values) + " the fields declare",
                                   m_path, fileLine);
      }
      ++point;
      return {};
    });
    if (!status) return status;
    if (point != m_h.points) {
      return core::makeLineError(
          ErrorCode::Truncated,
          "the file ends after " + std::to_string(point) + " of the header's " + std::to_string(m_h.points) + " points",
          m_path, lastLine);
    }
    if (m_buffer.empty()) return {};  // no point: nothing is read through the columns
    for (std::size_t f = 0; f < m_h.fields.size(); ++f)
      m_columns[f] = {m_buffer.data() + m_h.fields[f].offset, m_h.rowBytes};
    return {};
  }

  // One ascii value of field f into its bytes at `out`; nullptr when the text is not one.
  static const char* parseValue(const char* p, const char* end, const Field& f, std::uint8_t* out) {
    const auto store = [&](auto v) { std::memcpy(out, &v, sizeof v); };
    if (f.type == 'F') {
      if (f.size == 4) {
        float v;
        const char* next = parseNumber(p, end, v);
        if (next) store(v);
        return next;
      }
      double v;
      const char* next = parseNumber(p, end, v);
      if (next) store(v);
      return next;
    }
    const auto integral = [&]<typename T>(T*) -> const char* {
      T v;
      const char* next = parseNumber(p, end, v);
      if (next) store(v);
      return next;
    };
    const bool u = f.type == 'U';
    switch (f.size) {
      case 1:
        return u ? integral(static_cast<std::uint8_t*>(nullptr)) : integral(static_cast<std::int8_t*>(nullptr));
      case 2:
        return u ? integral(static_cast<std::uint16_t*>(nullptr)) : integral(static_cast<std::int16_t*>(nullptr));
      case 4:
        return u ? integral(static_cast<std::uint32_t*>(nullptr)) : integral(static_cast<std::int32_t*>(nullptr));
      default:
        return u ? integral(static_cast<std::uint64_t*>(nullptr)) : integral(static_cast<std::int64_t*>(nullptr));
    }
  }

  // Calls fn(pointIndex, outIndex) for every valid point among points [begin, end).
  template <typename Fn>
  void forValidIn(std::size_t begin, std::size_t end, Fn&& fn) const {
    for (std::size_t i = begin; i != end; ++i) {
      if (m_keep.empty()) {
        fn(i, i);
      } else if (m_keep[i] >= 0) {
        fn(i, static_cast<std::size_t>(m_keep[i]));
      }
    }
  }

  // Schedules field f's element e of every valid point, as double, into out (sized by the
  // caller, alive until runTasks): out only stores into its outIndex's slots.
  template <typename Out>
  void decodeInto(const Field& f, std::uint32_t e, Out out) {
    const Column c = m_columns[static_cast<std::size_t>(&f - m_h.fields.data())];
    const std::uint8_t* base = c.base + std::size_t{e} * f.size;
    m_tasks.emplace_back([this, &f, base, stride = c.stride, out](std::size_t begin, std::size_t end) {
      withLoader(f, [&](const auto& load) {
        forValidIn(begin, end, [&](std::size_t i, std::size_t o) { out(o, load(base + i * stride)); });
      });
    });
  }

  // Every scheduled field, block by block on both cores: a block's rows stay in the cache while
  // each field takes its values from them (one pass over the body, not one a field).
  void runTasks() {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_h.points, 8192), [&](const auto& r) {
      for (const auto& task : m_tasks) task(r.begin(), r.end());
    });
    m_tasks.clear();
  }

  core::Status decode(core::Dataset& dataset) {
    const Field* x = field("x");
    const Field* y = field("y");
    const Field* z = field("z");
    if (!x || !y || !z) {
      return core::makeLineError(ErrorCode::Malformed, "the fields lack x, y or z", m_path, m_h.dataLine);
    }
    for (const Field* f : {x, y, z}) {
      if (f->count != 1) {
        return core::makeLineError(
            ErrorCode::Malformed,
            "field '" + f->name + "' has COUNT " + std::to_string(f->count) + ", a coordinate needs 1", m_path,
            m_h.dataLine);
      }
    }
    core::PointCloud& cloud = dataset.cloud;
    const bool organized = m_h.organized();
    // An unorganized cloud is decoded as if every point were valid (most files have no NaN point),
    // then again without its NaN points if it has some: one pass over the body less.
    m_valid = organized ? findValid(*x, *y, *z) : m_h.points;
    struct Scheduled {
      bool normals;
      const Field *rgb, *intensity, *curvature;
    };
    const auto scheduleAll = [&]() {
      const std::size_t valid = m_valid;
      cloud.positions.resize(valid);
      cloud.origin = originOf(*x, *y, *z);
      core::Vec3f* positions = cloud.positions.data();
      const Eigen::Vector3d origin = cloud.origin;
      decodeInto(*x, 0, [=](std::size_t o, double v) { positions[o].x = static_cast<float>(v - origin.x()); });
      decodeInto(*y, 0, [=](std::size_t o, double v) { positions[o].y = static_cast<float>(v - origin.y()); });
      decodeInto(*z, 0, [=](std::size_t o, double v) { positions[o].z = static_cast<float>(v - origin.z()); });
      std::vector<const Field*> used = {x, y, z};
      const bool normals = scheduleNormals(cloud, used);
      const Field* rgb = scheduleColours(cloud, used);
      const Field* intensity = scheduleScalar(cloud.intensity, field("intensity"), used);
      const Field* curvature = scheduleScalar(cloud.curvature, field("curvature"), used);
      std::size_t extras = 0;
      for (const Field& f : m_h.fields) {
        if (std::find(used.begin(), used.end(), &f) == used.end() && f.name != "_") extras += f.count;
      }
      cloud.extraFields.reserve(cloud.extraFields.size() + extras);  // each field's values stay where they are
      for (const Field& f : m_h.fields) {
        if (std::find(used.begin(), used.end(), &f) != used.end() || f.name == "_") continue;
        for (std::uint32_t e = 0; e < f.count; ++e) {
          core::ExtraField& extra = cloud.extraFields.emplace_back();
          extra.name = f.count == 1 ? f.name : f.name + "_" + std::to_string(e);
          extra.sourceType = scalarTypeOf(f);
          extra.values.resize(valid);
          double* values = extra.values.data();
          decodeInto(f, e, [=](std::size_t o, double v) { values[o] = v; });
        }
      }
      return Scheduled{normals, rgb, intensity, curvature};
    };
    Scheduled scheduled = scheduleAll();
    runTasks();
    if (!organized && m_keep.empty() && !allFinite(cloud.positions)) {
      m_valid = findValid(*x, *y, *z);
      if (!m_keep.empty()) {  // NaN points, not positions beyond a float's range (checkOffsets names those)
        cloud = core::PointCloud{};
        scheduled = scheduleAll();
        runTasks();
      }
    }
    if (auto s = checkOffsets(cloud); !s) return s;
    if (scheduled.normals) finishNormals(cloud);
    if (scheduled.rgb) finishColours(cloud, *scheduled.rgb);
    if (scheduled.intensity) finishScalar(cloud.intensity, nullptr);
    if (scheduled.curvature) finishScalar(cloud.curvature, "curvature");
    if (organized) makeMap(dataset);
    const std::size_t dropped = m_h.points - m_valid;
    if (organized) {
      dataset.notes.push_back("organized " + std::to_string(m_h.width) + " x " + std::to_string(m_h.height) +
                              ": read as a panoramic map, " + std::to_string(dropped) + " NaN pixels invalid");
    } else if (dropped > 0) {
      dataset.notes.push_back("dropped " + std::to_string(dropped) +
                              " points with NaN coordinates (PCD's invalid points)");
    }
    dataset.notes.insert(dataset.notes.end(), m_notes.begin(), m_notes.end());
    dataset.sourceFormat = m_h.encoding == Encoding::Ascii    ? "pcd ascii"
                           : m_h.encoding == Encoding::Binary ? "pcd binary"
                                                              : "pcd binary_compressed";
    return {};
  }

  // Marks the points whose coordinates are all finite; returns how many. m_keep stays empty when
  // every point is.
  std::size_t findValid(const Field& x, const Field& y, const Field& z) {
    // One pass over x, y and z together: the common file has no NaN point and needs no m_keep.
    const auto finiteAt = [&](std::size_t i) {
      bool finite = true;
      for (const Field* f : {&x, &y, &z}) {
        if (f->type != 'F') continue;
        const Column c = m_columns[static_cast<std::size_t>(f - m_h.fields.data())];
        withLoader(*f, [&](const auto& load) { finite = finite && std::isfinite(load(c.base + i * c.stride)); });
      }
      return finite;
    };
    const std::size_t badCount = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, m_h.points, 8192), std::size_t{0},
        [&](const auto& r, std::size_t count) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) count += !finiteAt(i);
          return count;
        },
        std::plus<>());
    if (badCount == 0 && !m_h.organized()) return m_h.points;
    m_keep.resize(m_h.points);
    std::int32_t next = 0;
    for (std::size_t i = 0; i < m_h.points; ++i) m_keep[i] = finiteAt(i) ? next++ : core::kInvalidPoint;
    return static_cast<std::size_t>(next);
  }

  // Doubles far from zero get a whole-metre origin at the first valid point (see ply_reader.h).
  Eigen::Vector3d originOf(const Field& x, const Field& y, const Field& z) const {
    if (x.size < 8 && y.size < 8 && z.size < 8) return Eigen::Vector3d::Zero();
    std::optional<std::size_t> first;
    if (m_keep.empty() && m_h.points > 0) first = 0;
    for (std::size_t i = 0; i < m_keep.size() && !first; ++i) {
      if (m_keep[i] >= 0) first = i;
    }
    if (!first) return Eigen::Vector3d::Zero();
    double v[3];
    int k = 0;
    for (const Field* f : {&x, &y, &z}) {
      const Column c = m_columns[static_cast<std::size_t>(f - m_h.fields.data())];
      withLoader(*f, [&](const auto& load) { v[k] = load(c.base + *first * c.stride); });
      ++k;
    }
    return wholeMetreOrigin({v[0], v[1], v[2]});
  }

  static bool allFinite(const core::Array<core::Vec3f>& positions) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, positions.size(), 65536), true,
        [&](const auto& r, bool finite) {
          for (std::size_t i = r.begin(); i != r.end() && finite; ++i) {
            const core::Vec3f& p = positions[i];
            finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
          }
          return finite;
        },
        std::logical_and<>());
  }

  // A coordinate beyond a float's range from the origin: refused, named by its point.
  core::Status checkOffsets(const core::PointCloud& cloud) const {
    const auto it = std::find_if(cloud.positions.begin(), cloud.positions.end(), [](const core::Vec3f& p) {
      return !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z);
    });
    if (it == cloud.positions.end()) return {};
    const auto o = static_cast<std::size_t>(it - cloud.positions.begin());
    std::size_t point = o;
    if (!m_keep.empty())
      point = static_cast<std::size_t>(std::find(m_keep.begin(), m_keep.end(), static_cast<std::int32_t>(o)) -
                                       m_keep.begin());
    const std::string message =
        "point " + std::to_string(point) + "'s coordinates lie beyond a float's range from the others";
    if (m_h.encoding == Encoding::Binary)
      return byteError(ErrorCode::InvalidValue, message, m_h.bodyOffset + point * m_h.rowBytes);
    return core::makeError(ErrorCode::InvalidValue, message, m_path);
  }

  bool scheduleNormals(core::PointCloud& cloud, std::vector<const Field*>& used) {
    const Field* n[3] = {field("normal_x", "nx"), field("normal_y", "ny"), field("normal_z", "nz")};
    if (!n[0] || !n[1] || !n[2] || n[0]->count != 1 || n[1]->count != 1 || n[2]->count != 1) return false;
    used.insert(used.end(), {n[0], n[1], n[2]});
    cloud.normals.resize(cloud.pointCount());
    core::Vec3f* normals = cloud.normals.data();
    decodeInto(*n[0], 0, [=](std::size_t o, double v) { normals[o].x = static_cast<float>(v); });
    decodeInto(*n[1], 0, [=](std::size_t o, double v) { normals[o].y = static_cast<float>(v); });
    decodeInto(*n[2], 0, [=](std::size_t o, double v) { normals[o].z = static_cast<float>(v); });
    return true;
  }

  void finishNormals(core::PointCloud& cloud) {
    const auto finite = [](const core::Vec3f& v) {
      return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    const std::size_t bad = static_cast<std::size_t>(
        std::count_if(cloud.normals.begin(), cloud.normals.end(), [&](const core::Vec3f& v) { return !finite(v); }));
    if (bad > 0) {
      core::Array<core::Vec3f>().swap(cloud.normals);
      m_notes.push_back("the file's normals are not used: " + std::to_string(bad) +
                        " valid points have a NaN normal (they are estimated instead)");
    }
  }

  // Packed rgb/rgba straight into the colours; separate r, g, b fields into m_rgb first (their
  // scale is known only once every value is). Returns the red field in that second case.
  const Field* scheduleColours(core::PointCloud& cloud, std::vector<const Field*>& used) {
    const std::size_t n = cloud.pointCount();
    const Field* packed = field("rgb", "rgba");
    if (packed && packed->size == 4 && packed->count == 1) {
      used.push_back(packed);
      const bool withAlpha = m_h.find("rgba") >= 0 && m_h.find("rgb") < 0;
      cloud.colours.resize(n);
      if (withAlpha) cloud.alpha.resize(n);
      const Column c = m_columns[static_cast<std::size_t>(packed - m_h.fields.data())];
      core::Rgb8* colours = cloud.colours.data();
      std::uint8_t* alpha = withAlpha ? cloud.alpha.data() : nullptr;
      m_tasks.emplace_back([this, c, colours, alpha](std::size_t begin, std::size_t end) {
        forValidIn(begin, end, [&](std::size_t i, std::size_t o) {
          std::uint32_t bits;  // the 4 bytes as they are, whatever the TYPE says: PCL's packing
          std::memcpy(&bits, c.base + i * c.stride, 4);
          colours[o] = {static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                        static_cast<std::uint8_t>(bits)};
          if (alpha) alpha[o] = static_cast<std::uint8_t>(bits >> 24);
        });
      });
      return nullptr;
    }
    const Field* rgb[3] = {field("r", "red"), field("g", "green"), field("b", "blue")};
    if (!rgb[0] || !rgb[1] || !rgb[2] || rgb[0]->count != 1 || rgb[1]->count != 1 || rgb[2]->count != 1) return nullptr;
    used.insert(used.end(), {rgb[0], rgb[1], rgb[2]});
    for (int k = 0; k < 3; ++k) {
      m_rgb[k].resize(n);
      double* values = m_rgb[k].data();
      decodeInto(*rgb[k], 0, [=](std::size_t o, double v) { values[o] = std::isfinite(v) ? v : 0; });
    }
    return rgb[0];
  }

  void finishColours(core::PointCloud& cloud, const Field& red) {
    const std::size_t n = cloud.pointCount();
    double highest = 0;
    for (const auto& values : m_rgb) {
      if (n > 0) highest = std::max(highest, *std::max_element(values.begin(), values.end()));
    }
    // Floats within [0, 1] are fractions; values above 255 are 16-bit (LAS's convention, PDAL's
    // PCD): both scaled to 8 bits.
    const bool fractions = red.type == 'F' && highest <= 1.0;
    const double scale = fractions ? 255.0 : highest > 255 ? 255.0 / 65535.0 : 1.0;
    if (scale != 1.0)
      m_notes.push_back(fractions ? "colours in [0, 1] scaled to 0-255" : "16-bit colours scaled to 8 bits");
    cloud.colours.resize(n);
    const auto byte = [&](double v) {
      return static_cast<std::uint8_t>(std::clamp(std::round(v * scale), 0.0, 255.0));
    };
    for (std::size_t o = 0; o < n; ++o) cloud.colours[o] = {byte(m_rgb[0][o]), byte(m_rgb[1][o]), byte(m_rgb[2][o])};
  }

  // A single-valued float attribute; returns f when scheduled.
  const Field* scheduleScalar(core::Array<float>& out, const Field* f, std::vector<const Field*>& used) {
    if (!f || f->count != 1) return nullptr;
    used.push_back(f);
    out.resize(m_valid);
    float* values = out.data();
    decodeInto(*f, 0, [=](std::size_t o, double v) { values[o] = static_cast<float>(v); });
    return f;
  }

  // `mustBeFinite` names the attribute when NaN on a valid point drops it.
  void finishScalar(core::Array<float>& out, const char* mustBeFinite) {
    const auto bad =
        static_cast<std::size_t>(std::count_if(out.begin(), out.end(), [](float v) { return !std::isfinite(v); }));
    if (mustBeFinite && bad > 0) {
      core::Array<float>().swap(out);
      m_notes.push_back(std::string("the file's ") + mustBeFinite + " is not used: " + std::to_string(bad) +
                        " valid points have NaN");
    } else if (mustBeFinite && !out.empty() && std::all_of(out.begin(), out.end(), [](float v) { return v == 0; })) {
      // Open3D writes the field without computing it: a one-click would take every point as flat.
      core::Array<float>().swap(out);
      m_notes.push_back(std::string("the file's ") + mustBeFinite + " is 0 at every point (not computed): not used");
    }
  }

  // An organized cloud's grid: row r, column c is point r * WIDTH + c.
  void makeMap(core::Dataset& dataset) const {
    core::PointCloud& cloud = dataset.cloud;
    core::PanoramicMap map;
    map.name = m_path;
    map.rows = static_cast<std::uint32_t>(m_h.height);
    map.cols = static_cast<std::uint32_t>(m_h.width);
    const Eigen::Matrix3d rotation = m_h.viewRotation.toRotationMatrix();
    map.registration.topLeftCorner<3, 3>() = rotation;
    map.registration.topRightCorner<3, 1>() = m_h.viewTranslation;
    map.viewpoint = m_h.viewTranslation;
    map.axes = rotation.transpose();  // rows: the sensor's axes in the cloud's frame
    map.hasColour = cloud.hasColours();
    map.allocatePixels();
    const std::size_t n = cloud.pointCount();
    cloud.scanIndex.assign(n, 0);
    cloud.row.resize(n);
    cloud.col.resize(n);
    for (std::size_t pixel = 0; pixel < m_h.points; ++pixel) {
      const std::int32_t point = m_keep[pixel];
      map.pointIndex[pixel] = point;
      const auto at = static_cast<std::size_t>(point);
      const float intensity = point >= 0 && cloud.hasIntensity() ? cloud.intensity[at] : 0.0f;
      map.intensity[pixel] = intensity;
      map.colours[pixel] = point >= 0 && cloud.hasColours() ? cloud.colours[at] : core::Rgb8{0, 0, 0};
      if (point < 0) continue;
      cloud.row[at] = static_cast<std::uint32_t>(pixel / m_h.width);
      cloud.col[at] = static_cast<std::uint32_t>(pixel % m_h.width);
    }
    dataset.maps.push_back(std::move(map));
  }

  const char* m_data;
  std::size_t m_size;
  std::string m_path;
  Header m_h;
  std::vector<Column> m_columns;
  std::vector<std::uint8_t> m_buffer;  // the decompressed or parsed body
  std::vector<std::int32_t> m_keep;    // each point's index among the valid ones, or -1; empty: all
  std::vector<std::function<void(std::size_t, std::size_t)>> m_tasks;  // decodeInto's, until runTasks
  std::vector<double> m_rgb[3];  // separate colour fields, until their scale is known
  std::size_t m_valid = 0;
  std::vector<std::string> m_notes;
};

}  // namespace

core::Result<core::Dataset> readPcdBuffer(const char* data, std::size_t size, const std::string& name) {
  core::Dataset dataset;
  if (auto s = Reader(data, size, name).read(dataset); !s) return s.error();
  return dataset;
}

core::Result<core::Dataset> readPcd(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return readPcdBuffer(file.value().data(), file.value().size(), path);
}

}  // namespace pcan::io
