#include "io/dataset_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "io/e57/e57_reader.h"
#include "io/las/las_reader.h"
#include "io/las/las_writer.h"
#include "io/packet/pcf.h"
#include "io/pcd/pcd_reader.h"
#include "io/pcd/pcd_writer.h"
#include "io/ply/ply_reader.h"
#include "io/ply/ply_writer.h"
#include "io/ptx/ptx_reader.h"
#include "io/text/text_readers.h"

namespace pcan::io {

using core::ErrorCode;

constexpr const char* kKnownExtensions = ".ply, .ptx, .pcf, .pcd, .pts, .xyz, .txt, .csv, .asc, .las, .e57";

core::Result<FileFormat> formatFromName(const std::string& rawName) {
  std::string name = rawName;
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name == "ply") return FileFormat::Ply;
  if (name == "ptx") return FileFormat::Ptx;
  if (name == "pcf") return FileFormat::Pcf;
  if (name == "pcd") return FileFormat::Pcd;
  if (name == "pts") return FileFormat::Pts;
  if (name == "xyz" || name == "txt" || name == "csv" || name == "asc") return FileFormat::Xyz;
  if (name == "las" || name == "laz") return FileFormat::Las;
  if (name == "e57") return FileFormat::E57;
  return core::makeError(ErrorCode::UnknownFormat, "unknown format '" + rawName +
                                                       "'; known formats: ply, ptx, pcf, pcd, pts, xyz (txt, csv, asc), las, e57");
}

core::Result<FileFormat> formatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.empty()) {
    return core::makeError(ErrorCode::UnknownFormat,
                           "no file extension to tell the format; known: " + std::string(kKnownExtensions), path);
  }
  auto f = formatFromName(ext.substr(1));
  if (!f)
    return core::makeError(ErrorCode::UnknownFormat, "unknown extension '" + ext + "'; known: " + kKnownExtensions,
                           path);
  return f;
}

const char* formatName(FileFormat format) {
  switch (format) {
    case FileFormat::Ply:
      return "ply";
    case FileFormat::Ptx:
      return "ptx";
    case FileFormat::Pcf:
      return "pcf";
    case FileFormat::Pcd:
      return "pcd";
    case FileFormat::Pts:
      return "pts";
    case FileFormat::Xyz:
      return "xyz";
    case FileFormat::Las:
      return "las";
    case FileFormat::E57:
      return "e57";
  }
  return "?";
}

namespace {
// Float offsets keep 1 mm up to 8 km from the origin. Points much farther (files of unrelated
// places loaded together) are kept but the user is told how much precision they lost.
void noteLostPrecision(core::Dataset& dataset) {
  constexpr float kMillimetreRange = 8192.0f;
  const auto [lo, hi] = dataset.cloud.localBounds();
  const float reach = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  if (reach <= kMillimetreRange) return;
  const double ulpMm = static_cast<double>(reach) * 1.2e-7 * 1000.0;
  dataset.notes.push_back("points lie up to " + std::to_string(static_cast<long long>(reach / 1000.0f)) +
                          " km from the origin: positions keep only about " + std::to_string(ulpMm).substr(0, 5) +
                          " mm precision (load distant datasets separately)");
}
}  // namespace

core::Result<core::Dataset> readDataset(const std::vector<std::string>& paths, const ReadOptions& options) {
  if (paths.empty()) return core::makeError(ErrorCode::InvalidArgument, "no input file");
  auto first = formatFromPath(paths[0]);
  if (!first) return first.error();
  for (const auto& p : paths) {
    auto f = formatFromPath(p);
    if (!f) return f.error();
    if (paths.size() > 1 && f.value() != FileFormat::Ptx) {
      return core::makeError(ErrorCode::InvalidArgument,
                             "only PTX files can be loaded together into one dataset, and this one of the " +
                                 std::to_string(paths.size()) + " inputs is not PTX",
                             p);
    }
  }
  auto loaded = [&]() -> core::Result<core::Dataset> {
    switch (first.value()) {
      case FileFormat::Ply:
        return readPly(paths[0], {options.dropNonFinite, options.progress});
      case FileFormat::Ptx:
        return readPtx(paths, {options.dropNonFinite, options.progress, options.partial});
      case FileFormat::Pcf:
        return readPacket(paths[0], options.progress);
      case FileFormat::Pcd:
        return readPcd(paths[0]);
      case FileFormat::Pts:
        return readPts(paths[0], {options.columns, options.dropNonFinite});
      case FileFormat::Xyz:
        return readXyz(paths[0], {options.columns, options.dropNonFinite});
      case FileFormat::Las:
        return readLas(paths[0]);
      case FileFormat::E57:
        return readE57(paths[0]);
    }
    return core::makeError(ErrorCode::UnknownFormat, "unknown format", paths[0]);
  }();
  if (!loaded.ok()) return loaded;
  noteLostPrecision(loaded.value());
  return loaded;
}

core::Status saveDataset(const std::string& path, const core::Dataset& dataset, const SaveOptions& options) {
  FileFormat format;
  if (options.format) {
    format = *options.format;
  } else {
    auto f = formatFromPath(path);
    if (!f) return f.error();
    format = f.value();
  }
  switch (format) {
    case FileFormat::Ply: {
      PlyWriteOptions ply;
      ply.ascii = options.ascii;
      ply.progress = options.progress;
      return writePly(path, dataset.cloud, ply);
    }
    case FileFormat::Pcf:
      return writePacket(path, dataset);
    case FileFormat::Pcd:
      return writePcd(path, dataset.cloud);
    case FileFormat::Las:
      return writeLas(path, dataset.cloud);
    case FileFormat::Ptx:
    case FileFormat::Pts:
    case FileFormat::Xyz:
    case FileFormat::E57:
      break;
  }
  return core::makeError(ErrorCode::InvalidArgument,
                         std::string(formatName(format)) + " is an input format only; write ply, pcd, las or pcf", path);
}

}  // namespace pcan::io
