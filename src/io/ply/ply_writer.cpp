// PLY writer: docs/formats.md, "PLY". Rows are formatted in parallel blocks, written in order.
#include "io/ply/ply_writer.h"

#include <tbb/parallel_for.h>

#include <array>
#include <charconv>
#include <cstring>
#include <functional>

#include "io/common/atomic_file.h"

namespace pcan::io {

using core::ScalarType;

namespace {

// One output property: its header name, type, and how to fetch point i's value.
struct OutProperty {
  std::string name;
  ScalarType type;
  std::function<double(std::size_t)> value;  // used by the generic path only
};

template <typename T>
void appendBinary(std::string& out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
void appendText(std::string& out, T v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(end - buf));
}

void appendAs(std::string& out, ScalarType type, double v, bool ascii) {
  auto emit = [&](auto typed) {
    if (ascii) {
      if constexpr (sizeof(typed) == 1) {
        appendText(out, static_cast<int>(typed));
      } else {
        appendText(out, typed);
      }
    } else {
      appendBinary(out, typed);
    }
  };
  switch (type) {
    case ScalarType::Int8:
      emit(static_cast<std::int8_t>(v));
      break;
    case ScalarType::UInt8:
      emit(static_cast<std::uint8_t>(v));
      break;
    case ScalarType::Int16:
      emit(static_cast<std::int16_t>(v));
      break;
    case ScalarType::UInt16:
      emit(static_cast<std::uint16_t>(v));
      break;
    case ScalarType::Int32:
      emit(static_cast<std::int32_t>(v));
      break;
    case ScalarType::UInt32:
      emit(static_cast<std::uint32_t>(v));
      break;
    case ScalarType::Float32:
      emit(static_cast<float>(v));
      break;
    case ScalarType::Float64:
      emit(v);
      break;
  }
}

std::vector<OutProperty> chooseProperties(const core::PointCloud& c) {
  std::vector<OutProperty> props;
  const bool needDouble = c.origin != Eigen::Vector3d::Zero();
  const ScalarType coordType = needDouble ? ScalarType::Float64 : ScalarType::Float32;
  // Coordinates: with a zero origin the float offset is the value itself, written exactly.
  props.push_back(
      {"x", coordType, [&c](std::size_t i) { return c.origin.x() + static_cast<double>(c.positions[i].x); }});
  props.push_back(
      {"y", coordType, [&c](std::size_t i) { return c.origin.y() + static_cast<double>(c.positions[i].y); }});
  props.push_back(
      {"z", coordType, [&c](std::size_t i) { return c.origin.z() + static_cast<double>(c.positions[i].z); }});
  if (c.hasNormals()) {
    props.push_back({"nx", ScalarType::Float32, [&c](std::size_t i) { return static_cast<double>(c.normals[i].x); }});
    props.push_back({"ny", ScalarType::Float32, [&c](std::size_t i) { return static_cast<double>(c.normals[i].y); }});
    props.push_back({"nz", ScalarType::Float32, [&c](std::size_t i) { return static_cast<double>(c.normals[i].z); }});
  }
  if (c.hasColours()) {
    props.push_back({"red", ScalarType::UInt8, [&c](std::size_t i) { return static_cast<double>(c.colours[i].r); }});
    props.push_back({"green", ScalarType::UInt8, [&c](std::size_t i) { return static_cast<double>(c.colours[i].g); }});
    props.push_back({"blue", ScalarType::UInt8, [&c](std::size_t i) { return static_cast<double>(c.colours[i].b); }});
  }
  if (c.hasAlpha())
    props.push_back({"alpha", ScalarType::UInt8, [&c](std::size_t i) { return static_cast<double>(c.alpha[i]); }});
  if (c.hasIntensity())
    props.push_back(
        {"intensity", ScalarType::Float32, [&c](std::size_t i) { return static_cast<double>(c.intensity[i]); }});
  if (c.hasCurvature())
    props.push_back(
        {"curvature", ScalarType::Float32, [&c](std::size_t i) { return static_cast<double>(c.curvature[i]); }});
  if (c.hasScanGrid()) {
    props.push_back({"scan", ScalarType::UInt16, [&c](std::size_t i) { return static_cast<double>(c.scanIndex[i]); }});
    props.push_back({"row", ScalarType::UInt32, [&c](std::size_t i) { return static_cast<double>(c.row[i]); }});
    props.push_back({"col", ScalarType::UInt32, [&c](std::size_t i) { return static_cast<double>(c.col[i]); }});
  }
  for (const auto& field : c.extraFields) {
    props.push_back({field.name, field.sourceType, [&field](std::size_t i) { return field.values[i]; }});
  }
  return props;
}

std::string makeHeader(const core::PointCloud& cloud, const std::vector<OutProperty>& props,
                       const PlyWriteOptions& options) {
  std::string h = "ply\nformat ";
  h += options.ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  h += "comment written by PointCloudAnnotator\n";
  for (const auto& c : options.comments) h += "comment " + c + "\n";
  h += "element vertex " + std::to_string(cloud.pointCount()) + "\n";
  for (const auto& p : props) h += "property " + std::string(core::plyTypeName(p.type)) + " " + p.name + "\n";
  h += "end_header\n";
  return h;
}

// Fast path for the common float layout: one memcpy-style row build without std::function calls.
bool formatFastBinaryRow(const core::PointCloud& c, std::size_t i, std::string& out) {
  appendBinary(out, c.positions[i].x);
  appendBinary(out, c.positions[i].y);
  appendBinary(out, c.positions[i].z);
  if (c.hasNormals()) {
    appendBinary(out, c.normals[i].x);
    appendBinary(out, c.normals[i].y);
    appendBinary(out, c.normals[i].z);
  }
  if (c.hasColours()) {
    out.push_back(static_cast<char>(c.colours[i].r));
    out.push_back(static_cast<char>(c.colours[i].g));
    out.push_back(static_cast<char>(c.colours[i].b));
  }
  return true;
}

}  // namespace

core::Status writePly(const std::string& path, const core::PointCloud& cloud, const PlyWriteOptions& options) {
  auto writer = AtomicFileWriter::create(path);
  if (!writer) return writer.error();
  AtomicFileWriter& out = writer.value();
  const auto props = chooseProperties(cloud);
  if (auto s = out.write(makeHeader(cloud, props, options)); !s) return s;

  const bool fast = !options.ascii && cloud.origin == Eigen::Vector3d::Zero() && !cloud.hasAlpha() &&
                    !cloud.hasIntensity() && !cloud.hasCurvature() && !cloud.hasScanGrid() && cloud.extraFields.empty();
  const std::size_t n = cloud.pointCount();
  constexpr std::size_t kBlock = 1 << 16;
  constexpr std::size_t kBlocksPerRound = 8;  // formatted in parallel, then written in order
  std::vector<std::string> buffers(kBlocksPerRound);
  for (std::size_t roundStart = 0; roundStart < n; roundStart += kBlock * kBlocksPerRound) {
    tbb::parallel_for(std::size_t{0}, kBlocksPerRound, [&](std::size_t b) {
      std::string& buf = buffers[b];
      buf.clear();
      const std::size_t first = roundStart + b * kBlock;
      const std::size_t last = std::min(n, first + kBlock);
      for (std::size_t i = first; i < last; ++i) {
        if (fast) {
          formatFastBinaryRow(cloud, i, buf);
          continue;
        }
        for (std::size_t k = 0; k < props.size(); ++k) {
          if (options.ascii && k > 0) buf.push_back(' ');
          appendAs(buf, props[k].type, props[k].value(i), options.ascii);
        }
        if (options.ascii) buf.push_back('\n');
      }
    });
    for (const auto& buf : buffers) {
      if (auto s = out.write(buf); !s) return s;
    }
    core::reportProgress(
        options.progress,
        static_cast<double>(std::min(n, roundStart + kBlock * kBlocksPerRound)) / static_cast<double>(n),
        "writing PLY");
    if (core::cancelRequested(options.progress)) return core::makeError(core::ErrorCode::Cancelled, "cancelled", path);
  }
  return out.commit();
}

}  // namespace pcan::io
