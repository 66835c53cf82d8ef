#pragma once
// Constants of the project packet (PCF, PMF, GLF, SLF): docs/formats.md, "Project packet".
// Every file: 8-byte magic, uint32 version, uint32 reserved (0), then fixed little-endian fields.

#include <cstdint>

namespace pcan::io::packet {

inline constexpr char kPcfMagic[9] = "PCAN_PCF";
inline constexpr char kPmfMagic[9] = "PCAN_PMF";
inline constexpr char kGlfMagic[9] = "PCAN_GLF";
inline constexpr char kSlfMagic[9] = "PCAN_SLF";
inline constexpr std::uint32_t kVersion = 1;

// PCF attribute flags: which optional arrays follow the positions.
enum PcfFlag : std::uint32_t {
  kHasNormals = 1u << 0,
  kHasColours = 1u << 1,
  kHasAlpha = 1u << 2,
  kHasIntensity = 1u << 3,
  kHasCurvature = 1u << 4,
  kHasScanGrid = 1u << 5,
};
inline constexpr std::uint32_t kKnownPcfFlags = 0x3F;

// GLF group flags.
enum GroupFlag : std::uint8_t {
  kGroupLocked = 1u << 0,
  kGroupVisible = 1u << 1,
  kGroupSelected = 1u << 2,
};

inline constexpr std::uint32_t kNoLabel = 0xFFFFFFFFu;

}  // namespace pcan::io::packet
