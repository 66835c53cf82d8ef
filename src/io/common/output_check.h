#pragma once
// The checks every command and dialog that writes makes before any long work, so that a forgotten
// or mistyped output never destroys an input and a full disk is found at once, not after minutes:
//   - the output is not one of the inputs, nor a file of an input's packet (its PCF, PMFs, GLF,
//     SLF, journal), nor does the output's own packet land on one of them, nor is the output a
//     packet whose annotation a new geometry would orphan;
//   - its extension does not name another format than the one the command writes
//     ("-o seg.glf" for a KITTI export, "-o scan.ptx" for a PLY);
//   - its folder exists and can be written, and the output is not a folder.

#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace pcan::io {

struct OutputRule {
  std::string_view format;     // what is written, for messages: "PLY", "PNG", "KITTI labels"
  std::string_view extension;  // the extension it should carry, without the dot: "ply", "png", "label"
  // A packet with its annotation (segment planes): -o may name the input packet, updated in place.
  // A packet without one (convert) is refused over a packet that has an annotation, which the new
  // geometry would leave behind, no longer fitting.
  bool writesAnnotation = false;
};

// Every file a packet named by `path` (a .pcf, .glf, .slf or .journal) consists of, as they lie
// in its folder: stem.pcf, stem.glf, stem.slf, stem.journal and each stem_map<k>.pmf present.
[[nodiscard]] std::vector<std::string> packetFiles(const std::string& path);

// InvalidArgument with a message naming both files when the output is refused; IoFailure when its
// folder cannot be written.
[[nodiscard]] core::Status checkOutput(const std::string& output, const std::vector<std::string>& inputs,
                                       const OutputRule& rule);

}  // namespace pcan::io
