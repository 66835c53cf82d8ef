#pragma once
// E57 files built byte by byte from the standard's layout (ASTM E2807), independently of the
// reader: the tests' crafted files (values straddling packets, widths that are not byte aligned)
// and bench_make_clouds' 10 M-point scan. No dependency on pcan_io or GoogleTest.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace pcan::test {

// CRC-32C bit by bit, from the polynomial: not the reader's table-driven one.
std::uint32_t slowCrc32c(const std::uint8_t* p, std::size_t n);

template <typename T>
void put(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}

// Values packed least significant bit first, as E57 bytestreams hold integers.
class BitWriter {
 public:
  void add(std::uint64_t value, int bits);
  [[nodiscard]] const std::string& bytes() const { return m_bytes; }

 private:
  std::string m_bytes;
  std::uint64_t m_bit = 0;
};

// An E57 file: a header, one compressed-vector section a scan (its bytestreams split over
// packets of at most `packetBytes` each, so values straddle packets), the XML last, then pages
// with their checksums.
class E57Builder {
 public:
  static constexpr std::size_t kPageBytes = 1024, kPageData = 1020;  // a page: 1020 bytes and a CRC

  struct ScanData {
    std::string prototypeXml;              // the <prototype> children
    std::vector<std::string> bytestreams;  // one a field, in the prototype's order
    std::uint64_t records = 0;
    std::string extraXml;  // pose, indexBounds, colorLimits...
  };
  std::size_t packetBytes = 40;  // at most 65 535 / fields, a packet's length being 16 bits

  void add(ScanData s) { m_scans.push_back(std::move(s)); }
  // The whole file; `xmlOverride` replaces the XML section (for damaged files).
  [[nodiscard]] std::string bytes(const std::string& xmlOverride = "") const;

  static std::uint64_t physical(std::uint64_t logical) {
    return logical / kPageData * kPageBytes + logical % kPageData;
  }

 private:
  std::vector<ScanData> m_scans;
};

}  // namespace pcan::test
