// PCF and PMF: docs/formats.md, "PCF" and "PMF". Arrays are stored as contiguous blocks (structure
// of arrays) so loading is a bounds check and a memcpy per attribute.
#include "io/packet/pcf.h"


#include <filesystem>

#include "core/ids.h"
#include "io/common/atomic_file.h"
#include "io/common/byte_reader.h"
#include "io/common/mapped_file.h"
#include "io/packet/packet_format.h"
#include "io/packet/packet_writer_util.h"

namespace pcan::io {

using core::ErrorCode;
using namespace packet;

namespace {

std::uint32_t flagsOf(const core::PointCloud& c) {
  std::uint32_t f = 0;
  if (c.hasNormals()) f |= kHasNormals;
  if (c.hasColours()) f |= kHasColours;
  if (c.hasAlpha()) f |= kHasAlpha;
  if (c.hasIntensity()) f |= kHasIntensity;
  if (c.hasCurvature()) f |= kHasCurvature;
  if (c.hasScanGrid()) f |= kHasScanGrid;
  return f;
}

core::Status writePcf(const std::string& path, const core::PointCloud& c, const std::vector<std::string>& pmfNames) {
  if (auto s = c.validate(); !s) return s;
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.error();
  auto& out = w.value();
  core::Status s = writePreamble(out, kPcfMagic, kVersion);
  if (s) s = out.writeValue(static_cast<std::uint64_t>(c.pointCount()));
  if (s) s = out.writeValue(static_cast<std::uint32_t>(pmfNames.size()));
  if (s) s = out.writeValue(flagsOf(c));
  for (int k = 0; k < 3 && s; ++k) s = out.writeValue(c.origin[k]);
  if (s) s = out.writeValue(static_cast<std::uint32_t>(c.extraFields.size()));
  for (const auto& name : pmfNames) {
    if (s) s = writeString(out, name);
  }
  for (const auto& f : c.extraFields) {
    if (s) s = writeString(out, f.name);
    if (s) s = out.writeValue(static_cast<std::uint8_t>(f.sourceType));
  }
  if (s) s = writeArray(out, c.positions);
  if (s) s = writeArray(out, c.normals);
  if (s) s = writeArray(out, c.colours);
  if (s) s = writeArray(out, c.alpha);
  if (s) s = writeArray(out, c.intensity);
  if (s) s = writeArray(out, c.curvature);
  if (s) s = writeArray(out, c.scanIndex);
  if (s) s = writeArray(out, c.row);
  if (s) s = writeArray(out, c.col);
  for (const auto& f : c.extraFields) {
    if (s) s = writeArray(out, f.values);
  }
  if (!s) return s;
  return out.commit();
}

template <typename A>
core::Status readBlock(ByteReader& in, A& array, std::uint64_t count, const char* what) {
  if (auto s = in.require(count, sizeof(typename A::value_type), what); !s) return s;
  array.resize(static_cast<std::size_t>(count));
  return in.readArray(array.data(), count, what);
}

}  // namespace

core::Status writePmf(const std::string& path, const core::PanoramicMap& m) {
  if (m.colours.size() != m.pixelCount() || m.intensity.size() != m.pixelCount() ||
      m.pointIndex.size() != m.pixelCount()) {
    return core::makeError(ErrorCode::InvalidArgument, "map pixel arrays do not hold rows*cols entries", path);
  }
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.error();
  auto& out = w.value();
  core::Status s = writePreamble(out, kPmfMagic, kVersion);
  if (s) s = out.writeValue(m.rows);
  if (s) s = out.writeValue(m.cols);
  for (int r = 0; r < 4 && s; ++r) {
    for (int c = 0; c < 4 && s; ++c) s = out.writeValue(m.registration(r, c));
  }
  for (int k = 0; k < 3 && s; ++k) s = out.writeValue(m.viewpoint[k]);
  for (int r = 0; r < 3 && s; ++r) {
    for (int c = 0; c < 3 && s; ++c) s = out.writeValue(m.axes(r, c));
  }
  if (s) s = out.writeValue(static_cast<std::uint32_t>(m.hasColour ? 1 : 0));
  if (s) s = writeString(out, m.name);
  if (s) s = writeArray(out, m.colours);
  if (s) s = writeArray(out, m.intensity);
  if (s) s = writeArray(out, m.pointIndex);
  if (!s) return s;
  return out.commit();
}

namespace {

core::Result<core::PanoramicMap> readPmf(ByteReader& in) {
  std::uint32_t version = 0;
  if (auto s = in.readPreamble(kPmfMagic, kVersion, version); !s) return s.error();
  core::PanoramicMap m;
  core::Status s = in.read(m.rows, "rows");
  if (s) s = in.read(m.cols, "cols");
  for (int r = 0; r < 4 && s; ++r) {
    for (int c = 0; c < 4 && s; ++c) s = in.read(m.registration(r, c), "registration matrix");
  }
  for (int k = 0; k < 3 && s; ++k) s = in.read(m.viewpoint[k], "viewpoint");
  for (int r = 0; r < 3 && s; ++r) {
    for (int c = 0; c < 3 && s; ++c) s = in.read(m.axes(r, c), "scanner axes");
  }
  std::uint32_t flags = 0;
  if (s) s = in.read(flags, "map flags");
  if (s && flags > 1) s = in.error(ErrorCode::Malformed, "unknown map flags " + std::to_string(flags));
  m.hasColour = flags & 1;
  if (s) s = in.readString(m.name, "map name");
  if (!s) return s.error();
  const std::uint64_t pixels = m.pixelCount();
  // All three pixel arrays must fit before any is allocated: 3 + 4 + 4 bytes per pixel.
  if (auto r = in.require(pixels, 11, "pixels (rows x cols)"); !r) return r.error();
  s = readBlock(in, m.colours, pixels, "pixel colours");
  if (s) s = readBlock(in, m.intensity, pixels, "pixel intensities");
  if (s) s = readBlock(in, m.pointIndex, pixels, "pixel point ids");
  if (!s) return s.error();
  if (in.remaining() != 0) {
    return in.error(ErrorCode::CountMismatch, std::to_string(in.remaining()) + " bytes follow the last pixel");
  }
  return m;
}

core::Result<core::PointCloud> readPcf(ByteReader& in, std::vector<std::string>& pmfNames) {
  std::uint32_t version = 0;
  if (auto s = in.readPreamble(kPcfMagic, kVersion, version); !s) return s.error();
  core::PointCloud c;
  std::uint64_t count = 0;
  std::uint32_t mapCount = 0, flags = 0, extraCount = 0;
  core::Status s = in.read(count, "point count");
  if (s && count > core::kMaxPoints) {
    s = in.error(ErrorCode::InvalidValue, "point count " + std::to_string(count) + " exceeds the " +
                                              std::to_string(core::kMaxPoints) + " points a dataset can hold");
  }
  if (s) s = in.read(mapCount, "map count");
  if (s) s = in.read(flags, "attribute flags");
  if (s && (flags & ~kKnownPcfFlags))
    s = in.error(ErrorCode::Malformed, "unknown attribute flags " + std::to_string(flags));
  for (int k = 0; k < 3 && s; ++k) s = in.read(c.origin[k], "origin");
  if (s) s = in.read(extraCount, "extra field count");
  // Every name takes at least its 2-byte length: a lying count is caught before the loop runs long.
  if (s) s = in.require(std::uint64_t{mapCount} + extraCount, 2, "map and field names");
  pmfNames.clear();
  for (std::uint32_t k = 0; k < mapCount && s; ++k) {
    std::string pmf;
    s = in.readString(pmf, "PMF name");
    if (s && (pmf.empty() || pmf.find('/') != std::string::npos || pmf == "..")) {
      s = in.error(ErrorCode::Malformed, "PMF name '" + pmf + "' must be a plain file name in the PCF's folder");
    }
    pmfNames.push_back(std::move(pmf));
  }
  for (std::uint32_t k = 0; k < extraCount && s; ++k) {
    core::ExtraField f;
    std::uint8_t type = 0;
    s = in.readString(f.name, "extra field name");
    if (s) s = in.read(type, "extra field type");
    if (s && type > static_cast<std::uint8_t>(core::ScalarType::Float64)) {
      s = in.error(ErrorCode::Malformed, "extra field '" + f.name + "' has unknown type code " + std::to_string(type));
    }
    f.sourceType = static_cast<core::ScalarType>(type);
    c.extraFields.push_back(std::move(f));
  }
  if (!s) return s.error();
  std::size_t perPoint = 12;
  if (flags & kHasNormals) perPoint += 12;
  if (flags & kHasColours) perPoint += 3;
  if (flags & kHasAlpha) perPoint += 1;
  if (flags & kHasIntensity) perPoint += 4;
  if (flags & kHasCurvature) perPoint += 4;
  if (flags & kHasScanGrid) perPoint += 10;
  perPoint += 8 * extraCount;
  if (auto r = in.require(count, perPoint, "point arrays"); !r) return r.error();
  if (count * perPoint != in.remaining()) {
    return in.error(ErrorCode::CountMismatch, "point arrays for " + std::to_string(count) + " points take " +
                                                  std::to_string(count * perPoint) + " bytes but " +
                                                  std::to_string(in.remaining()) + " remain");
  }
  s = readBlock(in, c.positions, count, "positions");
  if (s && (flags & kHasNormals)) s = readBlock(in, c.normals, count, "normals");
  if (s && (flags & kHasColours)) s = readBlock(in, c.colours, count, "colours");
  if (s && (flags & kHasAlpha)) s = readBlock(in, c.alpha, count, "alpha");
  if (s && (flags & kHasIntensity)) s = readBlock(in, c.intensity, count, "intensity");
  if (s && (flags & kHasCurvature)) s = readBlock(in, c.curvature, count, "curvature");
  if (s && (flags & kHasScanGrid)) s = readBlock(in, c.scanIndex, count, "scan index");
  if (s && (flags & kHasScanGrid)) s = readBlock(in, c.row, count, "rows");
  if (s && (flags & kHasScanGrid)) s = readBlock(in, c.col, count, "cols");
  for (auto& f : c.extraFields) {
    if (s) s = readBlock(in, f.values, count, "extra field values");
  }
  if (!s) return s.error();
  if (auto v = c.validate(); !v) {
    auto e = v.error();
    e.path = in.path();
    return e;
  }
  return c;
}

}  // namespace

core::Result<core::PanoramicMap> readPmfBuffer(const char* data, std::size_t size, const std::string& name) {
  ByteReader in(data, size, name);
  return readPmf(in);
}

core::Result<core::PointCloud> readPcfBuffer(const char* data, std::size_t size, const std::string& name,
                                             std::vector<std::string>& pmfNames) {
  ByteReader in(data, size, name);
  return readPcf(in, pmfNames);
}

namespace {

// From the file, whose mapping is closed before the next file is read.
core::Result<core::PointCloud> readPcfFile(const std::string& path, std::vector<std::string>& pmfNames) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  ByteReader in(file.value());
  return readPcf(in, pmfNames);
}

core::Result<core::PanoramicMap> readPmfFile(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  ByteReader in(file.value());
  return readPmf(in);
}

}  // namespace

namespace {

core::Status stagePacketFiles(const std::string& pcfPath, const core::Dataset& dataset, StagedFileSet& set,
                              std::vector<std::string>* pmfPaths) {
  const std::filesystem::path pcf(pcfPath);
  const std::string stem = pcf.stem().string();
  std::vector<std::string> names;
  for (std::size_t k = 0; k < dataset.maps.size(); ++k) {
    names.push_back(stem + "_map" + std::to_string(k) + ".pmf");
    const std::string path = (pcf.parent_path() / names.back()).string();
    if (auto s = writePmf(set.stage(path), dataset.maps[k]); !s) {
      auto e = s.error();
      e.path = path;
      return e;
    }
    if (pmfPaths) pmfPaths->push_back(path);
  }
  if (auto s = writePcf(set.stage(pcfPath), dataset.cloud, names); !s) {
    auto e = s.error();
    e.path = pcfPath;
    return e;
  }
  return {};
}

}  // namespace

core::Status stagePacket(const std::string& pcfPath, const core::Dataset& dataset, StagedFileSet& set) {
  return stagePacketFiles(pcfPath, dataset, set, nullptr);
}

core::Status writePacket(const std::string& pcfPath, const core::Dataset& dataset, std::vector<std::string>* pmfPaths) {
  StagedFileSet set;
  if (auto s = stagePacketFiles(pcfPath, dataset, set, pmfPaths); !s) return s;
  return set.commit();
}

core::Result<core::Dataset> readPacket(const std::string& pcfPath, core::ProgressSink* progress) {
  std::vector<std::string> names;
  auto cloud = readPcfFile(pcfPath, names);
  if (!cloud) return cloud.error();
  core::Dataset dataset;
  dataset.cloud = std::move(cloud.value());
  dataset.sourceFormat = "pcf";
  const auto folder = std::filesystem::path(pcfPath).parent_path();
  for (std::size_t k = 0; k < names.size(); ++k) {
    core::reportProgress(progress, static_cast<double>(k) / static_cast<double>(names.size()), "reading maps");
    const std::string path = (folder / names[k]).string();
    auto map = readPmfFile(path);
    if (!map) return map.error();
    dataset.maps.push_back(std::move(map.value()));
  }
  if (auto s = dataset.validate(); !s) {
    auto e = s.error();
    e.path = pcfPath;
    return e;
  }
  return dataset;
}

}  // namespace pcan::io
