#pragma once
// Test helpers: fixture paths (from compile definitions, never "../"), a fresh temporary folder per
// test, file bytes, and seeded random clouds whose seed is printed on failure.

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/dataset.h"

namespace pcan::test {

// <corpus>/<relative>: real files written by other programs (see the corpus's PROVENANCE.md). The
// corpus is $PCAN_SHARED_DATA when set, else ../shared/data beside the checkout.
std::string sharedData(const std::string& relative);
std::string sharedDataDir();
bool hasSharedData();

// First line of every test that reads the shared corpus: a clone without it skips, naming the folder.
#define PCAN_REQUIRE_SHARED_DATA()                                                                        \
  if (!::pcan::test::hasSharedData())                                                                    \
  GTEST_SKIP() << "needs the shared real-data corpus, not found at " << ::pcan::test::sharedDataDir() \
               << " (set PCAN_SHARED_DATA to a copy of it)"
// First line of a quality test at room scale (hundreds of full-size clicks or fits): under ASan
// it would take minutes of CI for no more memory checking than the smaller tests of the same code
// give, so it runs in the Release pass only, and says so.
#if defined(__SANITIZE_ADDRESS__)
#define PCAN_RELEASE_ONLY_AT_ROOM_SCALE() \
  GTEST_SKIP() << "room-scale quality test: runs in the Release pass (the same code is checked under ASan by smaller tests)"
#else
#define PCAN_RELEASE_ONLY_AT_ROOM_SCALE() static_cast<void>(0)
#endif

// tests/data/<relative>: small fixtures made by us.
std::string testData(const std::string& relative);

// A new empty folder, removed with everything in it when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string path(const std::string& name) const;
  [[nodiscard]] const std::filesystem::path& root() const { return m_root; }

 private:
  std::filesystem::path m_root;
};

std::string readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::string& bytes);

// The ids from, from + 1, ..., to - 1.
std::vector<std::uint32_t> idRange(std::uint32_t from, std::uint32_t to);

// A file name made into a GoogleTest parameter name ("a-b.ply" -> "a_b_ply").
std::string safeTestName(const std::string& text);

// A cloud of `count` random points with every attribute filled (normals unit length), seeded.
core::PointCloud makeRandomCloud(std::size_t count, std::uint32_t seed, bool withAllAttributes = true);

}  // namespace pcan::test
