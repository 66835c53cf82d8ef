#pragma once
// LAS reader (ASPRS LAS 1.0-1.4, point data record formats 0-10): docs/formats.md, "LAS".
//
// Positions are X * scale + offset in double, kept as float offsets from a whole-metre origin at
// the centre of the header's bounds (so a georeferenced survey keeps its millimetres). Intensity
// becomes intensity, RGB colours (16-bit ones scaled to 8 bits); classification, return number and
// count, scan direction and edge flags, classification flags, scan angle (degrees), user data,
// point source id, GPS time, scanner channel, near infrared and every extra-bytes field (with its
// scale and offset) are kept as extra fields, named as PDAL names them. The 1.4 64-bit point count
// is used where the legacy one is 0; VLRs other than the extra-bytes descriptor, EVLRs and
// waveform packets are read past (noted). LAZ (compressed) is refused: LASzip is not available.
//
// Bad input gives an Error naming the file and the byte offset.

#include <string>

#include "core/dataset.h"
#include "core/error.h"

namespace pcan::io {

[[nodiscard]] core::Result<core::Dataset> readLas(const std::string& path);
// The same on bytes in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readLasBuffer(const char* data, std::size_t size, const std::string& name);

}  // namespace pcan::io
