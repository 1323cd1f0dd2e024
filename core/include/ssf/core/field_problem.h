#pragma once
// What an options check reports: the (dotted) key at fault and why. The configuration
// reader turns it into an InputError at that key's line.
#include <string>

namespace ssf::config {

struct FieldProblem {
  std::string key;      ///< dotted, relative to the options' section
  std::string problem;  ///< e.g. "0: expected >= 1"
};

}  // namespace ssf::config
