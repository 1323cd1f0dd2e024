// The headline of the comparison report: per dataset x condition the best estimator of
// each family, and one generated sentence per dataset (see comparison_parts.h).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "comparison_parts.h"

namespace ssf::report::comparison {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The best estimator of one family in one cell: fewest failed seeds, then lowest t.
struct FamilyBest {
  std::size_t estimator = 0;
  double t_m = kNaN;
  std::size_t failed = 0;
  std::size_t runs = 0;
  std::size_t resets = 0;
};

std::size_t resetsOf(const CellRuns& cell) {
  std::size_t n = 0;
  for (const ComparisonRun* r : cell.runs) n += r->resets;
  return n;
}

std::optional<FamilyBest> bestOf(const ComparisonInput& input, const Cells& cells, std::size_t d, std::size_t c,
                                 const std::string& family) {
  std::optional<FamilyBest> best;
  for (std::size_t e = 0; e < input.estimators.size(); ++e) {
    if (input.estimators[e].family != family) continue;
    const CellRuns* cell = cells.find(d, c, e);
    if (cell == nullptr) continue;
    FamilyBest candidate{e, cell->mean(&ComparisonRun::t_mae_m), cell->runs.size() - cell->ok(), cell->runs.size(),
                         resetsOf(*cell)};
    const bool better = !best || candidate.failed < best->failed ||
                        (candidate.failed == best->failed && std::isfinite(candidate.t_m) &&
                         !(candidate.t_m >= best->t_m));
    if (better) best = candidate;
  }
  return best;
}

std::vector<FamilyBest> familyBests(const ComparisonInput& input, const Cells& cells, std::size_t d, std::size_t c) {
  std::vector<FamilyBest> bests;
  for (const std::string& family : familiesOf(input)) {
    if (const std::optional<FamilyBest> b = bestOf(input, cells, d, c, family)) bests.push_back(*b);
  }
  return bests;
}

/// The family best with the lowest error, nullptr when every one failed.
const FamilyBest* leaderOf(const std::vector<FamilyBest>& bests) {
  const FamilyBest* leader = nullptr;
  for (const FamilyBest& b : bests) {
    if (std::isfinite(b.t_m) && (leader == nullptr || b.t_m < leader->t_m)) leader = &b;
  }
  return leader;
}

std::string significant(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string headlineFamilies(const ComparisonInput& input) {
  std::string out;
  for (const std::string& f : familiesOf(input)) out += (out.empty() ? "" : ", ") + f;
  return out;
}

/// "31 % lower than" / "4.2× lower than" / "level with" for a winner `t` against `other`.
std::string comparedWith(double t, double other) {
  if (!(other > 0.0) || !std::isfinite(t)) return "";
  const double ratio = other / t;
  if (ratio >= 2.0) return significant(ratio) + "× lower than";
  const double percent = 100.0 * (1.0 - t / other);
  if (percent < 0.5) return "level with";
  char text[48];
  std::snprintf(text, sizeof(text), "%.0f %% lower than", percent);
  return text;
}

/// "under all, hybrid-hard (hybrid) leads with 0.05 m, 31 % lower than the best classical (msckf, 0.072 m)".
std::string conditionClause(const ComparisonInput& input, const Cells& cells, std::size_t d, std::size_t c) {
  const std::vector<FamilyBest> bests = familyBests(input, cells, d, c);
  const FamilyBest* winner = leaderOf(bests);
  const std::string& condition = input.conditions[c].name;
  if (winner == nullptr) return "under " + condition + ", every estimator failed";
  const ComparisonEstimator& w = input.estimators[winner->estimator];
  std::string text = "under " + condition + ", " + w.label + " (" + w.family + ") leads with " +
                     significant(winner->t_m) + " m";
  std::vector<std::string> parts;
  for (const FamilyBest& b : bests) {
    if (&b == winner) continue;
    const ComparisonEstimator& o = input.estimators[b.estimator];
    if (!std::isfinite(b.t_m)) {
      parts.push_back("every " + o.family + " estimator failed");
    } else {
      parts.push_back(comparedWith(winner->t_m, b.t_m) + " the best " + o.family + " (" + o.label + ", " +
                      significant(b.t_m) + " m)");
    }
  }
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i == 0 ? ", " : " and ") + parts[i];
  return text;
}

/// "msckf failed on 2 of 3 seeds under all; ..." and "optimizer-full re-initialized 25 times under all; ...".
std::string failureClauses(const ComparisonInput& input, const Cells& cells, std::size_t d) {
  std::string failed, resets;
  for (std::size_t c : cells.conditionsOf(d)) {
    for (std::size_t e = 0; e < input.estimators.size(); ++e) {
      const CellRuns* cell = cells.find(d, c, e);
      if (cell == nullptr) continue;
      const std::size_t fails = cell->runs.size() - cell->ok(), n = resetsOf(*cell);
      const std::string& who = input.estimators[e].label;
      const std::string& under = input.conditions[c].name;
      if (fails > 0) {
        failed += (failed.empty() ? "" : "; ") + who + " on " + std::to_string(fails) + " of " +
                  std::to_string(cell->runs.size()) + (cell->runs.size() == 1 ? " run" : " seeds") + " under " + under;
      }
      if (n > 0) {
        resets += (resets.empty() ? "" : "; ") + who + " " + std::to_string(n) + (n == 1 ? " time" : " times") +
                  " under " + under;
      }
    }
  }
  return (failed.empty() ? std::string(" No run failed.") : " Failed: " + failed + ".") +
         (resets.empty() ? std::string(" No estimator re-initialized.") : " Re-initialized: " + resets + ".");
}

/// Among the single-kind conditions: which family leads how often.
std::string singleKindClause(const ComparisonInput& input, const Cells& cells, std::size_t d,
                             const std::vector<std::size_t>& kinds) {
  std::map<std::string, std::size_t> leads;
  for (std::size_t c : kinds) {
    const std::vector<FamilyBest> bests = familyBests(input, cells, d, c);
    const FamilyBest* winner = leaderOf(bests);
    if (winner != nullptr) ++leads[input.estimators[winner->estimator].family];
  }
  std::string text = "; of the " + std::to_string(kinds.size()) + " single-kind degradations";
  bool first = true;
  for (const std::string& family : familiesOf(input)) {
    if (!leads.count(family)) continue;
    text += std::string(first ? " " : ", ") + family + " leads " + std::to_string(leads[family]);
    first = false;
  }
  return first ? "" : text;
}

}  // namespace

Table headlineTable(const ComparisonInput& input, const Cells& cells) {
  Table t;
  t.id = "headline";
  t.title = "Headline — the best of each family per dataset and condition";
  t.columns = {"dataset", "condition"};
  t.column_groups = {{"", 2}};
  const std::vector<std::string> families = familiesOf(input);
  for (const std::string& family : families) {
    t.columns.insert(t.columns.end(), {"best", "t [m]", "Fail", "resets"});
    t.column_groups.push_back({family, 4});
  }
  std::vector<std::string> row_datasets;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    for (std::size_t c : cells.conditionsOf(d)) {
      std::vector<Cell> row = {input.datasets[d].name, input.conditions[c].name};
      for (const std::string& family : families) {
        const std::optional<FamilyBest> b = bestOf(input, cells, d, c, family);
        if (!b) {
          row.insert(row.end(), {"–", "–", "–", "–"});
          continue;
        }
        row.push_back(input.estimators[b->estimator].label);
        row.push_back(std::isfinite(b->t_m) ? Cell(b->t_m, 4) : Cell("Fail"));
        row.push_back(std::to_string(b->failed) + "/" + std::to_string(b->runs));
        row.push_back(Cell(static_cast<double>(b->resets), 0));
      }
      t.rows.push_back(std::move(row));
      row_datasets.push_back(input.datasets[d].name);
    }
  }
  t.rule_before_rows = familyRules(row_datasets);
  t.note = "best: the estimator of the family (" + headlineFamilies(input) +
           ") with the fewest failed seeds, then the lowest mean per-frame relative translation error t (paper "
           "metric, mean over its successful seeds). Fail: its failed runs / runs; resets: its re-initializations "
           "summed over seeds.";
  return t;
}

std::vector<std::string> headlineSentences(const ComparisonInput& input, const Cells& cells) {
  std::vector<std::string> sentences;
  for (std::size_t d = 0; d < input.datasets.size(); ++d) {
    const std::vector<std::size_t> conditions = cells.conditionsOf(d);
    if (conditions.empty()) continue;
    std::vector<std::size_t> kinds;
    std::string text;
    for (std::size_t c : conditions) {
      if (input.conditions[c].single_kind) {
        kinds.push_back(c);
        continue;
      }
      text += (text.empty() ? "" : "; ") + conditionClause(input, cells, d, c);
    }
    if (!kinds.empty()) text += singleKindClause(input, cells, d, kinds);
    if (text.empty()) continue;
    text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    sentences.push_back(input.datasets[d].name + ": " + text + "." + failureClauses(input, cells, d));
  }
  return sentences;
}

}  // namespace ssf::report::comparison
