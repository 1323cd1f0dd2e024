#include "ssf/report/writer.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"

namespace ssf::report {
namespace {

namespace fs = std::filesystem;

// The deterministic sections or the machine-dependent ones: where their files go (relative
// to the report folder) and, once rendered, their figures.
struct Part {
  const std::vector<Section>& sections;
  std::string tables_dir;
  std::string figures_dir;
  std::map<std::string, std::string> png;      // figure id -> PNG bytes
  std::map<std::string, std::string> problem;  // figure id -> why it has no PNG
};

// Unique per call, so concurrent reports (threads or processes) never share scratch files.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() /
              ("ssf_report_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++))) {}
  ~ScratchDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  static std::atomic<unsigned> counter_;
  fs::path path_;
};
std::atomic<unsigned> ScratchDir::counter_{0};

// Wide tables (the headline, Tables 2-4) scroll sideways instead of wrapping every name.
const char* kStyle = R"(body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:.85em;display:block;overflow-x:auto;max-width:100%}
caption{font-weight:bold;text-align:left;padding:.3em 0}
th,td{border:1px solid #bbb;padding:.2em .5em;white-space:nowrap}th{background:#eee}td.num{text-align:right;font-variant-numeric:tabular-nums}
tr.group-start td{border-top:2px solid #555}
p.note{font-size:.9em;color:#555}figure{margin:1.5em 0}figcaption{font-size:.9em;color:#444}
img{max-width:100%;height:auto;border:1px solid #ddd}.warning{background:#fff3cd;border:1px solid #e0c060;padding:.5em 1em})";

const char* kMachineWarning =
    "These numbers depend on the machine and on its load while the report was made; they are not part of the "
    "deterministic report (report.md, report.json, tables/) and differ from run to run.";

void checkId(const std::string& id, const std::string& what) {
  if (id.empty()) throw std::invalid_argument(what + " has an empty id");
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) throw std::invalid_argument(what + " id '" + id + "' may only hold letters, digits, '_' and '-'");
  }
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void writeText(const fs::path& path, const std::string& text) {
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

void makeFolder(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (!fs::is_directory(dir)) {
    throw InputError(dir.string(), 0, "", "cannot create the report folder: " + error.message());
  }
}

bool hasFigures(const std::vector<Section>& sections) {
  for (const auto& section : sections) {
    if (!section.figures.empty()) return true;
  }
  return false;
}

// The PNG signature, then the IHDR chunk: width and height big-endian at bytes 16-23.
std::optional<std::pair<std::uint32_t, std::uint32_t>> pngSize(const std::string& png) {
  if (png.size() < 24 || png.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0 ||
      png.compare(12, 4, "IHDR") != 0) {
    return std::nullopt;
  }
  const auto bigEndian = [&](std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(png[at + i]);
    return value;
  };
  return std::make_pair(bigEndian(16), bigEndian(20));
}

std::string pngLink(const Part& part, const Figure& figure) { return part.figures_dir + "/" + figure.id + ".png"; }

void renderFigure(Part& part, const Figure& figure, const fs::path& folder, const GnuplotRenderer& renderer,
                  const fs::path& scratch, WrittenReport& written) {
  const fs::path figure_work = scratch / part.figures_dir / figure.id;
  try {
    renderer.render(figure.plot, figure_work / "plot.png", figure_work);
    const std::string bytes = readBytes(figure_work / "plot.png");
    const fs::path png = folder / pngLink(part, figure);
    writeText(png, bytes);
    part.png[figure.id] = bytes;
    written.figures.push_back(png);
  } catch (const std::exception& e) {
    part.problem[figure.id] = e.what();
    written.plot_problems.push_back(figure.id + ": " + e.what());
  }
}

// Every figure's data CSV, and its PNG when plots are rendered and gnuplot works.
void renderFigures(Part& part, const fs::path& folder, const GnuplotRenderer& renderer, const WriteOptions& options,
                   const fs::path& scratch, WrittenReport& written) {
  for (const auto& section : part.sections) {
    for (const auto& figure : section.figures) {
      checkId(figure.id, "figure");
      const fs::path csv = folder / part.figures_dir / (figure.id + ".csv");
      writeText(csv, plotDataCsv(figure.plot));
      written.csv_files.push_back(csv);
      if (!options.render_plots) {
        part.problem[figure.id] = "plots were not rendered (disabled)";
      } else if (!renderer.available()) {
        part.problem[figure.id] = renderer.unavailableReason();
      } else {
        renderFigure(part, figure, folder, renderer, scratch, written);
      }
    }
  }
}

void writeTables(const Part& part, const fs::path& folder, WrittenReport& written) {
  for (const auto& section : part.sections) {
    for (const auto& table : section.tables) {
      checkId(table.id, "table");
      const fs::path stem = folder / part.tables_dir / table.id;
      writeText(stem.string() + ".csv", toCsv(table));
      writeText(stem.string() + ".tex", toLatex(table));
      written.csv_files.push_back(stem.string() + ".csv");
      written.latex_files.push_back(stem.string() + ".tex");
    }
  }
}

std::string markdownFigure(const Part& part, const Figure& figure) {
  std::ostringstream md;
  if (part.png.count(figure.id)) {
    md << "![" << figure.caption << "](" << pngLink(part, figure) << ")\n\n";
  } else {
    md << "*Figure not rendered (" << part.problem.at(figure.id) << ").*\n\n";
  }
  md << "*" << figure.caption << "* (data: " << part.figures_dir << "/" << figure.id << ".csv)\n\n";
  return md.str();
}

std::string markdownSections(const Part& part) {
  std::ostringstream md;
  for (const auto& section : part.sections) {
    md << "## " << section.heading << "\n\n";
    for (const auto& p : section.paragraphs) md << p << "\n\n";
    for (const auto& table : section.tables) {
      const std::string stem = part.tables_dir + "/" + table.id;
      md << toMarkdown(table) << "\n(CSV: " << stem << ".csv; LaTeX: " << stem << ".tex)\n\n";
    }
    for (const auto& figure : section.figures) md << markdownFigure(part, figure);
  }
  return md.str();
}

std::string markdownPage(const Document& document, const Part& main, bool has_machine_part,
                         const std::string& warning) {
  std::ostringstream md;
  md << "# " << document.title << "\n\n";
  if (!warning.empty()) md << "> **Note.** " << warning << "\n\n";
  for (const auto& p : document.paragraphs) md << p << "\n\n";
  md << markdownSections(main);
  // Only whether such sections exist, never their numbers: this page stays deterministic.
  if (has_machine_part) {
    md << "*Numbers that depend on the machine and its load are kept out of this report: see "
          "[machine_dependent.md](machine_dependent.md).*\n";
  }
  return md.str();
}

std::string htmlImage(const Part& part, const Figure& figure, bool self_contained) {
  const std::string& png = part.png.at(figure.id);
  std::string img = "<img alt=\"" + escapeHtml(figure.caption) + "\" src=\"";
  img += self_contained ? "data:image/png;base64," + base64Encode(png) : escapeHtml(pngLink(part, figure));
  img += "\"";
  // Known sizes let the browser lay the page out before the images arrive.
  if (const auto size = pngSize(png)) {
    img += " width=\"" + std::to_string(size->first) + "\" height=\"" + std::to_string(size->second) + "\"";
  }
  return img + ">\n";
}

std::string htmlFigure(const Part& part, const Figure& figure, bool self_contained) {
  std::string html = "<figure>\n";
  if (part.png.count(figure.id)) {
    html += htmlImage(part, figure, self_contained);
  } else {
    html += "<p class=\"warning\">Figure not rendered: " + escapeHtml(part.problem.at(figure.id)) + "</p>\n";
  }
  return html + "<figcaption>" + escapeHtml(figure.caption) + "</figcaption>\n</figure>\n";
}

std::string htmlSections(const Part& part, const std::string& heading_tag, bool self_contained) {
  std::ostringstream html;
  for (const auto& section : part.sections) {
    html << "<" << heading_tag << ">" << escapeHtml(section.heading) << "</" << heading_tag << ">\n";
    for (const auto& p : section.paragraphs) html << "<p>" << escapeHtml(p) << "</p>\n";
    for (const auto& table : section.tables) html << toHtml(table);
    for (const auto& figure : section.figures) html << htmlFigure(part, figure, self_contained);
  }
  return html.str();
}

std::string htmlPage(const Document& document, const Part& main, const Part& machine, const std::string& warning,
                     bool self_contained) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escapeHtml(document.title)
       << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << escapeHtml(document.title) << "</h1>\n";
  if (!warning.empty()) html << "<p class=\"warning\">" << escapeHtml(warning) << "</p>\n";
  for (const auto& p : document.paragraphs) html << "<p>" << escapeHtml(p) << "</p>\n";
  html << htmlSections(main, "h2", self_contained);
  if (!machine.sections.empty()) {
    html << "<h2 id=\"machine-dependent\">Machine-dependent</h2>\n<p class=\"warning\">" << kMachineWarning
         << " They are also in machine_dependent.md and machine/.</p>\n"
         << htmlSections(machine, "h3", self_contained);
  }
  html << "</body>\n</html>\n";
  return html.str();
}

// machine_dependent.md, or none (a stale one from an earlier run removed).
fs::path writeMachineMarkdown(const Document& document, const Part& machine, const fs::path& folder) {
  const fs::path path = folder / "machine_dependent.md";
  if (machine.sections.empty()) {
    std::error_code error;
    fs::remove(path, error);
    return {};
  }
  std::ostringstream md;
  md << "# " << document.title << ": machine-dependent numbers\n\n> **Note.** " << kMachineWarning << "\n\n"
     << markdownSections(machine);
  writeText(path, md.str());
  return path;
}

std::string plotWarning(const WriteOptions& options, const GnuplotRenderer& renderer) {
  if (!options.render_plots || renderer.available()) return "";
  return "Plots are missing: " + renderer.unavailableReason() +
         ". The tables below are complete; every plotted number is in figures/*.csv.";
}

void notePlotProblems(const WriteOptions& options, const GnuplotRenderer& renderer, WrittenReport& written) {
  if (options.render_plots && !renderer.available()) written.plot_problems.push_back(renderer.unavailableReason());
  if (!options.render_plots) written.plot_problems.emplace_back("plots were not rendered (disabled)");
}

void makeFolders(const fs::path& folder, const Part& main, const Part& machine) {
  makeFolder(folder / main.tables_dir);
  makeFolder(folder / main.figures_dir);
  if (!machine.sections.empty()) makeFolder(folder / machine.tables_dir);
  if (hasFigures(machine.sections)) makeFolder(folder / machine.figures_dir);
}

}  // namespace

std::string base64Encode(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (rest == 2) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

WrittenReport writeReport(const Document& document, const fs::path& folder, const WriteOptions& options) {
  Part main{document.sections, "tables", "figures", {}, {}};
  Part machine{document.machine_dependent, "machine", "machine/figures", {}, {}};
  makeFolders(folder, main, machine);
  WrittenReport written;
  const GnuplotRenderer renderer(options.gnuplot);
  {
    const ScratchDir scratch;
    renderFigures(main, folder, renderer, options, scratch.path(), written);
    renderFigures(machine, folder, renderer, options, scratch.path(), written);
  }
  notePlotProblems(options, renderer, written);
  writeTables(main, folder, written);
  writeTables(machine, folder, written);

  const std::string warning = plotWarning(options, renderer);
  written.markdown = folder / "report.md";
  writeText(written.markdown, markdownPage(document, main, !machine.sections.empty(), warning));
  written.html = folder / "report.html";
  writeText(written.html, htmlPage(document, main, machine, warning, options.self_contained));
  written.json = folder / "report.json";
  writeText(written.json, document.data.dump(2) + "\n");
  written.machine_markdown = writeMachineMarkdown(document, machine, folder);
  return written;
}

}  // namespace ssf::report
