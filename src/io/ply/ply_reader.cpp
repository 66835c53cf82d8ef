// PLY reader: docs/formats.md, "PLY". The header is parsed by ply_header; this file reads bodies.
// Binary vertex rows of fixed size are decoded column by column over blocks of rows that stay in
// cache, one loop per property with the type known at compile time; ascii bodies are split into
// line chunks (io/common/text_scan.h) parsed by both cores straight into the final arrays.
#include "io/ply/ply_reader.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>

#include "io/common/mapped_file.h"
#include "io/common/parallel_lines.h"
#include "io/common/text_scan.h"
#include "io/ply/ply_header.h"
#include "io/ply/ply_vertex_layout.h"

namespace pcan::io {

using core::ErrorCode;
using core::ScalarType;
using ply::Column;
using ply::Slot;

namespace {

// ---- scalar decoding ---------------------------------------------------------------------------

template <typename T, bool Swap>
inline T loadScalar(const char* p) {
  T v;
  if constexpr (Swap && sizeof(T) > 1) {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U bits;
    std::memcpy(&bits, p, sizeof bits);
    if constexpr (sizeof(T) == 2) bits = __builtin_bswap16(bits);
    if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
    if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
    std::memcpy(&v, &bits, sizeof v);
  } else {
    std::memcpy(&v, p, sizeof v);
  }
  return v;
}

// Calls fn(T{}) with T the C++ type of a PLY scalar type.
template <typename Fn>
inline void visitType(ScalarType type, Fn&& fn) {
  switch (type) {
    case ScalarType::Int8:
      fn(std::int8_t{});
      break;
    case ScalarType::UInt8:
      fn(std::uint8_t{});
      break;
    case ScalarType::Int16:
      fn(std::int16_t{});
      break;
    case ScalarType::UInt16:
      fn(std::uint16_t{});
      break;
    case ScalarType::Int32:
      fn(std::int32_t{});
      break;
    case ScalarType::UInt32:
      fn(std::uint32_t{});
      break;
    case ScalarType::Float32:
      fn(float{});
      break;
    case ScalarType::Float64:
      fn(double{});
      break;
  }
}

// ---- storing one value in its slot ------------------------------------------------------------

struct VertexTarget {
  core::PointCloud& cloud;
  Eigen::Vector3d origin;

  template <typename T>
  void store(const Column& c, std::size_t i, T v) const {
    switch (c.slot) {
      case Slot::X:
        cloud.positions[i].x = static_cast<float>(static_cast<double>(v) - origin.x());
        break;
      case Slot::Y:
        cloud.positions[i].y = static_cast<float>(static_cast<double>(v) - origin.y());
        break;
      case Slot::Z:
        cloud.positions[i].z = static_cast<float>(static_cast<double>(v) - origin.z());
        break;
      case Slot::NormalX:
        cloud.normals[i].x = static_cast<float>(v);
        break;
      case Slot::NormalY:
        cloud.normals[i].y = static_cast<float>(v);
        break;
      case Slot::NormalZ:
        cloud.normals[i].z = static_cast<float>(v);
        break;
      case Slot::Red:
        cloud.colours[i].r = ply::toColourByte(v);
        break;
      case Slot::Green:
        cloud.colours[i].g = ply::toColourByte(v);
        break;
      case Slot::Blue:
        cloud.colours[i].b = ply::toColourByte(v);
        break;
      case Slot::Alpha:
        cloud.alpha[i] = ply::toColourByte(v);
        break;
      case Slot::Intensity:
        cloud.intensity[i] = static_cast<float>(v);
        break;
      case Slot::Curvature:
        cloud.curvature[i] = static_cast<float>(v);
        break;
      case Slot::Extra:
        cloud.extraFields[static_cast<std::size_t>(c.extraIndex)].values[i] = static_cast<double>(v);
        break;
      case Slot::Skip:
        break;
    }
  }

  // The same for `count` rows of a fixed-size binary block: one tight loop per column.
  template <typename T, bool Swap>
  void storeColumn(const Column& c, const char* rows, std::size_t stride, std::size_t first, std::size_t count) const {
    const char* p = rows + c.byteOffset;
    auto fill = [&](auto* dst, std::size_t dstStride, auto convert) {
      for (std::size_t k = 0; k < count; ++k) dst[k * dstStride] = convert(loadScalar<T, Swap>(p + k * stride));
    };
    auto coord = [](double o) { return [o](T v) { return static_cast<float>(static_cast<double>(v) - o); }; };
    auto toFloat = [](T v) { return static_cast<float>(v); };
    auto toByte = [](T v) { return ply::toColourByte(v); };
    switch (c.slot) {
      case Slot::X:
        fill(&cloud.positions[first].x, 3, coord(origin.x()));
        break;
      case Slot::Y:
        fill(&cloud.positions[first].y, 3, coord(origin.y()));
        break;
      case Slot::Z:
        fill(&cloud.positions[first].z, 3, coord(origin.z()));
        break;
      case Slot::NormalX:
        fill(&cloud.normals[first].x, 3, toFloat);
        break;
      case Slot::NormalY:
        fill(&cloud.normals[first].y, 3, toFloat);
        break;
      case Slot::NormalZ:
        fill(&cloud.normals[first].z, 3, toFloat);
        break;
      case Slot::Red:
        fill(&cloud.colours[first].r, 3, toByte);
        break;
      case Slot::Green:
        fill(&cloud.colours[first].g, 3, toByte);
        break;
      case Slot::Blue:
        fill(&cloud.colours[first].b, 3, toByte);
        break;
      case Slot::Alpha:
        fill(&cloud.alpha[first], 1, toByte);
        break;
      case Slot::Intensity:
        fill(&cloud.intensity[first], 1, toFloat);
        break;
      case Slot::Curvature:
        fill(&cloud.curvature[first], 1, toFloat);
        break;
      case Slot::Extra:
        fill(&cloud.extraFields[static_cast<std::size_t>(c.extraIndex)].values[first], 1,
             [](T v) { return static_cast<double>(v); });
        break;
      case Slot::Skip:
        break;
    }
  }
};

// Rounds the first point to whole metres when coordinates need an origin (see header comment).
Eigen::Vector3d originFrom(double x, double y, double z) {
  auto r = [](double v) { return std::isfinite(v) ? std::round(v) : 0.0; };
  return {r(x), r(y), r(z)};
}

bool farFromZero(double x, double y, double z) {
  constexpr double kFar = 1000.0;  // beyond this a float offset from zero loses sub-0.1 mm precision
  return std::abs(x) > kFar || std::abs(y) > kFar || std::abs(z) > kFar;
}

// First error seen by any parallel chunk; the earliest chunk wins so messages are deterministic.
struct ChunkError {
  std::size_t chunk = std::numeric_limits<std::size_t>::max();
  core::Error error;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string path, const PlyReadOptions& options)
      : m_data(data), m_size(size), m_path(std::move(path)), m_options(options) {}
  // The input is this mapping: the binary vertex rows are given back as they are decoded.
  Reader(const MappedFile& file, const PlyReadOptions& options)
      : Reader(file.data(), file.size(), file.path(), options) {
    m_file = &file;
  }

  // Fills `dataset`, which arrives empty (its arrays may keep capacity from an earlier load).
  core::Status read(core::Dataset& dataset);

 private:
  core::Error byteError(ErrorCode code, std::string msg, std::size_t offset) const {
    return core::makeByteError(code, std::move(msg), m_path, offset);
  }
  core::Error lineError(ErrorCode code, std::string msg, const char* at) const {
    return core::makeLineError(code, std::move(msg), m_path, lineNumberAt(m_data, at));
  }

  // Walks the rows of a binary element and returns the offset after it; records where each row
  // starts in rowStarts when given (rows with lists vary in size).
  core::Result<std::size_t> skipBinaryElement(const ply::Element& e, std::size_t pos, bool swap,
                                              std::vector<std::size_t>* rowStarts = nullptr) const;
  core::Status readBinaryVerticesWithLists(const ply::Element& e, const ply::VertexLayout& layout, std::size_t& pos,
                                           bool swap, core::PointCloud& cloud);
  core::Status readBinaryVertices(const ply::Element& e, ply::VertexLayout& layout, std::size_t pos, bool swap,
                                  core::PointCloud& cloud);
  core::Status readAsciiBody(const ply::Header& header, int vertexIndex, const ply::VertexLayout* layout,
                             core::PointCloud& cloud);
  core::Status parseAsciiVertex(const ply::VertexLayout& layout, const VertexTarget& target, std::size_t i,
                                const char* p, const char* end) const;
  core::Status checkFinite(core::PointCloud& cloud, std::vector<std::string>& notes,
                           const std::function<core::Error(std::size_t)>& locate);

  const char* m_data;
  std::size_t m_size;
  const MappedFile* m_file = nullptr;
  std::string m_path;
  PlyReadOptions m_options;
  Eigen::Vector3d m_origin = Eigen::Vector3d::Zero();
  std::size_t m_vertexBodyOffset = 0;  // binary: first byte of vertex rows
  std::size_t m_vertexStride = 0;
  std::vector<std::size_t> m_vertexRowStarts;  // binary vertex rows with lists
  bool m_mayHoldNonFinite = true;              // cleared by a binary pass that checked every block
  std::vector<LineChunk> m_lineChunks;         // ascii
  std::uint64_t m_vertexFirstLine = 0;         // ascii: ordinal of the first vertex line
};

// ---- binary ----------------------------------------------------------------------------------

// Three adjacent properties that fill one packed triple as they are (float x y z with a zero origin,
// float nx ny nz, uchar red green blue, all native byte order): one 12- or 3-byte copy per row
// instead of three converting loads. This is the layout almost every PLY writer emits.
struct TripleGroup {
  std::size_t byteOffset;
  char* destination;  // first element of the target array
  std::size_t bytes;  // 12 or 3
};

std::vector<TripleGroup> findTripleGroups(ply::VertexLayout& layout, bool swap, core::PointCloud& cloud) {
  std::vector<TripleGroup> groups;
  if (swap) return groups;
  auto& cols = layout.columns;
  for (std::size_t k = 0; k + 2 < cols.size(); ++k) {
    const Slot s = cols[k].slot;
    const bool adjacent = cols[k + 1].byteOffset == cols[k].byteOffset + core::scalarSize(cols[k].type) &&
                          cols[k + 2].byteOffset == cols[k + 1].byteOffset + core::scalarSize(cols[k + 1].type);
    auto same = [&](Slot a, Slot b, Slot c, core::ScalarType t) {
      return cols[k].slot == a && cols[k + 1].slot == b && cols[k + 2].slot == c && cols[k].type == t &&
             cols[k + 1].type == t && cols[k + 2].type == t;
    };
    char* dst = nullptr;
    std::size_t bytes = 0;
    if (same(Slot::X, Slot::Y, Slot::Z, core::ScalarType::Float32) && !layout.coordinatesNeedOrigin) {
      dst = reinterpret_cast<char*>(cloud.positions.data());
      bytes = 12;
    } else if (same(Slot::NormalX, Slot::NormalY, Slot::NormalZ, core::ScalarType::Float32)) {
      dst = reinterpret_cast<char*>(cloud.normals.data());
      bytes = 12;
    } else if (same(Slot::Red, Slot::Green, Slot::Blue, core::ScalarType::UInt8)) {
      dst = reinterpret_cast<char*>(cloud.colours.data());
      bytes = 3;
    }
    if (!dst || !adjacent || s == Slot::Skip) continue;
    groups.push_back({cols[k].byteOffset, dst, bytes});
    for (std::size_t j = k; j < k + 3; ++j) cols[j].isCopiedAsGroup = true;
    k += 2;
  }
  return groups;
}

void copyTriples(const TripleGroup& g, const char* rows, std::size_t stride, std::size_t first, std::size_t count) {
  const char* src = rows + g.byteOffset;
  char* dst = g.destination + first * g.bytes;
  if (g.bytes == 12) {
    for (std::size_t k = 0; k < count; ++k) std::memcpy(dst + k * 12, src + k * stride, 12);
  } else {
    for (std::size_t k = 0; k < count; ++k) std::memcpy(dst + k * 3, src + k * stride, 3);
  }
}

core::Result<std::size_t> Reader::skipBinaryElement(const ply::Element& e, std::size_t pos, bool swap,
                                                    std::vector<std::size_t>* rowStarts) const {
  if (e.properties.empty() || e.count == 0) return pos;
  if (!e.hasLists() && !rowStarts) {
    const std::size_t row = e.fixedRowBytes();
    const std::size_t left = m_size - pos;
    if (e.count > left / row) {
      return byteError(ErrorCode::Truncated,
                       "element '" + e.name + "' declares " + std::to_string(e.count) + " rows of " +
                           std::to_string(row) + " bytes but only " + std::to_string(left) + " bytes remain",
                       pos);
    }
    return pos + static_cast<std::size_t>(e.count) * row;
  }
  if (rowStarts) {
    // Every row takes at least its scalars and list counts: a lying count fails before reserving.
    std::size_t minRow = 0;
    for (const auto& prop : e.properties) minRow += core::scalarSize(prop.isList ? prop.listCountType : prop.type);
    if (e.count > (m_size - pos) / minRow) {
      return byteError(ErrorCode::Truncated,
                       "element '" + e.name + "' declares " + std::to_string(e.count) + " rows of at least " +
                           std::to_string(minRow) + " bytes but only " + std::to_string(m_size - pos) + " bytes remain",
                       pos);
    }
    rowStarts->reserve(static_cast<std::size_t>(e.count));
  }
  for (std::uint64_t r = 0; r < e.count; ++r) {
    if (rowStarts) rowStarts->push_back(pos);
    for (const auto& prop : e.properties) {
      if (!prop.isList) {
        pos += core::scalarSize(prop.type);
        if (pos > m_size) break;
        continue;
      }
      const std::size_t cs = core::scalarSize(prop.listCountType);
      if (pos + cs > m_size) {
        pos = m_size + 1;
        break;
      }
      std::int64_t n = 0;
      visitType(prop.listCountType, [&](auto tag) {
        using T = decltype(tag);
        n = static_cast<std::int64_t>(swap ? loadScalar<T, true>(m_data + pos) : loadScalar<T, false>(m_data + pos));
      });
      if (n < 0) {
        return byteError(
            ErrorCode::InvalidValue,
            "element '" + e.name + "' row " + std::to_string(r) + " has a negative list length " + std::to_string(n),
            pos);
      }
      pos += cs;
      const std::size_t item = core::scalarSize(prop.type);
      if (static_cast<std::uint64_t>(n) > (m_size - pos) / item) {
        pos = m_size + 1;
        break;
      }
      pos += static_cast<std::size_t>(n) * item;
    }
    if (pos > m_size) {
      return byteError(ErrorCode::Truncated,
                       "file ends inside row " + std::to_string(r) + " of element '" + e.name + "' (declared " +
                           std::to_string(e.count) + " rows)",
                       m_size);
    }
  }
  return pos;
}

core::Status Reader::readBinaryVertices(const ply::Element& e, ply::VertexLayout& layout, std::size_t pos, bool swap,
                                        core::PointCloud& cloud) {
  const std::size_t stride = e.fixedRowBytes();
  const std::size_t left = m_size - pos;
  if (e.count > left / stride) {
    return byteError(ErrorCode::Truncated,
                     "element 'vertex' declares " + std::to_string(e.count) + " rows of " + std::to_string(stride) +
                         " bytes (" + std::to_string(e.count * stride) + ") but only " + std::to_string(left) +
                         " bytes remain",
                     pos);
  }
  const auto count = static_cast<std::size_t>(e.count);
  m_vertexBodyOffset = pos;
  m_vertexStride = stride;
  const char* rows = m_data + pos;
  if (layout.coordinatesNeedOrigin && count > 0) {
    double xyz[3] = {0, 0, 0};
    int axis = 0;
    for (const auto& c : layout.columns) {
      if (c.slot != Slot::X && c.slot != Slot::Y && c.slot != Slot::Z) continue;
      axis = c.slot == Slot::X ? 0 : (c.slot == Slot::Y ? 1 : 2);
      visitType(c.type, [&](auto tag) {
        using T = decltype(tag);
        xyz[axis] = static_cast<double>(swap ? loadScalar<T, true>(rows + c.byteOffset)
                                             : loadScalar<T, false>(rows + c.byteOffset));
      });
    }
    m_origin = originFrom(xyz[0], xyz[1], xyz[2]);
  }
  ply::allocateVertexArrays(layout, cloud, count);
  const VertexTarget target{cloud, m_origin};
  const auto groups = findTripleGroups(layout, swap, cloud);
  std::atomic<bool> sawNonFinite{false};

  constexpr std::size_t kBlock = 8192;  // rows per block: a few hundred KiB, stays in L2
  const std::size_t blocks = (count + kBlock - 1) / kBlock;
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  const auto decodeBlock = [&](std::size_t b) {
    const std::size_t first = b * kBlock;
    const std::size_t n = std::min(kBlock, count - first);
    for (const auto& group : groups) copyTriples(group, rows + first * stride, stride, first, n);
    for (const auto& c : layout.columns) {
      if (c.slot == Slot::Skip || c.isCopiedAsGroup) continue;
      visitType(c.type, [&](auto tag) {
        using T = decltype(tag);
        if (swap) {
          target.storeColumn<T, true>(c, rows + first * stride, stride, first, n);
        } else {
          target.storeColumn<T, false>(c, rows + first * stride, stride, first, n);
        }
      });
    }
    // Check the block's coordinates while they are in cache; the slow path locates or drops them.
    for (std::size_t i = first; i < first + n; ++i) {
      const core::Vec3f& p = cloud.positions[i];
      if (!std::isfinite(p.x + p.y + p.z)) sawNonFinite.store(true, std::memory_order_relaxed);
    }
    const std::size_t finished = done.fetch_add(1) + 1;
    if (m_options.progress && (finished % 64 == 0 || finished == blocks)) {
      core::reportProgress(m_options.progress, static_cast<double>(finished) / static_cast<double>(blocks),
                           "reading vertices");
      if (core::cancelRequested(m_options.progress)) cancelled = true;
    }
  };
  // A large file's rows are mapped and given back a stretch of blocks at a time (MappedFile): a
  // giveBack a block cost a fifth of the load in the other core's TLB flushes.
  const std::size_t kBlocksPerStretch = m_file && m_file->isPaged() ? 32 : 1;
  const std::size_t stretches = (blocks + kBlocksPerStretch - 1) / kBlocksPerStretch;
  const std::size_t rowsAt = static_cast<std::size_t>(rows - m_data);
  tbb::parallel_for(std::size_t{0}, stretches, [&](std::size_t stretch) {
    const std::size_t firstBlock = stretch * kBlocksPerStretch;
    const std::size_t endBlock = std::min(blocks, firstBlock + kBlocksPerStretch);
    const std::size_t firstRow = firstBlock * kBlock, endRow = std::min(count, endBlock * kBlock);
    if (m_file) m_file->populate(rowsAt + firstRow * stride, (endRow - firstRow) * stride);
    for (std::size_t b = firstBlock; b < endBlock && !cancelled.load(std::memory_order_relaxed); ++b) {
      decodeBlock(b);
    }
    if (m_file) m_file->giveBack(rowsAt + firstRow * stride, (endRow - firstRow) * stride);
  });
  if (cancelled) return core::makeError(ErrorCode::Cancelled, "cancelled", m_path);
  m_mayHoldNonFinite = sawNonFinite.load();
  return {};
}

core::Status Reader::readBinaryVerticesWithLists(const ply::Element& e, const ply::VertexLayout& layout,
                                                 std::size_t& pos, bool swap, core::PointCloud& cloud) {
  std::vector<std::size_t> rowStarts;
  auto end = skipBinaryElement(e, pos, swap, &rowStarts);
  if (!end) return end.error();
  m_vertexBodyOffset = pos;
  m_vertexRowStarts = rowStarts;
  pos = end.value();
  const auto count = static_cast<std::size_t>(e.count);
  // Decodes row r; with `sink` null it only returns the row's coordinates (for the origin).
  auto decodeRow = [&](std::size_t r, const VertexTarget* sink) {
    double xyz[3] = {0, 0, 0};
    const char* p = m_data + rowStarts[r];
    for (const auto& c : layout.columns) {
      if (c.isList) {
        std::uint64_t n = 0;
        visitType(c.listCountType, [&](auto tag) {
          using T = decltype(tag);
          n = static_cast<std::uint64_t>(swap ? loadScalar<T, true>(p) : loadScalar<T, false>(p));
        });
        p += core::scalarSize(c.listCountType) + n * core::scalarSize(c.type);
        continue;
      }
      visitType(c.type, [&](auto tag) {
        using T = decltype(tag);
        const T v = swap ? loadScalar<T, true>(p) : loadScalar<T, false>(p);
        if (sink) sink->store(c, r, v);
        if (c.slot == Slot::X) xyz[0] = static_cast<double>(v);
        if (c.slot == Slot::Y) xyz[1] = static_cast<double>(v);
        if (c.slot == Slot::Z) xyz[2] = static_cast<double>(v);
      });
      p += core::scalarSize(c.type);
    }
    return Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  };
  if (layout.coordinatesNeedOrigin && count > 0) {
    const Eigen::Vector3d first = decodeRow(0, nullptr);
    m_origin = originFrom(first.x(), first.y(), first.z());
  }
  ply::allocateVertexArrays(layout, cloud, count);
  const VertexTarget target{cloud, m_origin};
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t r) { decodeRow(r, &target); });
  return {};
}

// ---- ascii -----------------------------------------------------------------------------------

template <typename T>
const char* parseAs(const char* p, const char* end, double& out) {
  if constexpr (std::is_floating_point_v<T>) {
    T v;
    p = parseNumber(p, end, v);
    out = static_cast<double>(v);
    return p;
  } else {
    using Wide = std::conditional_t<std::is_signed_v<T>, std::int64_t, std::uint64_t>;
    Wide v;
    p = parseNumber(p, end, v);
    if (!p || v < static_cast<Wide>(std::numeric_limits<T>::min()) ||
        v > static_cast<Wide>(std::numeric_limits<T>::max())) {
      return nullptr;
    }
    out = static_cast<double>(v);
    return p;
  }
}

core::Status Reader::parseAsciiVertex(const ply::VertexLayout& layout, const VertexTarget& target, std::size_t i,
                                      const char* p, const char* end) const {
  std::size_t valueIndex = 0;
  for (const auto& c : layout.columns) {
    if (c.isList) {
      std::uint64_t n = 0;
      const char* q = parseNumber(p, end, n);
      if (!q)
        return lineError(ErrorCode::Malformed, "expected a list length, found '" + std::string(tokenAt(p, end)) + "'",
                         p);
      p = q;
      for (std::uint64_t k = 0; k < n; ++k) {
        double ignored;
        q = nullptr;
        visitType(c.type, [&](auto tag) { q = parseAs<decltype(tag)>(p, end, ignored); });
        if (!q) return lineError(ErrorCode::Malformed, "list of " + std::to_string(n) + " values ends early", p);
        p = q;
      }
      ++valueIndex;
      continue;
    }
    double v = 0;
    const char* q = nullptr;
    const bool isCoordinate = c.slot == Slot::X || c.slot == Slot::Y || c.slot == Slot::Z;
    if (isCoordinate) {
      q = parseNumber(p, end, v);  // text may hold more digits than its declared float
    } else {
      visitType(c.type, [&](auto tag) { q = parseAs<decltype(tag)>(p, end, v); });
    }
    if (!q) {
      const auto token = tokenAt(p, end);
      return lineError(token.empty() ? ErrorCode::CountMismatch : ErrorCode::Malformed,
                       token.empty() ? "vertex line has " + std::to_string(valueIndex) + " values, expected " +
                                           std::to_string(layout.columns.size())
                                     : "property '" + c.name + "' value '" + std::string(token) + "' is not a valid " +
                                           std::string(core::plyTypeName(c.type)),
                       p);
    }
    p = q;
    if (isCoordinate) {
      target.store(c, i, v);
    } else {
      // Back to the declared type, so a uchar colour is not taken for a float in [0,1].
      visitType(c.type, [&](auto tag) { target.store(c, i, static_cast<decltype(tag)>(v)); });
    }
    ++valueIndex;
  }
  if (skipBlanks(p, end) != end) {
    return lineError(ErrorCode::CountMismatch,
                     "vertex line has more than the " + std::to_string(layout.columns.size()) + " declared values", p);
  }
  return {};
}

core::Status Reader::readAsciiBody(const ply::Header& header, int vertexIndex, const ply::VertexLayout* layout,
                                   core::PointCloud& cloud) {
  const char* body = m_data + header.bodyOffset;
  m_lineChunks = indexLines(body, m_data + m_size, 256);
  const std::uint64_t totalLines =
      m_lineChunks.empty() ? 0 : m_lineChunks.back().firstLine + m_lineChunks.back().lineCount;
  std::uint64_t declared = 0;
  for (const auto& e : header.elements) declared += e.count;
  if (declared != totalLines) {
    // Point at the element where the body runs out (or the first extra line).
    std::uint64_t line = 0;
    for (const auto& e : header.elements) {
      if (line + e.count > totalLines) {
        return core::makeLineError(ErrorCode::Truncated,
                                   "element '" + e.name + "' declares " + std::to_string(e.count) +
                                       " lines but the file ends after " + std::to_string(totalLines - line),
                                   m_path, lineNumberAt(m_data, m_data + m_size));
      }
      line += e.count;
    }
    return lineError(ErrorCode::CountMismatch,
                     "the header declares " + std::to_string(declared) + " body lines but the file holds " +
                         std::to_string(totalLines) + "; this line is the first one too many",
                     findLine(m_lineChunks, declared));
  }
  if (vertexIndex < 0 || !layout) return {};
  std::uint64_t first = 0;
  for (int k = 0; k < vertexIndex; ++k) first += header.elements[static_cast<std::size_t>(k)].count;
  const auto count = static_cast<std::size_t>(header.elements[static_cast<std::size_t>(vertexIndex)].count);
  m_vertexFirstLine = first;
  if (count == 0) {
    ply::allocateVertexArrays(*layout, cloud, 0);
    return {};
  }

  // Origin from the first vertex, read alone before the parallel pass (errors are left to it).
  {
    const char* p = findLine(m_lineChunks, first);
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(m_data + m_size - p));
    const char* lineEnd = nl ? static_cast<const char*>(nl) : m_data + m_size;
    double xyz[3] = {0, 0, 0};
    for (const auto& c : layout->columns) {
      double v = 0;
      if (c.isList) {
        std::uint64_t n = 0;
        p = p ? parseNumber(p, lineEnd, n) : nullptr;
        for (std::uint64_t k = 0; p && k < n; ++k) p = parseNumber(p, lineEnd, v);
      } else {
        p = parseNumber(p, lineEnd, v);
        if (c.slot == Slot::X) xyz[0] = v;
        if (c.slot == Slot::Y) xyz[1] = v;
        if (c.slot == Slot::Z) xyz[2] = v;
      }
      if (!p) break;
    }
    if (layout->coordinatesNeedOrigin || farFromZero(xyz[0], xyz[1], xyz[2])) {
      m_origin = originFrom(xyz[0], xyz[1], xyz[2]);
    }
  }

  ply::allocateVertexArrays(*layout, cloud, count);
  const VertexTarget target{cloud, m_origin};
  return parseLinesInParallel(m_lineChunks, first, first + count, m_options.progress, "parsing vertices", m_path,
                              [&](std::uint64_t ordinal, const char* b, const char* e) {
                                return parseAsciiVertex(*layout, target, static_cast<std::size_t>(ordinal - first), b,
                                                        e);
                              });
}

// ---- common ----------------------------------------------------------------------------------

core::Status Reader::checkFinite(core::PointCloud& cloud, std::vector<std::string>& notes,
                                 const std::function<core::Error(std::size_t)>& locate) {
  const std::size_t n = cloud.pointCount();
  std::vector<std::uint8_t> bad;
  std::size_t badCount = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud.positions[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) continue;
    if (!m_options.dropNonFinite) return locate(i);
    if (bad.empty()) bad.assign(n, 0);
    bad[i] = 1;
    ++badCount;
  }
  if (badCount > 0) {
    cloud.removePoints(bad);
    notes.push_back("dropped " + std::to_string(badCount) + " points with non-finite coordinates");
  }
  return {};
}

core::Status Reader::read(core::Dataset& dataset) {
  auto header = ply::parseHeader(m_data, m_size, m_path);
  if (!header) return header.error();
  const ply::Header& h = header.value();
  dataset.notes.insert(dataset.notes.end(), h.notes.begin(), h.notes.end());
  const int vertexIndex = h.findElement("vertex");
  std::optional<ply::VertexLayout> layout;
  if (vertexIndex >= 0) {
    auto mapped = ply::mapVertexProperties(h.elements[static_cast<std::size_t>(vertexIndex)], dataset.cloud, m_path);
    if (!mapped) return mapped.error();
    layout = std::move(mapped.value());
  } else {
    dataset.notes.push_back("no 'vertex' element: the cloud is empty");
  }

  if (h.encoding == ply::Encoding::Ascii) {
    if (auto s = readAsciiBody(h, vertexIndex, layout ? &*layout : nullptr, dataset.cloud); !s) return s.error();
  } else {
    const bool swap = (h.encoding == ply::Encoding::BinaryBigEndian) == (std::endian::native == std::endian::little);
    std::size_t pos = h.bodyOffset;
    for (std::size_t k = 0; k < h.elements.size(); ++k) {
      const auto& e = h.elements[k];
      if (static_cast<int>(k) == vertexIndex && !e.hasLists()) {
        if (auto s = readBinaryVertices(e, *layout, pos, swap, dataset.cloud); !s) return s.error();
        pos += static_cast<std::size_t>(e.count) * e.fixedRowBytes();
        continue;
      }
      if (static_cast<int>(k) == vertexIndex) {
        if (auto s = readBinaryVerticesWithLists(e, *layout, pos, swap, dataset.cloud); !s) return s.error();
        continue;
      }
      auto next = skipBinaryElement(e, pos, swap);
      if (!next) return next.error();
      pos = next.value();
    }
    if (pos != m_size) {
      return byteError(ErrorCode::CountMismatch,
                       std::to_string(m_size - pos) + " bytes follow the last element the header declares", pos);
    }
  }
  dataset.cloud.origin = m_origin;
  dataset.sourceFormat =
      h.encoding == ply::Encoding::Ascii
          ? "ply ascii"
          : (h.encoding == ply::Encoding::BinaryLittleEndian ? "ply binary_little_endian" : "ply binary_big_endian");

  const bool binary = h.encoding != ply::Encoding::Ascii;
  auto locate = [&](std::size_t i) {
    if (binary) {
      const std::size_t at = m_vertexRowStarts.empty() ? m_vertexBodyOffset + i * m_vertexStride : m_vertexRowStarts[i];
      return byteError(
          ErrorCode::InvalidValue,
          "vertex " + std::to_string(i) + " has a non-finite coordinate (use --drop-invalid to drop such points)", at);
    }
    return lineError(ErrorCode::InvalidValue,
                     "vertex " + std::to_string(i) +
                         " has a non-finite or out-of-range coordinate (use --drop-invalid to drop such points)",
                     findLine(m_lineChunks, m_vertexFirstLine + i));
  };
  if (m_mayHoldNonFinite) {
    if (auto s = checkFinite(dataset.cloud, dataset.notes, locate); !s) return s.error();
  }
  for (std::size_t k = 0; k < h.elements.size(); ++k) {
    if (static_cast<int>(k) != vertexIndex && h.elements[k].count > 0) {
      dataset.notes.push_back("skipped element '" + h.elements[k].name + "' (" + std::to_string(h.elements[k].count) +
                              " rows)");
    }
  }
  if (layout) {
    for (std::size_t c = 0; c < layout->columns.size(); ++c) {
      if (layout->columns[c].isList) {
        dataset.notes.push_back("skipped vertex list property '" +
                                h.elements[static_cast<std::size_t>(vertexIndex)].properties[c].name + "'");
      }
    }
  }
  return {};
}

}  // namespace

core::Result<core::Dataset> readPlyBuffer(const char* data, std::size_t size, const std::string& name,
                                          const PlyReadOptions& options) {
  core::Dataset dataset;
  if (auto s = Reader(data, size, name, options).read(dataset); !s) return s.error();
  return dataset;
}

core::Result<core::Dataset> readPly(const std::string& path, const PlyReadOptions& options) {
  core::Dataset dataset;
  if (auto s = readPlyInto(path, dataset, options); !s) return s.error();
  return dataset;
}

core::Status readPlyInto(const std::string& path, core::Dataset& dataset, const PlyReadOptions& options) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  dataset.clearKeepingCapacity();
  auto s = Reader(file.value(), options).read(dataset);
  if (!s) dataset.clearKeepingCapacity();
  return s;
}

}  // namespace pcan::io
