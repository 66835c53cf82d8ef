#include "io/pcd/pcd_header.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string_view>

namespace pcan::io::pcd {

namespace {

using core::ErrorCode;

// More would be a histogram of histograms; PCL's own types stay far below.
constexpr std::size_t kMaxFields = 4096;
constexpr std::uint64_t kMaxCount = 1 << 20;

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

template <typename T>
bool parseWord(std::string_view w, T& out) {
  const char* first = w.data();
  if (!w.empty() && w.front() == '+') ++first;
  auto [end, ec] = std::from_chars(first, w.data() + w.size(), out);
  return ec == std::errc() && end == w.data() + w.size() && first != end;
}

class HeaderParser {
 public:
  HeaderParser(const char* data, std::size_t size, const std::string& path)
      : m_data(data), m_size(size), m_path(path) {}

  core::Result<Header> parse() {
    std::size_t pos = 0;
    std::uint64_t line = 0;
    bool sawFields = false, sawSize = false, sawType = false, sawWidth = false, sawPoints = false;
    while (pos < m_size) {
      ++line;
      const char* nl = static_cast<const char*>(std::memchr(m_data + pos, '\n', m_size - pos));
      const std::size_t end = nl ? static_cast<std::size_t>(nl - m_data) : m_size;
      const std::string_view text(m_data + pos, end - pos);
      pos = nl ? end + 1 : m_size;
      m_line = line;
      const std::vector<std::string_view> w = words(text);
      if (w.empty() || w[0].front() == '#') continue;
      const std::string key = lower(w[0]);
      const std::span<const std::string_view> values(w.data() + 1, w.size() - 1);
      core::Status s;
      if (key == "version") {
        s = {};
      } else if (key == "fields" || key == "columns") {
        s = readFields(values);
        sawFields = true;
      } else if (key == "size") {
        s = readPerField(values, "SIZE", [](Field& f, std::uint32_t v) { f.size = v; });
        sawSize = true;
      } else if (key == "type") {
        s = readTypes(values);
        sawType = true;
      } else if (key == "count") {
        s = readPerField(values, "COUNT", [](Field& f, std::uint32_t v) { f.count = v; });
      } else if (key == "width") {
        s = readNumber(values, "WIDTH", m_header.width);
        sawWidth = true;
      } else if (key == "height") {
        s = readNumber(values, "HEIGHT", m_header.height);
      } else if (key == "points") {
        s = readNumber(values, "POINTS", m_header.points);
        sawPoints = true;
      } else if (key == "viewpoint") {
        s = readViewpoint(values);
      } else if (key == "data") {
        if (auto d = readData(values); !d) return d.error();
        m_header.bodyOffset = pos;
        m_header.dataLine = line;
        if (!sawFields || !sawSize || !sawType) {
          return error(ErrorCode::Malformed, std::string("the header has no ") +
                                                 (!sawFields ? "FIELDS"
                                                  : !sawSize ? "SIZE"
                                                             : "TYPE") +
                                                 " line before DATA");
        }
        return finish(sawWidth, sawPoints);
      } else {
        return error(ErrorCode::Malformed, "unknown header keyword '" + std::string(w[0]) + "'");
      }
      if (!s) return s.error();
    }
    return core::makeLineError(ErrorCode::Truncated, "the file ends before the header's DATA line", m_path,
                               std::max<std::uint64_t>(line, 1));
  }

 private:
  core::Error error(ErrorCode code, std::string message) const {
    return core::makeLineError(code, std::move(message), m_path, m_line);
  }

  core::Status readFields(std::span<const std::string_view> values) {
    if (values.empty()) return error(ErrorCode::Malformed, "FIELDS names no field");
    if (values.size() > kMaxFields) return error(ErrorCode::Malformed, "more than 4096 fields");
    if (!m_header.fields.empty() && m_header.fields.size() != values.size()) {
      return error(ErrorCode::CountMismatch, "FIELDS names " + std::to_string(values.size()) +
                                                 " fields, an earlier line " + std::to_string(m_header.fields.size()));
    }
    m_header.fields.resize(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) m_header.fields[i].name = std::string(values[i]);
    return {};
  }

  // SIZE or COUNT: one positive integer a field, the fields named first.
  template <typename Set>
  core::Status readPerField(std::span<const std::string_view> values, const char* key, const Set& set) {
    if (m_header.fields.empty()) return error(ErrorCode::Malformed, std::string(key) + " comes before FIELDS");
    if (values.size() != m_header.fields.size()) {
      return error(ErrorCode::CountMismatch, std::string(key) + " gives " + std::to_string(values.size()) +
                                                 " values for " + std::to_string(m_header.fields.size()) + " fields");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::uint64_t v = 0;
      if (!parseWord(values[i], v) || v == 0 || v > kMaxCount) {
        return error(ErrorCode::Malformed, std::string(key) + " value '" + std::string(values[i]) + "' of field '" +
                                               m_header.fields[i].name + "' is not a whole number from 1 to 1048576");
      }
      set(m_header.fields[i], static_cast<std::uint32_t>(v));
    }
    return {};
  }

  core::Status readTypes(std::span<const std::string_view> values) {
    if (m_header.fields.empty()) return error(ErrorCode::Malformed, "TYPE comes before FIELDS");
    if (values.size() != m_header.fields.size()) {
      return error(ErrorCode::CountMismatch, "TYPE gives " + std::to_string(values.size()) + " values for " +
                                                 std::to_string(m_header.fields.size()) + " fields");
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::string t = lower(values[i]);
      if (t != "i" && t != "u" && t != "f") {
        return error(ErrorCode::Malformed, "TYPE '" + std::string(values[i]) + "' of field '" +
                                               m_header.fields[i].name + "' is not I, U or F");
      }
      m_header.fields[i].type = static_cast<char>(std::toupper(static_cast<unsigned char>(t[0])));
    }
    return {};
  }

  core::Status readNumber(std::span<const std::string_view> values, const char* key, std::uint64_t& out) {
    // Below 2^32 points: ids are 32-bit (and a bigger count than the file holds is caught later).
    if (values.size() != 1 || !parseWord(values[0], out) || out > std::numeric_limits<std::uint32_t>::max()) {
      return error(ErrorCode::Malformed, std::string(key) + " needs one whole number below 2^32");
    }
    return {};
  }

  core::Status readViewpoint(std::span<const std::string_view> values) {
    double v[7];
    if (values.size() != 7) return error(ErrorCode::Malformed, "VIEWPOINT needs 7 numbers: tx ty tz qw qx qy qz");
    for (std::size_t i = 0; i < 7; ++i) {
      if (!parseWord(values[i], v[i]) || !std::isfinite(v[i])) {
        return error(ErrorCode::Malformed, "VIEWPOINT value '" + std::string(values[i]) + "' is not a finite number");
      }
    }
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-9)) return error(ErrorCode::InvalidValue, "VIEWPOINT's rotation quaternion is zero");
    m_header.hasViewpoint = true;
    m_header.viewTranslation = Eigen::Vector3d(v[0], v[1], v[2]);
    m_header.viewRotation = q.normalized();
    return {};
  }

  core::Status readData(std::span<const std::string_view> values) {
    const std::string e = values.size() == 1 ? lower(values[0]) : std::string();
    if (e == "ascii") {
      m_header.encoding = Encoding::Ascii;
    } else if (e == "binary") {
      m_header.encoding = Encoding::Binary;
    } else if (e == "binary_compressed") {
      m_header.encoding = Encoding::BinaryCompressed;
    } else {
      return error(ErrorCode::Malformed, "DATA must be ascii, binary or binary_compressed");
    }
    return {};
  }

  core::Result<Header> finish(bool sawWidth, bool sawPoints) {
    Header& h = m_header;
    if (!sawWidth && !sawPoints) return error(ErrorCode::Malformed, "the header gives neither WIDTH nor POINTS");
    if (!sawWidth) h.width = h.height == 0 ? 0 : h.points / std::max<std::uint64_t>(h.height, 1);
    if (!sawPoints) h.points = h.width * h.height;
    if (h.width * h.height != h.points) {
      return error(ErrorCode::CountMismatch, "POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT (" +
                                                 std::to_string(h.width) + " x " + std::to_string(h.height) + ")");
    }
    std::size_t offset = 0;
    for (Field& f : h.fields) {
      const bool valid =
          f.type == 'F' ? (f.size == 4 || f.size == 8) : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
      if (!valid) {
        return error(ErrorCode::Malformed, "field '" + f.name + "' has TYPE " + std::string(1, f.type) + " of SIZE " +
                                               std::to_string(f.size) + " (F is 4 or 8 bytes, I and U 1, 2, 4 or 8)");
      }
      f.offset = offset;
      offset += f.bytes();
    }
    h.rowBytes = offset;
    return h;
  }

  const char* m_data;
  std::size_t m_size;
  const std::string& m_path;
  std::uint64_t m_line = 0;
  Header m_header;
};

}  // namespace

int Header::find(const std::string& name) const {
  const std::string wanted = lower(name);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (lower(fields[i].name) == wanted) return static_cast<int>(i);
  }
  return -1;
}

core::Result<Header> parseHeader(const char* data, std::size_t size, const std::string& path) {
  return HeaderParser(data, size, path).parse();
}

}  // namespace pcan::io::pcd
