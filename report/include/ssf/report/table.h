#pragma once
// A table of already formatted cells, written as Markdown, HTML, LaTeX or CSV.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ssf::report {

/// A cell: text as shown, and for numbers the full-precision value (CSV writes it).
struct Cell {
  Cell(std::string text_in) : text(std::move(text_in)) {}  // NOLINT: implicit on purpose
  Cell(const char* text_in) : text(text_in) {}              // NOLINT
  /// Shown with `precision` decimals (formatNumber).
  Cell(double value, int precision);
  std::string text;
  std::optional<double> number;
};

/// A header spanning `span` consecutive columns (a two-level header, as in the paper's tables).
struct ColumnGroup {
  std::string label;  ///< empty: no group label over these columns
  std::size_t span = 1;
};

struct Table {
  std::string id;     ///< file stem for its CSV and LaTeX (letters, digits, '_', '-')
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  ///< each as long as `columns`
  std::string note;   ///< shown under the table (units, definitions)
  /// Optional upper header row; the spans add up to columns.size(). HTML and LaTeX draw it
  /// as a second header row; Markdown and CSV, which have one header row, write
  /// "<group> <column>" instead.
  std::vector<ColumnGroup> column_groups;
  /// Row indices before which a rule separates row groups (families); LaTeX \midrule,
  /// an HTML class; Markdown and CSV ignore it. 0 (the header's rule is there already) and
  /// indices past the last row draw nothing.
  std::vector<std::size_t> rule_before_rows;
};

/// Fixed-point with `precision` decimals (scientific below 1e-3 or at/above 1e6); "n/a" for NaN.
std::string formatNumber(double value, int precision = 4);

/// Column names for a single header row: "<group> <column>" under a labelled group.
std::vector<std::string> flatColumnNames(const Table& table);

/// GitHub-flavoured Markdown; '|' in cells is escaped.
std::string toMarkdown(const Table& table);
/// An HTML <table id="table-<id>"> (cells escaped) with the title as <caption>, column
/// groups as an upper header row and class="group-start" on rows after a rule.
std::string toHtml(const Table& table);
/// A booktabs LaTeX table (\toprule / \midrule / \bottomrule, \cmidrule under column
/// groups) in a table environment, the title as caption and the note under it;
/// LaTeX's special characters escaped.
std::string toLatex(const Table& table);
/// RFC 4180 CSV with a header row; numbers at full precision (%.17g), NaN as empty.
std::string toCsv(const Table& table);

/// &, <, >, " escaped for HTML text and attributes.
std::string escapeHtml(const std::string& text);

}  // namespace ssf::report
