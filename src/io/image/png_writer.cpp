#include "io/image/png_writer.h"

#include <zlib.h>

#include <vector>

#include "io/common/atomic_file.h"

namespace pcan::io {

namespace {

void putBigEndian(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

// Length, type, data, CRC of type and data.
void chunk(std::vector<unsigned char>& out, const char* type, const std::vector<unsigned char>& data) {
  putBigEndian(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  putBigEndian(out, static_cast<std::uint32_t>(::crc32_z(0, out.data() + start, out.size() - start)));
}

}  // namespace

core::Status writePng(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
  if (width < 1 || height < 1 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    return core::makeError(core::ErrorCode::InvalidArgument, "an image needs width * height * 3 bytes", path);
  }
  // Each row after a filter byte 0 (none), then one zlib stream.
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> raw;
  raw.reserve((row + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
               rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)));
  }
  uLongf packedSize = ::compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> packed(packedSize);
  if (::compress2(packed.data(), &packedSize, raw.data(), static_cast<uLong>(raw.size()), 9) != Z_OK) {
    return core::makeError(core::ErrorCode::IoFailure, "cannot compress the image", path);
  }
  packed.resize(packedSize);
  std::vector<unsigned char> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<unsigned char> header;
  putBigEndian(header, static_cast<std::uint32_t>(width));
  putBigEndian(header, static_cast<std::uint32_t>(height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filters, no interlace
  chunk(png, "IHDR", header);
  chunk(png, "IDAT", packed);
  chunk(png, "IEND", {});
  auto out = AtomicFileWriter::create(path);
  if (!out) return out.error();
  if (auto s = out.value().write(png.data(), png.size()); !s) return s;
  return out.value().commit();
}

}  // namespace pcan::io
