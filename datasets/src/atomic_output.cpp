#include "ssf/datasets/atomic_output.h"

#include <unistd.h>

#include <fstream>
#include <string>

#include "ssf/core/input_error.h"

namespace ssf {
namespace {
std::filesystem::path temporarySibling(const std::filesystem::path& path) {
  return path.parent_path() / (path.filename().string() + ".tmp-" + std::to_string(::getpid()));
}

void ensureParentExists(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw InputError(parent.string(), 0, "", "cannot create folder: " + ec.message());
}
}  // namespace

void requireCreatable(const std::filesystem::path& path, const std::string& option) {
  std::error_code ec;
  std::filesystem::path ancestor = std::filesystem::absolute(path, ec).parent_path();
  while (!ancestor.empty() && !std::filesystem::exists(ancestor, ec) && ancestor != ancestor.parent_path()) {
    ancestor = ancestor.parent_path();
  }
  if (!std::filesystem::is_directory(ancestor, ec)) {
    throw InputError(path.string(), 0, option, "cannot be created: " + ancestor.string() + " is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw InputError(path.string(), 0, option, "cannot be created: folder " + ancestor.string() + " is not writable");
  }
}

void requireWritableFile(const std::filesystem::path& path, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string(), 0, option, "is a folder; give the name of the file to write");
  }
  requireCreatable(path, option);
}

void writeFileAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  ensureParentExists(path);
  const auto temp = temporarySibling(path);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path.string(), 0, "", "cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw InputError(path.string(), 0, "", "write failed");
    }
    std::filesystem::rename(temp, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

AtomicDirectory::AtomicDirectory(std::filesystem::path final_path)
    : final_path_(std::move(final_path)), temp_path_(temporarySibling(final_path_)) {
  if (std::filesystem::exists(final_path_)) {
    throw InputError(final_path_.string(), 0, "", "output already exists; choose a new folder or remove it");
  }
  ensureParentExists(final_path_);
  std::error_code ec;
  std::filesystem::remove_all(temp_path_, ec);
  std::filesystem::create_directories(temp_path_, ec);
  if (ec) throw InputError(temp_path_.string(), 0, "", "cannot create folder: " + ec.message());
}

AtomicDirectory::~AtomicDirectory() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove_all(temp_path_, ignored);
  }
}

void AtomicDirectory::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_path_, final_path_, ec);
  if (ec) throw InputError(final_path_.string(), 0, "", "cannot move output into place: " + ec.message());
  committed_ = true;
}

}  // namespace ssf
