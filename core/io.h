#pragma once
// Files that are either complete or absent: writes go to a temporary sibling that is renamed over
// the target on commit(), so a killed process never leaves a half-written result.

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>

namespace cipg {

/// An output file written atomically (temporary file + rename on commit).
class AtomicFile {
 public:
  /// Opens a temporary file beside `path`; throws InputError if the folder is not writable.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  /// The stream to write to.
  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames the temporary file over the target; throws on I/O failure.
  void commit();

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `content` to `path` atomically.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
/// Reads a whole file; throws InputError naming `what` if it cannot be read.
std::string read_file(const std::filesystem::path& path, const std::string& what);
/// Creates `dir` (and parents) if needed and checks it is writable; throws InputError naming `what`.
void ensure_writable_directory(const std::filesystem::path& dir, const std::string& what);
/// True if `dir` is absent, or a folder holding nothing but entries named in `ignored` (".lock");
/// false if it is something else than a folder. A folder that cannot be listed counts as empty.
bool folder_is_empty(const std::filesystem::path& dir, std::initializer_list<std::string_view> ignored = {});

}  // namespace cipg
