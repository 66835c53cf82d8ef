#include "io/e57/e57_reader.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <pugixml.hpp>
#include <vector>

#include "io/common/mapped_file.h"
#include "io/common/whole_metre_origin.h"
#include "io/e57/e57_pages.h"

namespace pcan::io {

namespace {

using core::ErrorCode;
using e57::Pages;

// One field of a scan's prototype, its values' bytes gathered from every data packet.
struct Field {
  enum class Kind { Float, Integer, Scaled } kind = Kind::Float;
  std::string name;
  bool single = false;  // Float: 4 bytes, else 8
  std::int64_t minimum = 0, maximum = 0;
  double scale = 1, offset = 0;
  int bits = 0;  // Integer, Scaled: bits a value, ceil(log2(max - min + 1))
  core::Array<std::uint8_t> stream;  // huge pages: a 10 M-point scan is hundreds of MB

  [[nodiscard]] std::uint64_t bytesFor(std::uint64_t records) const {
    if (kind == Kind::Float) return records * (single ? 4 : 8);
    return (records * static_cast<std::uint64_t>(bits) + 7) / 8;
  }
  // Value k (the stream holds bytesFor(k + 1) bytes and 16 of padding).
  [[nodiscard]] double at(std::uint64_t k) const {
    if (kind == Kind::Float) {
      if (single) {
        float v;
        std::memcpy(&v, stream.data() + k * 4, 4);
        return v;
      }
      double v;
      std::memcpy(&v, stream.data() + k * 8, 8);
      return v;
    }
    std::uint64_t raw = 0;
    if (bits > 0) {
      const std::uint64_t bit = k * static_cast<std::uint64_t>(bits);
      std::uint64_t lo, hi;
      std::memcpy(&lo, stream.data() + bit / 8, 8);
      std::memcpy(&hi, stream.data() + bit / 8 + 8, 8);
      const unsigned shift = bit % 8;
      raw = shift == 0 ? lo : (lo >> shift) | (hi << (64 - shift));
      if (bits < 64) raw &= (std::uint64_t{1} << bits) - 1;
    }
    // In unsigned arithmetic: a corrupt value beyond the field's span wraps instead of overflowing.
    const auto integer = static_cast<double>(static_cast<std::int64_t>(static_cast<std::uint64_t>(minimum) + raw));
    return kind == Kind::Scaled ? integer * scale + offset : integer;
  }
};

struct Scan {
  std::string name;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::uint64_t fileOffset = 0, records = 0;
  std::vector<Field> fields;
  std::optional<std::pair<double, double>> colourLimits, rowBounds, columnBounds;
};

double childNumber(const pugi::xml_node& node, const char* name, double otherwise) {
  const pugi::xml_node c = node.child(name);
  return c ? c.text().as_double(otherwise) : otherwise;
}

class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string path)
      : m_data(reinterpret_cast<const std::uint8_t*>(data)), m_size(size), m_path(std::move(path)) {}

  core::Status read(core::Dataset& dataset) {
    auto pages = Pages::open(m_data, m_size, m_path);
    if (!pages) return pages.error();
    m_pages = std::move(pages).value();
    std::uint8_t header[48];
    if (auto s = m_pages.read(0, 48, header, "the file header"); !s) return s;
    if (std::memcmp(header, "ASTM-E57", 8) != 0) {
      return core::makeByteError(ErrorCode::UnknownFormat, "not an E57 file: it does not begin with \"ASTM-E57\"",
                                 m_path, 0);
    }
    std::uint32_t major;
    std::uint64_t xmlPhysical, xmlLength, pageSize;
    std::memcpy(&major, header + 8, 4);
    std::memcpy(&xmlPhysical, header + 24, 8);
    std::memcpy(&xmlLength, header + 32, 8);
    std::memcpy(&pageSize, header + 40, 8);
    if (major != 1)
      return core::makeByteError(ErrorCode::UnsupportedVersion, "E57 version " + std::to_string(major) + " (1 is read)",
                                 m_path, 8);
    if (pageSize != e57::kPageBytes) {
      return core::makeByteError(ErrorCode::Malformed,
                                 "pages of " + std::to_string(pageSize) + " bytes (E57's are 1024)", m_path, 40);
    }
    auto xmlAt = m_pages.logical(xmlPhysical, "the XML section");
    if (!xmlAt) return xmlAt.error();
    if (xmlLength > m_pages.logicalSize())
      return m_pages.error(ErrorCode::Truncated, "the XML section runs past the end of the file", 32);
    std::string xml(static_cast<std::size_t>(xmlLength), '\0');
    if (auto s =
            m_pages.read(xmlAt.value(), xml.size(), reinterpret_cast<std::uint8_t*>(xml.data()), "the XML section");
        !s)
      return s;
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
    if (!parsed) {
      return m_pages.error(ErrorCode::Malformed,
                           std::string("the XML section is not well formed: ") + parsed.description(),
                           xmlAt.value() + static_cast<std::uint64_t>(std::max<std::ptrdiff_t>(0, parsed.offset)));
    }
    const pugi::xml_node root = doc.child("e57Root");
    if (!root) return m_pages.error(ErrorCode::Malformed, "the XML has no e57Root element", xmlAt.value());
    std::vector<Scan> scans;
    for (const pugi::xml_node& child : root.child("data3D").children("vectorChild")) {
      auto scan = describe(child);
      if (!scan) return scan.error();
      scans.push_back(std::move(scan).value());
    }
    const std::size_t images = static_cast<std::size_t>(
        std::distance(root.child("images2D").children().begin(), root.child("images2D").children().end()));
    for (Scan& s : scans) {
      if (auto st = gather(s); !st) return st;
    }
    if (auto st = assemble(scans, dataset); !st) return st;
    if (images > 0) dataset.notes.push_back(std::to_string(images) + " images (images2D) not read");
    dataset.sourceFormat = "e57";
    return {};
  }

 private:
  core::Error xmlError(std::string message) const {
    return core::makeError(ErrorCode::Malformed, "XML: " + std::move(message), m_path);
  }

  core::Result<Scan> describe(const pugi::xml_node& child) const {
    Scan scan;
    scan.name = child.child("name").text().as_string();
    if (const pugi::xml_node pose = child.child("pose")) {
      const pugi::xml_node r = pose.child("rotation");
      Eigen::Quaterniond q(childNumber(r, "w", 1), childNumber(r, "x", 0), childNumber(r, "y", 0),
                           childNumber(r, "z", 0));
      if (!(q.norm() > 1e-9) || !q.coeffs().allFinite())
        return xmlError("scan '" + scan.name + "': its pose's rotation is not a quaternion");
      scan.rotation = q.normalized().toRotationMatrix();
      const pugi::xml_node t = pose.child("translation");
      scan.translation = {childNumber(t, "x", 0), childNumber(t, "y", 0), childNumber(t, "z", 0)};
      if (!scan.translation.allFinite())
        return xmlError("scan '" + scan.name + "': its pose's translation is not finite");
    }
    const pugi::xml_node points = child.child("points");
    if (!points || std::string(points.attribute("type").as_string()) != "CompressedVector") {
      return xmlError("scan '" + scan.name + "' has no points CompressedVector");
    }
    scan.fileOffset = points.attribute("fileOffset").as_ullong();
    scan.records = points.attribute("recordCount").as_ullong();
    for (const pugi::xml_node& f : points.child("prototype").children()) {
      Field field;
      field.name = f.name();
      const std::string type = f.attribute("type").as_string();
      if (type == "Float") {
        field.kind = Field::Kind::Float;
        field.single = std::string(f.attribute("precision").as_string("double")) == "single";
      } else if (type == "Integer" || type == "ScaledInteger") {
        field.kind = type == "Integer" ? Field::Kind::Integer : Field::Kind::Scaled;
        field.minimum = f.attribute("minimum").as_llong(std::numeric_limits<std::int64_t>::min());
        field.maximum = f.attribute("maximum").as_llong(std::numeric_limits<std::int64_t>::max());
        field.scale = f.attribute("scale").as_double(1);
        field.offset = f.attribute("offset").as_double(0);
        if (field.maximum < field.minimum || !std::isfinite(field.scale) || !std::isfinite(field.offset)) {
          return xmlError("scan '" + scan.name + "': field " + field.name +
                          " has maximum below minimum or a bad scale");
        }
        const auto span = static_cast<std::uint64_t>(field.maximum) - static_cast<std::uint64_t>(field.minimum);
        while (field.bits < 64 && (span >> field.bits) != 0) ++field.bits;
      } else {
        return xmlError("scan '" + scan.name + "': field " + field.name + " of type '" + type +
                        "' (points hold Float, Integer or ScaledInteger)");
      }
      scan.fields.push_back(std::move(field));
    }
    if (scan.fields.empty()) return xmlError("scan '" + scan.name + "': its prototype has no field");
    const auto limits = [&](const char* element, const char* lo,
                            const char* hi) -> std::optional<std::pair<double, double>> {
      const pugi::xml_node n = child.child(element);
      if (!n || !n.child(lo) || !n.child(hi)) return std::nullopt;
      return std::pair{childNumber(n, lo, 0), childNumber(n, hi, 0)};
    };
    scan.colourLimits = limits("colorLimits", "colorRedMinimum", "colorRedMaximum");
    scan.rowBounds = limits("indexBounds", "rowMinimum", "rowMaximum");
    scan.columnBounds = limits("indexBounds", "columnMinimum", "columnMaximum");
    return scan;
  }

  // Reads the scan's compressed vector section: every data packet's bytestreams appended to
  // their fields (a value may continue in the next packet's buffer).
  core::Status gather(Scan& scan) {
    if (scan.records == 0) return {};
    auto start = m_pages.logical(scan.fileOffset, "a scan's points");
    if (!start) return start.error();
    std::uint8_t header[32];
    if (auto s = m_pages.read(start.value(), 32, header, "a compressed vector's section header"); !s) return s;
    if (header[0] != 1)
      return m_pages.error(ErrorCode::Malformed, "the section of scan '" + scan.name + "' is not a compressed vector's",
                           start.value());
    std::uint64_t sectionLength, dataPhysical;
    std::memcpy(&sectionLength, header + 8, 8);
    std::memcpy(&dataPhysical, header + 16, 8);
    if (sectionLength > m_pages.logicalSize() - start.value()) {
      return m_pages.error(ErrorCode::Truncated,
                           "the section of scan '" + scan.name + "' runs past the end of the file", start.value() + 8);
    }
    const std::uint64_t end = start.value() + sectionLength;
    auto dataAt = m_pages.logical(dataPhysical, "a scan's first data packet");
    if (!dataAt) return dataAt.error();
    // At most 8 points a byte of the file (values of 1 bit), 2^32 in all: a larger count is a lie
    // caught before the loops over it (fields of 0 bits, constants, take no bytes at all).
    if (scan.records > 8 * m_pages.logicalSize() + 1024 || scan.records > std::numeric_limits<std::uint32_t>::max()) {
      return m_pages.error(ErrorCode::InvalidValue,
                           "scan '" + scan.name + "' declares " + std::to_string(scan.records) +
                               " points, more than the file can hold",
                           start.value());
    }
    // Each stream's bytes in one allocation (its values need no more, and a stream cannot
    // outgrow its section): growing them packet by packet copied the scan over and over.
    for (Field& f : scan.fields) f.stream.reserve(std::min<std::uint64_t>(f.bytesFor(scan.records), sectionLength) + 16);
    std::vector<std::uint8_t> packet;
    for (std::uint64_t at = dataAt.value(); at < end;) {
      std::uint8_t head[4];
      if (auto s = m_pages.read(at, 4, head, "a packet header"); !s) return s;
      const std::size_t length = std::size_t{head[2]} + (std::size_t{head[3]} << 8) + 1;
      if (at + length > end)
        return m_pages.error(ErrorCode::Malformed,
                             "a packet of " + std::to_string(length) + " bytes runs past its section", at);
      if (head[0] == 1) {
        packet.resize(length);
        if (auto s = m_pages.read(at, length, packet.data(), "a data packet"); !s) return s;
        if (length < 6) return m_pages.error(ErrorCode::Malformed, "a data packet shorter than its header", at);
        const std::size_t streams = packet[4] | (std::size_t{packet[5]} << 8);
        if (streams != scan.fields.size()) {
          return m_pages.error(ErrorCode::Malformed,
                               "a data packet holds " + std::to_string(streams) + " bytestreams, the prototype " +
                                   std::to_string(scan.fields.size()) + " fields",
                               at);
        }
        std::size_t offset = 6 + 2 * streams;
        if (offset > length)
          return m_pages.error(ErrorCode::Malformed, "a data packet's buffer lengths run past it", at);
        for (std::size_t k = 0; k < streams; ++k) {
          const std::size_t n = packet[6 + 2 * k] | (std::size_t{packet[7 + 2 * k]} << 8);
          if (n > length - offset)
            return m_pages.error(ErrorCode::Malformed, "a data packet's buffers run past it", at);
          core::Array<std::uint8_t>& s = scan.fields[k].stream;
          s.insert(s.end(), packet.begin() + static_cast<std::ptrdiff_t>(offset),
                   packet.begin() + static_cast<std::ptrdiff_t>(offset + n));
          offset += n;
        }
      } else if (head[0] != 0 && head[0] != 2) {
        return m_pages.error(ErrorCode::Malformed,
                             "a packet of type " + std::to_string(head[0]) + " (0, 1 and 2 exist)", at);
      }
      at += length;
    }
    for (Field& f : scan.fields) {
      if (f.stream.size() < f.bytesFor(scan.records)) {
        return m_pages.error(ErrorCode::Truncated,
                             "scan '" + scan.name + "': field " + f.name + " holds " + std::to_string(f.stream.size()) +
                                 " bytes, its " + std::to_string(scan.records) + " points need " +
                                 std::to_string(f.bytesFor(scan.records)),
                             start.value());
      }
      f.stream.resize(f.stream.size() + 16, 0);  // at() reads 16 bytes from any value's first
    }
    return {};
  }

  core::Status assemble(const std::vector<Scan>& scans, core::Dataset& dataset) {
    const auto index = [](const Scan& s, const char* name) {
      for (std::size_t k = 0; k < s.fields.size(); ++k) {
        if (s.fields[k].name == name) return static_cast<int>(k);
      }
      return -1;
    };
    bool anyColour = false, anyIntensity = false, gridded = true, anyPoints = false;
    for (const Scan& s : scans) {
      anyColour |= index(s, "colorRed") >= 0;
      anyIntensity |= index(s, "intensity") >= 0;
      if (s.records > 0) {
        anyPoints = true;
        gridded = gridded && index(s, "rowIndex") >= 0 && index(s, "columnIndex") >= 0;
      }
    }
    gridded = gridded && anyPoints && scans.size() < 65535;
    core::PointCloud& cloud = dataset.cloud;
    std::size_t records = 0;  // each scan's count is bounded by the file's size (gather)
    for (const Scan& s : scans) records += s.records;
    if (records > std::numeric_limits<std::uint32_t>::max())  // point ids are 32 bits
      return xmlError("the scans declare " + std::to_string(records) + " points in all, more than 2^32");
    cloud.positions.reserve(records);
    if (anyColour) cloud.colours.reserve(records);
    if (anyIntensity) cloud.intensity.reserve(records);
    if (gridded) {
      cloud.scanIndex.reserve(records);
      cloud.row.reserve(records);
      cloud.col.reserve(records);
    }
    bool originSet = false;
    std::size_t dropped = 0;
    for (std::size_t si = 0; si < scans.size(); ++si) {
      const Scan& s = scans[si];
      const int cx = index(s, "cartesianX"), cy = index(s, "cartesianY"), cz = index(s, "cartesianZ");
      const int sr = index(s, "sphericalRange"), sa = index(s, "sphericalAzimuth"), se = index(s, "sphericalElevation");
      const bool cartesian = cx >= 0 && cy >= 0 && cz >= 0;
      if (s.records > 0 && !cartesian && !(sr >= 0 && sa >= 0 && se >= 0)) {
        return xmlError("scan '" + s.name + "' has neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation");
      }
      const int invalid = index(s, cartesian ? "cartesianInvalidState" : "sphericalInvalidState");
      const int red = index(s, "colorRed"), green = index(s, "colorGreen"), blue = index(s, "colorBlue");
      const int intensity = index(s, "intensity"), row = index(s, "rowIndex"), column = index(s, "columnIndex");
      double colourLow = 0, colourHigh = 255;
      if (red >= 0) {
        if (s.colourLimits) {
          std::tie(colourLow, colourHigh) = *s.colourLimits;
        } else if (s.fields[static_cast<std::size_t>(red)].kind != Field::Kind::Float) {
          colourLow = static_cast<double>(s.fields[static_cast<std::size_t>(red)].minimum);
          colourHigh = static_cast<double>(s.fields[static_cast<std::size_t>(red)].maximum);
        }
      }
      const double colourScale = colourHigh > colourLow ? 255.0 / (colourHigh - colourLow) : 1.0;
      const auto value = [&](int f, std::uint64_t k) { return s.fields[static_cast<std::size_t>(f)].at(k); };
      core::PanoramicMap map;
      if (gridded) {
        double rows = 0, cols = 0;
        for (std::uint64_t k = 0; k < s.records; ++k) {
          rows = std::max(rows, value(row, k));
          cols = std::max(cols, value(column, k));
        }
        if (s.rowBounds) rows = std::max(rows, s.rowBounds->second);
        if (s.columnBounds) cols = std::max(cols, s.columnBounds->second);
        if (rows + 1 > 1 << 20 || cols + 1 > 1 << 20)
          return xmlError("scan '" + s.name + "': a grid of more than 2^20 rows or columns");
        map.name = m_path + (scans.size() > 1 ? "#" + std::to_string(si) : "");
        map.rows = static_cast<std::uint32_t>(rows) + 1;
        map.cols = static_cast<std::uint32_t>(cols) + 1;
        map.registration.topLeftCorner<3, 3>() = s.rotation;
        map.registration.topRightCorner<3, 1>() = s.translation;
        map.viewpoint = s.translation;
        map.axes = s.rotation.transpose();
        map.hasColour = red >= 0;
        map.allocatePixels();
        std::fill(map.pointIndex.begin(), map.pointIndex.end(), core::kInvalidPoint);
        std::fill(map.colours.begin(), map.colours.end(), core::Rgb8{0, 0, 0});
        std::fill(map.intensity.begin(), map.intensity.end(), 0.0f);
      }
      for (std::uint64_t k = 0; k < s.records; ++k) {
        if (invalid >= 0 && value(invalid, k) != 0) {
          ++dropped;
          continue;
        }
        Eigen::Vector3d local;
        if (cartesian) {
          local = {value(cx, k), value(cy, k), value(cz, k)};
        } else {
          const double r = value(sr, k), az = value(sa, k), el = value(se, k);
          local = {r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el)};
        }
        const Eigen::Vector3d p = s.rotation * local + s.translation;
        if (!p.allFinite()) {
          ++dropped;
          continue;
        }
        if (!originSet) {
          cloud.origin = wholeMetreOrigin(p);
          originSet = true;
        }
        const Eigen::Vector3f offset = (p - cloud.origin).cast<float>();
        if (!offset.allFinite())
          return xmlError("scan '" + s.name + "': a point lies beyond a float's range from the first");
        const auto id = static_cast<std::uint32_t>(cloud.positions.size());
        cloud.positions.push_back({offset.x(), offset.y(), offset.z()});
        core::Rgb8 colour{0, 0, 0};
        if (red >= 0 && green >= 0 && blue >= 0) {
          const auto byte = [&](int f) {
            return static_cast<std::uint8_t>(
                std::clamp(std::round((value(f, k) - colourLow) * colourScale), 0.0, 255.0));
          };
          colour = {byte(red), byte(green), byte(blue)};
        }
        const float strength = intensity >= 0 ? static_cast<float>(value(intensity, k)) : 0.0f;
        if (anyColour) cloud.colours.push_back(colour);
        if (anyIntensity) cloud.intensity.push_back(strength);
        if (gridded) {
          const double rowValue = value(row, k), columnValue = value(column, k);
          if (!(rowValue >= 0) || !(columnValue >= 0)) {
            return xmlError("scan '" + s.name + "': a point's rowIndex or columnIndex is negative");
          }
          const auto r = static_cast<std::uint32_t>(rowValue), c = static_cast<std::uint32_t>(columnValue);
          cloud.scanIndex.push_back(static_cast<std::uint16_t>(dataset.maps.size()));
          cloud.row.push_back(r);
          cloud.col.push_back(c);
          const std::size_t pixel = std::size_t{r} * map.cols + c;
          if (map.pointIndex[pixel] == core::kInvalidPoint) {  // the first return of a pixel is its point
            map.pointIndex[pixel] = static_cast<std::int32_t>(id);
            map.colours[pixel] = colour;
            map.intensity[pixel] = strength;
          }
        }
      }
      if (gridded) dataset.maps.push_back(std::move(map));
    }
    if (!gridded && anyPoints) {
      bool someGrid = false;
      for (const Scan& s : scans) someGrid |= index(s, "rowIndex") >= 0 && s.records > 0;
      if (someGrid) dataset.notes.push_back("scans with and without a grid: read without panoramic maps");
    }
    if (dropped > 0)
      dataset.notes.push_back("dropped " + std::to_string(dropped) + " points marked invalid (or not finite)");
    static const std::vector<std::string> known = {"cartesianX",
                                                   "cartesianY",
                                                   "cartesianZ",
                                                   "sphericalRange",
                                                   "sphericalAzimuth",
                                                   "sphericalElevation",
                                                   "cartesianInvalidState",
                                                   "sphericalInvalidState",
                                                   "colorRed",
                                                   "colorGreen",
                                                   "colorBlue",
                                                   "intensity",
                                                   "rowIndex",
                                                   "columnIndex"};
    std::vector<std::string> unread;
    for (const Scan& s : scans) {
      for (const Field& f : s.fields) {
        if (std::find(known.begin(), known.end(), f.name) == known.end() &&
            std::find(unread.begin(), unread.end(), f.name) == unread.end()) {
          unread.push_back(f.name);
        }
      }
    }
    if (!unread.empty()) {
      std::string list;
      for (const std::string& n : unread) list += (list.empty() ? "" : ", ") + n;
      dataset.notes.push_back("point fields not read: " + list);
    }
    if (scans.size() > 1) dataset.notes.push_back(std::to_string(scans.size()) + " scans, each placed by its pose");
    return {};
  }

  const std::uint8_t* m_data;
  std::size_t m_size;
  std::string m_path;
  Pages m_pages;
};

}  // namespace

core::Result<core::Dataset> readE57Buffer(const char* data, std::size_t size, const std::string& name) {
  core::Dataset dataset;
  if (auto s = Reader(data, size, name).read(dataset); !s) return s.error();
  return dataset;
}

core::Result<core::Dataset> readE57(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return readE57Buffer(file.value().data(), file.value().size(), path);
}

}  // namespace pcan::io
