#include "support/test_support.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace pcan::test {

std::vector<std::uint32_t> idRange(std::uint32_t from, std::uint32_t to) {
  std::vector<std::uint32_t> ids(to - from);
  std::iota(ids.begin(), ids.end(), from);
  return ids;
}

std::string sharedDataDir() {
  const char* set = std::getenv("PCAN_SHARED_DATA");
  return set && *set ? std::string(set) : std::string(PCAN_SHARED_DATA_DIR);
}
bool hasSharedData() {
  std::error_code ec;
  return std::filesystem::is_directory(sharedDataDir(), ec);
}
std::string sharedData(const std::string& relative) {
  return sharedDataDir() + "/" + relative;
}
std::string testData(const std::string& relative) {
  return std::string(PCAN_TEST_DATA_DIR) + "/" + relative;
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "pcan-test-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  m_root = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(m_root, ec);
}

std::string TempDir::path(const std::string& name) const {
  return (m_root / name).string();
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string safeTestName(const std::string& text) {
  std::string name = text;
  for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return name;
}

core::PointCloud makeRandomCloud(std::size_t count, std::uint32_t seed, bool withAllAttributes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-50.0f, 50.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::uniform_int_distribution<int> byte(0, 255);
  core::PointCloud c;
  c.positions.resize(count);
  for (auto& p : c.positions) p = {coord(rng), coord(rng), coord(rng)};
  if (withAllAttributes) {
    c.normals.resize(count);
    for (auto& n : c.normals) {
      float x = gauss(rng), y = gauss(rng), z = gauss(rng);
      const float len = std::sqrt(x * x + y * y + z * z) + 1e-6f;
      n = {x / len, y / len, z / len};
    }
    c.colours.resize(count);
    for (auto& col : c.colours) {
      col = {static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
             static_cast<std::uint8_t>(byte(rng))};
    }
    c.intensity.resize(count);
    for (auto& i : c.intensity) i = static_cast<float>(byte(rng)) / 255.0f;
  }
  return c;
}

}  // namespace pcan::test
