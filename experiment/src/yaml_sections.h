#pragma once
// The experiment reader's section parsers, one file each (dataset_yaml.cpp,
// condition_yaml.cpp); experiment_yaml.cpp puts them together.
#include <cstddef>
#include <vector>

#include "ssf/experiment/experiment.h"
#include "yaml_context.h"

namespace ssf::experiment::yaml_detail {

/// datasets[index]: simulated, folder or real_motion.
DatasetSpec parseDataset(const Context& ctx, const YAML::Node& node, std::size_t index);
/// conditions[index]: a name or a map; a single kind at `probability` unless it says.
ConditionSpec parseCondition(const Context& ctx, const YAML::Node& node, std::size_t index, double probability);
/// sweeps[index] -> one condition per rate, named "<name>@<rate>"; rate 0 is clean.
std::vector<ConditionSpec> parseSweep(const Context& ctx, const YAML::Node& node, std::size_t index);

}  // namespace ssf::experiment::yaml_detail
