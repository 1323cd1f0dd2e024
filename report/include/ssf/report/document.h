#pragma once
// A report: titled sections of paragraphs, tables and figures, plus machine-readable data.
// writer.h turns it into Markdown + PNG files, one HTML page, CSV, LaTeX and JSON.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ssf/report/plot.h"
#include "ssf/report/table.h"

namespace ssf::report {

struct Figure {
  std::string id;       ///< file stem of its PNG and CSV (letters, digits, '_', '-')
  std::string caption;
  Plot plot;
};

struct Section {
  std::string heading;
  std::vector<std::string> paragraphs;  ///< plain text (escaped in HTML)
  std::vector<Table> tables;
  std::vector<Figure> figures;
};

struct Document {
  std::string title;
  std::vector<std::string> paragraphs;  ///< under the title
  std::vector<Section> sections;
  nlohmann::json data;  ///< every number of the report, written as report.json
  /// Sections whose numbers depend on the machine and the moment (speed): shown at the end
  /// of report.html under a banner saying so, and written to machine_dependent.md with
  /// their tables in machine/<id>.csv|.tex and figures in machine/figures/ -- never into
  /// report.md, report.json or tables/, which stay byte-identical when an experiment is rerun.
  std::vector<Section> machine_dependent;
};

}  // namespace ssf::report
