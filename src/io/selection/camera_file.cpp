#include "io/selection/camera_file.h"

#include <cmath>

#include "io/common/json_value.h"

namespace pcan::io {

namespace {

core::Error fileError(const std::string& path, const std::string& message) {
  return core::makeError(core::ErrorCode::Malformed, message, path);
}

bool readMatrix(const JsonValue* value, Eigen::Matrix4d& out) {
  const auto* rows = value ? value->asArray() : nullptr;
  if (!rows || rows->size() != 4) return false;
  for (int r = 0; r < 4; ++r) {
    const auto* row = (*rows)[static_cast<std::size_t>(r)].asArray();
    if (!row || row->size() != 4) return false;
    for (int c = 0; c < 4; ++c) {
      const double* v = (*row)[static_cast<std::size_t>(c)].asNumber();
      if (!v) return false;
      out(r, c) = *v;
    }
  }
  return true;
}

bool readPixels(const JsonValue* value, int& out) {
  const double* v = value ? value->asNumber() : nullptr;
  if (!v || !(*v >= 1 && *v <= 65536) || *v != std::floor(*v)) return false;
  out = static_cast<int>(*v);
  return true;
}

core::Result<selection::Camera> cameraFromJson(const core::Result<JsonValue>& json, const std::string& path) {
  if (!json) return json.error();
  const JsonValue& root = json.value();
  if (!root.asObject()) return fileError(path, "a camera file is a JSON object");
  selection::Camera camera;
  if (!readMatrix(root.find("view"), camera.view)) {
    return fileError(path, "'view' must be four rows of four numbers");
  }
  if (!readMatrix(root.find("projection"), camera.projection)) {
    return fileError(path, "'projection' must be four rows of four numbers");
  }
  if (!readPixels(root.find("width"), camera.width) || !readPixels(root.find("height"), camera.height)) {
    return fileError(path, "'width' and 'height' must be whole numbers of pixels, 1 to 65536");
  }
  if (auto s = camera.validate(); !s) return fileError(path, s.error().message);
  return camera;
}

}  // namespace

core::Result<selection::Camera> parseCameraJson(std::string_view text, const std::string& name) {
  return cameraFromJson(parseJson(text, name), name);
}

core::Result<selection::Camera> readCameraFile(const std::string& path) {
  return cameraFromJson(readJsonFile(path), path);
}

}  // namespace pcan::io
