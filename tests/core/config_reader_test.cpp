// The configuration reader: every field type read and printed back, nested sections,
// and every refusal naming file, line and key.
#include "ssf/core/config_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ssf/core/input_error.h"

namespace ssf::config {
namespace {

enum class Shape { kRound, kSquare };
std::string toString(Shape s) { return s == Shape::kRound ? "round" : "square"; }

struct Options {
  double depth_m = 60.0;
  int clones = 11;
  std::size_t frames = 4;
  std::uint64_t seed = 7;
  bool gating = true;
  std::string name = "default";
  Shape shape = Shape::kRound;
  double min_s = 1.0;
  double max_s = 2.0;
  std::vector<double> weights = {1.0, 2.0};
};

Schema schemaFor(Options& o) {
  Schema s("msckf");
  s.real("triangulation.max_depth_m", &o.depth_m, 1e-3, 1e6, "m")
      .integer("max_clones", &o.clones, 2, 1000)
      .count("window.frames", &o.frames, 1, 100)
      .unsignedInteger("seed", &o.seed)
      .flag("chi2_gating", &o.gating)
      .text("name", &o.name)
      .choice("shape", &o.shape, {Shape::kRound, Shape::kSquare})
      .real("window.min_s", &o.min_s, 0.0, 10.0, "s")
      .real("window.max_s", &o.max_s, 0.0, 10.0, "s")
      .custom(
          "weights",
          [&o](const YAML::Node& node, const Location& at) {
            if (!node.IsSequence()) at.fail(node, "expected a list of numbers");
            o.weights.clear();
            for (std::size_t i = 0; i < node.size(); ++i) o.weights.push_back(readReal(node[i], at, 0.0, 1e3));
          },
          [&o] {
            std::string text = "[";
            for (std::size_t i = 0; i < o.weights.size(); ++i) text += (i ? ", " : "") + formatReal(o.weights[i]);
            return text + "]";
          })
      .check([&o]() -> std::optional<FieldProblem> {
        if (o.min_s > o.max_s) return FieldProblem{"window.min_s", "must not exceed window.max_s"};
        return std::nullopt;
      });
  return s;
}

Options readText(const std::string& yaml) {
  Options o;
  schemaFor(o).read(loadText(yaml, "test.yaml"), "test.yaml");
  return o;
}

// The error's file, line, key and problem, as one comparable string.
std::string refusal(const std::string& yaml) {
  try {
    readText(yaml);
  } catch (const InputError& e) {
    return e.file() + ":" + std::to_string(e.line()) + ":" + e.field() + ": " + e.problem();
  }
  return "accepted";
}

TEST(ConfigReader, ReadsEveryFieldTypeAndNestedSections) {
  const Options o = readText(
      "triangulation:\n  max_depth_m: 1e2\nmax_clones: 20\nwindow: {frames: 9, min_s: 0.5}\n"
      "seed: 18446744073709551615\nchi2_gating: false\nname: run one\nshape: square\nweights: [3, 4.5]\n");
  EXPECT_EQ(o.depth_m, 100.0);
  EXPECT_EQ(o.clones, 20);
  EXPECT_EQ(o.frames, 9u);
  EXPECT_EQ(o.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(o.gating);
  EXPECT_EQ(o.name, "run one");
  EXPECT_EQ(o.shape, Shape::kSquare);
  EXPECT_EQ(o.min_s, 0.5);
  EXPECT_EQ(o.max_s, 2.0) << "absent keys keep their value";
  EXPECT_EQ(o.weights, (std::vector<double>{3.0, 4.5}));
}

TEST(ConfigReader, AbsentOrNullSectionReadsNothing) {
  Options o;
  schemaFor(o).read(YAML::Node(), "x.yaml");
  schemaFor(o).read(loadText("~", "x.yaml"), "x.yaml");
  EXPECT_EQ(o.clones, 11);
}

TEST(ConfigReader, IntegersAcceptWholeNumbersInAnyNotation) {
  EXPECT_EQ(readText("max_clones: 1e2\n").clones, 100);
  EXPECT_EQ(readText("max_clones: 30.0\n").clones, 30);
}

TEST(ConfigReader, RefusalsNameFileLineAndKey) {
  EXPECT_EQ(refusal("max_clones: 11\nmax_clone: 3\n"),
            "test.yaml:2:msckf.max_clone: unknown key (did you mean 'max_clones'?)");
  EXPECT_EQ(refusal("bogus: 1\n"), "test.yaml:1:msckf.bogus: unknown key");
  EXPECT_EQ(refusal("window:\n  frames: 3\n  frame: 2\n"),
            "test.yaml:3:msckf.window.frame: unknown key (did you mean 'window.frames'?)");
  EXPECT_EQ(refusal("max_clones: many\n"), "test.yaml:1:msckf.max_clones: 'many' is not a whole number");
  EXPECT_EQ(refusal("max_clones: 2.5\n"), "test.yaml:1:msckf.max_clones: '2.5' is not a whole number");
  EXPECT_EQ(refusal("max_clones: 1\n"), "test.yaml:1:msckf.max_clones: 1 is outside [2, 1000]");
  EXPECT_EQ(refusal("max_clones: 99999999999999999999\n"),
            "test.yaml:1:msckf.max_clones: 99999999999999999999 is outside [2, 1000]");
  EXPECT_EQ(refusal("triangulation: {max_depth_m: 0}\n"),
            "test.yaml:1:msckf.triangulation.max_depth_m: 0 is outside [0.001, 1e+06] m");
  EXPECT_EQ(refusal("triangulation: {max_depth_m: .inf}\n"),
            "test.yaml:1:msckf.triangulation.max_depth_m: '.inf' is not finite");
  EXPECT_EQ(refusal("triangulation: {max_depth_m: [1]}\n"),
            "test.yaml:1:msckf.triangulation.max_depth_m: expected a single value");
  EXPECT_EQ(refusal("triangulation: 5\n"), "test.yaml:1:msckf.triangulation: expected a mapping");
  EXPECT_EQ(refusal("seed: -1\n"), "test.yaml:1:msckf.seed: '-1' is not a whole number >= 0");
  EXPECT_EQ(refusal("seed: 99999999999999999999\n"),
            "test.yaml:1:msckf.seed: 99999999999999999999 is beyond 18446744073709551615");
  EXPECT_EQ(refusal("chi2_gating: maybe\n"), "test.yaml:1:msckf.chi2_gating: 'maybe' is not true or false");
  EXPECT_EQ(refusal("shape: oval\n"), "test.yaml:1:msckf.shape: 'oval' is not one of: round, square");
  EXPECT_EQ(refusal("weights: 3\n"), "test.yaml:1:msckf.weights: expected a list of numbers");
  EXPECT_EQ(refusal("max_clones: 3\nmax_clones: 4\n"), "test.yaml:2:msckf.max_clones: given twice");
  EXPECT_EQ(refusal("- 1\n"), "test.yaml:1:msckf: expected a mapping of settings");
  const std::string syntax = refusal("a: [1\n");
  EXPECT_EQ(syntax.rfind("test.yaml:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find(":: YAML syntax"), std::string::npos) << syntax;
}

TEST(ConfigReader, ChecksOverSeveralFieldsCiteTheKeyAtFault) {
  EXPECT_EQ(refusal("max_clones: 4\nwindow:\n  max_s: 1\n  min_s: 3\n"),
            "test.yaml:4:msckf.window.min_s: must not exceed window.max_s");
  // The key at fault was not given: the error cites the section.
  EXPECT_EQ(refusal("max_clones: 4\nwindow: {max_s: 0.5}\n"), "test.yaml:1:msckf.window.min_s: must not exceed window.max_s");
}

TEST(ConfigReader, PrintReadsBackToTheSameValues) {
  Options changed;
  changed.depth_m = 0.1 + 0.2;  // not exactly 0.3: the printer must keep every bit
  changed.clones = 17;
  changed.frames = 33;
  changed.seed = 123456789012345ull;
  changed.gating = false;
  changed.name = "yes";  // a word YAML would read as a flag if unquoted
  changed.shape = Shape::kSquare;
  changed.min_s = 0.25;
  changed.weights = {0.5, 1.0 / 3.0};
  const std::string printed = schemaFor(changed).print();
  Options read;
  schemaFor(read).read(loadText(printed, "printed"), "printed");
  EXPECT_EQ(read.depth_m, changed.depth_m) << printed;
  EXPECT_EQ(read.clones, 17);
  EXPECT_EQ(read.frames, 33u);
  EXPECT_EQ(read.seed, changed.seed);
  EXPECT_FALSE(read.gating);
  EXPECT_EQ(read.name, "yes");
  EXPECT_EQ(read.shape, Shape::kSquare);
  EXPECT_EQ(read.min_s, 0.25);
  EXPECT_EQ(read.weights, changed.weights);
  EXPECT_EQ(schemaFor(read).print(), printed);
}

TEST(ConfigReader, PrintGroupsSectionsAndCommentsUnits) {
  Options o;
  EXPECT_EQ(schemaFor(o).print(2),
            "  triangulation:\n    max_depth_m: 60  # m\n  max_clones: 11\n  window:\n    frames: 4\n"
            "    min_s: 1  # s\n    max_s: 2  # s\n  seed: 7\n  chi2_gating: true\n  name: \"default\"\n"
            "  shape: round  # one of: round, square\n  weights: [1, 2]\n");
}

TEST(ConfigReader, FormatRealIsShortestRoundTrip) {
  EXPECT_EQ(formatReal(0.1), "0.1");
  EXPECT_EQ(formatReal(1e-9), "1e-09");
  EXPECT_EQ(std::stod(formatReal(0.1 + 0.2)), 0.1 + 0.2);
}

TEST(ConfigReader, SecondsAreExactToTheNanosecond) {
  TimestampNs t = 0;
  Schema s;
  s.seconds("start_time_s", &t, 0.0, 9e9);
  s.read(loadText("start_time_s: 1000000000.000000001\n", "t.yaml"), "t.yaml");
  EXPECT_EQ(t, 1'000'000'000'000'000'001LL);
  EXPECT_EQ(s.print(), "start_time_s: 1000000000.000000001  # s\n");
  s.read(loadText("start_time_s: 1e9\n", "t.yaml"), "t.yaml");
  EXPECT_EQ(t, 1'000'000'000'000'000'000LL);
  s.read(loadText("start_time_s: 0.25\n", "t.yaml"), "t.yaml");
  EXPECT_EQ(t, 250'000'000LL);
  t = -1'500'000'000LL;
  EXPECT_EQ(s.print(), "start_time_s: -1.5  # s\n");
  t = 0;
  EXPECT_EQ(s.print(), "start_time_s: 0  # s\n");
  EXPECT_THROW(s.read(loadText("start_time_s: -1\n", "t.yaml"), "t.yaml"), InputError);
}

TEST(ConfigReader, LoadFileNamesAMissingFile) {
  try {
    loadFile("/nonexistent/x.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.yaml");
    EXPECT_EQ(e.problem(), "cannot open file");
  }
}

}  // namespace
}  // namespace ssf::config
