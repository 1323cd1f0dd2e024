// Trajectory files: exact round trips, exact time text, every malformed-input case
// named by file, line and field, and the real KITTI odometry ground truth.
#include "ssf/datasets/trajectory.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "ssf/core/input_error.h"
#include "test_data.h"

namespace ssf {
namespace {

namespace fs = std::filesystem;

fs::path writeText(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// Random poses with times that need all nine decimals, seeded.
Trajectory randomTrajectory(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<TimestampNs> step(1, 80'000'000);
  Trajectory trajectory;
  TimestampNs t_ns = 1'403'636'579'763'555'527;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Quaterniond q(uniform(rng), uniform(rng), uniform(rng), uniform(rng));
    const Eigen::Vector3d p(100 * uniform(rng), 100 * uniform(rng), 1e-7 * uniform(rng));
    trajectory.push_back({t_ns, SE3(q, p)});
    t_ns += step(rng);
  }
  return trajectory;
}

// Expects readTrajectory to throw InputError with this file, line and field.
void expectInputError(const fs::path& path, TrajectoryFormat format, std::int64_t line, const std::string& field,
                      const std::optional<fs::path>& times = std::nullopt, const fs::path& error_file = {}) {
  try {
    readTrajectory(path, format, times);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (error_file.empty() ? path : error_file).string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(TrajectoryTime, ParsesDecimalSecondsExactlyToNanoseconds) {
  EXPECT_EQ(parseSecondsAsNs("1403636579.763555527"), 1'403'636'579'763'555'527);
  EXPECT_EQ(parseSecondsAsNs("0.000000e+00"), 0);
  EXPECT_EQ(parseSecondsAsNs("1.042283e-01"), 104'228'300);
  EXPECT_EQ(parseSecondsAsNs("2.761000E+02"), 276'100'000'000);
  EXPECT_EQ(parseSecondsAsNs("-1.5"), -1'500'000'000);
  EXPECT_EQ(parseSecondsAsNs("+12"), 12'000'000'000);
  EXPECT_EQ(parseSecondsAsNs(".25"), 250'000'000);
  // Beyond nine decimals: rounded half away from zero at the nanosecond.
  EXPECT_EQ(parseSecondsAsNs("0.0000000014"), 1);
  EXPECT_EQ(parseSecondsAsNs("0.0000000015"), 2);
  EXPECT_EQ(parseSecondsAsNs("-0.0000000015"), -2);
  EXPECT_EQ(parseSecondsAsNs("1e-30"), 0);
  EXPECT_EQ(parseSecondsAsNs("9223372036.854775807"), std::numeric_limits<TimestampNs>::max());
  EXPECT_EQ(parseSecondsAsNs("9223372036.854775808"), std::nullopt);
  EXPECT_EQ(parseSecondsAsNs("1e300"), std::nullopt);
  for (const char* bad : {"", "-", ".", "e5", "1e", "1e+", "nan", "inf", "0x10", "1.2.3", "1 ", "1,5"}) {
    EXPECT_EQ(parseSecondsAsNs(bad), std::nullopt) << "'" << bad << "'";
  }
}

TEST(TrajectoryTime, FormatsNanosecondsWithNineExactDecimals) {
  EXPECT_EQ(formatNsAsSeconds(1'403'636'579'763'555'527), "1403636579.763555527");
  EXPECT_EQ(formatNsAsSeconds(0), "0.000000000");
  EXPECT_EQ(formatNsAsSeconds(5), "0.000000005");
  EXPECT_EQ(formatNsAsSeconds(-1'500'000'000), "-1.500000000");
  EXPECT_EQ(formatNsAsSeconds(std::numeric_limits<TimestampNs>::min()), "-9223372036.854775808");
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const auto t_ns = static_cast<TimestampNs>(rng());
    EXPECT_EQ(parseSecondsAsNs(formatNsAsSeconds(t_ns)), t_ns);
  }
}

TEST(TrajectoryFormatNames, ParseAndPrint) {
  for (const TrajectoryFormat f : {TrajectoryFormat::kTum, TrajectoryFormat::kKitti, TrajectoryFormat::kEurocCsv}) {
    EXPECT_EQ(trajectoryFormatFromString(toString(f)), f);
  }
  EXPECT_EQ(trajectoryFormatFromString("TUM"), std::nullopt);
  EXPECT_EQ(trajectoryFormatFromString(""), std::nullopt);
}

// Written and read back: times identical to the ns, translations bit-exact, rotations
// to rounding (TUM/EuRoC store the quaternion; KITTI the matrix, re-orthonormalized).
TEST(TrajectoryRoundTrip, EveryFormat) {
  const fs::path dir = test::makeTempDir("trajectory_round_trip");
  const Trajectory original = randomTrajectory(50, 42);
  for (const TrajectoryFormat format :
       {TrajectoryFormat::kTum, TrajectoryFormat::kKitti, TrajectoryFormat::kEurocCsv}) {
    SCOPED_TRACE(toString(format));
    const fs::path path = dir / ("traj_" + toString(format) + (format == TrajectoryFormat::kEurocCsv ? ".csv" : ".txt"));
    const fs::path times = dir / ("times_" + toString(format) + ".txt");
    writeTrajectory(original, path, format, times);
    EXPECT_EQ(detectTrajectoryFormat(path), format);
    const Trajectory read = readTrajectory(path, format, format == TrajectoryFormat::kKitti
                                                             ? std::optional<fs::path>(times)
                                                             : std::nullopt);
    ASSERT_EQ(read.size(), original.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].t_ns, original[i].t_ns) << i;
      const double tolerance = format == TrajectoryFormat::kKitti ? 1e-14 : 1e-15;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(read[i].T_W_B.translation()[k], original[i].T_W_B.translation()[k], 0.0) << i;
      }
      const Eigen::Quaterniond& qa = read[i].T_W_B.rotation();
      const Eigen::Quaterniond& qb = original[i].T_W_B.rotation();
      // KITTI loses the quaternion sign, which is the same rotation.
      const double sign = qa.dot(qb) < 0 ? -1.0 : 1.0;
      EXPECT_NEAR(qa.w(), sign * qb.w(), tolerance) << i;
      EXPECT_NEAR(qa.x(), sign * qb.x(), tolerance) << i;
      EXPECT_NEAR(qa.y(), sign * qb.y(), tolerance) << i;
      EXPECT_NEAR(qa.z(), sign * qb.z(), tolerance) << i;
    }
  }
  // No temporaries left behind by the atomic writer.
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(TrajectoryRead, KittiWithoutTimesIsTenHertz) {
  const fs::path dir = test::makeTempDir("trajectory_kitti_10hz");
  const fs::path path = writeText(dir, "poses.txt",
                                  "1 0 0 1 0 1 0 2 0 0 1 3\n"
                                  "0 -1 0 4 1 0 0 5 0 0 1 6\n");
  const Trajectory read = readTrajectory(path, TrajectoryFormat::kKitti);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].t_ns, 0);
  EXPECT_EQ(read[1].t_ns, 100'000'000);
  EXPECT_EQ(read[1].T_W_B.translation(), Eigen::Vector3d(4, 5, 6));
  // 90 degrees about z: x -> y.
  const Eigen::Vector3d x_rotated = read[1].T_W_B.rotation() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_rotated.x(), 0.0, 1e-15);
  EXPECT_NEAR(x_rotated.y(), 1.0, 1e-15);
}

TEST(TrajectoryRead, EurocGroundTruthWithExtraColumnsAndSlightlyNonUnitQuaternion) {
  const fs::path dir = test::makeTempDir("trajectory_euroc_gt");
  // 17 columns as state_groundtruth_estimate0/data.csv; |q| = 1.0004 is normalized.
  const fs::path path =
      writeText(dir, "data.csv",
                "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v...\n"
                "1403715524907143168,0.515356,1.996773,0.971104,0.1620608,0.7903010,-0.2054582,0.5547498,"
                "-0.002276,-0.009616,-0.005214,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n");
  const Trajectory read = readTrajectory(path, TrajectoryFormat::kEurocCsv);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].t_ns, 1403715524907143168);
  EXPECT_EQ(read[0].T_W_B.translation(), Eigen::Vector3d(0.515356, 1.996773, 0.971104));
  const double norm = std::sqrt(0.1620608 * 0.1620608 + 0.7903010 * 0.7903010 + 0.2054582 * 0.2054582 +
                                0.5547498 * 0.5547498);
  EXPECT_NEAR(read[0].T_W_B.rotation().w(), 0.1620608 / norm, 1e-15);
  EXPECT_NEAR(read[0].T_W_B.rotation().z(), 0.5547498 / norm, 1e-15);
}

TEST(TrajectoryRead, RealEurocGroundTruthReadsDirectly) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt/mav0/state_groundtruth_estimate0/data.csv");
  const fs::path path =
      test::sharedDataDir() / "euroc/V1_02_medium_imu_gt/mav0/state_groundtruth_estimate0/data.csv";
  const Trajectory read = readTrajectory(path, detectTrajectoryFormat(path));
  ASSERT_GT(read.size(), 16000u);  // 83.5 s at 200 Hz
  EXPECT_EQ(read.front().t_ns, 1403715524907143168);
  EXPECT_EQ(read.front().T_W_B.translation(), Eigen::Vector3d(0.515356, 1.996773, 0.971104));
}

TEST(TrajectoryRead, BadInputNamesFileLineAndField) {
  const fs::path dir = test::makeTempDir("trajectory_bad");
  const std::string good_tum = "1.0 0 0 0 0 0 0 1\n";
  const auto tum = [&](const std::string& name, const std::string& text) { return writeText(dir, name, text); };
  expectInputError(tum("short.txt", "# header\n" + good_tum + "2.0 0 0 0 0 0 1\n"), TrajectoryFormat::kTum, 3, "qw");
  expectInputError(tum("long.txt", good_tum + "2.0 0 0 0 0 0 0 1 9\n"), TrajectoryFormat::kTum, 2, "");
  expectInputError(tum("nan.txt", good_tum + "2.0 0 nan 0 0 0 0 1\n"), TrajectoryFormat::kTum, 2, "ty");
  expectInputError(tum("inf.txt", good_tum + "2.0 0 0 0 0 0 0 inf\n"), TrajectoryFormat::kTum, 2, "qw");
  expectInputError(tum("time.txt", good_tum + "2.0x 0 0 0 0 0 0 1\n"), TrajectoryFormat::kTum, 2, "timestamp");
  expectInputError(tum("dup.txt", good_tum + good_tum), TrajectoryFormat::kTum, 2, "timestamp");
  expectInputError(tum("back.txt", good_tum + "0.5 0 0 0 0 0 0 1\n"), TrajectoryFormat::kTum, 2, "timestamp");
  expectInputError(tum("norm.txt", good_tum + "2.0 0 0 0 0 0 0 1.01\n"), TrajectoryFormat::kTum, 2, "qx qy qz qw");
  expectInputError(tum("empty.txt", "# only a comment\n"), TrajectoryFormat::kTum, 0, "");

  const std::string good_csv = "100,0,0,0,1,0,0,0\n";
  expectInputError(tum("short.csv", good_csv + "200,0,0,0,1,0,0\n"), TrajectoryFormat::kEurocCsv, 2,
                   "timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z");
  expectInputError(tum("frac.csv", good_csv + "200.5,0,0,0,1,0,0,0\n"), TrajectoryFormat::kEurocCsv, 2, "timestamp");
  expectInputError(tum("dup.csv", good_csv + good_csv), TrajectoryFormat::kEurocCsv, 2, "timestamp");
  expectInputError(tum("nan.csv", good_csv + "200,0,0,0,NaN,0,0,0\n"), TrajectoryFormat::kEurocCsv, 2, "q_w");
  expectInputError(tum("norm.csv", good_csv + "200,0,0,0,0.5,0,0,0\n"), TrajectoryFormat::kEurocCsv, 2,
                   "q_w q_x q_y q_z");

  const std::string good_kitti = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  expectInputError(tum("short_kitti.txt", good_kitti + "1 0 0 0 0 1 0 0 0 0 1\n"), TrajectoryFormat::kKitti, 2, "t3");
  expectInputError(tum("nan_kitti.txt", good_kitti + "1 0 0 0 0 1 0 nan 0 0 1 0\n"), TrajectoryFormat::kKitti, 2,
                   "t2");
  expectInputError(tum("scaled_kitti.txt", good_kitti + "2 0 0 0 0 2 0 0 0 0 2 0\n"), TrajectoryFormat::kKitti, 2,
                   "r11..r33");
  expectInputError(tum("mirror_kitti.txt", good_kitti + "-1 0 0 0 0 1 0 0 0 0 1 0\n"), TrajectoryFormat::kKitti, 2,
                   "r11..r33");

  const fs::path poses = tum("poses_kitti.txt", good_kitti + good_kitti + good_kitti);
  const fs::path three_times = tum("times3.txt", "0.0\n0.1\n0.2\n");
  const fs::path two_times = tum("times2.txt", "0.0\n0.1\n");
  const fs::path four_times = tum("times4.txt", "0.0\n0.1\n# note\n0.2\n0.3\n");
  const fs::path dup_times = tum("times_dup.txt", "0.0\n0.1\n0.1\n");
  const fs::path bad_times = tum("times_bad.txt", "0.0\n0.1 0.2\n0.3\n");
  EXPECT_EQ(readTrajectory(poses, TrajectoryFormat::kKitti, three_times)[2].t_ns, 200'000'000);
  expectInputError(poses, TrajectoryFormat::kKitti, 3, "", two_times);
  expectInputError(poses, TrajectoryFormat::kKitti, 5, "time", four_times, four_times);
  expectInputError(poses, TrajectoryFormat::kKitti, 3, "time", dup_times, dup_times);
  expectInputError(poses, TrajectoryFormat::kKitti, 2, "", bad_times, bad_times);
  expectInputError(dir / "absent.txt", TrajectoryFormat::kTum, 0, "");
}

TEST(TrajectoryDetect, ByExtensionAndColumnCount) {
  const fs::path dir = test::makeTempDir("trajectory_detect");
  EXPECT_EQ(detectTrajectoryFormat(writeText(dir, "a.txt", "# c\n1 0 0 0 0 0 0 1\n")), TrajectoryFormat::kTum);
  EXPECT_EQ(detectTrajectoryFormat(writeText(dir, "b.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n")), TrajectoryFormat::kKitti);
  EXPECT_EQ(detectTrajectoryFormat(writeText(dir, "c.txt", "1,0,0,0,1,0,0,0\n")), TrajectoryFormat::kEurocCsv);
  EXPECT_EQ(detectTrajectoryFormat(writeText(dir, "d.csv", "#\n")), TrajectoryFormat::kEurocCsv);
  EXPECT_THROW(detectTrajectoryFormat(writeText(dir, "e.txt", "1 2 3\n")), InputError);
  EXPECT_THROW(detectTrajectoryFormat(writeText(dir, "f.txt", "")), InputError);
}

TEST(TrajectoryRead, RealKittiOdometryPoses05) {
  SSF_REQUIRE_SHARED_DATA("kitti_odometry_poses/05.txt");
  const fs::path dir = test::sharedDataDir() / "kitti_odometry_poses";
  const fs::path path = dir / "05.txt";
  ASSERT_EQ(detectTrajectoryFormat(path), TrajectoryFormat::kKitti);
  const Trajectory read = readTrajectory(path, TrajectoryFormat::kKitti, dir / "times_05.txt");
  ASSERT_EQ(read.size(), 2761u);
  EXPECT_EQ(read[0].t_ns, 0);
  EXPECT_EQ(read[1].t_ns, 104'228'300);  // "1.042283e-01"
  EXPECT_NEAR(read[0].T_W_B.translation().norm(), 0.0, 1e-15);
  EXPECT_NEAR(so3::angle(read[0].T_W_B.rotation()), 0.0, 1e-9);
  // Second pose: third translation entry of line 2 is 5.653511e-01 m forward.
  EXPECT_DOUBLE_EQ(read[1].T_W_B.translation().z(), 5.653511e-01);
}

}  // namespace
}  // namespace ssf
