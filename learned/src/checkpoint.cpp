#include "checkpoint.h"

#include <sstream>

#include "archive_format.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"

namespace ssf::learned {
namespace {

std::vector<std::pair<std::string, torch::Tensor>> namedTensors(SelectiveFusionNet& net) {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (const auto& p : net->named_parameters()) tensors.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers()) tensors.emplace_back(b.key(), b.value());
  return tensors;
}

std::string readString(torch::serialize::InputArchive& archive, const std::string& key, const std::string& file) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString()) {
    throw InputError(file, 0, key, "missing: not an ssf selective-fusion model file");
  }
  return value.toStringRef();
}

std::int64_t readInt(torch::serialize::InputArchive& archive, const std::string& key, const std::string& file) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isInt()) {
    throw InputError(file, 0, key, "missing: not an ssf selective-fusion model file");
  }
  return value.toInt();
}

/// Opens the archive and checks format and version; fills config.
std::string openArchive(const std::filesystem::path& path, torch::serialize::InputArchive& archive, LoadedModel& model) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(file, 0, "", "model file does not exist");
  try {
    archive.load_from(file);
  } catch (const c10::Error& e) {
    throw InputError(file, 0, "", std::string("cannot read model file (truncated, corrupted or not a model): ") +
                                      e.what_without_backtrace());
  }
  const std::string format = readString(archive, "format", file);
  if (format != kModelFormatName) {
    throw InputError(file, 0, "format", "is '" + format + "', expected '" + kModelFormatName + "'");
  }
  model.format_version = readInt(archive, "format_version", file);
  if (model.format_version != kModelFormatVersion) {
    throw InputError(file, 0, "format_version",
                     "is " + std::to_string(model.format_version) + ", this build reads " +
                         std::to_string(kModelFormatVersion));
  }
  std::string yaml = readString(archive, "config_yaml", file);
  model.config = parseLearnedConfig(yaml, file + " (embedded config)");
  return yaml;
}

}  // namespace

void saveModel(const std::filesystem::path& path, const LearnedConfig& config, SelectiveFusionNet& net,
               const ArchiveWriter& extra) {
  torch::serialize::OutputArchive archive;
  const std::string yaml = toYaml(config);
  const auto tensors = namedTensors(net);
  archive.write("format", c10::IValue(std::string(kModelFormatName)));
  archive.write("format_version", c10::IValue(kModelFormatVersion));
  archive.write("config_yaml", c10::IValue(yaml));
  archive.write("checksum", c10::IValue(archiveChecksum({&yaml}, tensors)));
  for (const auto& [name, tensor] : tensors) archive.write(archiveKey(name), tensor.detach().to(torch::kCPU));
  if (extra) extra(archive);
  writeFileAtomically(path, [&archive](std::ostream& out) { archive.save_to(out); });
}

LoadedModel readModelHeader(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  LoadedModel model;
  openArchive(path, archive, model);
  return model;
}

LoadedModel loadModel(const std::filesystem::path& path, const ArchiveReader& extra) {
  const std::string file = path.string();
  torch::serialize::InputArchive archive;
  LoadedModel model;
  const std::string yaml = openArchive(path, archive, model);
  model.net = SelectiveFusionNet(model.config.network);
  const auto tensors = namedTensors(model.net);
  {
    torch::NoGradGuard no_grad;
    for (const auto& [name, tensor] : tensors) {
      const torch::Tensor stored =
          readArchivedTensor(archive, name, file, "tensor missing (file does not match its config)");
      if (stored.sizes() != tensor.sizes() || stored.scalar_type() != tensor.scalar_type()) {
        throw InputError(file, 0, name,
                         "tensor has shape " + shapeText(stored.sizes()) + " but the config implies " +
                             shapeText(tensor.sizes()));
      }
      tensor.copy_(stored);
    }
  }
  if (readInt(archive, "checksum", file) != archiveChecksum({&yaml}, tensors)) {
    throw InputError(file, 0, "checksum", "does not match the weights: the file is corrupted");
  }
  for (const auto& p : model.net->parameters()) model.parameter_count += p.numel();
  if (extra) extra(archive);
  model.net->eval();
  return model;
}

}  // namespace ssf::learned
