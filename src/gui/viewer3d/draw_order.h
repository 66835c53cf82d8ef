#pragma once
// The order the 3D view draws points in, so that any first k of them are an even k/n of the cloud
// (issue 14's level of detail): while the camera moves the view draws a prefix within its point
// budget, and once it stops it draws the rest, a chunk a frame, over what is already there.
//
// The cloud is cut into blocks of 1024 consecutive points (scan or file order, which is spatially
// coherent); the order takes offset 0 of every block, then offset 512, then 256 and 768, ... (the
// bit-reversed offsets), so each prefix thins every block alike instead of leaving parts out.

#include <cstdint>
#include <vector>

namespace pcan::gui {

[[nodiscard]] std::vector<std::uint32_t> levelOfDetailOrder(std::uint32_t pointCount);

}  // namespace pcan::gui
