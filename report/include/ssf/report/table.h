#pragma once
// A table of already formatted cells, written as Markdown, HTML or CSV.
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

struct Table {
  std::string id;     ///< file stem for its CSV (letters, digits, '_', '-')
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  ///< each as long as `columns`
  std::string note;   ///< shown under the table (units, definitions)
};

/// Fixed-point with `precision` decimals (scientific below 1e-3 or at/above 1e6); "n/a" for NaN.
std::string formatNumber(double value, int precision = 4);

/// GitHub-flavoured Markdown; '|' in cells is escaped.
std::string toMarkdown(const Table& table);
/// An HTML <table> (cells escaped) with the title as <caption>.
std::string toHtml(const Table& table);
/// RFC 4180 CSV with a header row; numbers at full precision (%.17g), NaN as empty.
std::string toCsv(const Table& table);

/// &, <, >, " escaped for HTML text and attributes.
std::string escapeHtml(const std::string& text);

}  // namespace ssf::report
