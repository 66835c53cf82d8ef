#pragma once
// The camera file of `pcannotate select frustum|lasso|brush|point` (docs/formats.md, "Camera"): a
// JSON object with the view and projection matrices as four rows of four numbers and the viewport.
// Errors name the file and, for JSON syntax, the byte offset.

#include <string>
#include <string_view>

#include "core/error.h"
#include "selection/camera.h"

namespace pcan::io {

// `name` appears in error messages.
[[nodiscard]] core::Result<selection::Camera> parseCameraJson(std::string_view text, const std::string& name);
[[nodiscard]] core::Result<selection::Camera> readCameraFile(const std::string& path);

}  // namespace pcan::io
