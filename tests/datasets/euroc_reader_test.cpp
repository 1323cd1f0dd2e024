// EuRoC ASL reader: a valid small folder, then one test per kind of bad input, each
// asserting the file, line and field the error names.
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "euroc_fixture.h"
#include "ssf/datasets/dataset.h"
#include "ssf/datasets/euroc.h"
#include "ssf/core/input_error.h"
#include "expect_input_error.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

using test::EurocFixture;

using test::captureInputError;
using test::expectReadError;

TEST(EurocReader, ReadsAValidFolder) {
  EurocFixture fixture;
  fixture.write("euroc_valid");
  const Sequence sequence = readEurocAsl(fixture.root);
  EXPECT_EQ(sequence.name, fixture.root.filename().string());

  ASSERT_EQ(sequence.imu.size(), 5u);
  EXPECT_EQ(sequence.imu[1].t_ns, 1005000000);
  EXPECT_EQ(sequence.imu[1].gyro, Eigen::Vector3d(0.011, -0.021, 0.031));
  EXPECT_EQ(sequence.imu[1].accel, Eigen::Vector3d(9.8, 0.11, -0.21));
  EXPECT_EQ(sequence.imu_calibration.noise.gyro_noise_density, 1.6968e-04);

  ASSERT_EQ(sequence.cameras.size(), 1u);
  const CameraStream& cam0 = sequence.cameras[0];
  EXPECT_EQ(cam0.calibration.name, "cam0");
  EXPECT_EQ(cam0.calibration.intrinsics.fx, 458.654);
  ASSERT_EQ(cam0.frames.size(), 3u);
  EXPECT_EQ(cam0.frames[2].t_ns, 1100000000);
  EXPECT_EQ(fs::path(cam0.frames[2].image_path), fixture.mav0 / "cam0" / "data" / "1100000000.png");

  ASSERT_EQ(sequence.ground_truth.size(), 3u);
  const GroundTruthState& gt = sequence.ground_truth[1];
  EXPECT_EQ(gt.t_ns, 1010000000);
  EXPECT_EQ(gt.T_W_B.translation(), Eigen::Vector3d(0.2, 0.3, 0.4));
  const Eigen::Quaterniond q_expected = Eigen::Quaterniond(0.9998, 0.02, 0, 0).normalized();
  EXPECT_NEAR(gt.T_W_B.rotation().angularDistance(q_expected), 0.0, 1e-15);
  ASSERT_TRUE(gt.v_W && gt.gyro_bias && gt.accel_bias);
  EXPECT_EQ(*gt.v_W, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(*gt.gyro_bias, Eigen::Vector3d(-0.002, 0.02, 0.07));
  EXPECT_EQ(*gt.accel_bias, Eigen::Vector3d(-0.01, 0.06, 0.03));
}

TEST(EurocReader, AcceptsMav0ItselfAsRoot) {
  EurocFixture fixture;
  fixture.write("euroc_mav0_root");
  const Sequence sequence = readEurocAsl(fixture.mav0);
  EXPECT_EQ(sequence.imu.size(), 5u);
  EXPECT_EQ(sequence.cameras.size(), 1u);
}

TEST(EurocReader, GroundTruthIsOptional) {
  EurocFixture fixture;
  fixture.write("euroc_no_gt");
  fs::remove_all(fixture.mav0 / "state_groundtruth_estimate0");
  EXPECT_TRUE(readEurocAsl(fixture.root).ground_truth.empty());
}

TEST(EurocReader, AcceptsPoseOnlyGroundTruth) {
  EurocFixture fixture;
  fixture.gt_rows = {"1000000000,0.1,0.2,0.3,1,0,0,0", "1010000000,0.2,0.3,0.4,0,1,0,0"};
  fixture.write("euroc_pose_only");
  const Sequence sequence = readEurocAsl(fixture.root);
  ASSERT_EQ(sequence.ground_truth.size(), 2u);
  EXPECT_FALSE(sequence.ground_truth[1].v_W.has_value());
  EXPECT_FALSE(sequence.ground_truth[1].gyro_bias.has_value());
  EXPECT_EQ(sequence.ground_truth[1].T_W_B.rotation().coeffs(), Eigen::Vector4d(1, 0, 0, 0));  // x,y,z,w
}

// --- IMU data.csv -----------------------------------------------------------------

TEST(EurocReader, RejectsTruncatedImuRow) {
  EurocFixture fixture;
  fixture.imu_rows[2] = "1010000000,0.012,-0.022,0.032,9.79,0.12";
  fixture.write("euroc_imu_truncated");
  expectReadError(fixture, fixture.imuCsv(), 4, "a_RS_S_z", "truncated");
}

TEST(EurocReader, RejectsImuRowWithExtraField) {
  EurocFixture fixture;
  fixture.imu_rows[0] += ",1.0";
  fixture.write("euroc_imu_extra");
  expectReadError(fixture, fixture.imuCsv(), 2, "", "extra fields");
}

TEST(EurocReader, RejectsMalformedImuNumber) {
  EurocFixture fixture;
  fixture.imu_rows[1] = "1005000000,0.011,-0.02x,0.031,9.8,0.11,-0.21";
  fixture.write("euroc_imu_malformed");
  expectReadError(fixture, fixture.imuCsv(), 3, "w_RS_S_y", "not a number");
}

TEST(EurocReader, RejectsMalformedImuTimestamp) {
  EurocFixture fixture;
  fixture.imu_rows[3] = "1.015e9,0.013,-0.023,0.033,9.78,0.13,-0.23";
  fixture.write("euroc_imu_bad_time");
  expectReadError(fixture, fixture.imuCsv(), 5, "timestamp", "not an integer");
}

TEST(EurocReader, RejectsNanInImu) {
  EurocFixture fixture;
  fixture.imu_rows[4] = "1020000000,0.014,-0.024,0.034,nan,0.14,-0.24";
  fixture.write("euroc_imu_nan");
  expectReadError(fixture, fixture.imuCsv(), 6, "a_RS_S_x", "not finite");
}

TEST(EurocReader, RejectsInfInImu) {
  EurocFixture fixture;
  fixture.imu_rows[0] = "1000000000,0.01,-0.02,inf,9.81,0.1,-0.2";
  fixture.write("euroc_imu_inf");
  expectReadError(fixture, fixture.imuCsv(), 2, "w_RS_S_z", "not finite");
}

TEST(EurocReader, RejectsImuTimestampGoingBackwards) {
  EurocFixture fixture;
  fixture.imu_rows[2] = "1002000000,0.012,-0.022,0.032,9.79,0.12,-0.22";
  fixture.write("euroc_imu_backwards");
  expectReadError(fixture, fixture.imuCsv(), 4, "timestamp", "backwards");
}

TEST(EurocReader, RejectsDuplicateImuTimestamp) {
  EurocFixture fixture;
  fixture.imu_rows[1] = "1000000000,0.011,-0.021,0.031,9.8,0.11,-0.21";
  fixture.write("euroc_imu_duplicate");
  expectReadError(fixture, fixture.imuCsv(), 3, "timestamp", "duplicate timestamp 1000000000 after 1000000000 on line 2");
}

TEST(EurocReader, RejectsEmptyImuStream) {
  EurocFixture fixture;
  fixture.imu_rows.clear();
  fixture.write("euroc_imu_empty");
  expectReadError(fixture, fixture.imuCsv(), 0, "", "no IMU samples");
}

// --- missing folders and files -------------------------------------------------------

TEST(EurocReader, RejectsFolderWithoutMav0) {
  const fs::path empty = test::makeTempDir("euroc_empty");
  const InputError e = captureInputError([&] { readEurocAsl(empty); });
  EXPECT_EQ(fs::path(e.file()), empty);
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(e.problem().find("expected mav0/"), std::string::npos) << e.what();
}

TEST(EurocReader, RejectsMissingImuFolder) {
  EurocFixture fixture;
  fixture.write("euroc_no_imu");
  fs::remove_all(fixture.mav0 / "imu0");
  fs::create_directories(fixture.mav0 / "other");  // mav0 still there, imu0 not
  expectReadError(fixture, fixture.mav0 / "imu0", 0, "", "imu0/data.csv");
}

TEST(EurocReader, RejectsMissingImuCsv) {
  EurocFixture fixture;
  fixture.write("euroc_no_imu_csv");
  fs::remove(fixture.imuCsv());
  expectReadError(fixture, fixture.imuCsv(), 0, "", "missing file");
}

TEST(EurocReader, RejectsMissingImuSensorYaml) {
  EurocFixture fixture;
  fixture.write("euroc_no_imu_yaml");
  fs::remove(fixture.mav0 / "imu0" / "sensor.yaml");
  expectReadError(fixture, fixture.mav0 / "imu0" / "sensor.yaml", 0, "", "IMU calibration");
}

TEST(EurocReader, RejectsMissingCameraImageFolder) {
  EurocFixture fixture;
  fixture.write("euroc_no_cam_data");
  fs::remove_all(fixture.mav0 / "cam0" / "data");
  expectReadError(fixture, fixture.mav0 / "cam0" / "data", 0, "", "cam0/data/");
}

TEST(EurocReader, RejectsMissingCameraSensorYaml) {
  EurocFixture fixture;
  fixture.write("euroc_no_cam_yaml");
  fs::remove(fixture.mav0 / "cam0" / "sensor.yaml");
  expectReadError(fixture, fixture.mav0 / "cam0" / "sensor.yaml", 0, "", "camera calibration");
}

TEST(EurocReader, RejectsMissingGroundTruthCsv) {
  EurocFixture fixture;
  fixture.write("euroc_no_gt_csv");
  fs::remove(fixture.groundTruthCsv());
  expectReadError(fixture, fixture.groundTruthCsv(), 0, "", "17 columns");
}

TEST(EurocReader, PassesOnSensorYamlErrors) {
  EurocFixture fixture;
  fixture.write("euroc_bad_cam_yaml");
  std::string text = test::kCameraSensorYaml;
  text.replace(text.find("rate_hz: 20"), 11, "rate_hz: fast");
  EurocFixture::writeFile(fixture.mav0 / "cam0" / "sensor.yaml", text);
  expectReadError(fixture, fixture.mav0 / "cam0" / "sensor.yaml", 16, "rate_hz", "not a number");
}

// --- camera data.csv -----------------------------------------------------------------

TEST(EurocReader, RejectsImageListedButAbsent) {
  EurocFixture fixture;
  fixture.write("euroc_image_absent");
  fs::remove(fixture.mav0 / "cam0" / "data" / "1050000000.png");
  expectReadError(fixture, fixture.cameraCsv(), 3, "filename", "listed but absent");
}

TEST(EurocReader, RejectsAbsoluteImagePath) {
  EurocFixture fixture;
  fixture.camera_rows[1] = "1050000000,/etc/hostname";
  fixture.write("euroc_image_absolute");
  expectReadError(fixture, fixture.cameraCsv(), 3, "filename", "must be relative to data/");
}

// Found by fuzz_euroc: a name too long to stat threw std::filesystem_error.
TEST(EurocReader, RejectsImageNameTooLongToStat) {
  EurocFixture fixture;
  fixture.camera_rows[1] = "1050000000,sub/" + std::string(5000, 'h') + ".png";
  fixture.write("euroc_image_name_too_long");
  expectReadError(fixture, fixture.cameraCsv(), 3, "filename", "listed but absent");
}

TEST(EurocReader, RejectsCameraRowWithoutFilename) {
  EurocFixture fixture;
  fixture.camera_rows[2] = "1100000000";
  fixture.write("euroc_cam_truncated");
  expectReadError(fixture, fixture.cameraCsv(), 4, "filename", "truncated");
}

TEST(EurocReader, RejectsDuplicateCameraTimestamp) {
  EurocFixture fixture;
  fixture.camera_rows[2] = "1050000000,1100000000.png";
  fixture.write("euroc_cam_duplicate");
  expectReadError(fixture, fixture.cameraCsv(), 4, "timestamp", "duplicate");
}

// --- ground truth data.csv -------------------------------------------------------------

TEST(EurocReader, RejectsGroundTruthWithWrongColumnCount) {
  EurocFixture fixture;
  fixture.gt_rows = {"1000000000,0.1,0.2,0.3,1,0,0,0,0.01,0.02"};
  fixture.write("euroc_gt_columns");
  expectReadError(fixture, fixture.groundTruthCsv(), 2, "", "expected 17 fields");
}

TEST(EurocReader, RejectsTruncatedGroundTruthRow) {
  EurocFixture fixture;
  fixture.gt_rows[1] = "1010000000,0.2,0.3,0.4,0.9998,0.02,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06";
  fixture.write("euroc_gt_truncated");
  expectReadError(fixture, fixture.groundTruthCsv(), 3, "b_a_RS_S_z", "truncated");
}

TEST(EurocReader, RejectsNanInGroundTruth) {
  EurocFixture fixture;
  fixture.gt_rows[2] = "1020000000,0.3,0.4,0.5,0.9992,NaN,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03";
  fixture.write("euroc_gt_nan");
  expectReadError(fixture, fixture.groundTruthCsv(), 4, "q_RS_x", "not finite");
}

TEST(EurocReader, RejectsGroundTruthTimestampGoingBackwards) {
  EurocFixture fixture;
  fixture.gt_rows[2] = "1005000000,0.3,0.4,0.5,0.9992,0.04,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03";
  fixture.write("euroc_gt_backwards");
  expectReadError(fixture, fixture.groundTruthCsv(), 4, "timestamp", "backwards");
}

TEST(EurocReader, RejectsNonUnitGroundTruthQuaternion) {
  EurocFixture fixture;
  fixture.gt_rows[0] = "1000000000,0.1,0.2,0.3,0,0,0,0,0.01,0.02,0.03,-0.002,0.02,0.07,-0.01,0.06,0.03";
  fixture.write("euroc_gt_zero_quaternion");
  expectReadError(fixture, fixture.groundTruthCsv(), 2, "q_RS_w", "norm");
}

// --- readDataset: the layout is recognised from the folder -------------------------------

TEST(ReadDataset, RecognisesEurocAsl) {
  EurocFixture fixture;
  fixture.write("dataset_euroc");
  EXPECT_EQ(detectDataset(fixture.root), DatasetKind::kEurocAsl);
  EXPECT_EQ(detectDataset(fixture.mav0), DatasetKind::kEurocAsl);
  EXPECT_EQ(readDataset(fixture.root).imu.size(), 5u);
}

TEST(ReadDataset, RecognisesKittiRawByItsFolders) {
  const fs::path drive = test::makeTempDir("dataset_kitti") / "2011_09_26_drive_0001_sync";
  fs::create_directories(drive / "oxts");
  EXPECT_FALSE(detectDataset(drive).has_value());  // oxts/ alone is not a drive
  fs::create_directories(drive / "image_02");
  EXPECT_EQ(detectDataset(drive), DatasetKind::kKittiRaw);
}

TEST(ReadDataset, RejectsUnknownLayoutAndMissingPath) {
  const fs::path empty = test::makeTempDir("dataset_unknown");
  InputError e = captureInputError([&] { readDataset(empty); });
  EXPECT_EQ(fs::path(e.file()), empty);
  EXPECT_NE(e.problem().find("not a known dataset layout"), std::string::npos) << e.what();
  e = captureInputError([&] { readDataset(empty / "absent"); });
  EXPECT_EQ(fs::path(e.file()), empty / "absent");
  EXPECT_NE(e.problem().find("no such file"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace ssf
