#include "ssf/report/table.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ssf::report {
namespace {

void checkShape(const Table& table) {
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size()) {
      throw std::invalid_argument("table '" + table.title + "': a row has " + std::to_string(row.size()) +
                                  " cells for " + std::to_string(table.columns.size()) + " columns");
    }
  }
}

std::string escapeMarkdownCell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += "\"\"";
    else out += c;
  }
  return out + "\"";
}

std::string csvCell(const Cell& cell) {
  if (!cell.number) return csvField(cell.text);
  if (std::isnan(*cell.number)) return "";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", *cell.number);
  return buffer;
}

}  // namespace

Cell::Cell(double value, int precision) : text(formatNumber(value, precision)), number(value) {}

std::string formatNumber(double value, int precision) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < 1e-3 || magnitude >= 1e6)) {
    std::snprintf(buffer, sizeof(buffer), "%.*e", precision > 0 ? precision - 1 : 0, value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.*f", precision, value);
  }
  return buffer;
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string toMarkdown(const Table& table) {
  checkShape(table);
  std::ostringstream out;
  if (!table.title.empty()) out << "**" << table.title << "**\n\n";
  out << "|";
  for (const auto& c : table.columns) out << " " << escapeMarkdownCell(c) << " |";
  out << "\n|";
  for (std::size_t i = 0; i < table.columns.size(); ++i) out << (i == 0 ? " --- |" : " ---: |");
  out << "\n";
  for (const auto& row : table.rows) {
    out << "|";
    for (const auto& cell : row) out << " " << escapeMarkdownCell(cell.text) << " |";
    out << "\n";
  }
  if (!table.note.empty()) out << "\n" << table.note << "\n";
  return out.str();
}

std::string toHtml(const Table& table) {
  checkShape(table);
  std::ostringstream out;
  out << "<table>\n";
  if (!table.title.empty()) out << "<caption>" << escapeHtml(table.title) << "</caption>\n";
  out << "<thead><tr>";
  for (const auto& c : table.columns) out << "<th>" << escapeHtml(c) << "</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    out << "<tr>";
    for (std::size_t i = 0; i < row.size(); ++i) out << (i == 0 ? "<td>" : "<td class=\"num\">") << escapeHtml(row[i].text) << "</td>";
    out << "</tr>\n";
  }
  out << "</tbody>\n</table>\n";
  if (!table.note.empty()) out << "<p class=\"note\">" << escapeHtml(table.note) << "</p>\n";
  return out.str();
}

std::string toCsv(const Table& table) {
  checkShape(table);
  std::ostringstream out;
  for (std::size_t i = 0; i < table.columns.size(); ++i) out << (i ? "," : "") << csvField(table.columns[i]);
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csvCell(row[i]);
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf::report
