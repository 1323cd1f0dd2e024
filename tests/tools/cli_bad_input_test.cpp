// Bad input, faults and limits (issue 22), tried as a new user would: the real ssf
// binary on generated bad datasets and bad command lines. One table; every case
// asserts the exit code and that the message names the file (and line and field),
// the option, or, for blank images, the warning and the diagnostics count.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_run.h"
#include "test_data.h"

namespace fs = std::filesystem;

namespace ssf {
namespace {

using test::CommandResult;
using test::quoted;

/// Stopped after 60 s: a command that never returns fails.
CommandResult runSsf(const std::string& arguments) { return test::runSsf(arguments, true, 60); }

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::trunc) << text; }

/// Replaces field `field` (0-based) of line `line` (1-based) of a CSV file.
void setCsvField(const fs::path& csv, int line, int field, const std::string& value) {
  std::istringstream in(readText(csv));
  std::string out, row;
  for (int number = 1; std::getline(in, row); ++number) {
    if (number == line) {
      std::vector<std::string> fields;
      std::stringstream cells(row);
      for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
      fields.at(static_cast<std::size_t>(field)) = value;
      row.clear();
      for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + fields[i];
    }
    out += row + "\n";
  }
  writeText(csv, out);
}

/// Keeps only the header line of a CSV file.
void keepHeaderOnly(const fs::path& csv) {
  const std::string text = readText(csv);
  writeText(csv, text.substr(0, text.find('\n') + 1));
}

std::vector<fs::path> images(const fs::path& dataset) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(dataset / "mav0" / "cam0" / "data")) paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

fs::path imuCsv(const fs::path& d) { return d / "mav0" / "imu0" / "data.csv"; }
fs::path cameraCsv(const fs::path& d) { return d / "mav0" / "cam0" / "data.csv"; }
fs::path groundTruthCsv(const fs::path& d) { return d / "mav0" / "state_groundtruth_estimate0" / "data.csv"; }

constexpr int kWidth = 64, kHeight = 32;  // the simulated base dataset's size

/// One row of the table: how to break a copy of the base dataset, what to run on it,
/// and what the answer must say. `dataset` is the broken copy, `work` a scratch folder.
struct Case {
  std::string name;
  std::function<void(const fs::path& dataset, const fs::path& work)> breakIt;
  std::function<std::string(const fs::path& dataset, const fs::path& work)> arguments;
  int exit_code = 2;
  std::function<std::vector<std::string>(const fs::path& dataset, const fs::path& work)> needles;
  /// Extra checks after the command (files left behind, diagnostics); may be empty.
  std::function<void(const fs::path& dataset, const fs::path& work, const CommandResult& r)> after = {};
  /// A hang guard, not a speed target (those are benchmarks): seconds the command may
  /// take beyond the bare start of the binary (`ssf --help`). `simulate --duration inf`
  /// used to never return; that refusals come before any work is checked by what they
  /// leave behind (nothing).
  double max_seconds = 30.0;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

const char* kRunMsckf = "run --estimator msckf --init ground-truth ";

std::string runOn(const fs::path& d, const fs::path& w) {
  return kRunMsckf + quoted(d) + " --out " + quoted(w / "t.txt");
}

void noTrajectory(const fs::path&, const fs::path& w, const CommandResult&) {
  EXPECT_FALSE(fs::exists(w / "t.txt")) << "a refused run must not write its trajectory";
}

std::string tinyExperiment(const std::string& datasets, const std::string& estimators) {
  return "name: tiny\nseeds: [1]\nconditions: [normal]\ndatasets:\n" + datasets + "estimators: " + estimators + "\n";
}

std::vector<Case> cases() {
  const auto none = [](const fs::path&, const fs::path&) {};
  std::vector<Case> t;
  // --- 1. plausibility limits on every input --------------------------------------
  t.push_back({"ImuAccel1e300",
               [](const fs::path& d, const fs::path&) { setCsvField(imuCsv(d), 10, 4, "1e300"); },
               runOn, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{imuCsv(d).string() + ":10: field 'a_RS_S_x'", "1e+300"};
               },
               noTrajectory});
  t.push_back({"ImuAccel1e4DeadReckoning",
               [](const fs::path& d, const fs::path&) { setCsvField(imuCsv(d), 20, 6, "1e4"); },
               [](const fs::path& d, const fs::path& w) {
                 return "run --estimator imu-dead-reckoning --init ground-truth " + quoted(d) + " --out " + quoted(w / "t.txt");
               },
               2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{imuCsv(d).string() + ":20: field 'a_RS_S_z'", "beyond +-490.3325"};
               },
               noTrajectory});
  t.push_back({"GyroBeyondTheSensorRange",
               [](const fs::path& d, const fs::path&) {
                 setCsvField(imuCsv(d), 5, 2, "40");
                 std::ofstream(d / "mav0" / "imu0" / "sensor.yaml", std::ios::app) << "gyroscope_range: 34.9\n";
               },
               [](const fs::path& d, const fs::path&) { return "inspect " + quoted(d); }, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{imuCsv(d).string() + ":5: field 'w_RS_S_y'", "gyroscope_range"};
               }});
  t.push_back({"ImageOfAnotherSize",
               [](const fs::path& d, const fs::path&) {
                 cv::imwrite(images(d)[7].string(), cv::Mat(kHeight / 2, kWidth / 2, CV_8UC1, cv::Scalar(90)));
               },
               runOn, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{images(d)[7].string(), "32x16 pixels but the calibration of cam0 says 64x32"};
               },
               noTrajectory});
  t.push_back({"BlankImagesWarnAndCount",
               [](const fs::path& d, const fs::path&) {
                 for (const fs::path& png : images(d)) cv::imwrite(png.string(), cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(0)));
               },
               [](const fs::path& d, const fs::path& w) { return runOn(d, w) + " --diagnostics " + quoted(w / "d.json"); },
               0,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{"warning: " + std::to_string(images(d).size()) + " of " +
                                                 std::to_string(images(d).size()) + " frames have no usable texture"};
               },
               [](const fs::path& d, const fs::path& w, const CommandResult& r) {
                 const nlohmann::json j = nlohmann::json::parse(readText(w / "d.json"));
                 EXPECT_EQ(j["frames_textureless"], images(d).size()) << r.output;
                 EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n') > 0, true);
                 EXPECT_EQ(r.output.find("no usable texture"), r.output.rfind("no usable texture")) << "warned once";
               }});
  t.push_back({"HeaderOnlyCameraCsv", [](const fs::path& d, const fs::path&) { keepHeaderOnly(cameraCsv(d)); },
               [](const fs::path& d, const fs::path&) { return "inspect " + quoted(d); }, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{cameraCsv(d).string() + ": no image rows"};
               }});
  t.push_back({"HeaderOnlyImuCsv", [](const fs::path& d, const fs::path&) { keepHeaderOnly(imuCsv(d)); },
               [](const fs::path& d, const fs::path&) { return "inspect " + quoted(d); }, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{imuCsv(d).string() + ": no IMU samples"};
               }});
  // --- 4. inspect --decode ----------------------------------------------------------
  t.push_back({"DecodeFindsTruncatedAndMisSized",
               [](const fs::path& d, const fs::path&) {
                 fs::resize_file(images(d)[3], fs::file_size(images(d)[3]) / 3);
                 cv::imwrite(images(d)[5].string(), cv::Mat(kHeight, kWidth + 2, CV_8UC1, cv::Scalar(7)));
               },
               [](const fs::path& d, const fs::path&) { return "inspect --decode " + quoted(d); }, 2,
               [](const fs::path& d, const fs::path&) {
                 return std::vector<std::string>{"2 unreadable or mis-sized", images(d)[3].string() + ": image could not be decoded",
                                                 images(d)[5].string() + ": image is 66x32", "decode"};
               }});
  t.push_back({"DecodeOnAGoodDataset", none,
               [](const fs::path& d, const fs::path&) { return "inspect --decode --json " + quoted(d); }, 0,
               [](const fs::path&, const fs::path&) { return std::vector<std::string>{"\"problems\": []"}; }});
  // --- 4. evaluate refuses degenerate alignments -------------------------------------
  for (const char* align : {"se3", "sim3", "posyaw"}) {
    t.push_back({std::string("EvaluateTwoPoses_") + align,
                 [](const fs::path& d, const fs::path& w) {
                   const std::string gt = readText(groundTruthCsv(d));
                   std::istringstream in(gt);
                   std::string header, a, b;
                   std::getline(in, header), std::getline(in, a), std::getline(in, b);
                   writeText(w / "two.csv", header + "\n" + a + "\n" + b + "\n");
                 },
                 [align](const fs::path& d, const fs::path& w) {
                   return "evaluate --gt " + quoted(groundTruthCsv(d)) + " --est " + quoted(w / "two.csv") +
                          " --format euroc --align " + align;
                 },
                 2,
                 [align](const fs::path&, const fs::path& w) {
                   return std::vector<std::string>{(w / "two.csv").string() + ": field '--align': " + align +
                                                   " alignment on 2 poses is undetermined"};
                 }});
  }
  // --- 2. strict command lines, refused in well under a second -----------------------
  struct BadOption {
    std::string name, arguments, needle;
  };
  const std::vector<BadOption> options = {
      {"SimulateSeedMinus1", "simulate --profile car --seed -1 --out /tmp/never", "--seed: must not be negative"},
      {"SimulateSeedOverflow", "simulate --profile car --seed 99999999999999999999 --out /tmp/never", "--seed: must be in"},
      {"SimulateDurationInf", "simulate --profile car --duration inf --out /tmp/never", "--duration: must be finite"},
      {"SimulateDurationNan", "simulate --profile car --duration nan --out /tmp/never", "--duration: must be finite"},
      {"SimulateDuration1e7", "simulate --profile car --duration 1e7 --out /tmp/never", "--duration: must be in [0.5, 3600]"},
      {"SimulateResolutionTiny", "simulate --profile car --resolution 8x8 --out /tmp/never", "--resolution: must be WxH"},
      {"SimulateResolutionHuge", "simulate --profile car --resolution 99999999999x16 --out /tmp/never", "--resolution"},
      {"DegradeSeedMinus1", "degrade /tmp/x --out /tmp/never --seed -1", "--seed: must not be negative"},
      {"RunSeedOverflow", "run -e msckf /tmp/x --out /tmp/never.txt --degrade all --seed 99999999999999999999",
       "--seed: must be in"},
      {"EvaluateAlignFirstNegative", "evaluate --gt /etc/hostname --est /etc/hostname --align-first -2",
       "--align-first: must not be negative"},
      {"CompareJobsText", "compare --out /tmp/never --jobs many", "--jobs: must be a whole number"},
  };
  for (const BadOption& o : options) {
    t.push_back({o.name, none, [a = o.arguments](const fs::path&, const fs::path&) { return a; }, 2,
                 [n = o.needle](const fs::path&, const fs::path&) { return std::vector<std::string>{n}; },
                 [](const fs::path&, const fs::path&, const CommandResult&) { EXPECT_FALSE(fs::exists("/tmp/never")); },
                 });
  }
  // --- 3. outputs checked before the work --------------------------------------------
  // A static start on a platform moving from the first frame never comes: no trajectory,
  // a non-zero exit and the reason (issue 20).
  t.push_back({"RunStaticStartWhileMoving",
               [](const fs::path&, const fs::path& w) {  // a MAV in flight from its first sample
                 ASSERT_EQ(runSsf("simulate --profile mav --seed 3 --duration 2 --resolution 160x80 --out " +
                                  quoted(w / "mav")).exit_code, 0);
               },
               [](const fs::path&, const fs::path& w) {
                 return "run --estimator msckf --init static " + quoted(w / "mav") + " --out " + quoted(w / "t.txt");
               },
               1,
               [](const fs::path&, const fs::path&) {
                 return std::vector<std::string>{"msckf never started (--init static): static start:",
                                                 "needs --init auto or dynamic"};
               },
               noTrajectory});
  t.push_back({"RunDynamicStartWithoutOne", none,
               [](const fs::path& d, const fs::path& w) {
                 return "run --estimator imu-dead-reckoning --init dynamic " + quoted(d) + " --out " + quoted(w / "t.txt");
               },
               2,
               [](const fs::path&, const fs::path&) {
                 return std::vector<std::string>{"imu-dead-reckoning has no dynamic start"};
               },
               noTrajectory});
  t.push_back({"MeasurementsFromAnEstimatorWithoutThem", none,
               [](const fs::path& d, const fs::path& w) { return runOn(d, w) + " --measurements " + quoted(w / "m.csv"); },
               2,
               [](const fs::path&, const fs::path& w) {
                 return std::vector<std::string>{(w / "m.csv").string() + ": field '--measurements'",
                                                 "msckf has no learned front end"};
               },
               noTrajectory});
  t.push_back({"RunOutIsAFolder", none,
               [](const fs::path& d, const fs::path& w) { return kRunMsckf + quoted(d) + " --out " + quoted(w); }, 2,
               [](const fs::path&, const fs::path& w) {
                 return std::vector<std::string>{w.string() + ": field '--out': is a folder"};
               },
               {}});
  t.push_back({"RunDiagnosticsUnwritable", [](const fs::path&, const fs::path& w) { writeText(w / "file", "x"); },
               [](const fs::path& d, const fs::path& w) {
                 return runOn(d, w) + " --diagnostics " + quoted(w / "file" / "d.json");
               },
               2,
               [](const fs::path&, const fs::path& w) {
                 return std::vector<std::string>{(w / "file" / "d.json").string() + ": field '--diagnostics'",
                                                 "is not a folder"};
               },
               noTrajectory});
  t.push_back({"CompareMissingFolderNamesYamlLine",
               [](const fs::path&, const fs::path& w) {
                 writeText(w / "x.yaml", tinyExperiment("  - {name: a, kind: simulated, profile: car}\n"
                                                        "  - {name: b, kind: folder, path: /no/such/dataset}\n",
                                                        "[msckf]"));
               },
               [](const fs::path&, const fs::path& w) { return "compare " + quoted(w / "x.yaml") + " --out " + quoted(w / "out"); },
               2,
               [](const fs::path&, const fs::path& w) {
                 return std::vector<std::string>{(w / "x.yaml").string() + ":6: field 'datasets[1].path'",
                                                 "/no/such/dataset"};
               },
               [](const fs::path&, const fs::path& w, const CommandResult&) { EXPECT_FALSE(fs::exists(w / "out")); }, 5.0});
  t.push_back({"CompareMisspeltEstimator",
               [](const fs::path&, const fs::path& w) {
                 writeText(w / "x.yaml", tinyExperiment("  - {name: a, kind: simulated, profile: car}\n", "[msckf, mskcf]"));
               },
               [](const fs::path&, const fs::path& w) { return "compare " + quoted(w / "x.yaml") + " --out " + quoted(w / "out"); },
               2,
               [](const fs::path&, const fs::path& w) {
                 return std::vector<std::string>{(w / "x.yaml").string() + ":6: field 'estimators[1]'",
                                                 "unknown estimator 'mskcf'"};
               },
               [](const fs::path&, const fs::path& w, const CommandResult&) { EXPECT_FALSE(fs::exists(w / "out")); }, 5.0});
  t.push_back({"CompareCleansAKilledRunsTemporaries",
               [](const fs::path&, const fs::path& w) {
                 writeText(w / "x.yaml", tinyExperiment("  - {name: a, kind: simulated, profile: car, duration_s: 1, "
                                                        "resolution: 64x32}\n",
                                                        "[imu-dead-reckoning]"));
                 char host[256] = "host";
                 ::gethostname(host, sizeof(host) - 1);
                 // What a compare killed while rendering leaves: pid 4194999 is above any pid_max.
                 const std::string stale = "a-0123.partial-" + std::string(host) + "-4194999";
                 fs::create_directories(w / "out" / "datasets" / (stale + ".tmp-4194999") / "mav0");
                 fs::create_directories(w / "out" / "datasets" / stale);
               },
               [](const fs::path&, const fs::path& w) {
                 return "compare " + quoted(w / "x.yaml") + " --out " + quoted(w / "out") + " --no-plots --jobs 1";
               },
               0, [](const fs::path&, const fs::path&) { return std::vector<std::string>{"left by a comparison that was killed"}; },
               [](const fs::path&, const fs::path& w, const CommandResult& r) {
                 for (const auto& entry : fs::directory_iterator(w / "out" / "datasets")) {
                   EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path() << "\n" << r.output;
                   EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path() << "\n" << r.output;
                 }
               },
               60.0});
  return t;
}

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  /// One small simulated dataset for every case (each works on its own copy).
  static void SetUpTestSuite() {
    base_ = new fs::path(test::makeTempDir("cli_bad_input_base") / "car");
    const CommandResult r = runSsf("simulate --profile car --seed 3 --duration 1.5 --resolution " +
                                   std::to_string(kWidth) + "x" + std::to_string(kHeight) + " --out " + quoted(*base_));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    startup_s_ = runSsf("--help").seconds;
  }
  static void TearDownTestSuite() {
    fs::remove_all(base_->parent_path());
    delete base_;
  }
  static fs::path* base_;
  static double startup_s_;  ///< [s] `ssf --help`: loading the binary, no work
};
fs::path* BadInput::base_ = nullptr;
double BadInput::startup_s_ = 0.0;

TEST_P(BadInput, RefusedWithAClearMessage) {
  const Case& c = GetParam();
  const fs::path work = test::makeTempDir("cli_bad_input_" + c.name);
  const fs::path dataset = work / "data";
  fs::copy(*base_, dataset, fs::copy_options::recursive);
  fs::create_directories(work / "scratch");
  const fs::path scratch = work / "scratch";
  c.breakIt(dataset, scratch);
  const CommandResult r = runSsf(c.arguments(dataset, scratch));
  EXPECT_EQ(r.exit_code, c.exit_code) << r.output;
  for (const std::string& needle : c.needles(dataset, scratch)) {
    EXPECT_NE(r.output.find(needle), std::string::npos) << "missing '" << needle << "' in:\n" << r.output;
  }
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
  EXPECT_LT(r.seconds - startup_s_, c.max_seconds) << "start-up alone takes " << startup_s_ << " s\n" << r.output;
  if (c.after) c.after(dataset, scratch, r);
  if (!HasFailure()) fs::remove_all(work);
}

INSTANTIATE_TEST_SUITE_P(Issue22, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace ssf
