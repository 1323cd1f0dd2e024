// The renderer's threads (RenderOptions::threads, `ssf simulate --threads`) split each
// frame's rows; every pixel is a pure function of (world, pose, time, frame index), so the
// images must be byte-identical for any thread count. Checked on a whole written sequence
// (PNG files compared byte for byte), on a real KITTI drive at its default resolution,
// and for odd counts that leave uneven row blocks.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "ssf/datasets/sensor_yaml.h"
#include "ssf/core/input_error.h"
#include "ssf/simulator/real_motion.h"
#include "ssf/simulator/simulation.h"
#include "ssf/simulator/simulation_config.h"
#include "test_data.h"

namespace ssf::simulator {
namespace {

namespace fs = std::filesystem;

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<fs::path> sortedPngs(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

SimulationConfig shortCar(int threads) {
  SimulationConfig config = defaultSimulationConfig(MotionProfile::kCar);
  config.seed = 7;
  config.duration_s = 1.5;
  config.camera.width = 160;
  config.camera.height = 96;
  config.render.threads = threads;
  return config;
}

TEST(ParallelRender, WrittenSequenceIsByteIdenticalForOneAndTwoThreads) {
  const fs::path dir = test::makeTempDir("parallel_render");
  writeSimulation(Simulation(shortCar(1)), dir / "one");
  writeSimulation(Simulation(shortCar(2)), dir / "two");
  const std::vector<fs::path> one = sortedPngs(dir / "one" / "mav0" / "cam0" / "data");
  const std::vector<fs::path> two = sortedPngs(dir / "two" / "mav0" / "cam0" / "data");
  ASSERT_GE(one.size(), 15u);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].filename(), two[i].filename());
    const std::string a = fileBytes(one[i]);
    EXPECT_GT(a.size(), 1000u) << one[i];  // a real image, not an empty file
    EXPECT_TRUE(a == fileBytes(two[i])) << "frame " << i << " differs: " << one[i].filename();
  }
  fs::remove_all(dir);
}

TEST(ParallelRender, UnevenRowBlocksAndAllCoresGiveTheSamePixels) {
  // 37 rows: with 2, 3 or 5 threads the row blocks do not divide the image evenly.
  SimulationConfig config = shortCar(1);
  config.camera.width = 53;
  config.camera.height = 37;
  const Simulation reference(config);
  std::vector<cv::Mat> expected;
  for (std::size_t f = 0; f < 4; ++f) expected.push_back(reference.renderFrame(f));
  for (int threads : {0, 2, 3, 5, 64}) {
    config.render.threads = threads;
    const Simulation parallel(config);
    for (std::size_t f = 0; f < expected.size(); ++f) {
      const cv::Mat image = parallel.renderFrame(f);
      ASSERT_EQ(image.size(), expected[f].size());
      EXPECT_EQ(cv::norm(image, expected[f], cv::NORM_INF), 0.0) << threads << " threads, frame " << f;
    }
  }
}

TEST(ParallelRender, RealKittiDriveAtDefaultResolution) {
  SSF_REQUIRE_SHARED_DATA("kitti_odometry_poses/04.txt");
  const fs::path poses_dir = test::sharedDataDir() / "kitti_odometry_poses";
  const KittiPoses poses = readKittiPoses(poses_dir / "04.txt", poses_dir / "times_04.txt");
  KittiDriveOptions options;  // 620x188, 2x2 supersampling: what `ssf simulate --trajectory` renders
  options.camera = readCameraSensorYaml(fs::path(SSF_SOURCE_DIR) / "config" / "simulator" / "kitti_cam0.yaml");
  options.max_frames = 3;
  options.render.threads = 1;
  const KittiDriveSimulation one(poses, options);
  options.render.threads = 2;
  const KittiDriveSimulation two(poses, options);
  ASSERT_EQ(one.frameCount(), 3u);
  for (std::size_t f = 0; f < one.frameCount(); ++f) {
    const cv::Mat a = one.renderFrame(f);
    const cv::Mat b = two.renderFrame(f);
    ASSERT_EQ(a.cols, 620);
    ASSERT_EQ(a.rows, 188);
    cv::Scalar mean, stddev;
    cv::meanStdDev(a, mean, stddev);
    EXPECT_GT(stddev[0], 5.0) << "frame " << f << " is flat: nothing rendered";
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "frame " << f;
  }
}

TEST(ParallelRender, ThreadCountIsRangeChecked) {
  SimulationConfig config = shortCar(-1);
  EXPECT_THROW(Simulation{config}, std::invalid_argument);
  EXPECT_EQ(parseSimulationConfig("profile: car\nrender:\n  threads: 3\n", "inline.yaml").render.threads, 3);
  EXPECT_EQ(parseSimulationConfig("profile: car\n", "inline.yaml").render.threads, 1);  // default: one thread
  EXPECT_THROW(parseSimulationConfig("profile: car\nrender:\n  threads: 300\n", "inline.yaml"), InputError);
  EXPECT_GE(effectiveRenderThreads(0), 1);
  EXPECT_EQ(effectiveRenderThreads(4), 4);
}

}  // namespace
}  // namespace ssf::simulator
