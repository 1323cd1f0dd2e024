#pragma once
// Outputs are written under a temporary name and renamed into place, so a
// failure or a kill never leaves a half-written file or folder behind.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace ssf {

/// Writes `path` by calling `write` on a stream to "<path>.tmp-<pid>", then renames.
/// Throws InputError naming the path when it cannot be written; on any exception
/// the temporary is removed and `path` is left as it was.
void writeFileAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Checks, before any work, that `path` can be created: its nearest existing ancestor
/// is a writable folder. Throws InputError naming `path` and `option` (e.g. "--out").
void requireCreatable(const std::filesystem::path& path, const std::string& option);

/// requireCreatable, and `path` is not an existing folder (an output file's name).
void requireWritableFile(const std::filesystem::path& path, const std::string& option);

/// A folder built under a temporary sibling name and renamed to `final_path` by
/// commit(). Destroyed without commit() (an exception), it removes the temporary.
class AtomicDirectory {
 public:
  /// Throws InputError if `final_path` already exists or its parent cannot be written.
  explicit AtomicDirectory(std::filesystem::path final_path);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  /// Where to write while building.
  const std::filesystem::path& path() const { return temp_path_; }
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  bool committed_ = false;
};

}  // namespace ssf
