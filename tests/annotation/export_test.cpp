#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "annotation/export_plan.h"
#include "document/dataset_loading.h"
#include "annotation/fingerprint.h"
#include "io/annotation/label_exports.h"
#include "io/common/json_value.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "io/las/las_reader.h"
#include "io/las/las_writer.h"
#include "io/pcd/pcd_reader.h"
#include "io/ply/ply_reader.h"
#include "random_session.h"
#include "document/document.h"
#include "support/test_support.h"

namespace pcan::annotation {
namespace {

// Groups: 1 "wall" (points 0-9), 2 "wall" (10-14), 3 "wall" with a plane (15-19), 4 unlabelled
// (20-24), 5 "chair" empty.
Annotation fiveGroups() {
  Annotation a(30, {});
  for (int i = 0; i < 5; ++i) (void)a.createGroup();
  const auto ids = [](std::uint32_t b, std::uint32_t e) {
    std::vector<std::uint32_t> v;
    for (std::uint32_t i = b; i < e; ++i) v.push_back(i);
    return v;
  };
  (void)a.add(1, ids(0, 10));
  (void)a.add(2, ids(10, 15));
  (void)a.add(3, ids(15, 20));
  (void)a.add(4, ids(20, 25));
  (void)a.setLabel(std::vector<std::uint32_t>{1, 2, 3}, "wall");
  (void)a.setLabel(std::vector<std::uint32_t>{5}, "chair");
  core::Primitive plane;
  plane.parameters = {0, 1, 0, -3};
  (void)a.setPrimitive(3, plane);
  return a;
}

TEST(ExportPlan, MergesSameLabelGroupsWithoutPrimitiveAndNamesTheUnlabelled) {
  const Annotation a = fiveGroups();
  const ExportPlan p = planExport(a);
  ASSERT_EQ(p.labels.size(), 2u);  // sorted by name; the empty chair is left out
  EXPECT_EQ(p.labels[0].name, "Unlabelled_4");
  EXPECT_EQ(p.labels[1].name, "wall");
  ASSERT_EQ(p.instances.size(), 3u);
  EXPECT_EQ(p.instances[0].groups, (std::vector<std::uint32_t>{1, 2}));  // merged
  EXPECT_EQ(p.instances[0].points, 15u);
  EXPECT_EQ(p.instances[1].groups, std::vector<std::uint32_t>{3});       // has a primitive
  EXPECT_TRUE(p.instances[1].primitive);
  EXPECT_EQ(p.instances[2].label, 1u);
  const std::vector<std::uint32_t> labels = p.pointLabels(a), instances = p.pointInstances(a);
  EXPECT_EQ(labels[0], 2u);
  EXPECT_EQ(instances[12], 1u);
  EXPECT_EQ(instances[17], 2u);
  EXPECT_EQ(labels[22], 1u);
  EXPECT_EQ(labels[27], 0u);
  EXPECT_EQ(instances[27], 0u);
  ExportOptions keep;
  keep.keepInstances = true;
  keep.recordEmptyGroups = true;
  const ExportPlan k = planExport(a, keep);
  EXPECT_EQ(k.instances.size(), 5u);
  EXPECT_EQ(k.labels.size(), 3u);
  EXPECT_EQ(k.instances[4].points, 0u);
}

TEST(LabelExports, PlyKittiAndSummariesCarryThePlan) {
  const pcan::test::TempDir dir;
  const Annotation a = fiveGroups();
  const ExportPlan p = planExport(a);
  core::Dataset d;
  for (int i = 0; i < 30; ++i) d.cloud.positions.push_back({static_cast<float>(i), 0, 0});
  ASSERT_TRUE(io::writeLabelledPly(dir.path("l.ply"), d, a, p).ok());
  auto back = io::readPly(dir.path("l.ply"));
  ASSERT_TRUE(back.ok()) << back.error().describe();
  const core::ExtraField* label = back.value().cloud.findExtraField("label");
  const core::ExtraField* instance = back.value().cloud.findExtraField("instance");
  ASSERT_TRUE(label && instance);
  const auto labels = p.pointLabels(a), instances = p.pointInstances(a);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(label->values[i], labels[i]) << i;
    EXPECT_EQ(instance->values[i], instances[i]) << i;
  }
  // The same ids as PCD fields, label and object, as PCL's labelled clouds read them.
  ASSERT_TRUE(io::writeLabels("pcd", dir.path("l.pcd"), d, a, {}).ok());
  auto pcd = io::readPcd(dir.path("l.pcd"));
  ASSERT_TRUE(pcd.ok()) << pcd.error().describe();
  const core::ExtraField* pcdLabel = pcd.value().cloud.findExtraField("label");
  const core::ExtraField* pcdObject = pcd.value().cloud.findExtraField("object");
  ASSERT_TRUE(pcdLabel && pcdObject);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(pcdLabel->values[i], labels[i]) << i;
    EXPECT_EQ(pcdObject->values[i], instances[i]) << i;
    EXPECT_EQ(pcd.value().cloud.positions[i].x, static_cast<float>(i));
  }
  // As LAS: each label's class (an ASPRS one where its name is, from 64 otherwise), the group id.
  ASSERT_TRUE(io::writeLabels("las", dir.path("l.las"), d, a, {}).ok());
  auto las = io::readLas(dir.path("l.las"));
  ASSERT_TRUE(las.ok()) << las.error().describe();
  const core::ExtraField* cls = las.value().cloud.findExtraField("Classification");
  const core::ExtraField* group = las.value().cloud.findExtraField("group");
  ASSERT_TRUE(cls && group);
  std::map<std::uint32_t, std::uint8_t> classOfLabel = {{0, 1}};
  std::uint8_t next = 64;
  for (const ExportedLabel& l : p.labels) classOfLabel[l.id] = io::standardLasClass(l.name) ? io::standardLasClass(l.name) : next++;
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_EQ(cls->values[i], classOfLabel[labels[i]]) << i;
    EXPECT_EQ(group->values[i], a.pointGroups()[i]) << i;
    EXPECT_NEAR(las.value().cloud.globalPosition(i).x(), static_cast<double>(i), 5e-4);
  }
  EXPECT_EQ(pcan::test::readBytes(dir.path("l.classes.csv")), "class,label\n1,(in no group)\n64,Unlabelled_4\n65,wall\n");
  ASSERT_TRUE(io::writeSemanticKitti(dir.path("l.label"), a, p).ok());
  const std::string raw = pcan::test::readBytes(dir.path("l.label"));
  ASSERT_EQ(raw.size(), 30u * 4);
  std::uint32_t v17 = 0;
  std::memcpy(&v17, raw.data() + 17 * 4, 4);
  EXPECT_EQ(v17, 2u | (2u << 16));  // wall, the plane's instance
  ASSERT_TRUE(io::writeLabelMap(dir.path("l.json"), p).ok());
  const std::string json = pcan::test::readBytes(dir.path("l.json"));
  auto parsed = io::parseJson(json, "l.json");
  ASSERT_TRUE(parsed.ok()) << parsed.error().describe();
  EXPECT_NE(json.find("{\"id\": 2, \"label\": 2, \"groups\": [3], \"points\": 5, \"invalidPixels\": 0, "
                      "\"primitive\": {\"type\":\"plane\",\"parameters\":[0,1,0,-3]}}"),
            std::string::npos)
      << json;
  ASSERT_TRUE(io::writeSummaryCsv(dir.path("s.csv"), p).ok());
  EXPECT_EQ(pcan::test::readBytes(dir.path("s.csv")),
            "instance,label_id,label,groups,points,invalid_pixels,primitive,parameters\n"
            "1,2,wall,1 2,15,0,,\n"
            "2,2,wall,3,5,0,plane,0 1 0 -3\n"
            "3,1,Unlabelled_4,4,5,0,,\n");
}

// State -> GLF/SLF -> state, field by field, for a random session's final state; and an import of
// a pair that does not fit is refused, the annotation untouched.
TEST(AnnotationFiles, RoundTripExactlyAndMismatchedFilesAreRefused) {
  const pcan::test::TempDir dir;
  Annotation a(test::kPoints, test::kMaps);
  test::Session session(5);
  for (int i = 0; i < 2000; ++i) session.step(a);
  ASSERT_GE(a.groups().size(), 2u);
  ASSERT_TRUE(io::writeLabelling(dir.path("a.glf"), dir.path("a.slf"), a.toLabelling()).ok());
  auto l = io::readLabelling(dir.path("a.glf"), dir.path("a.slf"), test::kPoints, test::kMaps);
  ASSERT_TRUE(l.ok()) << l.error().describe();
  auto back = Annotation::fromLabelling(std::move(l).value(), test::kPoints, test::kMaps);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(fingerprint(back.value()), fingerprint(a));
  for (const auto& [id, g] : a.groups()) {
    const Group* h = back.value().group(id);
    ASSERT_NE(h, nullptr) << id;
    EXPECT_EQ(h->attributes, g.attributes) << id;
    EXPECT_EQ(h->invalidPixels, g.invalidPixels) << id;
    EXPECT_EQ(h->pointCount, g.pointCount) << id;
  }
  // A session on a packet of a different point count refuses the pair.
  core::Dataset small;
  for (int i = 0; i < 10; ++i) small.cloud.positions.push_back({static_cast<float>(i), 1, 2});
  ASSERT_TRUE(io::writePacket(dir.path("small.pcf"), small).ok());
  document::LoadOptions load;
  load.normals = document::NormalsOnLoad::Skip;
  document::OpenOptions options;
  options.load = load;
  auto s = document::Document::open({dir.path("small.pcf")}, options);
  ASSERT_TRUE(s.ok()) << s.error().describe();
  ASSERT_TRUE(s.value()->annotation().createGroup().ok());
  const std::uint64_t before = fingerprint(s.value()->annotation());
  const auto refused = s.value()->importLabelling(dir.path("a.glf"), dir.path("a.slf"));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().describe().find("a.glf"), std::string::npos) << refused.error().describe();
  EXPECT_EQ(fingerprint(s.value()->annotation()), before);
  // A damaged file is refused the same way; a pair that fits replaces the annotation, one undo step.
  Annotation fits(10, {});
  const std::uint32_t g = fits.createGroup().value();
  ASSERT_TRUE(fits.add(g, std::vector<std::uint32_t>{1, 2, 3}).ok());
  ASSERT_TRUE(io::writeLabelling(dir.path("s.glf"), dir.path("s.slf"), fits.toLabelling()).ok());
  std::string glf = pcan::test::readBytes(dir.path("s.glf"));
  pcan::test::writeBytes(dir.path("bad.glf"), glf.substr(0, glf.size() - 5));
  EXPECT_FALSE(s.value()->importLabelling(dir.path("bad.glf"), dir.path("s.slf")).ok());
  EXPECT_EQ(fingerprint(s.value()->annotation()), before);
  ASSERT_TRUE(s.value()->importLabelling(dir.path("s.glf"), dir.path("s.slf")).ok());
  EXPECT_EQ(fingerprint(s.value()->annotation()), fingerprint(fits));
  ASSERT_TRUE(s.value()->annotation().undo().ok());
  EXPECT_EQ(fingerprint(s.value()->annotation()), before);
  // Export needs an Export As first, then writes the same place again.
  EXPECT_FALSE(s.value()->exportAgain().ok());
  ASSERT_TRUE(s.value()->exportAs("summary-csv", dir.path("e.csv")).ok());
  ASSERT_TRUE(s.value()->annotation().add(1, std::vector<std::uint32_t>{4}).ok());
  ASSERT_TRUE(s.value()->exportAgain().ok());
  EXPECT_NE(pcan::test::readBytes(dir.path("e.csv")).find(",1,0,,"), std::string::npos)
      << pcan::test::readBytes(dir.path("e.csv"));
}

}  // namespace
}  // namespace pcan::annotation
