#pragma once
// The bytes of one annotation Change (annotation/change.h), as a journal record's payload
// (docs/formats.md, "Journal"). Little-endian, lengths before their items; decode checks every
// length against the bytes left before it allocates, so any bytes give a Change or an error.

#include <string>

#include "annotation/change.h"
#include "core/array.h"
#include "core/error.h"
#include "io/common/byte_reader.h"

namespace pcan::io {

// Record bytes: huge pages when large, as a step may move millions of points.
using ChangeBytes = core::Array<char>;

// Appends the change's bytes to `out`; backward (forward = false) gives the bytes of
// annotation::inverted(change), which is how a journal records an undo.
void encodeChange(const annotation::Change& change, bool forward, ChangeBytes& out);
[[nodiscard]] core::Status decodeChange(ByteReader& in, annotation::Change& change);

}  // namespace pcan::io
