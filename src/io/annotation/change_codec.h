#pragma once
// The bytes of one annotation Change (annotation/change.h), as a journal record's payload
// (docs/formats.md, "Journal"). Little-endian, lengths before their items; decode checks every
// length against the bytes left before it allocates, so any bytes give a Change or an error.

#include <string>

#include "annotation/change.h"
#include "core/error.h"
#include "io/common/byte_reader.h"

namespace pcan::io {

void encodeChange(const annotation::Change& change, std::string& out);
[[nodiscard]] core::Status decodeChange(ByteReader& in, annotation::Change& change);

}  // namespace pcan::io
