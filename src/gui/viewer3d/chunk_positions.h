#pragma once
// The positions of one upload chunk of the 3D view's buffers, in the form the GPU keeps them
// (issue 14: the window's memory at 50 M points under 1.5x the dataset's; software OpenGL keeps
// its buffers in the process's memory, so their bytes are ours).
//
// A chunk whose box is small enough is quantised: each coordinate as a 16-bit count of steps
// over the box (6 bytes a point instead of 12), with a step of at most maxStepM; the vertex
// shader computes origin + step * counts. A chunk too large for that (a far point seen through a
// window makes the first chunks, which thin the whole cloud, span it) keeps floats, read by the
// same shader with origin 0 and step 1.
//
// Example: two points (0, 0, 0) and (6.5535, 1, 0) with maxStepM 0.5 mm: step (0.1 mm, 1/65535 m,
// 1), counts (0, 0, 0) and (65535, 65535, 0); decoded within half a step of the input.
//
// Why 0.5 mm: under the noise of any scanner we read (1 to 3 mm), and a 16-bit box then spans up to
// 32.8 m, which holds a room's every chunk and a building's local ones.

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "core/array.h"
#include "core/vec.h"

namespace pcan::gui {

struct ChunkPositions {
  static constexpr float kMaxStepM = 0.0005f;

  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // local coordinates of count 0, metres
  Eigen::Vector3f step = Eigen::Vector3f::Ones();     // metres a count (1: floats)
  std::span<const std::uint16_t> counts;              // x, y, z a point, when quantised (the caller's)
  core::Array<core::Vec3f> floats;                    // otherwise

  [[nodiscard]] bool quantised() const { return !counts.empty(); }
  [[nodiscard]] std::size_t size() const { return quantised() ? counts.size() / 3 : floats.size(); }
  // What goes up to the GPU: three GL_UNSIGNED_SHORT or three GL_FLOAT a point.
  [[nodiscard]] const void* data() const {
    return quantised() ? static_cast<const void*>(counts.data()) : static_cast<const void*>(floats.data());
  }
  [[nodiscard]] std::size_t bytes() const {
    return quantised() ? counts.size() * sizeof(std::uint16_t) : floats.size() * sizeof(core::Vec3f);
  }
  // Point i as the shader computes it.
  [[nodiscard]] Eigen::Vector3f at(std::size_t i) const;
};

// `positions` (local coordinates) as a chunk: quantised into `counts` (three a position, storage
// the caller keeps: one array for the whole cloud, whose pages go back as chunks reach the GPU)
// when every axis's step is at most maxStepM, else floats.
[[nodiscard]] ChunkPositions chunkPositions(std::span<const core::Vec3f> positions, std::span<std::uint16_t> counts,
                                            float maxStepM = ChunkPositions::kMaxStepM);

}  // namespace pcan::gui
