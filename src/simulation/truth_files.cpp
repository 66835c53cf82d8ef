#include "simulation/truth_files.h"

#include <bit>
#include <cstring>

#include "io/common/atomic_file.h"
#include "io/common/json_value.h"
#include "io/common/json_writer.h"
#include "io/common/mapped_file.h"

namespace pcan::simulation {

static_assert(std::endian::native == std::endian::little, "truth files are little-endian uint32 arrays");

namespace {

using io::jsonNumber;
using io::jsonString;
using io::JsonValue;

std::string jsonVector(const Eigen::Vector3d& v) {
  std::string out = "[";
  out += jsonNumber(v.x()) + ", " + jsonNumber(v.y()) + ", " + jsonNumber(v.z()) + "]";
  return out;
}

core::Error truthError(const std::string& path, const std::string& what) {
  return core::makeError(core::ErrorCode::Malformed, what, path);
}

// Typed access to truth.json members, each failure naming the member.
struct Reader {
  const std::string& path;

  core::Result<const JsonValue*> member(const JsonValue& object, const char* key) const {
    const JsonValue* v = object.find(key);
    if (!v) return truthError(path, std::string("missing member \"") + key + "\"");
    return v;
  }
  core::Result<double> number(const JsonValue& object, const char* key) const {
    auto v = member(object, key);
    if (!v) return v.error();
    const double* d = v.value()->asNumber();
    if (!d) return truthError(path, std::string("\"") + key + "\" is not a number");
    return *d;
  }
  core::Result<std::string> text(const JsonValue& object, const char* key) const {
    auto v = member(object, key);
    if (!v) return v.error();
    const std::string* s = v.value()->asString();
    if (!s) return truthError(path, std::string("\"") + key + "\" is not a string");
    return *s;
  }
  core::Status numbers(const JsonValue& object, const char* key, double* out, std::size_t count) const {
    auto v = member(object, key);
    if (!v) return v.error();
    const JsonValue::Array* a = v.value()->asArray();
    if (!a || a->size() != count) {
      return truthError(path, std::string("\"") + key + "\" is not an array of " + std::to_string(count) + " numbers");
    }
    for (std::size_t i = 0; i < count; ++i) {
      const double* d = (*a)[i].asNumber();
      if (!d) return truthError(path, std::string("\"") + key + "\" holds a non-number");
      out[i] = *d;
    }
    return {};
  }
  core::Result<const JsonValue::Array*> array(const JsonValue& object, const char* key) const {
    auto v = member(object, key);
    if (!v) return v.error();
    const JsonValue::Array* a = v.value()->asArray();
    if (!a) return truthError(path, std::string("\"") + key + "\" is not an array");
    return a;
  }
};

core::Result<TruthScan> parseScan(const Reader& r, const JsonValue& s) {
  TruthScan scan;
  double rows = 0, cols = 0, inFile = 0;
  auto ptx = r.text(s, "ptx");
  auto truthFile = r.text(s, "truth");
  if (!ptx) return ptx.error();
  if (!truthFile) return truthFile.error();
  for (auto [key, out] : {std::pair{"rows", &rows}, std::pair{"cols", &cols}, std::pair{"scanInFile", &inFile},
                          std::pair{"yawRad", &scan.yaw}}) {
    auto v = r.number(s, key);
    if (!v) return v.error();
    *out = v.value();
  }
  if (auto st = r.numbers(s, "position", scan.position.data(), 3); !st) return st.error();
  if (!(rows >= 1 && cols >= 1 && rows <= 1e6 && cols <= 1e6 && inFile >= 0 && inFile < 65536)) {
    return truthError(r.path, "scan rows, cols or scanInFile out of range");
  }
  scan.ptxFile = ptx.value();
  scan.truthFile = truthFile.value();
  scan.rows = static_cast<std::uint32_t>(rows);
  scan.cols = static_cast<std::uint32_t>(cols);
  scan.scanInFile = static_cast<std::uint32_t>(inFile);
  return scan;
}

core::Result<TruthInstance> parseInstance(const Reader& r, const JsonValue& o) {
  TruthInstance t;
  auto id = r.number(o, "instance");
  auto cls = r.text(o, "class");
  auto object = r.text(o, "object");
  auto type = r.text(o, "primitive");
  if (!id) return id.error();
  if (!cls) return cls.error();
  if (!object) return object.error();
  if (!type) return type.error();
  if (!(id.value() >= 0 && id.value() < 4294967295.0)) return truthError(r.path, "instance id out of range");
  t.instance = static_cast<std::uint32_t>(id.value());
  t.className = cls.value();
  t.objectName = object.value();
  bool known = false;
  for (std::uint8_t code = 1; code <= 5; ++code) {
    const auto pt = core::primitiveTypeFromCode(code);
    if (pt && core::primitiveTypeName(*pt) == type.value()) {
      t.primitive.type = *pt;
      known = true;
    }
  }
  if (!known) return truthError(r.path, "unknown primitive \"" + type.value() + "\"");
  const auto count = static_cast<std::size_t>(core::primitiveParameterCount(t.primitive.type));
  if (auto st = r.numbers(o, "parameters", t.primitive.parameters.data(), count); !st) return st.error();
  double bounds[6];
  if (auto st = r.numbers(o, "bounds", bounds, 6); !st) return st.error();
  t.boundsMin = {bounds[0], bounds[1], bounds[2]};
  t.boundsMax = {bounds[3], bounds[4], bounds[5]};
  return t;
}

}  // namespace

const TruthInstance* Truth::find(std::uint32_t instance) const {
  // Ids are 1..n in order as the simulator writes them; fall back to a search otherwise.
  if (instance >= 1 && instance <= instances.size() && instances[instance - 1].instance == instance) {
    return &instances[instance - 1];
  }
  for (const auto& t : instances) {
    if (t.instance == instance) return &t;
  }
  return nullptr;
}

Truth describeTruth(const Scene& scene, const std::vector<ScannerPose>& poses, const ScanSettings& settings,
                    const std::vector<TruthScan>& files) {
  Truth truth;
  truth.seed = settings.seed;
  truth.rangeNoiseM = settings.rangeNoiseM;
  truth.scans = files;
  for (std::size_t k = 0; k < truth.scans.size() && k < poses.size(); ++k) {
    truth.scans[k].rows = settings.rows;
    truth.scans[k].cols = settings.cols;
    truth.scans[k].position = poses[k].position;
    truth.scans[k].yaw = poses[k].yaw;
  }
  for (const SceneSurface& s : scene.surfaces()) {
    const auto [lo, hi] = boundsOf(s.shape);
    truth.instances.push_back({s.instanceId, s.className, s.objectName, primitiveOf(s.shape), lo, hi});
  }
  return truth;
}

core::Status writeTruthJson(const std::string& path, const Truth& truth) {
  std::string j = "{\n  \"format\": \"pcannotate-simulation-truth\",\n  \"version\": 1,\n";
  j += "  \"seed\": " + std::to_string(truth.seed) + ",\n";
  j += "  \"rangeNoiseM\": " + jsonNumber(truth.rangeNoiseM) + ",\n  \"scans\": [\n";
  for (std::size_t k = 0; k < truth.scans.size(); ++k) {
    const TruthScan& s = truth.scans[k];
    j += "    {\"ptx\": " + jsonString(s.ptxFile) + ", \"scanInFile\": " + std::to_string(s.scanInFile) +
         ", \"truth\": " + jsonString(s.truthFile) + ", \"rows\": " + std::to_string(s.rows) +
         ", \"cols\": " + std::to_string(s.cols) + ", \"position\": " + jsonVector(s.position) +
         ", \"yawRad\": " + jsonNumber(s.yaw) + "}" + (k + 1 < truth.scans.size() ? ",\n" : "\n");
  }
  j += "  ],\n  \"instances\": [\n";
  for (std::size_t k = 0; k < truth.instances.size(); ++k) {
    const TruthInstance& t = truth.instances[k];
    std::string params;
    for (int i = 0; i < core::primitiveParameterCount(t.primitive.type); ++i) {
      if (i > 0) params += ", ";
      params += jsonNumber(t.primitive.parameters[static_cast<std::size_t>(i)]);
    }
    j += "    {\"instance\": " + std::to_string(t.instance) + ", \"class\": " + jsonString(t.className) +
         ", \"object\": " + jsonString(t.objectName) +
         ", \"primitive\": " + jsonString(std::string(core::primitiveTypeName(t.primitive.type))) +
         ", \"parameters\": [" + params + "], \"bounds\": [" + jsonNumber(t.boundsMin.x()) + ", " +
         jsonNumber(t.boundsMin.y()) + ", " + jsonNumber(t.boundsMin.z()) + ", " + jsonNumber(t.boundsMax.x()) + ", " +
         jsonNumber(t.boundsMax.y()) + ", " + jsonNumber(t.boundsMax.z()) + "]}" +
         (k + 1 < truth.instances.size() ? ",\n" : "\n");
  }
  j += "  ]\n}\n";
  auto writer = io::AtomicFileWriter::create(path);
  if (!writer) return writer.error();
  if (auto s = writer.value().write(j); !s) return s;
  return writer.value().commit();
}

core::Result<Truth> readTruthJson(const std::string& path) {
  auto file = io::MappedFile::open(path);
  if (!file) return file.error();
  return parseTruthJson(std::string_view(file.value().data(), file.value().size()), path);
}

core::Result<Truth> parseTruthJson(std::string_view text, const std::string& path) {
  auto doc = io::parseJson(text, path);
  if (!doc) return doc.error();
  const JsonValue& root = doc.value();
  const Reader r{path};
  auto format = r.text(root, "format");
  if (!format) return format.error();
  if (format.value() != "pcannotate-simulation-truth") {
    return core::makeError(core::ErrorCode::UnknownFormat, "not a simulation truth file", path);
  }
  auto version = r.number(root, "version");
  if (!version) return version.error();
  if (version.value() != 1) {
    return core::makeError(core::ErrorCode::UnsupportedVersion, "truth version is not 1", path);
  }
  Truth truth;
  auto seed = r.number(root, "seed");
  auto noise = r.number(root, "rangeNoiseM");
  if (!seed) return seed.error();
  if (!noise) return noise.error();
  if (!(seed.value() >= 0 && seed.value() < 1.8e19)) return truthError(path, "seed out of range");
  truth.seed = static_cast<std::uint64_t>(seed.value());
  truth.rangeNoiseM = noise.value();
  auto scans = r.array(root, "scans");
  if (!scans) return scans.error();
  for (const JsonValue& s : *scans.value()) {
    auto scan = parseScan(r, s);
    if (!scan) return scan.error();
    truth.scans.push_back(std::move(scan.value()));
  }
  auto instances = r.array(root, "instances");
  if (!instances) return instances.error();
  for (const JsonValue& o : *instances.value()) {
    auto t = parseInstance(r, o);
    if (!t) return t.error();
    truth.instances.push_back(std::move(t.value()));
  }
  return truth;
}

core::Status writePixelTruth(const std::string& path, const core::Array<std::uint32_t>& instances) {
  auto writer = io::AtomicFileWriter::create(path);
  if (!writer) return writer.error();
  if (auto s = writer.value().write(instances.data(), instances.size() * sizeof(std::uint32_t)); !s) return s;
  return writer.value().commit();
}

core::Result<core::Array<std::uint32_t>> readPixelTruth(const std::string& path, std::uint64_t expectedPixels) {
  auto file = io::MappedFile::open(path);
  if (!file) return file.error();
  const std::size_t size = file.value().size();
  if (size != expectedPixels * sizeof(std::uint32_t)) {
    return core::makeError(core::ErrorCode::CountMismatch,
                           "holds " + std::to_string(size) + " bytes, expected " + std::to_string(expectedPixels) +
                               " uint32 pixel ids (" + std::to_string(expectedPixels * 4) + " bytes)",
                           path);
  }
  core::Array<std::uint32_t> ids(expectedPixels);
  std::memcpy(ids.data(), file.value().data(), size);
  return ids;
}

}  // namespace pcan::simulation
