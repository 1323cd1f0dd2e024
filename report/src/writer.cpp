#include "ssf/report/writer.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "ssf/datasets/atomic_output.h"
#include "ssf/estimator/input_error.h"

namespace ssf::report {
namespace {

namespace fs = std::filesystem;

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

const char* kStyle = R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0}caption{font-weight:bold;text-align:left;padding:.3em 0}
th,td{border:1px solid #bbb;padding:.25em .6em}th{background:#eee}td.num{text-align:right;font-variant-numeric:tabular-nums}
p.note{font-size:.9em;color:#555}figure{margin:1.5em 0}figcaption{font-size:.9em;color:#444}
img{max-width:100%;border:1px solid #ddd}.warning{background:#fff3cd;border:1px solid #e0c060;padding:.5em 1em})";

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
  WrittenReport written;
  std::error_code error;
  fs::create_directories(folder / "tables", error);
  fs::create_directories(folder / "figures", error);
  if (!fs::is_directory(folder / "tables") || !fs::is_directory(folder / "figures")) {
    throw InputError(folder.string(), 0, "", "cannot create the report folder: " + error.message());
  }

  // Render every figure first; remember which PNGs exist.
  std::map<std::string, std::string> png_bytes;  // figure id -> PNG
  std::map<std::string, std::string> figure_problem;
  const GnuplotRenderer renderer(options.gnuplot);
  // Unique per call, so concurrent reports (threads or processes) never share scratch files.
  static std::atomic<unsigned> call_counter{0};
  const fs::path work = fs::temp_directory_path() /
                        ("ssf_report_" + std::to_string(::getpid()) + "_" + std::to_string(call_counter++));
  for (const auto& section : document.sections) {
    for (const auto& figure : section.figures) {
      checkId(figure.id, "figure");
      const fs::path csv = folder / "figures" / (figure.id + ".csv");
      writeText(csv, plotDataCsv(figure.plot));
      written.csv_files.push_back(csv);
      if (!options.render_plots) {
        figure_problem[figure.id] = "plots were not rendered (disabled)";
        continue;
      }
      if (!renderer.available()) {
        figure_problem[figure.id] = renderer.unavailableReason();
        continue;
      }
      const fs::path figure_work = work / figure.id;
      try {
        renderer.render(figure.plot, figure_work / "plot.png", figure_work);
        const std::string bytes = readBytes(figure_work / "plot.png");
        const fs::path png = folder / "figures" / (figure.id + ".png");
        writeText(png, bytes);
        png_bytes[figure.id] = bytes;
        written.figures.push_back(png);
      } catch (const std::exception& e) {
        figure_problem[figure.id] = e.what();
        written.plot_problems.push_back(figure.id + ": " + e.what());
      }
    }
  }
  fs::remove_all(work, error);
  if (options.render_plots && !renderer.available()) written.plot_problems.push_back(renderer.unavailableReason());
  if (!options.render_plots) written.plot_problems.emplace_back("plots were not rendered (disabled)");

  for (const auto& section : document.sections) {
    for (const auto& table : section.tables) {
      checkId(table.id, "table");
      const fs::path csv = folder / "tables" / (table.id + ".csv");
      writeText(csv, toCsv(table));
      written.csv_files.push_back(csv);
    }
  }

  std::string global_warning;
  if (options.render_plots && !renderer.available()) {
    global_warning = "Plots are missing: " + renderer.unavailableReason() +
                     ". The tables below are complete; every plotted number is in figures/*.csv.";
  }

  // Markdown.
  std::ostringstream md;
  md << "# " << document.title << "\n\n";
  if (!global_warning.empty()) md << "> **Note.** " << global_warning << "\n\n";
  for (const auto& p : document.paragraphs) md << p << "\n\n";
  for (const auto& section : document.sections) {
    md << "## " << section.heading << "\n\n";
    for (const auto& p : section.paragraphs) md << p << "\n\n";
    for (const auto& table : section.tables) md << toMarkdown(table) << "\n(CSV: tables/" << table.id << ".csv)\n\n";
    for (const auto& figure : section.figures) {
      if (png_bytes.count(figure.id)) {
        md << "![" << figure.caption << "](figures/" << figure.id << ".png)\n\n";
      } else {
        md << "*Figure not rendered (" << figure_problem[figure.id] << ").*\n\n";
      }
      md << "*" << figure.caption << "* (data: figures/" << figure.id << ".csv)\n\n";
    }
  }
  written.markdown = folder / "report.md";
  writeText(written.markdown, md.str());

  // HTML, self-contained.
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escapeHtml(document.title)
       << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << escapeHtml(document.title) << "</h1>\n";
  if (!global_warning.empty()) html << "<p class=\"warning\">" << escapeHtml(global_warning) << "</p>\n";
  for (const auto& p : document.paragraphs) html << "<p>" << escapeHtml(p) << "</p>\n";
  for (const auto& section : document.sections) {
    html << "<h2>" << escapeHtml(section.heading) << "</h2>\n";
    for (const auto& p : section.paragraphs) html << "<p>" << escapeHtml(p) << "</p>\n";
    for (const auto& table : section.tables) html << toHtml(table);
    for (const auto& figure : section.figures) {
      html << "<figure>\n";
      if (png_bytes.count(figure.id)) {
        html << "<img alt=\"" << escapeHtml(figure.caption) << "\" src=\"data:image/png;base64,"
             << base64Encode(png_bytes[figure.id]) << "\">\n";
      } else {
        html << "<p class=\"warning\">Figure not rendered: " << escapeHtml(figure_problem[figure.id]) << "</p>\n";
      }
      html << "<figcaption>" << escapeHtml(figure.caption) << "</figcaption>\n</figure>\n";
    }
  }
  html << "</body>\n</html>\n";
  written.html = folder / "report.html";
  writeText(written.html, html.str());

  written.json = folder / "report.json";
  writeText(written.json, document.data.dump(2) + "\n");
  return written;
}

}  // namespace ssf::report
