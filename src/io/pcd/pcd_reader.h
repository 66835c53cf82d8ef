#pragma once
// PCD reader (PCL's format, versions 0.5-0.7): docs/formats.md, "PCD".
//
// ascii, binary and binary_compressed (LZF, fields stored one after another) bodies with any
// field layout. x y z are required (any type; doubles far from zero keep a double origin, as the
// PLY reader does); normal_x/y/z (or nx/ny/nz), a packed rgb or rgba (4 bytes, TYPE F, U or I:
// PCL's bits 0x00RRGGBB), separate r/g/b or red/green/blue (16-bit ones scaled to 8 bits),
// intensity and curvature are recognised; every other field is kept as an ExtraField (a COUNT of
// n gives name_0 ... name_n-1; PCL's padding fields "_" are skipped).
//
// Invalid points are NaN in PCD: an unorganized cloud drops them (with a note), an organized one
// (WIDTH and HEIGHT above 1, an image's grid) becomes a panoramic map whose NaN pixels are invalid,
// its viewpoint and axes from the header's VIEWPOINT. Normals or curvature that are NaN on some
// valid point are not used (noted): the loader estimates normals instead.
//
// Bad input gives an Error naming the file and the line (header, ascii) or byte offset (binary).

#include <string>

#include "core/dataset.h"
#include "core/error.h"

namespace pcan::io {

[[nodiscard]] core::Result<core::Dataset> readPcd(const std::string& path);
// The same on bytes in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readPcdBuffer(const char* data, std::size_t size, const std::string& name);

}  // namespace pcan::io
