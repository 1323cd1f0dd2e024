// KITTI raw reader on small synthetic drives written in the download's layout: IMU
// values, ground truth against a hand computation of the devkit formula, the
// camera-IMU chain against hand-composed 4x4 matrices, exact timestamps, and the
// file/line/field of every malformed-file case.
#include "ssf/datasets/kitti_raw.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ssf/core/input_error.h"
#include "test_data.h"

namespace ssf {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A 2011_09_26 calibration (values of the real download, 7 significant digits).
const char* const kImuToVelo =
    "calib_time: 25-May-2012 16:47:16\n"
    "R: 9.999976e-01 7.553071e-04 -2.035826e-03 -7.854027e-04 9.998898e-01 -1.482298e-02 2.024406e-03 "
    "1.482454e-02 9.998881e-01\n"
    "T: -8.086759e-01 3.195559e-01 -7.997231e-01\n";
const char* const kVeloToCam =
    "calib_time: 15-Mar-2012 11:37:16\n"
    "R: 7.533745e-03 -9.999714e-01 -6.166020e-04 1.480249e-02 7.280733e-04 -9.998902e-01 9.998621e-01 "
    "7.523790e-03 1.480755e-02\n"
    "T: -4.069766e-03 -7.631618e-02 -2.717806e-01\n"
    "delta_f: 0.000000e+00 0.000000e+00\n"
    "delta_c: 0.000000e+00 0.000000e+00\n";

std::string camToCam() {
  std::string text = "calib_time: 09-Jan-2012 13:57:47\ncorner_dist: 9.950000e-02\n";
  for (int i = 0; i < 4; ++i) {
    const std::string s = "0" + std::to_string(i);
    text += "S_" + s + ": 1.392000e+03 5.120000e+02\n";
    text += "K_" + s + ": 9.597910e+02 0.000000e+00 6.960217e+02 0.000000e+00 9.569251e+02 2.241806e+02 0 0 1\n";
    text += "D_" + s + ": -3.691481e-01 1.968681e-01 1.353473e-03 5.677587e-04 -6.770705e-02\n";
    if (i == 2) {
      text += "R_02: 9.999758e-01 -5.267463e-03 -4.552439e-03 5.251945e-03 9.999804e-01 -3.413835e-03 "
              "4.570332e-03 3.389843e-03 9.999838e-01\n";
      text += "T_02: 5.956621e-02 2.900141e-04 2.577209e-03\n";
    } else {
      text += "R_" + s + ": 1 0 0 0 1 0 0 0 1\nT_" + s + ": " + std::to_string(-0.5 * i) + " 0 0\n";
    }
    text += "S_rect_" + s + ": 1.242000e+03 3.750000e+02\n";
    text += "R_rect_" + s +
            ": 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 -4.278459e-03 7.402527e-03 "
            "4.351614e-03 9.999631e-01\n";
    if (i == 2) {
      text += "P_rect_02: 7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 "
              "1.728540e+02 2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03\n";
    } else {
      text += "P_rect_" + s + ": 7.215377e+02 0 6.095593e+02 " + std::to_string(-386.1448 * (i == 1)) +
              " 0 7.215377e+02 1.728540e+02 0 0 0 1 0\n";
    }
  }
  return text;
}

// One oxts line: pose fields given, the rest a recognisable function of the index.
struct PacketSpec {
  double lat, lon, alt, roll, pitch, yaw;
};

std::string oxtsLine(const PacketSpec& p, int k) {
  char line[1024];
  std::snprintf(line, sizeof(line),
                "%.14f %.14f %.11f %.6f %.6f %.13f "          // lat lon alt roll pitch yaw
                "%.6f %.6f %.6f %.6f %.6f "                     // vn ve vf vl vu
                "%.6f %.6f %.6f %.6f %.6f %.6f "                // ax ay az af al au
                "%.6f %.6f %.6f %.6f %.6f %.6f "                // wx wy wz wf wl wu
                "%.6f %.6f %d %d %d %d %d\n",                   // accuracies, flags
                p.lat, p.lon, p.alt, p.roll, p.pitch, p.yaw, 1.0 + k, -2.0 - k, 3.0, 0.25, -0.125, 0.5 + k, -0.25,
                9.81 + 0.01 * k, 0.1, 0.2, 0.3, 0.01 * k, -0.02, 0.03 + 0.001 * k, 0.4, 0.5, 0.6, 0.1, 0.05, 4, 10 + k,
                5, 5, 6);
  return line;
}

const std::vector<PacketSpec> kPackets = {
    {49.015003823272, 8.4342971002335, 116.43032836914, 0.035752, 0.00903, -2.6087069803847},
    {49.015006400000, 8.4342940000000, 116.45000000000, 0.036100, 0.00850, -2.6080000000000},
    {49.015009100000, 8.4342905000000, 116.47500000000, 0.034900, -0.01200, -2.5900000000000},
    {49.015012000000, 8.4342871000000, 116.50000000000, 0.030000, 0.02000, -2.5700000000000},
};

const std::vector<std::string> kStamps = {
    "2011-09-26 13:02:25.951199337", "2011-09-26 13:02:26.052786427", "2011-09-26 13:02:26.154276515",
    "2011-09-26 13:02:26.255782986"};

// Independent UTC conversion (glibc timegm) of "YYYY-MM-DD HH:MM:SS" + fraction digits.
TimestampNs referenceNs(const std::string& stamp) {
  std::tm tm{};
  tm.tm_year = std::stoi(stamp.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(stamp.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(stamp.substr(8, 2));
  tm.tm_hour = std::stoi(stamp.substr(11, 2));
  tm.tm_min = std::stoi(stamp.substr(14, 2));
  tm.tm_sec = std::stoi(stamp.substr(17, 2));
  std::string fraction = stamp.size() > 20 ? stamp.substr(20) : "";
  fraction.resize(9, '0');
  return static_cast<TimestampNs>(timegm(&tm)) * 1'000'000'000 + std::stoll(fraction);
}

// Writes day/drive_name with oxts packets (in the given stamp order) and cameras 0 and 2.
fs::path writeDrive(const fs::path& day, const std::string& drive_name, const std::vector<std::string>& oxts_stamps,
                    const std::vector<std::string>& camera_stamps, const std::vector<std::size_t>& packet_of_line) {
  writeText(day / "calib_imu_to_velo.txt", kImuToVelo);
  writeText(day / "calib_velo_to_cam.txt", kVeloToCam);
  writeText(day / "calib_cam_to_cam.txt", camToCam());
  const fs::path drive = day / drive_name;
  std::string stamps;
  for (std::size_t i = 0; i < oxts_stamps.size(); ++i) {
    stamps += oxts_stamps[i] + "\n";
    char name[32];
    std::snprintf(name, sizeof(name), "%010zu.txt", i);
    writeText(drive / "oxts" / "data" / name, oxtsLine(kPackets[packet_of_line[i]], static_cast<int>(i)));
  }
  writeText(drive / "oxts" / "timestamps.txt", stamps);
  for (const char* camera : {"image_00", "image_02"}) {
    std::string text;
    for (std::size_t i = 0; i < camera_stamps.size(); ++i) {
      text += camera_stamps[i] + "\n";
      char name[32];
      std::snprintf(name, sizeof(name), "%010zu.png", i);
      writeText(drive / camera / "data" / name, "not decoded by the reader");
    }
    writeText(drive / camera / "timestamps.txt", text);
  }
  return drive;
}

fs::path writeSyncedDrive(const fs::path& day) {
  return writeDrive(day, "2011_09_26_drive_0001_sync", kStamps, kStamps, {0, 1, 2, 3});
}

// The devkit formula, written out with explicit trigonometry and 4x4 matrices.
Eigen::Matrix4d handOxtsPose(const PacketSpec& p, double lat0) {
  const double pi = std::acos(-1.0);
  const double er = 6378137.0;
  const double scale = std::cos(lat0 * pi / 180.0);
  const double mx = scale * p.lon * pi * er / 180.0;
  const double my = scale * er * std::log(std::tan((90.0 + p.lat) * pi / 360.0));
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(p.roll), -std::sin(p.roll), 0, std::sin(p.roll), std::cos(p.roll);
  Ry << std::cos(p.pitch), 0, std::sin(p.pitch), 0, 1, 0, -std::sin(p.pitch), 0, std::cos(p.pitch);
  Rz << std::cos(p.yaw), -std::sin(p.yaw), 0, std::sin(p.yaw), std::cos(p.yaw), 0, 0, 0, 1;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = Rz * Ry * Rx;
  T.topRightCorner<3, 1>() = Eigen::Vector3d(mx, my, p.alt);
  return T;
}

Eigen::Matrix4d rigid(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

Eigen::Matrix3d rowMajor3(std::initializer_list<double> v) {
  Eigen::Matrix3d R;
  auto it = v.begin();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = *it++;
  return R;
}

const Eigen::Matrix4d kVeloImu = rigid(rowMajor3({9.999976e-01, 7.553071e-04, -2.035826e-03, -7.854027e-04, 9.998898e-01,
                                                  -1.482298e-02, 2.024406e-03, 1.482454e-02, 9.998881e-01}),
                                       {-8.086759e-01, 3.195559e-01, -7.997231e-01});
const Eigen::Matrix4d kCamVelo = rigid(rowMajor3({7.533745e-03, -9.999714e-01, -6.166020e-04, 1.480249e-02, 7.280733e-04,
                                                  -9.998902e-01, 9.998621e-01, 7.523790e-03, 1.480755e-02}),
                                       {-4.069766e-03, -7.631618e-02, -2.717806e-01});
const Eigen::Matrix4d kRect = rigid(rowMajor3({9.999239e-01, 9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01,
                                               -4.278459e-03, 7.402527e-03, 4.351614e-03, 9.999631e-01}),
                                    Eigen::Vector3d::Zero());

// Poses subtract Mercator coordinates of about 4e6 m, so double rounding is ~1e-9 m.
constexpr double kPoseTolerance = 5e-8;
// The reader keeps rotations as re-orthonormalized quaternions while the hand chain
// multiplies the 7-digit matrices as printed (non-orthonormal by ~5e-7).
constexpr double kChainTolerance = 1e-5;

void expectMatrixNear(const Eigen::Matrix4d& actual, const Eigen::Matrix4d& expected, double tolerance) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(actual(r, c), expected(r, c), tolerance) << "(" << r << "," << c << ")";
}

template <typename F>
void expectInputError(F&& f, const fs::path& file, std::int64_t line, const std::string& field) {
  try {
    f();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(fs::path(e.file()).lexically_normal(), file.lexically_normal()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(KittiTimestamp, ExactToTheNanosecondAgainstTimegm) {
  for (const std::string stamp : {"2011-09-26 13:02:25.964389445", "2011-09-26 13:02:25.000000001",
                                  "2012-02-29 23:59:59.999999999", "1970-01-01 00:00:00.000000000",
                                  "2000-03-01 00:00:00.5", "1969-12-31 23:59:59.25", "2100-12-31 12:00:00"}) {
    EXPECT_EQ(parseKittiTimestamp(stamp.substr(0, 10), stamp.substr(11)), referenceNs(stamp)) << stamp;
  }
  EXPECT_EQ(parseKittiTimestamp("2011-09-26", "13:02:25.964389445"), 1317042145964389445);
  for (const auto& [date, time] : std::vector<std::pair<std::string, std::string>>{
           {"2011-13-26", "13:02:25.9"}, {"2011-02-29", "13:02:25.9"}, {"2011-04-31", "13:02:25.9"},
           {"2011-09-26", "24:00:00.0"}, {"2011-09-26", "13:60:25.9"}, {"2011-09-26", "13:02:60.9"},
           {"2011-09-26", "13:02:25."}, {"2011-09-26", "13:02:25.1234567890"}, {"2011-09-26", "13:02:25,5"},
           {"2011-9-26", "13:02:25.5"}, {"20x1-09-26", "13:02:25.5"}, {"1899-12-31", "13:02:25.5"},
           {"2011-09-26", "13:2:25.50"}, {"2011-09-26", "13:02:25.-5"}, {"2011-09-00", "13:02:25.5"}}) {
    EXPECT_EQ(parseKittiTimestamp(date, time), std::nullopt) << date << " " << time;
  }
}

TEST(KittiOxts, PacketFieldsAndMalformedLines) {
  const fs::path dir = test::makeTempDir("kitti_oxts");
  const fs::path path = dir / "0000000000.txt";
  writeText(path, oxtsLine(kPackets[0], 3));
  const OxtsPacket p = readOxtsPacket(path);
  EXPECT_DOUBLE_EQ(p.lat, 49.015003823272);
  EXPECT_DOUBLE_EQ(p.yaw, -2.6087069803847);
  EXPECT_DOUBLE_EQ(p.vn, 4.0);
  EXPECT_DOUBLE_EQ(p.ve, -5.0);
  EXPECT_EQ(p.a_B, Eigen::Vector3d(3.5, -0.25, 9.84));
  EXPECT_EQ(p.w_B, Eigen::Vector3d(0.03, -0.02, 0.033));
  EXPECT_EQ(p.a_level, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(p.numsats, 13);
  EXPECT_EQ(p.orimode, 6);

  std::string good = oxtsLine(kPackets[0], 0);
  good.pop_back();  // newline
  const auto replaceField = [&](int index, const std::string& value) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (start < good.size()) {
      const std::size_t end = good.find(' ', start);
      fields.push_back(good.substr(start, end - start));
      start = end == std::string::npos ? good.size() : end + 1;
    }
    fields[static_cast<std::size_t>(index)] = value;
    std::string line;
    for (const auto& f : fields) line += (line.empty() ? "" : " ") + f;
    return line + "\n";
  };
  const auto bad = [&](const std::string& name, const std::string& text, std::int64_t line, const std::string& field) {
    writeText(dir / name, text);
    expectInputError([&] { readOxtsPacket(dir / name); }, dir / name, line, field);
  };
  bad("short.txt", good.substr(0, good.rfind(' ')) + "\n", 1, "orimode");
  bad("nan.txt", replaceField(8, "nan"), 1, "vf");
  bad("flag.txt", replaceField(26, "10.5"), 1, "numsats");
  bad("lat.txt", replaceField(0, "95.0"), 1, "lat");
  bad("degrees.txt", replaceField(5, "-149.5"), 1, "yaw");
  bad("accel.txt", replaceField(13, "1e4"), 1, "az");    // beyond the 50 g plausibility bound
  bad("gyro.txt", replaceField(18, "-75"), 1, "wy");     // beyond 50 rad/s
  bad("two.txt", good + "\n\n" + good + "\n", 3, "");
  bad("empty.txt", "", 0, "");
}

TEST(KittiOxts, PosesFollowTheDevkitFormula) {
  std::vector<OxtsPacket> packets;
  for (const PacketSpec& s : kPackets) {
    OxtsPacket p;
    p.lat = s.lat, p.lon = s.lon, p.alt = s.alt, p.roll = s.roll, p.pitch = s.pitch, p.yaw = s.yaw;
    packets.push_back(p);
  }
  const std::vector<SE3> poses = oxtsToPoses(packets);
  ASSERT_EQ(poses.size(), kPackets.size());
  const Eigen::Matrix4d T0_inv = handOxtsPose(kPackets[0], kPackets[0].lat).inverse();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SCOPED_TRACE(i);
    expectMatrixNear(poses[i].matrix(), T0_inv * handOxtsPose(kPackets[i], kPackets[0].lat), kPoseTolerance);
  }
  // Scale sanity: +2.58e-6 deg north (0.287 m) and -3.10e-6 deg east at 49 deg (0.226 m).
  EXPECT_NEAR(poses[1].translation().norm(), std::hypot(0.2866, 0.2262), 0.002);
  EXPECT_TRUE(oxtsToPoses({}).empty());
}

TEST(KittiRaw, SyncedDriveImuGroundTruthCamerasAndCalibration) {
  const fs::path day = test::makeTempDir("kitti_synced") / "2011_09_26";
  const fs::path drive = writeSyncedDrive(day);
  KittiRawOptions options;
  options.cameras = {0, 2};
  KittiRawReport report;
  const Sequence sequence = readKittiRaw(drive.string() + "/", options, &report);
  EXPECT_EQ(report.layout, KittiRawLayout::kSynced);
  EXPECT_EQ(report.oxts_packets, 4u);
  EXPECT_EQ(report.oxts_out_of_order, 0u);
  EXPECT_EQ(report.oxts_duplicates_dropped, 0u);
  TimestampNs largest_gap = 0;
  for (std::size_t i = 1; i < kStamps.size(); ++i) {
    largest_gap = std::max(largest_gap, referenceNs(kStamps[i]) - referenceNs(kStamps[i - 1]));
  }
  EXPECT_EQ(report.largest_oxts_gap_ns, largest_gap);
  EXPECT_EQ(sequence.name, "2011_09_26_drive_0001_sync");

  ASSERT_EQ(sequence.imu.size(), 4u);
  ASSERT_EQ(sequence.ground_truth.size(), 4u);
  const Eigen::Matrix4d T0_inv = handOxtsPose(kPackets[0], kPackets[0].lat).inverse();
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const double k = static_cast<double>(i);
    EXPECT_EQ(sequence.imu[i].t_ns, referenceNs(kStamps[i]));
    // The file holds 6 decimals of these values; 1e-12 covers the decimal rounding of the sums.
    const Eigen::Vector3d accel(0.5 + k, -0.25, 9.81 + 0.01 * k), gyro(0.01 * k, -0.02, 0.03 + 0.001 * k);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(sequence.imu[i].accel[a], accel[a], 1e-12);
      EXPECT_NEAR(sequence.imu[i].gyro[a], gyro[a], 1e-12);
    }
    EXPECT_EQ(sequence.ground_truth[i].t_ns, referenceNs(kStamps[i]));
    const Eigen::Matrix4d expected = T0_inv * handOxtsPose(kPackets[i], kPackets[0].lat);
    expectMatrixNear(sequence.ground_truth[i].T_W_B.matrix(), expected, kPoseTolerance);
    // Velocity: ENU (ve, vn, vu) rotated into W = first body frame.
    ASSERT_TRUE(sequence.ground_truth[i].v_W.has_value());
    const Eigen::Vector3d v_enu(-2.0 - k, 1.0 + k, -0.125);
    const Eigen::Vector3d v_expected = T0_inv.topLeftCorner<3, 3>() * v_enu;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR((*sequence.ground_truth[i].v_W)[a], v_expected[a], 1e-12);
  }
  EXPECT_NEAR(sequence.imu_calibration.noise.rate_hz, 3.0 / nsToSeconds(referenceNs(kStamps[3]) - referenceNs(kStamps[0])),
              1e-9);

  ASSERT_EQ(sequence.cameras.size(), 2u);
  for (const CameraStream& camera : sequence.cameras) {
    ASSERT_EQ(camera.frames.size(), 4u);
    EXPECT_EQ(camera.frames[3].t_ns, referenceNs(kStamps[3]));
    EXPECT_EQ(fs::path(camera.frames[3].image_path).filename(), "0000000003.png");
    EXPECT_TRUE(fs::exists(camera.frames[3].image_path));
  }
  const CameraCalibration& cam0 = sequence.cameras[0].calibration;
  EXPECT_EQ(cam0.name, "image_00");
  EXPECT_EQ(cam0.intrinsics.width, 1242);
  EXPECT_EQ(cam0.intrinsics.height, 375);
  EXPECT_EQ(cam0.intrinsics.fx, 7.215377e+02);
  EXPECT_EQ(cam0.intrinsics.cy, 1.728540e+02);
  EXPECT_EQ(cam0.intrinsics.distortion, DistortionModel::kNone);
  const Eigen::Matrix4d T_rect0_imu = kRect * kCamVelo * kVeloImu;
  expectMatrixNear(cam0.T_B_C.matrix(), T_rect0_imu.inverse(), kChainTolerance);

  // image_02: the rectified baseline from P_rect_02 = K [I | t].
  const double fx = 7.215377e+02, cx = 6.095593e+02, fy = 7.215377e+02, cy = 1.728540e+02;
  const double tz = 2.745884e-03, ty = (2.163791e-01 - cy * tz) / fy, tx = (4.485728e+01 - cx * tz) / fx;
  const Eigen::Matrix4d T_rect2_imu = rigid(Eigen::Matrix3d::Identity(), {tx, ty, tz}) * T_rect0_imu;
  expectMatrixNear(sequence.cameras[1].calibration.T_B_C.matrix(), T_rect2_imu.inverse(), kChainTolerance);
  EXPECT_NEAR(tx, 0.06, 0.01);  // the colour camera sits about 6 cm right of the gray one
}

TEST(KittiRaw, GravityAlignedWorldIsLevelAtTheFirstHeading) {
  const fs::path day = test::makeTempDir("kitti_level") / "2011_09_26";
  const fs::path drive = writeSyncedDrive(day);
  KittiRawOptions options;
  options.gravity_aligned_world = true;
  options.cameras = {};
  const Sequence sequence = readKittiRaw(drive, options);
  const Eigen::Matrix4d T_enu_0 = handOxtsPose(kPackets[0], kPackets[0].lat);
  const double yaw0 = kPackets[0].yaw;
  Eigen::Matrix3d Rz0;
  Rz0 << std::cos(yaw0), -std::sin(yaw0), 0, std::sin(yaw0), std::cos(yaw0), 0, 0, 0, 1;
  // W: ENU rotated by the first heading, origin at the first position.
  const Eigen::Matrix4d T_W_enu = rigid(Rz0, T_enu_0.topRightCorner<3, 1>()).inverse();
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    expectMatrixNear(sequence.ground_truth[i].T_W_B.matrix(), T_W_enu * handOxtsPose(kPackets[i], kPackets[0].lat),
                     kPoseTolerance);
  }
}

TEST(KittiRaw, ExtractLayoutSortsOxtsDropsRepeatsAndUsesRawCameras) {
  const fs::path day = test::makeTempDir("kitti_extract") / "2011_09_26";
  // File order: t0, t2, t1, t1 (repeat), t3 -> one out of order, one repeat dropped.
  const std::vector<std::string> oxts = {kStamps[0], kStamps[2], kStamps[1], kStamps[1], kStamps[3]};
  const fs::path drive =
      writeDrive(day, "2011_09_26_drive_0001_extract", oxts, {kStamps[0], kStamps[3]}, {0, 2, 1, 1, 3});
  KittiRawOptions options;
  options.cameras = {2};
  KittiRawReport report;
  const Sequence sequence = readKittiRaw(drive, options, &report);
  EXPECT_EQ(report.layout, KittiRawLayout::kExtract);
  EXPECT_EQ(report.oxts_packets, 5u);
  EXPECT_EQ(report.oxts_out_of_order, 2u);  // both copies of t1 come after t2
  EXPECT_EQ(report.oxts_duplicates_dropped, 1u);
  ASSERT_EQ(sequence.imu.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(sequence.imu[i].t_ns, referenceNs(kStamps[i])) << i;
  // The first of the two t1 packets (file line 3, index 2) is kept.
  EXPECT_EQ(sequence.imu[1].accel.x(), 0.5 + 2);
  EXPECT_EQ(sequence.imu[2].accel.x(), 0.5 + 1);

  const CameraCalibration& cam2 = sequence.cameras.at(0).calibration;
  EXPECT_EQ(cam2.intrinsics.width, 1392);
  EXPECT_EQ(cam2.intrinsics.fx, 9.597910e+02);
  EXPECT_EQ(cam2.intrinsics.distortion, DistortionModel::kRadialTangential);
  EXPECT_EQ(cam2.intrinsics.coeffs, (std::vector<double>{-3.691481e-01, 1.968681e-01, 1.353473e-03, 5.677587e-04}));
  const Eigen::Matrix4d T_cam2_cam0 = rigid(rowMajor3({9.999758e-01, -5.267463e-03, -4.552439e-03, 5.251945e-03,
                                                       9.999804e-01, -3.413835e-03, 4.570332e-03, 3.389843e-03,
                                                       9.999838e-01}),
                                            {5.956621e-02, 2.900141e-04, 2.577209e-03});
  expectMatrixNear(cam2.T_B_C.matrix(), (T_cam2_cam0 * kCamVelo * kVeloImu).inverse(), kChainTolerance);
}

TEST(KittiRaw, MalformedFilesNameFileLineAndField) {
  const fs::path day = test::makeTempDir("kitti_bad") / "2011_09_26";
  const fs::path drive = writeSyncedDrive(day);
  KittiRawOptions both;
  both.cameras = {0, 2};
  const auto read = [&] { readKittiRaw(drive, both); };
  read();  // the untouched drive is fine

  // Timestamp with a bad month on line 3 of oxts/timestamps.txt.
  const fs::path oxts_stamps = drive / "oxts" / "timestamps.txt";
  writeText(oxts_stamps, kStamps[0] + "\n" + kStamps[1] + "\n2011-19-26 13:02:26.154276515\n" + kStamps[3] + "\n");
  expectInputError(read, oxts_stamps, 3, "timestamp");
  writeText(oxts_stamps, kStamps[0] + "\n" + kStamps[1] + "\n2011-09-26\n" + kStamps[3] + "\n");
  expectInputError(read, oxts_stamps, 3, "time");
  writeText(oxts_stamps, kStamps[0] + "\n" + kStamps[1] + "\n" + kStamps[2] + "\n" + kStamps[3] + "\n");

  // A packet with a truncated line.
  const fs::path packet = drive / "oxts" / "data" / "0000000002.txt";
  writeText(packet, "49.0 8.4 116.0\n");
  expectInputError(read, packet, 1, "roll");
  fs::remove(packet);
  expectInputError(read, packet, 0, "");
  writeText(packet, oxtsLine(kPackets[2], 2));

  // Camera timestamps repeated; an image missing.
  const fs::path camera_stamps = drive / "image_02" / "timestamps.txt";
  writeText(camera_stamps, kStamps[0] + "\n" + kStamps[1] + "\n" + kStamps[1] + "\n" + kStamps[3] + "\n");
  expectInputError(read, camera_stamps, 3, "timestamp");
  writeText(camera_stamps, kStamps[0] + "\n" + kStamps[1] + "\n" + kStamps[2] + "\n" + kStamps[3] + "\n");
  const fs::path image = drive / "image_02" / "data" / "0000000001.png";
  fs::remove(image);
  expectInputError(read, image, 0, "");
  writeText(image, "x");

  // Calibration: a rotation that is not one, a short T, a missing key, a bad size.
  const fs::path velo_to_cam = day / "calib_velo_to_cam.txt";
  writeText(velo_to_cam, "calib_time: x\nR: 1 0 0 0 1 0 0 0 2\nT: 0 0 0\n");
  expectInputError(read, velo_to_cam, 2, "R");
  writeText(velo_to_cam, "calib_time: x\nR: 1 0 0 0 1 0 0 0 1\nT: 0 0\n");
  expectInputError(read, velo_to_cam, 3, "T");
  writeText(velo_to_cam, "R: 1 0 0 0 1 0 0 0 1\n");
  expectInputError(read, velo_to_cam, 0, "T");
  writeText(velo_to_cam, "R: 1 0 0 0 1 0 0 0 1\nT 0 0 0\n");
  expectInputError(read, velo_to_cam, 2, "key");
  writeText(velo_to_cam, "R: 1 0 0 0 1 0 0 0 1\nT: 0 0 0\nT: 0 0 0\n");
  expectInputError(read, velo_to_cam, 3, "T");
  writeText(velo_to_cam, kVeloToCam);
  const fs::path cam_to_cam = day / "calib_cam_to_cam.txt";
  std::string text = camToCam();
  writeText(cam_to_cam, text.replace(text.find("S_rect_02: 1.242000e+03"), 23, "S_rect_02: 1.242500e+03"));
  const std::int64_t s_rect_line = 1 + std::count(text.begin(), text.begin() + text.find("S_rect_02"), '\n');
  expectInputError(read, cam_to_cam, s_rect_line, "S_rect_02");
  text = camToCam();
  writeText(cam_to_cam, text.replace(text.find("P_rect_03: 7.215377e+02"), 23, "P_rect_03: -7.215377e+02"));
  const std::int64_t p_rect_line = 1 + std::count(text.begin(), text.begin() + text.find("P_rect_03"), '\n');
  expectInputError(read, cam_to_cam, p_rect_line, "P_rect_03");
  writeText(cam_to_cam, camToCam());

  KittiRawOptions fifth;
  fifth.cameras = {4};
  expectInputError([&] { readKittiRaw(drive, fifth); }, drive, 0, "cameras");
  expectInputError([&] { readKittiRaw(day / "absent_drive"); }, day / "absent_drive", 0, "");
  read();
}

}  // namespace
}  // namespace ssf
