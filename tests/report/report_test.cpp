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

// Two column groups (one unlabelled), a family rule and LaTeX's special characters.
Table groupedTable() {
  Table t;
  t.id = "err_by-family";
  t.title = "Errors & drift_%";
  t.columns = {"run", "t [%]", "r [°/100 m]"};
  t.column_groups = {{"", 1}, {"KITTI #1", 2}};
  t.rows = {{"msckf_a", "1.5", "0.3"}, {"neural {x}", "2~", "$5^2"}, {"[a\\b]", "–", "×"}};
  t.rule_before_rows = {0, 2, 7};  // 0 and 7 have no rows to separate
  t.note = "Mean of 5 runs; 100% = ok.";
  return t;
}

TEST(Table, LatexIsBooktabsWithGroupsRulesAndEscapes) {
  EXPECT_EQ(toLatex(groupedTable()),
            "\\begin{table}[htbp]\n"
            "\\centering\n"
            "\\caption{Errors \\& drift\\_\\%}\n"
            "\\label{tab:err_by-family}\n"
            "\\begin{tabular}{lrr}\n"
            "\\toprule\n"
            " & \\multicolumn{2}{c}{KITTI \\#1} \\\\\n"
            "\\cmidrule(lr){2-3}\n"
            "run & t [\\%] & r [°/100 m] \\\\\n"
            "\\midrule\n"
            "msckf\\_a & 1.5 & 0.3 \\\\\n"
            "neural \\{x\\} & 2\\textasciitilde{} & \\$5\\textasciicircum{}2 \\\\\n"
            "\\midrule\n"
            "{}[a\\textbackslash{}b] & – & × \\\\\n"
            "\\bottomrule\n"
            "\\end{tabular}\n"
            "\\par\\smallskip{\\footnotesize Mean of 5 runs; 100\\% = ok.\\par}\n"
            "\\end{table}\n");
}

TEST(Table, LatexWithoutGroupsHasOneHeaderRow) {
  const std::string tex = toLatex(smallTable());
  EXPECT_NE(tex.find("\\caption{Errors \\textless{}m\\textgreater{}}\n"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\toprule\nrun & rmse \\\\\n\\midrule\na\\textbar{}b & 0.123 \\\\\n"), std::string::npos) << tex;
  EXPECT_EQ(tex.find("multicolumn"), std::string::npos);
  EXPECT_EQ(tex.find("smallskip"), std::string::npos);  // no note
}

TEST(Table, ColumnGroupSpansMustAddUpToTheColumns) {
  Table t = groupedTable();
  t.column_groups = {{"", 1}, {"KITTI #1", 1}};
  EXPECT_THROW(toLatex(t), std::invalid_argument);
  EXPECT_THROW(toHtml(t), std::invalid_argument);
  EXPECT_THROW(toMarkdown(t), std::invalid_argument);
  EXPECT_THROW(toCsv(t), std::invalid_argument);
  t.column_groups = {{"a", 0}, {"b", 3}};
  EXPECT_THROW(toLatex(t), std::invalid_argument);
}

TEST(Table, HtmlHasTwoHeaderRowsAnIdAndRowGroupClasses) {
  const std::string html = toHtml(groupedTable());
  EXPECT_EQ(html.rfind("<table id=\"table-err_by-family\">\n", 0), 0u) << html;
  EXPECT_NE(html.find("<thead><tr><th class=\"group\"></th><th class=\"group\" colspan=\"2\">KITTI #1</th></tr>\n"
                      "<tr><th>run</th><th>t [%]</th><th>r [°/100 m]</th></tr></thead>"),
            std::string::npos)
      << html;
  // Only row 2 starts a group (0 and 7 draw nothing).
  EXPECT_NE(html.find("<tr class=\"group-start\"><td>[a\\b]</td>"), std::string::npos) << html;
  EXPECT_EQ(html.find("group-start"), html.rfind("group-start"));
  EXPECT_NE(html.find("<tr><td>msckf_a</td>"), std::string::npos);
}

TEST(Table, MarkdownAndCsvFlattenTheGroupsIntoTheColumnNames) {
  const std::string md = toMarkdown(groupedTable());
  EXPECT_NE(md.find("| run | KITTI #1 t [%] | KITTI #1 r [°/100 m] |\n| --- | ---: | ---: |\n"), std::string::npos)
      << md;
  const std::string csv = toCsv(groupedTable());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "run,KITTI #1 t [%],KITTI #1 r [°/100 m]");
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

WriteOptions withoutGnuplot() {
  WriteOptions options;
  options.gnuplot.executable = "ssf-no-such-gnuplot";
  return options;
}

TEST(Writer, WithoutGnuplotTheReportSaysSoAndKeepsItsTables) {
  const auto dir = test::makeTempDir("report_no_gnuplot");
  const WrittenReport written = writeReport(tinyDocument(), dir, withoutGnuplot());
  EXPECT_TRUE(written.figures.empty());
  ASSERT_FALSE(written.plot_problems.empty());
  const std::string md = readFile(written.markdown);
  EXPECT_NE(md.find("gnuplot not found"), std::string::npos) << md;
  EXPECT_NE(md.find("| a\\|b | 0.123 |"), std::string::npos);
  EXPECT_NE(md.find("(CSV: tables/small.csv; LaTeX: tables/small.tex)"), std::string::npos) << md;
  const std::string html = readFile(written.html);
  EXPECT_NE(html.find("gnuplot not found"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"table-small\">"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(readFile(dir / "tables" / "small.csv"), toCsv(smallTable()));
  EXPECT_TRUE(std::filesystem::exists(dir / "figures" / "line.csv"));
  EXPECT_NE(readFile(written.json).find("\"answer\": 42"), std::string::npos);
}

TEST(Writer, WritesALatexFileBesideEveryTableCsv) {
  const auto dir = test::makeTempDir("report_latex");
  const WrittenReport written = writeReport(tinyDocument(), dir, withoutGnuplot());
  EXPECT_EQ(readFile(dir / "tables" / "small.tex"), toLatex(smallTable()));
  ASSERT_EQ(written.latex_files.size(), 1u);
  EXPECT_EQ(written.latex_files[0], dir / "tables" / "small.tex");
}

TEST(Writer, ByDefaultThePageLinksItsPngs) {
  const GnuplotRenderer renderer;
  if (!renderer.available()) GTEST_SKIP() << renderer.unavailableReason();
  const auto dir = test::makeTempDir("report_gnuplot");
  const WrittenReport written = writeReport(tinyDocument(), dir);
  ASSERT_EQ(written.figures.size(), 2u) << (written.plot_problems.empty() ? "" : written.plot_problems.front());
  const std::string png = readFile(dir / "figures" / "line.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string html = readFile(written.html);
  // The size comes from the PNG header: gnuplot renders at the requested size.
  const GnuplotOptions size;
  EXPECT_NE(html.find("<img alt=\"A line.\" src=\"figures/line.png\" width=\"" + std::to_string(size.width_px) +
                      "\" height=\"" + std::to_string(size.height_px) + "\">"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("src=\"figures/bars.png\""), std::string::npos);
  EXPECT_EQ(html.find("data:image/png;base64"), std::string::npos);
  EXPECT_EQ(html.find("loading="), std::string::npos);
  EXPECT_NE(readFile(written.markdown).find("![A line.](figures/line.png)"), std::string::npos);
}

TEST(Writer, ASelfContainedPageEmbedsItsPngs) {
  const GnuplotRenderer renderer;
  if (!renderer.available()) GTEST_SKIP() << renderer.unavailableReason();
  const auto dir = test::makeTempDir("report_gnuplot_embedded");
  WriteOptions options;
  options.self_contained = true;
  const WrittenReport written = writeReport(tinyDocument(), dir, options);
  ASSERT_EQ(written.figures.size(), 2u) << (written.plot_problems.empty() ? "" : written.plot_problems.front());
  const std::string png = readFile(dir / "figures" / "line.png");
  const std::string html = readFile(written.html);
  // The PNG bytes themselves are in the page.
  EXPECT_NE(html.find("src=\"data:image/png;base64," + base64Encode(png) + "\""), std::string::npos);
  EXPECT_EQ(html.find("figures/line.png"), std::string::npos);
}

Document withSpeed(const std::string& fps) {
  Document doc = tinyDocument();
  Section speed;
  speed.heading = "Speed";
  speed.paragraphs = {"Frames per second on this machine."};
  Table t;
  t.id = "speed";
  t.title = "Throughput";
  t.columns = {"estimator", "fps"};
  t.rows = {{"msckf", fps}};
  speed.tables.push_back(t);
  LinePlot line;
  line.series = {{"fps", {0, 1}, {1, 2}, Series::Style::kLine, ""}};
  speed.figures.push_back({"fps_over_time", "Speed over time.", line});
  doc.machine_dependent.push_back(speed);
  return doc;
}

TEST(Writer, MachineDependentSectionsStayOutOfTheDeterministicFiles) {
  const auto dir = test::makeTempDir("report_machine");
  const WrittenReport written = writeReport(withSpeed("123.4 fps"), dir, withoutGnuplot());
  const std::string html = readFile(written.html);
  const std::size_t banner = html.find("<h2 id=\"machine-dependent\">Machine-dependent</h2>\n<p class=\"warning\">");
  ASSERT_NE(banner, std::string::npos) << html;
  EXPECT_GT(banner, html.find("<table id=\"table-small\">"));  // after the normal sections
  EXPECT_NE(html.find("depend on the machine", banner), std::string::npos);
  EXPECT_GT(html.find("<h3>Speed</h3>"), banner);
  EXPECT_GT(html.find("<table id=\"table-speed\">"), banner);
  EXPECT_NE(html.find("123.4 fps"), std::string::npos);

  ASSERT_EQ(written.machine_markdown, dir / "machine_dependent.md");
  const std::string machine_md = readFile(written.machine_markdown);
  EXPECT_NE(machine_md.find("## Speed"), std::string::npos) << machine_md;
  EXPECT_NE(machine_md.find("| msckf | 123.4 fps |"), std::string::npos) << machine_md;
  EXPECT_NE(machine_md.find("(CSV: machine/speed.csv; LaTeX: machine/speed.tex)"), std::string::npos);
  EXPECT_EQ(machine_md.find("| a\\|b |"), std::string::npos);  // the normal sections are not repeated
  EXPECT_EQ(readFile(dir / "machine" / "speed.csv"), toCsv(withSpeed("123.4 fps").machine_dependent[0].tables[0]));
  EXPECT_NE(readFile(dir / "machine" / "speed.tex").find("msckf & 123.4 fps"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "machine" / "figures" / "fps_over_time.csv"));

  const std::string md = readFile(written.markdown);
  EXPECT_EQ(md.find("123.4"), std::string::npos) << md;
  EXPECT_EQ(md.find("Speed"), std::string::npos) << md;
  EXPECT_NE(md.find("[machine_dependent.md](machine_dependent.md)"), std::string::npos);
  EXPECT_EQ(readFile(written.json).find("123.4"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "tables" / "speed.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "tables" / "speed.tex"));
  EXPECT_FALSE(std::filesystem::exists(dir / "figures" / "fps_over_time.csv"));
}

TEST(Writer, OtherMachineNumbersLeaveTheDeterministicFilesByteIdentical) {
  const auto dir = test::makeTempDir("report_machine_rerun");
  writeReport(withSpeed("123.4 fps"), dir, withoutGnuplot());
  const std::string md = readFile(dir / "report.md");
  const std::string json = readFile(dir / "report.json");
  const std::string csv = readFile(dir / "tables" / "small.csv");
  const std::string tex = readFile(dir / "tables" / "small.tex");
  writeReport(withSpeed("99.0 fps"), dir, withoutGnuplot());
  EXPECT_EQ(readFile(dir / "report.md"), md);
  EXPECT_EQ(readFile(dir / "report.json"), json);
  EXPECT_EQ(readFile(dir / "tables" / "small.csv"), csv);
  EXPECT_EQ(readFile(dir / "tables" / "small.tex"), tex);
  EXPECT_NE(readFile(dir / "machine_dependent.md").find("99.0 fps"), std::string::npos);

  // Without machine-dependent sections the stale page goes and report.md no longer points to it.
  const WrittenReport written = writeReport(tinyDocument(), dir, withoutGnuplot());
  EXPECT_TRUE(written.machine_markdown.empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "machine_dependent.md"));
  EXPECT_EQ(readFile(written.markdown).find("machine_dependent"), std::string::npos);
  EXPECT_EQ(readFile(written.html).find("Machine-dependent"), std::string::npos);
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
