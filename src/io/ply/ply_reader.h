#pragma once
// PLY reader: docs/formats.md, "PLY".
//
// Reads ascii, binary_little_endian and binary_big_endian files with any property order and type.
// The 'vertex' element becomes the point cloud: x/y/z are required; nx/ny/nz (or normal_x...),
// red/green/blue/alpha (uchar, or float in [0,1]; r/g/b and diffuse_* spellings too),
// intensity/scalar_intensity and curvature are recognised; every other scalar vertex property is
// kept as an ExtraField. Other elements (faces, edges, custom) and list properties are read past
// and noted in Dataset::notes.
//
// Coordinates stored as double (or as ascii text far from zero) are split into a double origin
// (the first point, rounded to metres) plus float offsets, keeping sub-millimetre precision.
//
// Bad input gives an Error naming the file and line (ascii) or byte offset (binary): truncation,
// counts that disagree with the body, unknown types, non-numeric text, NaN/inf coordinates (unless
// dropNonFinite), missing x/y/z. Both cores parse at once (oneTBB).

#include <string>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::io {

struct PlyReadOptions {
  bool dropNonFinite = false;  // drop points with a NaN/inf coordinate (counted in notes) instead of failing
  core::ProgressSink* progress = nullptr;
};

[[nodiscard]] core::Result<core::Dataset> readPly(const std::string& path, const PlyReadOptions& options = {});
// The same into an existing dataset, reusing its arrays' memory: reloading or reading many files in
// a row then touches no fresh pages (each costs microseconds on our VMs). On failure `dataset` is
// left empty.
[[nodiscard]] core::Status readPlyInto(const std::string& path, core::Dataset& dataset,
                                       const PlyReadOptions& options = {});
// The same on bytes in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readPlyBuffer(const char* data, std::size_t size, const std::string& name,
                                                        const PlyReadOptions& options = {});

}  // namespace pcan::io
