#pragma once
// E57 reader (ASTM E2807): docs/formats.md, "E57".
//
// The pages' checksums (e57_pages.h), the XML section (pugixml), and each scan of /data3D: its
// points' compressed vector (data packets of bit-packed integers, scaled integers and floats of
// either precision, any bit width), cartesian or spherical coordinates, invalid states, colour
// (scaled from the scan's colour limits to 0-255), intensity (as written), the pose applied (a
// quaternion and a translation). A scan with rowIndex and columnIndex becomes a panoramic map when
// every scan of the file is one (a file mixing kinds is read without maps, noted). Other point
// fields (time stamps, returns, ...) and images2D are read past, named in a note.
//
// Bad input gives an Error naming the file and the byte offset (or the XML's).

#include <string>

#include "core/dataset.h"
#include "core/error.h"

namespace pcan::io {

[[nodiscard]] core::Result<core::Dataset> readE57(const std::string& path);
// The same on bytes in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readE57Buffer(const char* data, std::size_t size, const std::string& name);

}  // namespace pcan::io
