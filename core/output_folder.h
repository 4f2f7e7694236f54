#pragma once
// Output folders: what kind of cipg result a folder holds (read from the file that marks it), and
// exclusive use of a folder by one process. Every command that writes a folder checks its kind and
// takes its lock before writing anything, so a refused or concurrent invocation changes nothing.
//
// The kinds and their marks (files cipg already writes; no extra marker file):
//   reproduction   reproduce.toml           (cipg reproduce)
//   sweep          sweep.toml               (cipg sweep, sweep merge)
//   Fig. 2         config.toml starting "# cipg fig2 configuration"  (cipg figure fig2, reproduce's fig2/)
//   run            config.toml (any other)  (cipg run; each experiment folder of a reproduction or sweep)
// A folder with none of these that is not empty (".lock" aside) is of no cipg kind.

#include <filesystem>
#include <string>

namespace cipg {

/// The kind of an output folder.
enum class FolderKind {
  kEmpty,        ///< absent, or holding nothing but .lock
  kReproduction, ///< reproduce.toml
  kSweep,        ///< sweep.toml
  kFig2,         ///< config.toml of Fig. 2
  kRun,          ///< config.toml of an experiment
  kUnknown,      ///< not empty, no mark (or not a folder)
};

/// The kind of `dir` (see the table above).
FolderKind folder_kind(const std::filesystem::path& dir);
/// "a reproduction folder (reproduce.toml)", "a run folder (config.toml)", ...
std::string folder_kind_description(FolderKind kind);

/// Throws InputError (exit code 2) naming `dir` and its kind unless it is empty or absent or of
/// kind `expected`. `command` prefixes the message ("reproduce", "figure fig2").
void require_folder_kind(const std::filesystem::path& dir, FolderKind expected, const std::string& command);

/// Writes DIR/STATUS (the one writer of STATUS files): atomically by core/io.h's rule, or, on a full
/// disk, in place (truncating it frees the space the new text needs; a torn STATUS still says "not
/// complete"). "running\n" registers the folder as running in this process until a final STATUS
/// (any other text) is written there; finish_running_folders() finalizes what is left.
void write_status(const std::filesystem::path& dir, const std::string& text);
/// Writes "incomplete: stopped by an error: FAILURE" into the STATUS of every folder this process
/// marked "running" and gave no final STATUS since: the executable calls it on every error exit,
/// so no failure (a write error while folders are prepared, a bad record found on resume) leaves a
/// STATUS saying "running". Best effort; never throws.
void finish_running_folders(const std::string& failure) noexcept;

/// Exclusive use of an output folder by one process: an flock on DIR/.lock (which records the
/// holder's pid), released when the object is destroyed or the process dies. `run`, `reproduce`
/// and `sweep` take it before their first write, so two invocations cannot write one folder.
class FolderLock {
 public:
  /// Takes the lock (creating DIR/.lock; DIR must exist); throws InputError naming the folder and
  /// the holder's pid if another process holds it.
  explicit FolderLock(const std::filesystem::path& dir);
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Releases the lock.
  ~FolderLock();

 private:
  int fd_ = -1;
};

}  // namespace cipg
