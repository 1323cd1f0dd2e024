#pragma once
// Writes a Document into a folder:
//   report.md            Markdown, figures linked as figures/<id>.png
//   report.html          one page linking figures/<id>.png (keep the folder together), or
//                        with WriteOptions::self_contained the PNGs embedded as base64 data URIs
//   report.json          Document::data
//   tables/<id>.csv      every table, numbers at full precision
//   tables/<id>.tex      every table as a booktabs LaTeX table (toLatex)
//   figures/<id>.png     rendered plots (when gnuplot is available)
//   figures/<id>.csv     every plotted number
//   machine_dependent.md Document::machine_dependent (only when it has sections; a stale
//                        one is removed), its tables in machine/<id>.csv|.tex and its
//                        figures in machine/figures/; report.html shows them at the end
// report.md, report.json and tables/ hold nothing machine-dependent: an experiment rerun
// rewrites them byte-identical.
// Without gnuplot (or when a plot fails) the pages say so and keep their tables.
// Every file is written atomically; the folder may already exist (files are replaced).
#include <filesystem>
#include <string>
#include <vector>

#include "ssf/report/document.h"
#include "ssf/report/gnuplot.h"

namespace ssf::report {

struct WriteOptions {
  GnuplotOptions gnuplot;
  bool render_plots = true;  ///< false: skip gnuplot (pages say plots were not rendered)
  /// true: report.html embeds its PNGs as base64 data URIs (one file to mail around);
  /// false: it links figures/<id>.png (a light page; keep the folder together).
  bool self_contained = false;
};

struct WrittenReport {
  std::filesystem::path markdown;
  std::filesystem::path html;
  std::filesystem::path json;
  std::vector<std::filesystem::path> figures;  ///< PNGs actually rendered
  std::vector<std::filesystem::path> csv_files;    ///< tables' and figures' data
  std::vector<std::filesystem::path> latex_files;  ///< tables' .tex
  std::filesystem::path machine_markdown;          ///< machine_dependent.md; empty when none
  std::vector<std::string> plot_problems;      ///< why plots are missing, if any
};

/// Throws InputError when the folder or a file cannot be written.
WrittenReport writeReport(const Document& document, const std::filesystem::path& folder, const WriteOptions& options = {});

/// RFC 4648 base64 with padding.
std::string base64Encode(const std::string& bytes);

}  // namespace ssf::report
