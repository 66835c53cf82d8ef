#pragma once
// Where a document's files live (issue 13).
//
// A packet `room.pcf` (with its PMFs) is annotated by `room.glf` + `room.slf` beside it and
// journaled to `room.journal`. Any other input (a PLY, a PTX set) is journaled beside its first
// file (`scan.ply.journal`) when that folder is writable, else in the user's state folder
// (`$XDG_STATE_HOME/pointcloudannotator/`, by default `~/.local/state/pointcloudannotator/`) under
// a name made from the inputs' absolute paths. Either way the journal's starting state includes
// the inputs' identity (paths, sizes, modification times), so the journal of a file that changed
// since is never replayed onto it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pcan::document {

struct PacketPaths {
  std::string pcf, glf, slf, journal;
  // From the packet's PCF (or its GLF): the other files share its folder and stem.
  [[nodiscard]] static PacketPaths of(const std::string& pcfOrGlf);
};

// The packet the inputs name: one path ending in .pcf or .glf (any case); nullopt otherwise.
[[nodiscard]] std::optional<PacketPaths> packetOf(const std::vector<std::string>& inputs);

[[nodiscard]] std::string defaultStateFolder();

// The inputs' identity: absolute paths, sizes and modification times (a file that cannot be
// read counts by its path alone).
[[nodiscard]] std::uint64_t inputKey(const std::vector<std::string>& inputs);

enum class JournalPlace {
  BesideWhenWritable,  // beside the first input if its folder is writable, else the state folder
  StateFolder,         // always the state folder (scan folders left untouched, read-only media)
};

// The journal of inputs that are not a packet (see above); its folder is made when journaling begins.
[[nodiscard]] std::string journalPathFor(const std::vector<std::string>& inputs, const std::string& stateFolder,
                                         JournalPlace place = JournalPlace::BesideWhenWritable);

}  // namespace pcan::document
