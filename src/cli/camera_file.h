#pragma once
// The camera file of `pcannotate select frustum|lasso|point` (docs/formats.md, "Camera"): a JSON
// object with the view and projection matrices as four rows of four numbers and the viewport.

#include <string>

#include "core/error.h"
#include "selection/camera.h"

namespace pcan::cli {

[[nodiscard]] core::Result<selection::Camera> readCameraFile(const std::string& path);

}  // namespace pcan::cli
