#include "io/las/las_writer.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "io/common/atomic_file.h"
#include "io/common/scalar_bytes.h"

namespace pcan::io {

namespace {

template <typename T>
void put(std::vector<std::uint8_t>& out, std::size_t at, T v) {
  std::memcpy(out.data() + at, &v, sizeof v);
}

// The fields the reader names from a record's own bytes (las_reader.h), written back there.
const char* const kRecordFields[] = {"ReturnNumber",   "NumberOfReturns", "ScanDirectionFlag", "EdgeOfFlightLine",
                                     "Classification", "ClassFlags",      "ScanAngleRank",     "UserData",
                                     "PointSourceId",  "GpsTime",         "ScanChannel"};

bool isRecordField(const std::string& name) {
  return std::find_if(std::begin(kRecordFields), std::end(kRecordFields), [&](const char* f) { return name == f; }) !=
         std::end(kRecordFields);
}

// LAS extra-bytes data types (1.4 table 24) and their sizes.
std::pair<std::uint8_t, std::size_t> extraType(core::ScalarType t) {
  using core::ScalarType;
  switch (t) {
    case ScalarType::UInt8:
      return {1, 1};
    case ScalarType::Int8:
      return {2, 1};
    case ScalarType::UInt16:
      return {3, 2};
    case ScalarType::Int16:
      return {4, 2};
    case ScalarType::UInt32:
      return {5, 4};
    case ScalarType::Int32:
      return {6, 4};
    case ScalarType::Float32:
      return {9, 4};
    case ScalarType::Float64:
      return {10, 8};
  }
  return {10, 8};
}

std::vector<std::uint8_t> vlrHeader(const char* user, std::uint16_t record, std::size_t length, const char* what) {
  std::vector<std::uint8_t> h(54, 0);
  std::memcpy(h.data() + 2, user, std::strlen(user));
  put<std::uint16_t>(h, 18, record);
  put<std::uint16_t>(h, 20, static_cast<std::uint16_t>(length));
  std::memcpy(h.data() + 22, what, std::min<std::size_t>(31, std::strlen(what)));
  return h;
}

template <typename T>
T clampTo(double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min()),
               hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::clamp(std::round(v), lo, hi));
}

}  // namespace

std::uint8_t standardLasClass(const std::string& label) {
  static const std::map<std::string, std::uint8_t> classes = {{"ground", 2},
                                                              {"low vegetation", 3},
                                                              {"medium vegetation", 4},
                                                              {"high vegetation", 5},
                                                              {"vegetation", 5},
                                                              {"building", 6},
                                                              {"noise", 7},
                                                              {"low point", 7},
                                                              {"water", 9},
                                                              {"rail", 10},
                                                              {"road", 11},
                                                              {"road surface", 11},
                                                              {"wire", 14},
                                                              {"transmission tower", 15},
                                                              {"bridge", 17},
                                                              {"bridge deck", 17},
                                                              {"high noise", 18},
                                                              {"overhead structure", 19},
                                                              {"snow", 21}};
  std::string lower = label;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::replace(lower.begin(), lower.end(), '_', ' ');
  const auto it = classes.find(lower);
  return it == classes.end() ? 0 : it->second;
}

core::Status writeLas(const std::string& path, const core::PointCloud& cloud, const LasWriteOptions& options) {
  const std::size_t n = cloud.pointCount();
  if (!options.classification.empty() && options.classification.size() != n) {
    return core::makeError(core::ErrorCode::CountMismatch, "a class for another number of points", path);
  }
  for (const auto& [name, values] : options.uint32Fields) {
    if (values.size() != n)
      return core::makeError(core::ErrorCode::CountMismatch, "field " + name + ": another number of values", path);
  }
  const bool colour = cloud.hasColours();
  const std::uint8_t format = colour ? 7 : 6;
  const std::size_t own = colour ? 36 : 30;
  // Extra bytes: the cloud's other fields, then the caller's.
  std::vector<const core::ExtraField*> extras;
  for (const core::ExtraField& f : cloud.extraFields) {
    if (!isRecordField(f.name)) extras.push_back(&f);
  }
  std::vector<std::uint8_t> descriptors;
  std::size_t record = own;
  const auto describe = [&](const std::string& name, std::uint8_t type, std::size_t bytes) {
    std::vector<std::uint8_t> d(192, 0);
    d[2] = type;
    std::memcpy(d.data() + 4, name.data(), std::min<std::size_t>(31, name.size()));
    descriptors.insert(descriptors.end(), d.begin(), d.end());
    record += bytes;
  };
  for (const core::ExtraField* f : extras) {
    const auto [type, bytes] = extraType(f->sourceType);
    describe(f->name, type, bytes);
  }
  for (const auto& field : options.uint32Fields) describe(field.first, 5, 4);
  if (record > 0xFFFF || descriptors.size() > 0xFFFF) {
    return core::makeError(core::ErrorCode::InvalidArgument, "too many extra fields for a LAS record", path);
  }
  // Millimetres around the centre, coarser if the cloud spans more than int32 millimetres.
  const auto [lo, hi] = cloud.localBounds();
  const Eigen::Vector3d low = cloud.origin + lo.cast<double>(), high = cloud.origin + hi.cast<double>();
  const Eigen::Vector3d offset = ((low + high) / 2).array().round().matrix();
  double scale = 0.001;
  while ((high - offset).cwiseAbs().maxCoeff() / scale > 2.0e9 || (low - offset).cwiseAbs().maxCoeff() / scale > 2.0e9)
    scale *= 10;
  const auto named = [&](const char* name) { return cloud.findExtraField(name); };
  const core::ExtraField* returnNumber = named("ReturnNumber");
  const core::ExtraField* returns = named("NumberOfReturns");
  const core::ExtraField* direction = named("ScanDirectionFlag");
  const core::ExtraField* edge = named("EdgeOfFlightLine");
  const core::ExtraField* classField = named("Classification");
  const core::ExtraField* flags = named("ClassFlags");
  const core::ExtraField* angle = named("ScanAngleRank");
  const core::ExtraField* user = named("UserData");
  const core::ExtraField* source = named("PointSourceId");
  const core::ExtraField* gps = named("GpsTime");
  const core::ExtraField* channel = named("ScanChannel");
  const auto valueOr = [](const core::ExtraField* f, std::size_t i, double otherwise) {
    return f ? f->values[i] : otherwise;
  };
  std::vector<std::uint8_t> lookup;
  if (!options.classNames.empty()) {
    for (const auto& [cls, name] : options.classNames) {
      std::uint8_t entry[16] = {};
      entry[0] = cls;
      std::memcpy(entry + 1, name.data(), std::min<std::size_t>(14, name.size()));
      lookup.insert(lookup.end(), entry, entry + 16);
    }
  }
  std::vector<std::uint8_t> vlrs;
  if (!lookup.empty()) {
    const auto h = vlrHeader("LASF_Spec", 0, lookup.size(), "classification lookup");
    vlrs.insert(vlrs.end(), h.begin(), h.end());
    vlrs.insert(vlrs.end(), lookup.begin(), lookup.end());
  }
  if (!descriptors.empty()) {
    const auto h = vlrHeader("LASF_Spec", 4, descriptors.size(), "extra bytes");
    vlrs.insert(vlrs.end(), h.begin(), h.end());
    vlrs.insert(vlrs.end(), descriptors.begin(), descriptors.end());
  }
  std::vector<std::uint8_t> header(375, 0);
  std::memcpy(header.data(), "LASF", 4);
  put<std::uint16_t>(header, 6, 0x10);  // global encoding: WKT (required for formats 6-10)
  header[24] = 1;
  header[25] = 4;
  std::memcpy(header.data() + 26, "PointCloudAnnotator", 19);
  std::memcpy(header.data() + 58, "pcannotate", 10);
  put<std::uint16_t>(header, 94, 375);
  put<std::uint32_t>(header, 96, static_cast<std::uint32_t>(375 + vlrs.size()));
  put<std::uint32_t>(header, 100, (lookup.empty() ? 0u : 1u) + (descriptors.empty() ? 0u : 1u));
  header[104] = format;
  put<std::uint16_t>(header, 105, static_cast<std::uint16_t>(record));
  for (int a = 0; a < 3; ++a) {
    put<double>(header, static_cast<std::size_t>(131 + 8 * a), scale);
    put<double>(header, static_cast<std::size_t>(155 + 8 * a), offset[a]);
    put<double>(header, static_cast<std::size_t>(179 + 16 * a), n ? high[a] : 0.0);
    put<double>(header, static_cast<std::size_t>(187 + 16 * a), n ? low[a] : 0.0);
  }
  put<std::uint64_t>(header, 247, n);
  // LAS intensity is 16-bit: PTX's fractions in [0, 1] scale to it, Leica's -2048..2047 shift and
  // scale to it, whole values in range stay.
  double intensityScale = 1, intensityShift = 0;
  if (cloud.hasIntensity() && n > 0) {
    const auto [lowest, highest] = std::minmax_element(cloud.intensity.begin(), cloud.intensity.end());
    const bool fractions =
        *lowest >= 0 && *highest <= 1 &&
        std::any_of(cloud.intensity.begin(), cloud.intensity.end(), [](float v) { return v != std::floor(v); });
    if (fractions) intensityScale = 65535;
    if (*lowest < 0 && *lowest >= -2048 && *highest <= 2047) {
      intensityShift = 2048;
      intensityScale = 16;
    }
  }
  // Points by return number, in the header before the points: a pass of their own.
  std::array<std::uint64_t, 15> byReturn{};
  for (std::size_t i = 0; i < n; ++i) {
    const double rn = std::clamp(valueOr(returnNumber, i, 1), 0.0, 15.0);
    if (rn >= 1) ++byReturn[static_cast<std::size_t>(rn) - 1];
  }
  for (std::size_t r = 0; r < 15; ++r) put<std::uint64_t>(header, 255 + 8 * r, byReturn[r]);
  auto out = AtomicFileWriter::create(path);
  if (!out) return out.error();
  if (auto s = out.value().write(header.data(), header.size()); !s) return s;
  if (auto s = out.value().write(vlrs.data(), vlrs.size()); !s) return s;
  constexpr std::size_t kBlock = 1 << 16;
  std::vector<std::uint8_t> rows;
  for (std::size_t first = 0; first < n; first += kBlock) {
    rows.clear();
    for (std::size_t i = first; i < std::min(n, first + kBlock); ++i) {
      const Eigen::Vector3d p = cloud.globalPosition(i);
      for (int a = 0; a < 3; ++a) appendBytes(rows, clampTo<std::int32_t>((p[a] - offset[a]) / scale));
      appendBytes(rows, cloud.hasIntensity()
                            ? clampTo<std::uint16_t>((cloud.intensity[i] + intensityShift) * intensityScale)
                            : std::uint16_t{0});
      const auto bits = [&](const core::ExtraField* f, double otherwise, double highest) {
        return static_cast<unsigned>(std::clamp(valueOr(f, i, otherwise), 0.0, highest));
      };
      appendBytes(rows, static_cast<std::uint8_t>(bits(returnNumber, 1, 15) | (bits(returns, 1, 15) << 4)));
      appendBytes(rows, static_cast<std::uint8_t>(bits(flags, 0, 15) | (bits(channel, 0, 3) << 4) |
                                                  (bits(direction, 0, 1) << 6) | (bits(edge, 0, 1) << 7)));
      const double cls = !options.classification.empty() ? options.classification[i] : valueOr(classField, i, 0);
      appendBytes(rows, clampTo<std::uint8_t>(cls));
      appendBytes(rows, clampTo<std::uint8_t>(valueOr(user, i, 0)));
      appendBytes(rows, clampTo<std::int16_t>(valueOr(angle, i, 0) / 0.006));
      appendBytes(rows, clampTo<std::uint16_t>(valueOr(source, i, 0)));
      appendBytes(rows, valueOr(gps, i, 0));
      if (colour) {
        for (std::uint8_t c : {cloud.colours[i].r, cloud.colours[i].g, cloud.colours[i].b}) {
          appendBytes(rows, static_cast<std::uint16_t>(c * 257));
        }
      }
      for (const core::ExtraField* f : extras) appendScalar(rows, f->sourceType, f->values[i]);
      for (const auto& field : options.uint32Fields) appendBytes(rows, field.second[i]);
    }
    if (auto s = out.value().write(rows.data(), rows.size()); !s) return s;
  }
  return out.value().commit();
}

}  // namespace pcan::io
