#include "core/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <utility>

#include "core/error.h"
#include "core/io.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

bool first_line_is(const fs::path& file, const std::string& line) {
  std::ifstream in(file);
  std::string first;
  return in && std::getline(in, first) && first.rfind(line, 0) == 0;
}

}  // namespace

FolderKind folder_kind(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return FolderKind::kEmpty;
  if (!fs::is_directory(dir, ec)) return FolderKind::kUnknown;
  if (fs::exists(dir / "reproduce.toml", ec)) return FolderKind::kReproduction;
  if (fs::exists(dir / "sweep.toml", ec)) return FolderKind::kSweep;
  if (fs::exists(dir / "config.toml", ec))
    return first_line_is(dir / "config.toml", "# cipg fig2 configuration") ? FolderKind::kFig2 : FolderKind::kRun;
  return folder_is_empty(dir, {".lock"}) ? FolderKind::kEmpty : FolderKind::kUnknown;
}

std::string folder_kind_description(FolderKind kind) {
  switch (kind) {
    case FolderKind::kEmpty:
      return "an empty folder";
    case FolderKind::kReproduction:
      return "a reproduction folder (it has reproduce.toml)";
    case FolderKind::kSweep:
      return "a sweep folder (it has sweep.toml)";
    case FolderKind::kFig2:
      return "a Fig. 2 folder (its config.toml is Fig. 2's)";
    case FolderKind::kRun:
      return "a run folder (its config.toml is an experiment's)";
    case FolderKind::kUnknown:
      break;
  }
  return "not a cipg output folder (it holds files but no reproduce.toml, sweep.toml or config.toml)";
}

void require_folder_kind(const fs::path& dir, FolderKind expected, const std::string& command) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(command + ": output folder '" + dir.string() + "' exists and is not a folder");
  const FolderKind kind = folder_kind(dir);
  if (kind == FolderKind::kEmpty || kind == expected) return;
  throw InputError(command + ": output folder '" + dir.string() + "' is " + folder_kind_description(kind) + ", not " +
                   folder_kind_description(expected).substr(0, folder_kind_description(expected).find(" (")) +
                   "; nothing was written; choose another --out");
}

FolderLock::FolderLock(const fs::path& dir) {
  const fs::path path = dir / ".lock";
  // never a link's target, never a FIFO
  fd_ = open_regular_file(path, O_RDWR | O_CREAT, "output folder '" + dir.string() + "': its lock file");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InputError("output folder '" + dir.string() + "' is in use by another cipg process" +
                     (n > 0 ? " (pid " + std::string(pid, static_cast<size_t>(n)) + ")" : std::string()) +
                     "; wait for it to end (or stop it) before resuming");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the pid is only informative
  }
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace cipg
