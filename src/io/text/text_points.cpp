#include "io/text/text_points.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "io/common/text_scan.h"

namespace pcan::io {

namespace {

using core::ErrorCode;

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && isBlankChar(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlankChar(s.back())) s.remove_suffix(1);
  return s;
}

bool parseValue(std::string_view text, double& out) {
  const char* end = text.data() + text.size();
  const char* next = text.empty() ? nullptr : parseNumber(text.data(), end, out);
  return next == end;
}

std::string quoted(std::string_view text) {
  std::string out = "'";
  out.append(text);
  out.push_back('\'');
  return out;
}

// One line's failure: where it starts and why (the line number is counted only for the first).
struct LineFailure {
  std::size_t chunk = std::numeric_limits<std::size_t>::max();
  const char* line = nullptr;
  std::string message;
};

}  // namespace

void splitValues(std::string_view line, char separator, std::vector<std::string_view>& out) {
  out.clear();
  if (separator == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && isBlankChar(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !isBlankChar(line[i])) ++i;
      if (i > start) out.push_back(line.substr(start, i - start));
    }
    return;
  }
  line = trimmed(line);
  if (line.empty()) return;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = line.find(separator, start);
    out.push_back(trimmed(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
    if (at == std::string_view::npos) return;
    start = at + 1;
  }
}

std::vector<std::vector<double>> sampleRows(const TextBody& body, std::size_t lines) {
  std::vector<std::vector<double>> rows;
  std::vector<std::string_view> values;
  std::string_view text(body.begin, static_cast<std::size_t>(body.end - body.begin));
  while (!text.empty() && rows.size() < lines) {
    const std::size_t nl = std::min(text.find('\n'), text.size());
    splitValues(text.substr(0, nl), body.separator, values);
    text.remove_prefix(std::min(text.size(), nl + 1));
    if (values.empty()) continue;
    std::vector<double> row(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!parseValue(values[i], row[i])) return rows;
    }
    if (!rows.empty() && row.size() != rows.front().size()) return rows;
    rows.push_back(std::move(row));
  }
  return rows;
}

double colourScale(const std::vector<std::vector<double>>& sample, const ColumnLayout& layout) {
  double highest = 0;
  bool whole = true;
  for (const auto& row : sample) {
    for (std::size_t c = 0; c < layout.size() && c < row.size(); ++c) {
      const ColumnRole r = layout.roles[c];
      if (r != ColumnRole::Red && r != ColumnRole::Green && r != ColumnRole::Blue) continue;
      highest = std::max(highest, row[c]);
      whole = whole && row[c] == std::floor(row[c]);
    }
  }
  if (highest > 255) return 255.0 / 65535.0;
  if (highest <= 1 && !whole) return 255.0;
  return 1.0;
}

core::Result<TextAppend> appendTextPoints(const TextBody& body, const ColumnLayout& layout, double colourFactor,
                                          bool dropInvalid, core::PointCloud& cloud) {
  const std::size_t base = cloud.pointCount();
  const std::size_t parts = 4 * std::max(1u, std::thread::hardware_concurrency());
  const std::vector<LineChunk> chunks = indexLines(body.begin, body.end, parts);
  std::size_t total = 0;
  for (const LineChunk& c : chunks) total += c.lineCount;
  const std::size_t n = base + total;
  cloud.positions.resize(n);
  if (layout.has(ColumnRole::NX)) cloud.normals.resize(n);
  if (layout.has(ColumnRole::Red)) cloud.colours.resize(n);
  if (layout.has(ColumnRole::Alpha)) cloud.alpha.resize(n);
  if (layout.has(ColumnRole::Intensity)) cloud.intensity.resize(n);
  std::vector<core::ExtraField*> extras(layout.size(), nullptr);
  for (std::size_t c = 0; c < layout.size(); ++c) {
    if (layout.roles[c] != ColumnRole::Extra) continue;
    if (!cloud.findExtraField(layout.names[c])) {
      core::ExtraField f;
      f.name = layout.names[c];
      f.sourceType = core::ScalarType::Float64;
      cloud.extraFields.push_back(std::move(f));
    }
  }
  for (std::size_t c = 0; c < layout.size(); ++c) {  // after every push_back: the pointers stay
    if (layout.roles[c] != ColumnRole::Extra) continue;
    for (core::ExtraField& f : cloud.extraFields) {
      if (f.name == layout.names[c]) extras[c] = &f;
    }
    extras[c]->values.resize(n);
  }
  std::vector<std::uint8_t> bad(dropInvalid ? n : 0, 0);
  std::vector<LineFailure> failures(chunks.size());
  const Eigen::Vector3d origin = cloud.origin;
  const auto colour = [&](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::round(v * colourFactor), 0.0, 255.0));
  };
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t k) {
    std::vector<std::string_view> values;
    forEachLine(chunks[k], [&](std::uint64_t ordinal, const char* lineBegin, const char* lineEnd) {
      const std::size_t i = base + ordinal;
      const auto fail = [&](std::string message) {
        if (dropInvalid) {
          bad[i] = 1;
          return true;
        }
        failures[k] = {k, lineBegin, std::move(message)};
        return false;
      };
      splitValues(std::string_view(lineBegin, static_cast<std::size_t>(lineEnd - lineBegin)), body.separator, values);
      if (values.size() != layout.size()) {
        return fail(std::to_string(values.size()) + " values where the columns (" + layout.describe() + ") need " +
                    std::to_string(layout.size()) + " (--drop-invalid drops such lines)");
      }
      for (std::size_t c = 0; c < values.size(); ++c) {
        double v;
        if (!parseValue(values[c], v)) {
          return fail(quoted(values[c]) + " is not a number (column " + std::to_string(c + 1) + ", " + layout.names[c] +
                      ")");
        }
        const ColumnRole role = layout.roles[c];
        if (role != ColumnRole::Extra && role != ColumnRole::Skip && role != ColumnRole::Intensity &&
            !std::isfinite(v)) {
          return fail(quoted(values[c]) + " in column " + std::to_string(c + 1) + " (" + layout.names[c] +
                      ") is not finite (--drop-invalid drops such lines)");
        }
        switch (role) {
          case ColumnRole::X:
            cloud.positions[i].x = static_cast<float>(v - origin.x());
            break;
          case ColumnRole::Y:
            cloud.positions[i].y = static_cast<float>(v - origin.y());
            break;
          case ColumnRole::Z:
            cloud.positions[i].z = static_cast<float>(v - origin.z());
            break;
          case ColumnRole::NX:
            cloud.normals[i].x = static_cast<float>(v);
            break;
          case ColumnRole::NY:
            cloud.normals[i].y = static_cast<float>(v);
            break;
          case ColumnRole::NZ:
            cloud.normals[i].z = static_cast<float>(v);
            break;
          case ColumnRole::Red:
            cloud.colours[i].r = colour(v);
            break;
          case ColumnRole::Green:
            cloud.colours[i].g = colour(v);
            break;
          case ColumnRole::Blue:
            cloud.colours[i].b = colour(v);
            break;
          case ColumnRole::Alpha:
            cloud.alpha[i] = colour(v);
            break;
          case ColumnRole::Intensity:
            cloud.intensity[i] = static_cast<float>(v);
            break;
          case ColumnRole::Extra:
            extras[c]->values[i] = v;
            break;
          case ColumnRole::Skip:
            break;
        }
      }
      const core::Vec3f& p = cloud.positions[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        return fail("the coordinates lie beyond a float's range from the first point");
      }
      return true;
    });
  });
  for (const LineFailure& f : failures) {
    if (f.line) {
      cloud.resize(base);
      return core::makeLineError(ErrorCode::Malformed, f.message, body.path, lineNumberAt(body.file, f.line));
    }
  }
  TextAppend result;
  if (dropInvalid) {
    result.dropped = static_cast<std::size_t>(std::count(bad.begin(), bad.end(), std::uint8_t{1}));
    if (result.dropped > 0) cloud.removePoints(bad);
  }
  result.appended = total - result.dropped;
  return result;
}

}  // namespace pcan::io
