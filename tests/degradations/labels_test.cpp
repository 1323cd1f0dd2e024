// Label CSV: exact round trip of kinds and parameters, errors naming line and field.
#include <fstream>

#include <gtest/gtest.h>

#include "ssf/degradations/labels.h"
#include "ssf/core/input_error.h"
#include "test_data.h"

namespace ssf {
namespace {

TEST(DegradationLabels, KindNamesRoundTrip) {
  ASSERT_EQ(allDegradationKinds().size(), kDegradationKindCount);
  for (const DegradationKind kind : allDegradationKinds()) {
    const auto back = degradationKindFromString(toString(kind));
    ASSERT_TRUE(back.has_value()) << toString(kind);
    EXPECT_EQ(*back, kind);
  }
  EXPECT_EQ(toString(DegradationKind::kBlurNoise), "blur_noise");
  EXPECT_FALSE(degradationKindFromString("blur").has_value());
}

TEST(DegradationLabels, CsvRoundTripIsExact) {
  std::vector<FrameLabel> labels(3);
  labels[0] = {1403715273262142976, 0, {}};
  labels[1] = {1403715273312142976, 1,
               {{DegradationKind::kOcclusion, {{"x", 12}, {"y", 40}, {"width", 64}, {"height", 64}}},
                {DegradationKind::kBlurNoise, {{"sigma_x", 1.0 / 3.0}, {"salt_pepper_fraction", 0.05}}}}};
  labels[2] = {1403715273362142976, 2,
               {{DegradationKind::kMissingImage, {}},
                {DegradationKind::kSpatialMisalignment, {{"rx", -2.5e-7}, {"ry", 0.1}, {"rz", 1e300}}}}};
  const auto dir = test::makeTempDir("labels");
  writeLabelsCsv(labels, dir / "labels.csv");
  const auto back = readLabelsCsv(dir / "labels.csv");
  ASSERT_EQ(back.size(), labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, labels[i].t_ns);
    EXPECT_EQ(back[i].frame_index, labels[i].frame_index);
    ASSERT_EQ(back[i].applied.size(), labels[i].applied.size()) << i;
    for (std::size_t j = 0; j < labels[i].applied.size(); ++j) {
      EXPECT_EQ(back[i].applied[j].kind, labels[i].applied[j].kind);
      EXPECT_EQ(back[i].applied[j].parameters, labels[i].applied[j].parameters);  // bit-exact doubles
    }
  }
  EXPECT_TRUE(back[2].has(DegradationKind::kMissingImage));
  EXPECT_FALSE(back[2].has(DegradationKind::kOcclusion));
  ASSERT_NE(back[1].find(DegradationKind::kOcclusion), nullptr);
  EXPECT_EQ(back[1].find(DegradationKind::kOcclusion)->parameters.at("y"), 40.0);
}

TEST(DegradationLabels, ReadsTheDocumentedExample) {
  const auto dir = test::makeTempDir("labels");
  std::ofstream(dir / "l.csv") << "#timestamp [ns],frame_index,kinds,parameters\n"
                                  "1403715273262142976,0,none,\n"
                                  "1403715273312142976,1,occlusion|blur_noise,occlusion.x=12;occlusion.y=40;"
                                  "occlusion.size=64;blur_noise.sigma=3.75\n";
  const auto labels = readLabelsCsv(dir / "l.csv");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_TRUE(labels[0].applied.empty());
  ASSERT_EQ(labels[1].applied.size(), 2u);
  EXPECT_EQ(labels[1].applied[1].kind, DegradationKind::kBlurNoise);
  EXPECT_EQ(labels[1].applied[1].parameters.at("sigma"), 3.75);
}

void expectError(const std::string& body, std::int64_t line, const std::string& field) {
  const auto dir = test::makeTempDir("labels");
  std::ofstream(dir / "bad.csv") << "#timestamp [ns],frame_index,kinds,parameters\n" << body;
  try {
    readLabelsCsv(dir / "bad.csv");
    FAIL() << "no error for:\n" << body;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.file().find("bad.csv"), std::string::npos);
  }
}

TEST(DegradationLabels, BadRowsNameLineAndField) {
  expectError("10,0,none,\n20,1,fog,\n", 3, "kinds");
  expectError("10,0,occlusion,blur_noise.sigma=1\n", 2, "parameters");
  expectError("10,0,occlusion,occlusion.x=abc\n", 2, "parameters");
  expectError("10,0,occlusion,occlusion.x\n", 2, "parameters");
  expectError("10,0,occlusion|occlusion,\n", 2, "kinds");
  expectError("10,-1,none,\n", 2, "frame_index");
  expectError("10,0,none,\n10,1,none,\n", 3, "timestamp");
  expectError("10,0,none\n", 2, "parameters");
}

}  // namespace
}  // namespace ssf
