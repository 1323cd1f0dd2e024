#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "ssf/report/evaluation_report.h"
#include "ssf/report/gnuplot.h"
#include "ssf/report/table.h"
#include "ssf/report/writer.h"
#include "test_data.h"

namespace ssf::report {
namespace {

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Table smallTable() {
  Table t;
  t.id = "small";
  t.title = "Errors <m>";
  t.columns = {"run", "rmse"};
  t.rows = {{"a|b", Cell(0.123456789, 3)}, {"c,\"d\"", Cell(std::nan(""), 3)}};
  return t;
}

TEST(Table, MarkdownEscapesPipesAndRightAlignsNumbers) {
  const std::string md = toMarkdown(smallTable());
  EXPECT_NE(md.find("| run | rmse |\n| --- | ---: |\n| a\\|b | 0.123 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| n/a |"), std::string::npos);
}

TEST(Table, HtmlEscapesText) {
  const std::string html = toHtml(smallTable());
  EXPECT_NE(html.find("<caption>Errors &lt;m&gt;</caption>"), std::string::npos) << html;
  EXPECT_NE(html.find("c,&quot;d&quot;"), std::string::npos);
}

TEST(Table, CsvQuotesAndKeepsFullPrecision) {
  EXPECT_EQ(toCsv(smallTable()), "run,rmse\na|b,0.123456789\n\"c,\"\"d\"\"\",\n");
}

TEST(Table, RowsMustMatchTheColumns) {
  Table t = smallTable();
  t.rows.push_back({"only one"});
  EXPECT_THROW(toCsv(t), std::invalid_argument);
}

TEST(Table, FormatNumberUsesScientificForTinyValues) {
  EXPECT_EQ(formatNumber(1.23456, 2), "1.23");
  EXPECT_EQ(formatNumber(0.0001234, 3), "1.23e-04");
  EXPECT_EQ(formatNumber(0.0, 2), "0.00");
}

TEST(Base64, MatchesTheRfc4648TestVectors) {
  EXPECT_EQ(base64Encode(""), "");
  EXPECT_EQ(base64Encode("f"), "Zg==");
  EXPECT_EQ(base64Encode("fo"), "Zm8=");
  EXPECT_EQ(base64Encode("foo"), "Zm9v");
  EXPECT_EQ(base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64Encode(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(PlotData, CsvHoldsEveryPlottedNumber) {
  LinePlot line;
  line.x_label = "x [m]";
  line.y_label = "y [m]";
  line.series = {{"gt", {0.0, 1.5}, {2.0, 0.25}, Series::Style::kLine, ""}};
  EXPECT_EQ(plotDataCsv(line), "series,x [m],y [m]\ngt,0,2\ngt,1.5,0.25\n");
  BarChart bars;
  bars.categories = {"clean", "occlusion"};
  bars.groups = {{"msckf", {0.1, std::nan("")}, ""}};
  EXPECT_EQ(plotDataCsv(bars), "category,msckf\nclean,0.10000000000000001\nocclusion,\n");
}

Document tinyDocument() {
  Document doc;
  doc.title = "Tiny";
  Section s;
  s.heading = "Only";
  s.tables.push_back(smallTable());
  LinePlot line;
  line.title = "a line";
  line.x_label = "x";
  line.y_label = "y";
  line.series = {{"s", {0, 1, 2}, {0, 1, 4}, Series::Style::kLine, "#0072B2"}};
  s.figures.push_back({"line", "A line.", line});
  BarChart bars;
  bars.title = "bars";
  bars.categories = {"a", "b"};
  bars.groups = {{"g1", {1.0, 2.0}, ""}, {"g2", {1.5, std::nan("")}, "#D55E00"}};
  s.figures.push_back({"bars", "Bars.", bars});
  doc.sections.push_back(s);
  doc.data = {{"answer", 42}};
  return doc;
}

TEST(Writer, WithoutGnuplotTheReportSaysSoAndKeepsItsTables) {
  const auto dir = test::makeTempDir("report_no_gnuplot");
  WriteOptions options;
  options.gnuplot.executable = "ssf-no-such-gnuplot";
  const WrittenReport written = writeReport(tinyDocument(), dir, options);
  EXPECT_TRUE(written.figures.empty());
  ASSERT_FALSE(written.plot_problems.empty());
  const std::string md = readFile(written.markdown);
  EXPECT_NE(md.find("gnuplot not found"), std::string::npos) << md;
  EXPECT_NE(md.find("| a\\|b | 0.123 |"), std::string::npos);
  const std::string html = readFile(written.html);
  EXPECT_NE(html.find("gnuplot not found"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_EQ(readFile(dir / "tables" / "small.csv"), toCsv(smallTable()));
  EXPECT_TRUE(std::filesystem::exists(dir / "figures" / "line.csv"));
  EXPECT_NE(readFile(written.json).find("\"answer\": 42"), std::string::npos);
}

TEST(Writer, RendersPngsWithGnuplotAndEmbedsThemInTheHtml) {
  const GnuplotRenderer renderer;
  if (!renderer.available()) GTEST_SKIP() << renderer.unavailableReason();
  const auto dir = test::makeTempDir("report_gnuplot");
  const WrittenReport written = writeReport(tinyDocument(), dir);
  ASSERT_EQ(written.figures.size(), 2u) << (written.plot_problems.empty() ? "" : written.plot_problems.front());
  const std::string png = readFile(dir / "figures" / "line.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string html = readFile(written.html);
  // The page is self-contained: the PNG bytes themselves are in it.
  EXPECT_NE(html.find("src=\"data:image/png;base64," + base64Encode(png) + "\""), std::string::npos);
  EXPECT_EQ(html.find("figures/line.png"), std::string::npos);
  EXPECT_NE(readFile(written.markdown).find("![A line.](figures/line.png)"), std::string::npos);
}

TEST(Gnuplot, AFailingScriptIsReportedWithGnuplotsMessage) {
  const GnuplotRenderer renderer;
  if (!renderer.available()) GTEST_SKIP() << renderer.unavailableReason();
  const auto dir = test::makeTempDir("report_gnuplot_fail");
  LinePlot line;
  line.series = {{"s", {0, 1}, {0, 1}, Series::Style::kLine, "not-a-colour-name"}};
  try {
    renderer.render(line, dir / "x.png", dir);
    FAIL() << "expected a gnuplot failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exit status"), std::string::npos) << e.what();
  }
}

TEST(EvaluationReport, TopViewUsesTheTwoWidestAxes) {
  std::vector<SE3> flat_z;   // z-up world: x/y
  std::vector<SE3> kitti;    // camera frame, y down: x/z
  for (int i = 0; i < 10; ++i) {
    flat_z.emplace_back(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i, 0.5 * i, 0.01 * i));
    kitti.emplace_back(Eigen::Matrix3d::Identity(), Eigen::Vector3d(i, 0.02 * i, 3.0 * i));
  }
  EXPECT_EQ(topViewAxes(flat_z), std::make_pair(0, 1));
  EXPECT_EQ(topViewAxes(kitti), std::make_pair(0, 2));
}

}  // namespace
}  // namespace ssf::report
