// `ssf inspect` run as a user runs it: the real binary, its output and exit code.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

using test::CommandResult;
using test::quoted;
using test::runSsf;

TEST(CliInspect, ReportsTheExcerptsStreams) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt");
  const CommandResult r = runSsf("inspect " + quoted(test::sharedDataDir() / "euroc" / "V1_01_easy_excerpt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(cam0: 95 frames .* at 20\.00 Hz)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(imu0: 29120 samples .* over 145\.595 s at 200\.00 Hz)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(fx 458\.654 fy 457\.296 cx 367\.215 cy 248\.375)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(gyroscope noise density 0\.00016968)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(cam0: 100\.0 % of 4\.700 s)"))) << r.output;
}

TEST(CliInspect, JsonOutputParses) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_02_medium_imu_gt");
  const CommandResult r =
      runSsf("inspect --json " + quoted(test::sharedDataDir() / "euroc" / "V1_02_medium_imu_gt"), false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["dataset"]["name"], "V1_02_medium_imu_gt");
  EXPECT_EQ(j["dataset"]["kind"], "EuRoC ASL");
  EXPECT_TRUE(j["cameras"].empty());
  EXPECT_EQ(j["imu"]["stream"]["count"], 17100);
  EXPECT_NEAR(j["imu"]["stream"]["median_rate_hz"].get<double>(), 200.0, 1e-2);
  EXPECT_NEAR(j["ground_truth"]["duration_s"].get<double>(), 83.5, 0.01);
  EXPECT_EQ(j["imu"]["calibration"]["gyroscope_random_walk"], 1.9393e-05);
}

TEST(CliInspect, CorruptedImuRowFailsNamingFileAndLine) {
  SSF_REQUIRE_SHARED_DATA("euroc/V1_01_easy_excerpt");
  const fs::path source = test::sharedDataDir() / "euroc" / "V1_01_easy_excerpt" / "mav0";
  const fs::path copy = test::makeTempDir("cli_inspect_corrupt") / "V1_01_corrupt";
  fs::create_directories(copy / "mav0" / "imu0");
  fs::create_directory_symlink(fs::absolute(source / "cam0"), copy / "mav0" / "cam0");
  fs::create_directory_symlink(fs::absolute(source / "state_groundtruth_estimate0"),
                               copy / "mav0" / "state_groundtruth_estimate0");
  fs::copy_file(source / "imu0" / "sensor.yaml", copy / "mav0" / "imu0" / "sensor.yaml");

  // Line 1001 of the copy (a data row) loses its last two fields.
  const fs::path csv = copy / "mav0" / "imu0" / "data.csv";
  {
    std::ifstream in(source / "imu0" / "data.csv");
    std::ofstream out(csv);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (number == 1001) line = line.substr(0, line.rfind(',', line.rfind(',') - 1));
      out << line << "\n";
    }
  }
  const CommandResult r = runSsf("inspect " + quoted(copy));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(csv.string() + ":1001:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a_RS_S_y"), std::string::npos) << r.output;
  fs::remove_all(copy.parent_path());  // a 4 MB copy of the IMU stream
}

TEST(CliInspect, UnknownLayoutFails) {
  const fs::path empty = test::makeTempDir("cli_inspect_empty");
  const CommandResult r = runSsf("inspect " + quoted(empty));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a known dataset layout"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ssf
