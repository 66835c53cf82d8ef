#include "io/las/las_reader.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "io/common/mapped_file.h"
#include "io/common/whole_metre_origin.h"

namespace pcan::io {

namespace {

using core::ErrorCode;

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

constexpr std::size_t kLegacyHeaderBytes = 227, kHeader14Bytes = 375, kVlrHeaderBytes = 54, kDescriptorBytes = 192;
// Each format's own bytes, before any extra bytes.
constexpr std::array<std::uint16_t, 11> kFormatBytes = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

struct Header {
  std::uint8_t major = 0, minor = 0;
  std::uint16_t headerBytes = 0;
  std::uint32_t pointOffset = 0, vlrCount = 0;
  std::uint8_t format = 0;
  std::uint16_t recordBytes = 0;
  std::uint64_t points = 0;
  double scale[3] = {1, 1, 1}, offset[3] = {0, 0, 0}, max[3] = {0, 0, 0}, min[3] = {0, 0, 0};
  std::uint32_t evlrCount = 0;
};

// One extra-bytes field (the 1.4 descriptor), or one element of a deprecated 2- or 3-array.
struct ExtraBytes {
  std::string name;
  std::uint8_t type = 0;  // 1..10: uchar, char, ushort, short, ulong, long, ulonglong, longlong, float, double
  std::size_t at = 0;     // byte in the record
  double scale = 1, offset = 0;
};

constexpr std::array<std::uint8_t, 11> kExtraTypeBytes = {0, 1, 1, 2, 2, 4, 4, 8, 8, 4, 8};

double loadExtra(const std::uint8_t* p, std::uint8_t type) {
  switch (type) {
    case 1:
      return p[0];
    case 2:
      return static_cast<std::int8_t>(p[0]);
    case 3:
      return load<std::uint16_t>(p);
    case 4:
      return load<std::int16_t>(p);
    case 5:
      return load<std::uint32_t>(p);
    case 6:
      return load<std::int32_t>(p);
    case 7:
      return static_cast<double>(load<std::uint64_t>(p));
    case 8:
      return static_cast<double>(load<std::int64_t>(p));
    case 9:
      return load<float>(p);
    default:
      return load<double>(p);
  }
}

core::ScalarType scalarTypeOf(std::uint8_t type) {
  using core::ScalarType;
  static constexpr std::array<ScalarType, 11> types = {ScalarType::UInt8,   ScalarType::UInt8,   ScalarType::Int8,
                                                       ScalarType::UInt16,  ScalarType::Int16,   ScalarType::UInt32,
                                                       ScalarType::Int32,   ScalarType::Float64, ScalarType::Float64,
                                                       ScalarType::Float32, ScalarType::Float64};
  return types[type];
}

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string path)
      : m_data(reinterpret_cast<const std::uint8_t*>(data)), m_size(size), m_path(std::move(path)) {}

  core::Status read(core::Dataset& dataset) {
    if (auto s = readHeader(); !s) return s;
    if (auto s = readVlrs(); !s) return s;
    if (auto s = readPoints(dataset.cloud); !s) return s;
    dataset.sourceFormat =
        "las " + std::to_string(m_h.major) + "." + std::to_string(m_h.minor) + " format " + std::to_string(m_h.format);
    dataset.notes.insert(dataset.notes.end(), m_notes.begin(), m_notes.end());
    return {};
  }

 private:
  core::Error error(ErrorCode code, std::string message, std::size_t at) const {
    return core::makeByteError(code, std::move(message), m_path, at);
  }

  core::Status readHeader() {
    if (m_size < 4 || std::memcmp(m_data, "LASF", 4) != 0) {
      return error(ErrorCode::UnknownFormat, "not a LAS file: it does not begin with \"LASF\"", 0);
    }
    if (m_size < kLegacyHeaderBytes) {
      return error(ErrorCode::Truncated, "the file ends inside the 227-byte header", m_size);
    }
    m_h.major = m_data[24];
    m_h.minor = m_data[25];
    if (m_h.major != 1 || m_h.minor > 4) {
      return error(
          ErrorCode::UnsupportedVersion,
          "LAS version " + std::to_string(m_h.major) + "." + std::to_string(m_h.minor) + " (1.0 to 1.4 are read)", 24);
    }
    m_h.headerBytes = load<std::uint16_t>(m_data + 94);
    m_h.pointOffset = load<std::uint32_t>(m_data + 96);
    m_h.vlrCount = load<std::uint32_t>(m_data + 100);
    const std::uint8_t formatByte = m_data[104];
    m_h.recordBytes = load<std::uint16_t>(m_data + 105);
    m_h.points = load<std::uint32_t>(m_data + 107);
    const std::size_t minimum = m_h.minor >= 4 ? kHeader14Bytes : kLegacyHeaderBytes;
    if (m_h.headerBytes < minimum || m_h.headerBytes > m_size) {
      return error(ErrorCode::Malformed,
                   "the header size " + std::to_string(m_h.headerBytes) + " is below LAS 1." +
                       std::to_string(m_h.minor) + "'s " + std::to_string(minimum) + " or beyond the file",
                   94);
    }
    if (m_h.pointOffset < m_h.headerBytes || m_h.pointOffset > m_size) {
      return error(
          ErrorCode::Malformed,
          "the point data's offset " + std::to_string(m_h.pointOffset) + " lies inside the header or beyond the file",
          96);
    }
    if (formatByte & 0xC0) {
      return error(ErrorCode::UnknownFormat,
                   "the points are LAZ-compressed (point format byte " + std::to_string(formatByte) +
                       "): LASzip is not available here; decompress the file first (laszip, PDAL)",
                   104);
    }
    m_h.format = formatByte;
    if (m_h.format > 10)
      return error(ErrorCode::Malformed, "point format " + std::to_string(m_h.format) + " (0 to 10 exist)", 104);
    if (m_h.recordBytes < kFormatBytes[m_h.format]) {
      return error(ErrorCode::Malformed,
                   "records of " + std::to_string(m_h.recordBytes) + " bytes are shorter than point format " +
                       std::to_string(m_h.format) + "'s " + std::to_string(kFormatBytes[m_h.format]),
                   105);
    }
    for (int a = 0; a < 3; ++a) {
      m_h.scale[a] = load<double>(m_data + 131 + 8 * a);
      m_h.offset[a] = load<double>(m_data + 155 + 8 * a);
      m_h.max[a] = load<double>(m_data + 179 + 16 * a);
      m_h.min[a] = load<double>(m_data + 187 + 16 * a);
      if (!std::isfinite(m_h.scale[a]) || m_h.scale[a] == 0 || !std::isfinite(m_h.offset[a])) {
        return error(ErrorCode::InvalidValue, std::string("the ") + "xyz"[a] + " scale or offset is zero or not finite",
                     static_cast<std::size_t>(131 + 8 * a));
      }
    }
    if (m_h.minor >= 4) {
      m_h.evlrCount = load<std::uint32_t>(m_data + 243);
      const std::uint64_t count = load<std::uint64_t>(m_data + 247);
      if (m_h.points != 0 && count != 0 && count != m_h.points) {
        return error(ErrorCode::CountMismatch,
                     "the 64-bit point count " + std::to_string(count) + " disagrees with the legacy one " +
                         std::to_string(m_h.points),
                     247);
      }
      if (count != 0) m_h.points = count;
    }
    if (m_h.points > std::numeric_limits<std::uint32_t>::max()) {
      return error(ErrorCode::InvalidValue, std::to_string(m_h.points) + " points: more than 2^32 are not read", 107);
    }
    const std::size_t room = (m_size - m_h.pointOffset) / m_h.recordBytes;
    if (m_h.points > room) {
      return error(ErrorCode::Truncated,
                   "the header promises " + std::to_string(m_h.points) + " points of " +
                       std::to_string(m_h.recordBytes) + " bytes, the file holds " + std::to_string(room),
                   m_h.pointOffset + room * m_h.recordBytes);
    }
    return {};
  }

  core::Status readVlrs() {
    std::size_t at = m_h.headerBytes;
    for (std::uint32_t k = 0; k < m_h.vlrCount; ++k) {
      if (m_h.pointOffset - at < kVlrHeaderBytes) {
        return error(ErrorCode::Malformed,
                     "VLR " + std::to_string(k) + " of " + std::to_string(m_h.vlrCount) + " runs into the point data",
                     at);
      }
      const std::string user(reinterpret_cast<const char*>(m_data + at + 2),
                             strnlen(reinterpret_cast<const char*>(m_data + at + 2), 16));
      const std::uint16_t record = load<std::uint16_t>(m_data + at + 18);
      const std::uint16_t length = load<std::uint16_t>(m_data + at + 20);
      const std::size_t body = at + kVlrHeaderBytes;
      if (m_h.pointOffset - body < length) {
        return error(ErrorCode::Malformed,
                     "VLR " + std::to_string(k) + " ('" + user + "', " + std::to_string(length) +
                         " bytes) runs into the point data",
                     at + 20);
      }
      if (user == "laszip encoded") {
        return error(ErrorCode::UnknownFormat,
                     "the file carries LASzip's VLR: compressed points, not read here (decompress it first)", at);
      }
      if (user == "LASF_Spec" && record == 4) {
        if (auto s = readExtraBytes(body, length); !s) return s;
      }
      at = body + length;
    }
    return {};
  }

  // The extra-bytes descriptors, laid out after the format's own bytes in their order.
  core::Status readExtraBytes(std::size_t body, std::size_t length) {
    std::size_t at = kFormatBytes[m_h.format];
    for (std::size_t d = 0; d + kDescriptorBytes <= length; d += kDescriptorBytes) {
      const std::uint8_t* p = m_data + body + d;
      const std::uint8_t type = p[2], options = p[3];
      const std::string name(reinterpret_cast<const char*>(p + 4), strnlen(reinterpret_cast<const char*>(p + 4), 32));
      if (type == 0) {  // undocumented: options holds the byte count
        at += options;
        continue;
      }
      if (type > 30)
        return error(ErrorCode::Malformed, "extra bytes '" + name + "' of type " + std::to_string(type), body + d + 2);
      const std::uint8_t base = type <= 10 ? type : static_cast<std::uint8_t>((type - 11) % 10 + 1);
      const int count = type <= 10 ? 1 : type <= 20 ? 2 : 3;
      for (int e = 0; e < count; ++e) {
        ExtraBytes x;
        x.name = count == 1 ? name : name + "_" + std::to_string(e);
        x.type = base;
        x.at = at;
        if (options & 8) x.scale = load<double>(p + 112 + 8 * e);
        if (options & 16) x.offset = load<double>(p + 136 + 8 * e);
        at += kExtraTypeBytes[base];
        m_extras.push_back(std::move(x));
      }
    }
    if (at > m_h.recordBytes) {
      return error(ErrorCode::Malformed,
                   "the extra-bytes descriptors need " + std::to_string(at) + " bytes a record, the records have " +
                       std::to_string(m_h.recordBytes),
                   body);
    }
    return {};
  }

  // Calls fn(i, record) for every point, on both cores.
  template <typename Fn>
  void forPoints(Fn&& fn) const {
    const std::uint8_t* first = m_data + m_h.pointOffset;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_h.points, 16384), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i, first + i * m_h.recordBytes);
    });
  }

  // The centre of the header's bounds, rounded to metres when far from zero: float offsets from it
  // keep a survey's millimetres. Bounds that do not hold the first point (a writer that left them
  // out) give way to that point.
  Eigen::Vector3d originOf() const {
    if (m_h.points == 0) return Eigen::Vector3d::Zero();
    Eigen::Vector3d first, centre;
    const std::uint8_t* p = m_data + m_h.pointOffset;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      first[a] = load<std::int32_t>(p + 4 * a) * m_h.scale[a] + m_h.offset[a];
      centre[a] = (m_h.min[a] + m_h.max[a]) / 2;
      const double slack = std::abs(m_h.scale[a]);
      inside = inside && first[a] >= m_h.min[a] - slack && first[a] <= m_h.max[a] + slack;
    }
    const Eigen::Vector3d at = inside && centre.allFinite() ? centre : first;
    return wholeMetreOrigin(at);
  }

  // 16-bit colours (any value above 255) scale to 8 bits; 8-bit ones stored in 16 stay.
  double colourScale(int rgbAt) const {
    std::uint16_t highest = 0;
    const std::uint8_t* first = m_data + m_h.pointOffset;
    for (std::size_t i = 0; i < m_h.points && highest <= 255; ++i) {
      for (int c = 0; c < 3; ++c)
        highest = std::max(highest, load<std::uint16_t>(first + i * m_h.recordBytes + rgbAt + 2 * c));
    }
    return highest > 255 ? 255.0 / 65535.0 : 1.0;
  }

  // The record fields every format has, in readPoints' order (then GpsTime, ScanChannel and
  // Infrared where the format has them, from kFixed on, then the extra bytes).
  enum StandardField { kReturn, kReturns, kDirection, kEdge, kClass, kFlags, kAngle, kUser, kSource, kFixed };

  // Which of readPoints' standard fields (kept's order; extra bytes are always kept) hold 0 in
  // every record: one pass OR-ing the records' bytes after intensity, on both cores.
  std::vector<bool> zeroFields(int f, std::size_t gpsOut, std::size_t channelOut, std::size_t nirOut,
                               std::size_t count) const {
    constexpr std::size_t kFrom = 14, kBytes = 32;  // record bytes 14..45 hold every standard field
    using Mask = std::array<std::uint8_t, kBytes>;
    const std::size_t upto = std::min<std::size_t>(kFormatBytes[f], kFrom + kBytes) - kFrom;
    const std::uint8_t* first = m_data + m_h.pointOffset;
    const Mask any = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, m_h.points, 65536), Mask{},
        [&](const auto& r, Mask m) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const std::uint8_t* p = first + i * m_h.recordBytes + kFrom;
            for (std::size_t b = 0; b < upto; ++b) m[b] |= p[b];
          }
          return m;
        },
        [](Mask a, const Mask& b) {
          for (std::size_t k = 0; k < kBytes; ++k) a[k] |= b[k];
          return a;
        });
    const auto bits = [&](std::size_t at, std::uint8_t mask) { return (any[at - kFrom] & mask) != 0; };
    const auto bytes = [&](std::size_t at, std::size_t n) {
      for (std::size_t k = 0; k < n; ++k)
        if (bits(at + k, 0xFF)) return true;
      return false;
    };
    std::vector<bool> zero(count, false);
    if (m_h.points == 0) return zero;
    if (f < 6) {
      zero[kReturn] = !bits(14, 0x07), zero[kReturns] = !bits(14, 0x38), zero[kDirection] = !bits(14, 0x40);
      zero[kEdge] = !bits(14, 0x80), zero[kClass] = !bits(15, 0x1F), zero[kFlags] = !bits(15, 0xE0);
      zero[kAngle] = !bits(16, 0xFF), zero[kUser] = !bits(17, 0xFF), zero[kSource] = !bytes(18, 2);
      if (f != 0 && f != 2) zero[gpsOut] = !bytes(20, 8);
    } else {
      zero[kReturn] = !bits(14, 0x0F), zero[kReturns] = !bits(14, 0xF0), zero[kFlags] = !bits(15, 0x0F);
      zero[channelOut] = !bits(15, 0x30), zero[kDirection] = !bits(15, 0x40), zero[kEdge] = !bits(15, 0x80);
      zero[kClass] = !bits(16, 0xFF), zero[kUser] = !bits(17, 0xFF), zero[kAngle] = !bytes(18, 2);
      zero[kSource] = !bytes(20, 2), zero[gpsOut] = !bytes(22, 8);
      if (f == 8 || f == 10) zero[nirOut] = !bytes(36, 2);
    }
    return zero;
  }

  core::Status readPoints(core::PointCloud& cloud) {
    using core::ScalarType;
    const std::size_t n = m_h.points;
    const int f = m_h.format;
    const bool modern = f >= 6;
    const bool gps = f != 0 && f != 2;
    const int rgbAt = f == 2 ? 20 : (f == 3 || f == 5) ? 28 : (f == 7 || f == 8 || f == 10) ? 30 : -1;
    const int nirAt = (f == 8 || f == 10) ? 36 : -1;
    cloud.origin = originOf();
    cloud.positions.resize(n);
    cloud.intensity.resize(n);
    if (rgbAt >= 0) cloud.colours.resize(n);
    const double rgbScale = rgbAt >= 0 ? colourScale(rgbAt) : 1.0;
    if (rgbScale != 1.0) m_notes.push_back("16-bit colours scaled to 8 bits");
    // Kept as PDAL names them; the order: the record's.
    std::vector<std::pair<std::string, ScalarType>> kept = {
        {"ReturnNumber", ScalarType::UInt8},      {"NumberOfReturns", ScalarType::UInt8},
        {"ScanDirectionFlag", ScalarType::UInt8}, {"EdgeOfFlightLine", ScalarType::UInt8},
        {"Classification", ScalarType::UInt8},    {"ClassFlags", ScalarType::UInt8},
        {"ScanAngleRank", ScalarType::Float32},   {"UserData", ScalarType::UInt8},
        {"PointSourceId", ScalarType::UInt16}};
    if (gps) kept.emplace_back("GpsTime", ScalarType::Float64);
    if (modern) kept.emplace_back("ScanChannel", ScalarType::UInt8);
    if (nirAt >= 0) kept.emplace_back("Infrared", ScalarType::UInt16);
    const std::size_t firstExtra = kept.size();
    for (const ExtraBytes& x : m_extras) {
      kept.emplace_back(x.name, x.scale != 1 || x.offset != 0 ? ScalarType::Float64 : scalarTypeOf(x.type));
    }
    const std::size_t gpsOut = kFixed, channelOut = kFixed + (gps ? 1 : 0), nirOut = channelOut + (modern ? 1 : 0);
    // A record field that is zero in every point (most writers fill only some) is not kept: at 8
    // bytes a point each it would triple a cloud's memory, and the LAS writer writes 0 for it again.
    const std::vector<bool> zero = zeroFields(f, gpsOut, channelOut, nirOut, kept.size());
    std::vector<double*> out(kept.size(), nullptr);
    std::string dropped;
    cloud.extraFields.reserve(cloud.extraFields.size() + kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k) {
      if (zero[k]) {
        dropped += (dropped.empty() ? "" : ", ") + kept[k].first;
        continue;
      }
      core::ExtraField field;
      field.name = kept[k].first;
      field.sourceType = kept[k].second;
      field.values.resize(n);
      cloud.extraFields.push_back(std::move(field));
      out[k] = cloud.extraFields.back().values.data();
    }
    if (!dropped.empty()) m_notes.push_back("fields zero in every point, not kept: " + dropped);
    const auto set = [&out](std::size_t k, std::size_t i, double v) {
      if (out[k]) out[k][i] = v;
    };
    const Eigen::Vector3d origin = cloud.origin;
    forPoints([&](std::size_t i, const std::uint8_t* p) {
      double xyz[3];
      for (int a = 0; a < 3; ++a) xyz[a] = load<std::int32_t>(p + 4 * a) * m_h.scale[a] + m_h.offset[a] - origin[a];
      cloud.positions[i] = {static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])};
      cloud.intensity[i] = load<std::uint16_t>(p + 12);
      const std::uint8_t r = p[14];
      if (!modern) {
        set(kReturn, i, r & 7);
        set(kReturns, i, (r >> 3) & 7);
        set(kDirection, i, (r >> 6) & 1);
        set(kEdge, i, r >> 7);
        set(kClass, i, p[15] & 31);
        set(kFlags, i, p[15] >> 5);  // synthetic, key-point, withheld
        set(kAngle, i, static_cast<std::int8_t>(p[16]));
        set(kUser, i, p[17]);
        set(kSource, i, load<std::uint16_t>(p + 18));
        if (gps) set(gpsOut, i, load<double>(p + 20));
      } else {
        set(kReturn, i, r & 15);
        set(kReturns, i, r >> 4);
        set(kFlags, i, p[15] & 15);  // synthetic, key-point, withheld, overlap
        set(channelOut, i, (p[15] >> 4) & 3);
        set(kDirection, i, (p[15] >> 6) & 1);
        set(kEdge, i, p[15] >> 7);
        set(kClass, i, p[16]);
        set(kUser, i, p[17]);
        set(kAngle, i, load<std::int16_t>(p + 18) * 0.006);  // degrees
        set(kSource, i, load<std::uint16_t>(p + 20));
        set(gpsOut, i, load<double>(p + 22));
      }
      if (rgbAt >= 0) {
        const auto byte = [&](int c) {
          return static_cast<std::uint8_t>(
              std::min(255.0, std::round(load<std::uint16_t>(p + rgbAt + 2 * c) * rgbScale)));
        };
        cloud.colours[i] = {byte(0), byte(1), byte(2)};
      }
      if (nirAt >= 0) set(nirOut, i, load<std::uint16_t>(p + nirAt));
      for (std::size_t e = 0; e < m_extras.size(); ++e) {
        const ExtraBytes& x = m_extras[e];
        out[firstExtra + e][i] = loadExtra(p + x.at, x.type) * x.scale + x.offset;
      }
    });
    const auto bad = std::find_if(cloud.positions.begin(), cloud.positions.end(), [](const core::Vec3f& v) {
      return !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z);
    });
    if (bad != cloud.positions.end()) {
      const auto i = static_cast<std::size_t>(bad - cloud.positions.begin());
      return error(ErrorCode::InvalidValue,
                   "point " + std::to_string(i) + "'s scaled coordinates do not fit a float offset",
                   m_h.pointOffset + i * m_h.recordBytes);
    }
    std::size_t described = kFormatBytes[f];
    for (const ExtraBytes& x : m_extras) described = std::max(described, x.at + kExtraTypeBytes[x.type]);
    if (m_h.recordBytes > described && m_extras.empty()) {
      m_notes.push_back(std::to_string(m_h.recordBytes - described) +
                        " extra bytes a record without a descriptor: skipped");
    }
    if (f == 4 || f == 5 || f == 9 || f == 10) m_notes.push_back("waveform packets not read");
    if (m_h.evlrCount > 0) m_notes.push_back(std::to_string(m_h.evlrCount) + " extended VLRs skipped");
    return {};
  }

  const std::uint8_t* m_data;
  std::size_t m_size;
  std::string m_path;
  Header m_h;
  std::vector<ExtraBytes> m_extras;
  std::vector<std::string> m_notes;
};

}  // namespace

core::Result<core::Dataset> readLasBuffer(const char* data, std::size_t size, const std::string& name) {
  core::Dataset dataset;
  if (auto s = Reader(data, size, name).read(dataset); !s) return s.error();
  return dataset;
}

core::Result<core::Dataset> readLas(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return readLasBuffer(file.value().data(), file.value().size(), path);
}

}  // namespace pcan::io
