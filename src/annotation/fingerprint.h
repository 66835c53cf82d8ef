#pragma once
// A 64-bit fingerprint of the whole annotation state (FNV-1a over every group field and every
// point's group): equal states have equal fingerprints. A journal names the saved state it starts
// from by it, so it is never replayed onto another; tests compare thousands of states by it.

#include <cstdint>

#include "annotation/annotation.h"

namespace pcan::annotation {

[[nodiscard]] std::uint64_t fingerprint(const Annotation& annotation);
// The same without the view flags (visible, selected): what undo and redo restore.
[[nodiscard]] std::uint64_t editFingerprint(const Annotation& annotation);

}  // namespace pcan::annotation
