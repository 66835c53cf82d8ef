#include "io/e57/e57_pages.h"

#include <array>
#include <cstring>

namespace pcan::io::e57 {

namespace {

// Slicing by 8: eight tables, eight bytes a step.
struct CrcTables {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  CrcTables() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ ((c & 1) ? 0x82F63B78u : 0u);
      t[0][i] = c;
    }
    for (std::uint32_t i = 0; i < 256; ++i) {
      for (std::size_t s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFF];
    }
  }
};

const CrcTables& tables() {
  static const CrcTables t;
  return t;
}

}  // namespace

std::uint32_t crc32c(const std::uint8_t* data, std::size_t size) {
  const auto& t = tables().t;
  std::uint32_t crc = 0xFFFFFFFFu;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint32_t lo, hi;
    std::memcpy(&lo, data + i, 4);
    std::memcpy(&hi, data + i + 4, 4);
    lo ^= crc;
    crc = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^ t[3][hi & 0xFF] ^
          t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
  }
  for (; i < size; ++i) crc = (crc >> 8) ^ t[0][(crc ^ data[i]) & 0xFF];
  return crc ^ 0xFFFFFFFFu;
}

core::Result<Pages> Pages::open(const std::uint8_t* data, std::size_t size, std::string path) {
  if (size == 0 || size % kPageBytes != 0) {
    return core::makeByteError(
        core::ErrorCode::Truncated,
        "an E57 file is whole pages of 1024 bytes; this one is " + std::to_string(size) + " bytes", path,
        size / kPageBytes * kPageBytes);
  }
  for (std::size_t page = 0; page < size / kPageBytes; ++page) {
    const std::uint8_t* p = data + page * kPageBytes;
    const std::uint32_t stored = (std::uint32_t{p[1020]} << 24) | (std::uint32_t{p[1021]} << 16) |
                                 (std::uint32_t{p[1022]} << 8) | std::uint32_t{p[1023]};
    if (crc32c(p, kPageData) != stored) {
      return core::makeByteError(core::ErrorCode::Malformed,
                                 "page " + std::to_string(page) + "'s checksum is wrong (the file is damaged)", path,
                                 page * kPageBytes + kPageData);
    }
  }
  Pages pages;
  pages.m_data = data;
  pages.m_size = size;
  pages.m_path = std::move(path);
  return pages;
}

core::Result<std::uint64_t> Pages::logical(std::uint64_t physical, const char* what) const {
  if (physical >= m_size || physical % kPageBytes >= kPageData) {
    return core::makeError(core::ErrorCode::Malformed,
                           std::string(what) + " at physical offset " + std::to_string(physical) +
                               (physical >= m_size ? " beyond the file" : ", inside a page's checksum"),
                           m_path);
  }
  return physical / kPageBytes * kPageData + physical % kPageBytes;
}

core::Status Pages::read(std::uint64_t at, std::size_t n, std::uint8_t* out, const char* what) const {
  if (at > logicalSize() || n > logicalSize() - at) {
    return error(core::ErrorCode::Truncated, std::string(what) + " runs past the end of the file",
                 std::min(at, logicalSize()));
  }
  while (n > 0) {
    const std::uint64_t page = at / kPageData, inPage = at % kPageData;
    const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(kPageData - inPage, n));
    std::memcpy(out, m_data + page * kPageBytes + inPage, take);
    out += take;
    at += take;
    n -= take;
  }
  return {};
}

core::Error Pages::error(core::ErrorCode code, std::string message, std::uint64_t logicalOffset) const {
  const std::uint64_t physical = logicalOffset / kPageData * kPageBytes + logicalOffset % kPageData;
  return core::makeByteError(code, std::move(message), m_path, physical);
}

}  // namespace pcan::io::e57
