#include "ssf/report/table.h"

#include <algorithm>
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
  if (table.column_groups.empty()) return;
  std::size_t spanned = 0;
  for (const auto& group : table.column_groups) {
    if (group.span == 0) throw std::invalid_argument("table '" + table.title + "': a column group spans no column");
    spanned += group.span;
  }
  if (spanned != table.columns.size()) {
    throw std::invalid_argument("table '" + table.title + "': the column groups span " + std::to_string(spanned) +
                                " columns of " + std::to_string(table.columns.size()));
  }
}

// A rule before row 0 would double the header's rule and one past the last row has nothing to
// separate: both draw nothing.
bool ruleBefore(const Table& table, std::size_t row) {
  return row > 0 && row < table.rows.size() &&
         std::find(table.rule_before_rows.begin(), table.rule_before_rows.end(), row) != table.rule_before_rows.end();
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

// The ten specials, plus <, > and | which the default (OT1) fonts print as other glyphs.
// Bytes >= 0x80 (UTF-8) pass through: LaTeX reads UTF-8 input by default.
std::string escapeLatex(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '<': out += "\\textless{}"; break;
      case '>': out += "\\textgreater{}"; break;
      case '|': out += "\\textbar{}"; break;
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '\n': out += ' '; break;  // a blank line would end the paragraph inside a cell
      default: out += c;
    }
  }
  return out;
}

std::string joinLatexRow(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? " & " : "") + cells[i];
  // The previous row's \\ (or a rule) would read a leading '[' or '*' as its own argument.
  if (!out.empty() && (out[0] == '[' || out[0] == '*')) out = "{}" + out;
  return out + " \\\\\n";
}

// The upper header row and a \cmidrule under every labelled group.
std::string latexGroupHeader(const Table& table) {
  std::vector<std::string> cells;
  std::string rules;
  std::size_t first = 1;  // LaTeX counts columns from 1
  for (const auto& group : table.column_groups) {
    if (group.label.empty()) {
      cells.insert(cells.end(), group.span, "");
    } else {
      cells.push_back("\\multicolumn{" + std::to_string(group.span) + "}{c}{" + escapeLatex(group.label) + "}");
      rules += "\\cmidrule(lr){" + std::to_string(first) + "-" + std::to_string(first + group.span - 1) + "}";
    }
    first += group.span;
  }
  return joinLatexRow(cells) + (rules.empty() ? "" : rules + "\n");
}

std::string latexBody(const Table& table) {
  std::string out;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (ruleBefore(table, r)) out += "\\midrule\n";
    std::vector<std::string> cells;
    for (const auto& cell : table.rows[r]) cells.push_back(escapeLatex(cell.text));
    out += joinLatexRow(cells);
  }
  return out;
}

std::string htmlGroupHeader(const Table& table) {
  std::string out = "<tr>";
  for (const auto& group : table.column_groups) {
    out += "<th class=\"group\"";
    if (group.span > 1) out += " colspan=\"" + std::to_string(group.span) + "\"";
    out += ">" + escapeHtml(group.label) + "</th>";
  }
  return out + "</tr>\n";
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

std::vector<std::string> flatColumnNames(const Table& table) {
  std::vector<std::string> names = table.columns;
  std::size_t first = 0;
  for (const auto& group : table.column_groups) {
    if (!group.label.empty()) {
      for (std::size_t i = first; i < first + group.span; ++i) names[i] = group.label + " " + names[i];
    }
    first += group.span;
  }
  return names;
}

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
  for (const auto& c : flatColumnNames(table)) out << " " << escapeMarkdownCell(c) << " |";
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
  out << "<table";
  if (!table.id.empty()) out << " id=\"table-" << escapeHtml(table.id) << "\"";
  out << ">\n";
  if (!table.title.empty()) out << "<caption>" << escapeHtml(table.title) << "</caption>\n";
  out << "<thead>";
  if (!table.column_groups.empty()) out << htmlGroupHeader(table);
  out << "<tr>";
  for (const auto& c : table.columns) out << "<th>" << escapeHtml(c) << "</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    out << (ruleBefore(table, r) ? "<tr class=\"group-start\">" : "<tr>");
    for (std::size_t i = 0; i < row.size(); ++i) {
      out << (row[i].number ? "<td class=\"num\">" : "<td>") << escapeHtml(row[i].text) << "</td>";
    }
    out << "</tr>\n";
  }
  out << "</tbody>\n</table>\n";
  if (!table.note.empty()) out << "<p class=\"note\">" << escapeHtml(table.note) << "</p>\n";
  return out.str();
}

std::string toLatex(const Table& table) {
  checkShape(table);
  std::string out = "\\begin{table}[htbp]\n\\centering\n";
  if (!table.title.empty()) out += "\\caption{" + escapeLatex(table.title) + "}\n";
  if (!table.id.empty()) out += "\\label{tab:" + table.id + "}\n";
  out += "\\begin{tabular}{" + std::string(table.columns.empty() ? 0 : 1, 'l') +
         std::string(table.columns.empty() ? 0 : table.columns.size() - 1, 'r') + "}\n\\toprule\n";
  if (!table.column_groups.empty()) out += latexGroupHeader(table);
  std::vector<std::string> names;
  for (const auto& c : table.columns) names.push_back(escapeLatex(c));
  out += joinLatexRow(names) + "\\midrule\n" + latexBody(table) + "\\bottomrule\n\\end{tabular}\n";
  if (!table.note.empty()) out += "\\par\\smallskip{\\footnotesize " + escapeLatex(table.note) + "\\par}\n";
  return out + "\\end{table}\n";
}

std::string toCsv(const Table& table) {
  checkShape(table);
  std::ostringstream out;
  const std::vector<std::string> names = flatColumnNames(table);
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << csvField(names[i]);
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csvCell(row[i]);
    out << "\n";
  }
  return out.str();
}

}  // namespace ssf::report
