// peer_round_trip: the PCD files we write, read back by PCL 1.13 and Open3D 0.16, value for value
// (issue 17). Built with -DPCAN_BUILD_PEER_BENCH=ON only (PCL and Open3D from scripts/setup-peers);
// registered with ctest when the tests are built too, and run by hand otherwise:
//
//   build-bench/bin/peer_round_trip
//
// The cloud: a real scan of ../shared/data (Open3D's fragment: 113 662 points with normals and
// colours), given an intensity and an annotation of three labelled groups so that every field our
// writers emit is there. No LAS or E57 peer is packaged for Debian 12 (no PDAL, LASzip, libLAS or
// libE57Format, and Debian's CloudCompare 2.11 is built without its LAS, PCD and E57 plugins:
// "unhandled file extension"), so those round trips stay with our own readers (tests/io).
#include <gtest/gtest.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/utility/Logging.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "annotation/annotation.h"
#include "annotation/export_plan.h"
#include "io/annotation/label_exports.h"
#include "io/dataset_io.h"

namespace pcan {
namespace {

const std::string kSharedData = PCAN_SHARED_DATA_DIR;

struct Scratch {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pcan-peer-" + std::to_string(::getpid()));
  Scratch() { std::filesystem::create_directories(dir); }
  ~Scratch() { std::filesystem::remove_all(dir); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir / name).string(); }
};

core::Dataset fragmentWithIntensity() {
  auto d = io::readDataset({kSharedData + "/pcd/open3d-fragment-binary-rgb-normals.pcd"});
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().describe());
  if (!d.ok()) return {};
  core::Dataset data = std::move(d.value());
  data.cloud.intensity.resize(data.cloud.pointCount());
  for (std::size_t i = 0; i < data.cloud.pointCount(); ++i) data.cloud.intensity[i] = static_cast<float>(i % 4096);
  return data;
}

// PCL's field `name` of point i as a uint32 (PCLPointCloud2 keeps every field, typed or not).
std::uint32_t uint32Field(const pcl::PCLPointCloud2& blob, const std::string& name, std::size_t i) {
  for (const auto& f : blob.fields) {
    if (f.name != name) continue;
    std::uint32_t v = 0;
    std::memcpy(&v, blob.data.data() + i * blob.point_step + f.offset, 4);
    return v;
  }
  ADD_FAILURE() << "PCL finds no field " << name;
  return ~0u;
}

class PeerRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSharedData)) GTEST_SKIP() << kSharedData << " is missing: the real scans' folder";
    pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  }
  Scratch scratch;
};

TEST_F(PeerRoundTrip, PclAndOpen3dReadOurPcdWithTheSameValues) {
  const core::Dataset d = fragmentWithIntensity();
  const core::PointCloud& c = d.cloud;
  ASSERT_EQ(c.pointCount(), 113662u);
  const std::string path = scratch.path("fragment.pcd");
  ASSERT_TRUE(io::saveDataset(path, d).ok());

  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
  pcl::PointCloud<pcl::PointXYZRGBNormal> typed;
  pcl::fromPCLPointCloud2(blob, typed);
  pcl::PointCloud<pcl::PointXYZI> withIntensity;
  pcl::fromPCLPointCloud2(blob, withIntensity);
  ASSERT_EQ(typed.size(), c.pointCount());
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    const auto& p = typed[i];
    const Eigen::Vector3d g = c.globalPosition(i);
    ASSERT_EQ(p.x, static_cast<float>(g.x())) << i;
    ASSERT_EQ(p.y, static_cast<float>(g.y())) << i;
    ASSERT_EQ(p.z, static_cast<float>(g.z())) << i;
    ASSERT_EQ(p.normal_x, c.normals[i].x) << i;
    ASSERT_EQ(p.normal_y, c.normals[i].y) << i;
    ASSERT_EQ(p.normal_z, c.normals[i].z) << i;
    ASSERT_EQ(p.r, c.colours[i].r) << i;
    ASSERT_EQ(p.g, c.colours[i].g) << i;
    ASSERT_EQ(p.b, c.colours[i].b) << i;
    ASSERT_EQ(withIntensity[i].intensity, c.intensity[i]) << i;
  }

  open3d::geometry::PointCloud o3d;
  ASSERT_TRUE(open3d::io::ReadPointCloud(path, o3d));
  ASSERT_EQ(o3d.points_.size(), c.pointCount());
  ASSERT_TRUE(o3d.HasNormals() && o3d.HasColors());
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    const Eigen::Vector3d g = c.globalPosition(i);
    for (int a = 0; a < 3; ++a) ASSERT_EQ(o3d.points_[i][a], static_cast<double>(static_cast<float>(g[a]))) << i;
    ASSERT_EQ(o3d.normals_[i].cast<float>(), Eigen::Vector3f(c.normals[i].x, c.normals[i].y, c.normals[i].z)) << i;
    ASSERT_EQ(std::lround(o3d.colors_[i].x() * 255), c.colours[i].r) << i;  // Open3D keeps colours as [0, 1]
    ASSERT_EQ(std::lround(o3d.colors_[i].z() * 255), c.colours[i].b) << i;
  }
}

TEST_F(PeerRoundTrip, PclReadsTheLabelsOfOurLabelledPcdAsPointXYZRGBL) {
  const core::Dataset d = fragmentWithIntensity();
  const std::size_t n = d.cloud.pointCount();
  ASSERT_GT(n, 0u);
  // Three groups by thirds of the height (floor, table, wall), every tenth point in none.
  annotation::Annotation a(n, {});
  for (int k = 0; k < 3; ++k) (void)a.createGroup();
  double low = 1e300, high = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    low = std::min(low, d.cloud.globalPosition(i).z()), high = std::max(high, d.cloud.globalPosition(i).z());
  std::vector<std::uint32_t> members[3];
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i % 10 == 0) continue;
    const double third = 3 * (d.cloud.globalPosition(i).z() - low) / (high - low);
    members[std::min<std::size_t>(2, static_cast<std::size_t>(third))].push_back(i);
  }
  for (const auto& m : members) ASSERT_GT(m.size(), n / 100);
  const char* names[3] = {"floor", "table", "wall"};
  for (std::uint32_t g = 0; g < 3; ++g) {
    (void)a.add(g + 1, members[g]);
    (void)a.setLabel(std::vector<std::uint32_t>{g + 1}, names[g]);
  }
  const std::string path = scratch.path("labelled.pcd");
  ASSERT_TRUE(io::writeLabels("pcd", path, d, a, {}).ok());
  const annotation::ExportPlan plan = annotation::planExport(a);
  const std::vector<std::uint32_t> labels = plan.pointLabels(a), objects = plan.pointInstances(a);

  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
  ASSERT_EQ(cloud.size(), n);
  std::size_t labelled = 0;
  ASSERT_EQ(plan.labels.size(), 3u);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(cloud[i].label, labels[i]) << i;
    ASSERT_EQ(uint32Field(blob, "object", i), objects[i]) << i;
    ASSERT_EQ(cloud[i].x, static_cast<float>(d.cloud.globalPosition(i).x())) << i;
    labelled += labels[i] != 0;
  }
  EXPECT_EQ(labelled, n - (n + 9) / 10);  // every point but each tenth one
}

}  // namespace
}  // namespace pcan
