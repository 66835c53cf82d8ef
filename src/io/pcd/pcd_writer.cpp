#include "io/pcd/pcd_writer.h"

#include <cmath>
#include <cstring>

#include "io/common/atomic_file.h"
#include "io/common/scalar_bytes.h"

namespace pcan::io {

namespace {

// One field of the row: its header words and how a point's bytes are made.
struct Column {
  std::string name;
  char type;
  unsigned size;
};

Column columnOf(const core::ExtraField& f) {
  using core::ScalarType;
  switch (f.sourceType) {
    case ScalarType::Int8:
      return {f.name, 'I', 1};
    case ScalarType::UInt8:
      return {f.name, 'U', 1};
    case ScalarType::Int16:
      return {f.name, 'I', 2};
    case ScalarType::UInt16:
      return {f.name, 'U', 2};
    case ScalarType::Int32:
      return {f.name, 'I', 4};
    case ScalarType::UInt32:
      return {f.name, 'U', 4};
    case ScalarType::Float32:
      return {f.name, 'F', 4};
    case ScalarType::Float64:
      return {f.name, 'F', 8};
  }
  return {f.name, 'F', 8};
}

}  // namespace

core::Status writePcd(const std::string& path, const core::PointCloud& cloud, const PcdWriteOptions& options) {
  const std::size_t n = cloud.pointCount();
  for (const auto& [name, values] : options.uint32Fields) {
    if (values.size() != n) {
      return core::makeError(core::ErrorCode::CountMismatch, "field " + name + " has another number of values", path);
    }
    if (cloud.findExtraField(name)) {
      return core::makeError(core::ErrorCode::InvalidArgument, "the cloud already has a property named " + name, path);
    }
  }
  const auto [lo, hi] = cloud.localBounds();
  const double reach = std::max((cloud.origin + lo.cast<double>()).cwiseAbs().maxCoeff(),
                                (cloud.origin + hi.cast<double>()).cwiseAbs().maxCoeff());
  const bool doubles = reach > 10000;
  std::vector<Column> columns;
  const unsigned coordinate = doubles ? 8 : 4;
  for (const char* axis : {"x", "y", "z"}) columns.push_back({axis, 'F', coordinate});
  if (cloud.hasColours()) columns.push_back({cloud.hasAlpha() ? "rgba" : "rgb", cloud.hasAlpha() ? 'U' : 'F', 4});
  if (cloud.hasNormals()) {
    for (const char* axis : {"normal_x", "normal_y", "normal_z"}) columns.push_back({axis, 'F', 4});
  }
  if (cloud.hasCurvature()) columns.push_back({"curvature", 'F', 4});
  if (cloud.hasIntensity()) columns.push_back({"intensity", 'F', 4});
  for (const core::ExtraField& f : cloud.extraFields) columns.push_back(columnOf(f));
  for (const auto& field : options.uint32Fields) columns.push_back({field.first, 'U', 4});
  std::string header = "# .PCD v0.7 - Point Cloud Data file format (pcannotate)\nVERSION 0.7\nFIELDS";
  const auto line = [&](const char* key, const auto& word) {
    header.append("\n").append(key);
    for (const Column& c : columns) header.append(" ").append(word(c));
  };
  for (const Column& c : columns) header.append(" ").append(c.name);
  line("SIZE", [](const Column& c) { return std::to_string(c.size); });
  line("TYPE", [](const Column& c) { return std::string(1, c.type); });
  line("COUNT", [](const Column&) { return std::string("1"); });
  header += "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) +
            "\nDATA binary\n";
  auto out = AtomicFileWriter::create(path);
  if (!out) return out.error();
  if (auto s = out.value().write(header); !s) return s;
  std::vector<std::uint8_t> rows;
  constexpr std::size_t kBlock = 1 << 14;
  for (std::size_t first = 0; first < n; first += kBlock) {
    rows.clear();
    for (std::size_t i = first; i < std::min(n, first + kBlock); ++i) {
      const Eigen::Vector3d p = cloud.globalPosition(i);
      for (int a = 0; a < 3; ++a) doubles ? appendBytes(rows, p[a]) : appendBytes(rows, static_cast<float>(p[a]));
      if (cloud.hasColours()) {
        const core::Rgb8 c = cloud.colours[i];
        const std::uint32_t alpha = cloud.hasAlpha() ? cloud.alpha[i] : 255;  // opaque, as PCL packs rgb
        appendBytes(rows, (alpha << 24) | (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b);
      }
      if (cloud.hasNormals()) {
        appendBytes(rows, cloud.normals[i].x);
        appendBytes(rows, cloud.normals[i].y);
        appendBytes(rows, cloud.normals[i].z);
      }
      if (cloud.hasCurvature()) appendBytes(rows, cloud.curvature[i]);
      if (cloud.hasIntensity()) appendBytes(rows, cloud.intensity[i]);
      for (const core::ExtraField& f : cloud.extraFields) appendScalar(rows, f.sourceType, f.values[i]);
      for (const auto& field : options.uint32Fields) appendBytes(rows, field.second[i]);
    }
    if (auto s = out.value().write(rows.data(), rows.size()); !s) return s;
  }
  return out.value().commit();
}

}  // namespace pcan::io
