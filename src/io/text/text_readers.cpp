#include "io/text/text_readers.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include "io/common/mapped_file.h"
#include "io/common/text_scan.h"
#include "io/common/whole_metre_origin.h"
#include "io/text/text_points.h"

namespace pcan::io {

namespace {

using core::ErrorCode;

constexpr std::size_t kSampleLines = 1000;

// The line at p (without "\n"), and where the next one starts.
std::string_view lineAt(const char* p, const char* end, const char*& next) {
  const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
  const char* lineEnd = nl ? static_cast<const char*>(nl) : end;
  next = nl ? lineEnd + 1 : end;
  return {p, static_cast<std::size_t>(lineEnd - p)};
}

bool isBlank(std::string_view line) {
  return skipBlanks(line.data(), line.data() + line.size()) == line.data() + line.size();
}

bool isNumber(std::string_view s) {
  double v;
  const char* end = s.data() + s.size();
  return !s.empty() && parseNumber(s.data(), end, v) == end;
}

// The whole-metre origin of a first point far from zero (as the PLY reader's).
Eigen::Vector3d originOf(const std::vector<double>& row, const ColumnLayout& layout) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t c = 0; c < layout.size() && c < row.size(); ++c) {
    if (layout.roles[c] == ColumnRole::X) p.x() = row[c];
    if (layout.roles[c] == ColumnRole::Y) p.y() = row[c];
    if (layout.roles[c] == ColumnRole::Z) p.z() = row[c];
  }
  return wholeMetreOrigin(p);
}

std::string scaleNote(double factor) {
  return factor == 1.0 ? std::string()
         : factor > 1  ? "colours in [0, 1] scaled to 0-255"
                       : "16-bit colours scaled to 8 bits";
}

core::Status checkCount(const ColumnLayout& layout, std::size_t values, const std::string& path, std::uint64_t line) {
  if (layout.size() == values) return {};
  return core::makeLineError(ErrorCode::InvalidArgument,
                             "--columns names " + std::to_string(layout.size()) + " columns (" + layout.describe() +
                                 "), the line has " + std::to_string(values) + " values",
                             path, line);
}

class XyzReader {
 public:
  XyzReader(const char* data, std::size_t size, std::string path, const TextReadOptions& o)
      : m_data(data), m_end(data + size), m_path(std::move(path)), m_options(o) {}

  core::Status read(core::Dataset& dataset) {
    // Comments and blank lines first; the last comment may name the columns.
    const char* p = m_data;
    std::string_view lastComment, first;
    std::uint64_t line = 0;
    while (p < m_end) {
      const char* next;
      const std::string_view l = lineAt(p, m_end, next);
      ++line;
      const std::string_view t =
          l.substr(static_cast<std::size_t>(skipBlanks(l.data(), l.data() + l.size()) - l.data()));
      if (t.empty() || t.front() == '\r') {
        p = next;
        continue;
      }
      if (t.front() == '#' || t.front() == '%' || t.substr(0, 2) == "//") {
        lastComment = t.substr(t.front() == '/' ? 2 : 1);
        p = next;
        continue;
      }
      first = l;
      break;
    }
    if (first.empty()) return core::makeError(ErrorCode::Malformed, "no point: the file holds no data line", m_path);
    const char separator = first.find(',') != std::string_view::npos   ? ','
                           : first.find(';') != std::string_view::npos ? ';'
                                                                       : ' ';
    std::vector<std::string_view> values;
    splitValues(first, separator, values);
    const bool header = !std::all_of(values.begin(), values.end(), isNumber);
    std::vector<std::string> names;
    const std::uint64_t firstLine = line;
    if (header) {
      for (auto v : values) names.emplace_back(v);
      lineAt(p, m_end, p);  // the body starts after it
      ++line;
    } else if (!lastComment.empty()) {
      std::vector<std::string_view> commented;
      splitValues(lastComment, separator, commented);
      if (commented.size() == values.size() && std::none_of(commented.begin(), commented.end(), isNumber)) {
        for (auto v : commented) names.emplace_back(v);
      }
    }
    TextBody body{m_data, p, m_end, separator, m_path};
    const auto sample = sampleRows(body, kSampleLines);
    if (sample.empty()) {
      return core::makeLineError(ErrorCode::Malformed, "the first data line is not all numbers", m_path, line);
    }
    ColumnLayout layout;
    std::string how;
    if (!m_options.columns.empty()) {
      auto l = parseColumnList(m_options.columns);
      if (!l) return l.error();
      layout = std::move(l).value();
      if (auto s = checkCount(layout, sample.front().size(), m_path, line); !s) return s;
      how = "as --columns says";
    } else if (!names.empty()) {
      auto l = layoutFromNames(names, "the header line");
      if (!l) return core::makeLineError(ErrorCode::Malformed, l.error().message, m_path, firstLine);
      layout = std::move(l).value();
      how = "named by the header";
    } else {
      layout = guessLayout(sample);
      how = "guessed from the values; --columns to override";
    }
    core::PointCloud& cloud = dataset.cloud;
    cloud.origin = originOf(sample.front(), layout);
    const double factor = colourScale(sample, layout);
    auto appended = appendTextPoints(body, layout, factor, m_options.dropInvalid, cloud);
    if (!appended) return appended.error();
    dataset.notes.push_back("columns " + layout.describe() + " (" + how + ")");
    if (const std::string s = scaleNote(factor); !s.empty() && layout.has(ColumnRole::Red)) dataset.notes.push_back(s);
    if (appended.value().dropped > 0) {
      dataset.notes.push_back("dropped " + std::to_string(appended.value().dropped) +
                              " lines that did not fit the columns");
    }
    dataset.sourceFormat = separator == ','   ? "text, comma separated"
                           : separator == ';' ? "text, semicolon separated"
                                              : "text";
    return {};
  }

 private:
  const char* m_data;
  const char* m_end;
  std::string m_path;
  TextReadOptions m_options;
};

class PtsReader {
 public:
  PtsReader(const char* data, std::size_t size, std::string path, const TextReadOptions& o)
      : m_data(data), m_end(data + size), m_path(std::move(path)), m_options(o) {}

  core::Status read(core::Dataset& dataset) {
    const char* p = m_data;
    std::size_t blocks = 0, dropped = 0;
    std::optional<ColumnLayout> layout;
    double factor = 1;
    while (p < m_end) {
      const char* next;
      const std::string_view l = lineAt(p, m_end, next);
      if (isBlank(l)) {
        p = next;
        continue;
      }
      const std::uint64_t line = lineOf(p);
      std::vector<std::string_view> values;
      splitValues(l, ' ', values);
      std::uint64_t count = 0;
      const bool counted =
          values.size() == 1 && std::from_chars(values[0].data(), values[0].data() + values[0].size(), count).ptr ==
                                    values[0].data() + values[0].size();
      if (values.size() == 1 && !counted) {
        return core::makeLineError(ErrorCode::Malformed, "'" + std::string(values[0]) + "' is not a point count",
                                   m_path, line);
      }
      // Without a count line the rest of the file is one block.
      const char* begin = counted ? next : p;
      const char* end = m_end;
      if (counted) {
        std::uint64_t found = 0;
        end = afterLines(begin, count, found);
        if (found < count) {
          return core::makeLineError(ErrorCode::Truncated,
                                     "the block's count line promises " + std::to_string(count) + " points, " +
                                         std::to_string(found) + " lines follow",
                                     m_path, line);
        }
      } else if (blocks == 0) {
        dataset.notes.push_back("no count line: every line is a point");
      }
      TextBody body{m_data, begin, end, ' ', m_path};
      const auto sample = sampleRows(body, kSampleLines);
      if (!sample.empty()) {
        const std::uint64_t firstLine = lineOf(begin);
        if (!layout) {
          auto found = layoutOf(sample.front().size(), firstLine);
          if (!found) return found.error();
          layout = std::move(found).value();
          dataset.cloud.origin = originOf(sample.front(), *layout);
          factor = colourScale(sample, *layout);
        } else if (sample.front().size() != layout->size()) {
          return core::makeLineError(ErrorCode::Malformed,
                                     "this block's lines have " + std::to_string(sample.front().size()) +
                                         " values, the first block's " + std::to_string(layout->size()),
                                     m_path, firstLine);
        }
      }
      if (layout) {
        auto appended = appendTextPoints(body, *layout, factor, m_options.dropInvalid, dataset.cloud);
        if (!appended) return appended.error();
        dropped += appended.value().dropped;
      } else if (begin != end) {  // lines, none of them numbers
        return core::makeLineError(ErrorCode::Malformed, "the block's first line is not all numbers", m_path,
                                   lineOf(begin));
      }
      ++blocks;
      p = end;
    }
    if (blocks > 1) dataset.notes.push_back(std::to_string(blocks) + " blocks, read as one cloud");
    if (layout) dataset.notes.push_back("columns " + layout->describe());
    if (dropped > 0)
      dataset.notes.push_back("dropped " + std::to_string(dropped) + " lines that did not fit the columns");
    dataset.sourceFormat = "pts";
    return {};
  }

 private:
  // The line number at p, counted on from the last one asked (p only moves forward).
  std::uint64_t lineOf(const char* p) {
    m_line += static_cast<std::uint64_t>(std::count(m_counted, p, '\n'));
    m_counted = p;
    return m_line;
  }

  // Where the count-th non-blank line from p ends; `found` how many there were.
  const char* afterLines(const char* p, std::uint64_t count, std::uint64_t& found) const {
    while (p < m_end && found < count) {
      const char* next;
      if (!isBlank(lineAt(p, m_end, next))) ++found;
      p = next;
    }
    return p;
  }

  core::Result<ColumnLayout> layoutOf(std::size_t values, std::uint64_t line) const {
    if (!m_options.columns.empty()) {
      auto l = parseColumnList(m_options.columns);
      if (!l) return l.error();
      if (auto s = checkCount(l.value(), values, m_path, line); !s) return s.error();
      return l;
    }
    switch (values) {
      case 3:
        return layoutFromNames({"x", "y", "z"}, "PTS");
      case 4:
        return layoutFromNames({"x", "y", "z", "i"}, "PTS");
      case 6:
        return layoutFromNames({"x", "y", "z", "r", "g", "b"}, "PTS");
      case 7:
        return layoutFromNames({"x", "y", "z", "i", "r", "g", "b"}, "PTS");
      default:
        return core::makeLineError(ErrorCode::Malformed,
                                   std::to_string(values) +
                                       " values: a PTS line holds x y z, x y z i, x y z r g b or x y z i r g b "
                                       "(--columns names others)",
                                   m_path, line);
    }
  }

  const char* m_data;
  const char* m_end;
  std::string m_path;
  TextReadOptions m_options;
  const char* m_counted = m_data;
  std::uint64_t m_line = 1;
};

template <typename Reader>
core::Result<core::Dataset> readBuffer(const char* data, std::size_t size, const std::string& name,
                                       const TextReadOptions& options) {
  core::Dataset dataset;
  if (auto s = Reader(data, size, name, options).read(dataset); !s) return s.error();
  return dataset;
}

template <typename Reader>
core::Result<core::Dataset> readFile(const std::string& path, const TextReadOptions& options) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return readBuffer<Reader>(file.value().data(), file.value().size(), path, options);
}

}  // namespace

core::Result<core::Dataset> readXyz(const std::string& path, const TextReadOptions& options) {
  return readFile<XyzReader>(path, options);
}
core::Result<core::Dataset> readPts(const std::string& path, const TextReadOptions& options) {
  return readFile<PtsReader>(path, options);
}
core::Result<core::Dataset> readXyzBuffer(const char* data, std::size_t size, const std::string& name,
                                          const TextReadOptions& options) {
  return readBuffer<XyzReader>(data, size, name, options);
}
core::Result<core::Dataset> readPtsBuffer(const char* data, std::size_t size, const std::string& name,
                                          const TextReadOptions& options) {
  return readBuffer<PtsReader>(data, size, name, options);
}

}  // namespace pcan::io
