#include "io/common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>

#include "io/ply/ply_writer.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

std::size_t filesIn(const test::TempDir& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir.root()), {}));
}

TEST(AtomicFileWriter, CommitReplacesTargetAndLeavesNoTemporary) {
  test::TempDir dir;
  const auto target = dir.path("a.bin");
  test::writeBytes(target, "old contents");
  auto w = AtomicFileWriter::create(target);
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w.value().write(std::string("new")).ok());
  EXPECT_EQ(test::readBytes(target), "old contents");  // untouched until commit
  ASSERT_TRUE(w.value().commit().ok());
  EXPECT_EQ(test::readBytes(target), "new");
  EXPECT_EQ(filesIn(dir), 1u);
}

TEST(AtomicFileWriter, AbandonedWriterDeletesItsTemporary) {
  test::TempDir dir;
  {
    auto w = AtomicFileWriter::create(dir.path("b.bin"));
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(w.value().write(std::string(3 << 20, 'x')).ok());
    EXPECT_EQ(filesIn(dir), 1u);  // the temporary
  }
  EXPECT_EQ(filesIn(dir), 0u);
}

TEST(AtomicFileWriter, MissingFolderIsAnError) {
  auto w = AtomicFileWriter::create("/nonexistent-folder/x.ply");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().path, "/nonexistent-folder/x.ply");
}

// A real write failure halfway (the file size limit makes write() fail with EFBIG) must leave the
// previous file exactly as it was and no temporary behind.
TEST(AtomicFileWriter, WriterFailingHalfwayLeavesOldFileIntact) {
  test::TempDir dir;
  const auto target = dir.path("cloud.ply");
  const auto cloud = test::makeRandomCloud(200000, 7);  // about 6 MB of PLY
  ASSERT_TRUE(writePly(target, test::makeRandomCloud(1000, 3)).ok());
  const std::string before = test::readBytes(target);

  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* previousHandler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1 << 20;  // 1 MiB: the write fails a sixth of the way through
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const auto status = writePly(target, cloud);
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previousHandler);

  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, core::ErrorCode::IoFailure);
  EXPECT_NE(status.error().message.find("file left unchanged"), std::string::npos) << status.error().message;
  EXPECT_EQ(test::readBytes(target), before);
  EXPECT_EQ(filesIn(dir), 1u);
}

}  // namespace
}  // namespace pcan::io
