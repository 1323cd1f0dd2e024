#include "encoder_checkpoint.h"

#include <sstream>

#include "archive_format.h"
#include "ssf/datasets/atomic_output.h"
#include "ssf/core/input_error.h"

namespace ssf::learned {
namespace {

// The network registers the encoder under this name (SelectiveFusionNetImpl).
constexpr const char* kVisualPrefix = "visual.";

bool isConv(const std::string& name) { return name.rfind("conv", 0) == 0; }

c10::IValue readValue(torch::serialize::InputArchive& archive, const std::string& key, const std::string& file) {
  c10::IValue value;
  if (!archive.try_read(key, value)) {
    throw InputError(file, 0, key, std::string("missing: not an ssf pretrained encoder file (") + kEncoderFormatName + ")");
  }
  return value;
}

std::string visualText(const VisualEncoderConfig& v) {
  std::ostringstream out;
  out << "channel_multiplier " << v.channel_multiplier << ", color " << (v.color ? "true" : "false");
  return out.str();
}

/// Copies `pretrained` into the parameters `destination` names (encoder names, prefixed).
void copyInto(torch::OrderedDict<std::string, torch::Tensor> destination, const std::string& prefix,
              const VisualEncoderConfig& target, const PretrainedEncoder& pretrained, const std::string& file) {
  torch::NoGradGuard no_grad;
  std::size_t expected = 0;
  for (const auto& item : destination) {
    if (item.key().rfind(prefix, 0) == 0 && isConv(item.key().substr(prefix.size()))) ++expected;
  }
  if (expected != pretrained.tensors.size()) {
    throw InputError(file, 0, "tensors",
                     "holds " + std::to_string(pretrained.tensors.size()) + " encoder tensors but the network has " +
                         std::to_string(expected));
  }
  for (const auto& [name, stored] : pretrained.tensors) {
    torch::Tensor* tensor = destination.find(prefix + name);
    if (!tensor) throw InputError(file, 0, name, "the network's visual encoder has no such tensor");
    if (stored.sizes() != tensor->sizes() || stored.scalar_type() != tensor->scalar_type()) {
      throw InputError(file, 0, name,
                       "tensor has shape " + shapeText(stored.sizes()) + " but the network's is " +
                           shapeText(tensor->sizes()) + " (file pretrained with " +
                           visualText(pretrained.config.network.visual) + "; network has " + visualText(target) + ")");
    }
    tensor->copy_(stored);
  }
}

}  // namespace

void saveEncoder(const std::filesystem::path& path, const LearnedConfig& config, FlowNetSEncoder& encoder,
                 const std::string& summary) {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;
  for (const auto& p : encoder->named_parameters()) {
    if (isConv(p.key())) tensors.emplace_back(p.key(), p.value().detach().to(torch::kCPU));
  }
  const std::string yaml = toYaml(config);
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string(kEncoderFormatName)));
  archive.write("format_version", c10::IValue(kEncoderFormatVersion));
  archive.write("config_yaml", c10::IValue(yaml));
  archive.write("summary", c10::IValue(summary));
  std::string names;
  for (const auto& t : tensors) names += t.first + "\n";
  archive.write("tensor_names", c10::IValue(names));
  archive.write("checksum", c10::IValue(archiveChecksum({&yaml, &summary}, tensors)));
  for (const auto& [name, tensor] : tensors) archive.write(archiveKey(name), tensor);
  writeFileAtomically(path, [&archive](std::ostream& out) { archive.save_to(out); });
}

PretrainedEncoder loadEncoderFile(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(file, 0, "", "encoder file does not exist");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(file);
  } catch (const c10::Error& e) {
    throw InputError(file, 0, "", std::string("cannot read encoder file (truncated, corrupted or not an encoder): ") +
                                      e.what_without_backtrace());
  }
  const c10::IValue format = readValue(archive, "format", file);
  if (!format.isString() || format.toStringRef() != kEncoderFormatName) {
    throw InputError(file, 0, "format",
                     "is '" + (format.isString() ? format.toStringRef() : std::string("?")) + "', expected '" +
                         kEncoderFormatName + "' (a pretrained encoder from `ssf pretrain-flow`)");
  }
  PretrainedEncoder encoder;
  const c10::IValue version = readValue(archive, "format_version", file);
  encoder.format_version = version.isInt() ? version.toInt() : -1;
  if (encoder.format_version != kEncoderFormatVersion) {
    throw InputError(file, 0, "format_version",
                     "is " + std::to_string(encoder.format_version) + ", this build reads " +
                         std::to_string(kEncoderFormatVersion));
  }
  const std::string yaml = readValue(archive, "config_yaml", file).toStringRef();
  encoder.config = parseLearnedConfig(yaml, file + " (embedded config)");
  encoder.summary = readValue(archive, "summary", file).toStringRef();
  std::stringstream names(readValue(archive, "tensor_names", file).toStringRef());
  std::string name;
  while (std::getline(names, name)) {
    if (name.empty()) continue;
    encoder.tensors.emplace_back(name, readArchivedTensor(archive, name, file, "tensor listed but missing"));
  }
  const c10::IValue stored_checksum = readValue(archive, "checksum", file);
  if (!stored_checksum.isInt() || stored_checksum.toInt() != archiveChecksum({&yaml, &encoder.summary}, encoder.tensors)) {
    throw InputError(file, 0, "checksum", "does not match the weights: the file is corrupted");
  }
  return encoder;
}

void initializeEncoder(FlowNetSEncoder& encoder, const VisualEncoderConfig& visual, const PretrainedEncoder& pretrained,
                       const std::string& file) {
  copyInto(encoder->named_parameters(), "", visual, pretrained, file);
}

void initializeVisualEncoder(SelectiveFusionNet& net, const PretrainedEncoder& pretrained, const std::string& file) {
  copyInto(net->named_parameters(), kVisualPrefix, net->config().visual, pretrained, file);
}

}  // namespace ssf::learned
