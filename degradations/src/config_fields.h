#pragma once
// The one list of configurable fields: the YAML parser, the range checks and the
// YAML printer all walk it, so a field is named once. Internal to the library.
#include <string>
#include <vector>

#include "ssf/degradations/degradation_config.h"
#include "ssf/degradations/labels.h"

namespace ssf::detail {

/// A numeric field bound to one config instance; exactly one of real/integer is set.
struct ConfigField {
  std::string key;
  double* real = nullptr;
  int* integer = nullptr;
  double min = 0.0;  ///< inclusive
  double max = 0.0;  ///< inclusive
  std::string unit;  ///< printed as a comment
};

struct ConfigSection {
  DegradationKind kind;
  std::vector<ConfigField> fields;
};

std::vector<ConfigField> topLevelFields(DegradationConfig& config);
std::vector<ConfigSection> kindSections(DegradationConfig& config);

/// Range check of one bound field: empty when fine, else the problem.
std::string rangeProblem(const ConfigField& field);
/// Checks that involve two fields of a section (min <= max); sets `key` to the field at fault.
std::string crossFieldProblem(const DegradationConfig& config, DegradationKind kind, std::string* key);

}  // namespace ssf::detail
