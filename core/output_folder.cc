#include "core/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <mutex>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/io.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

// Reads only the start of a regular file: a FIFO or device named like a mark is never read (it
// would block, or never end); such a folder is of no kind, and its marks are refused where read.
bool first_line_is(const fs::path& file, const std::string& line) {
  try {
    const int fd = open_regular_file(file, O_RDONLY, "mark file", 0, /*follow_links=*/true);
    std::string head(line.size(), '\0');
    const ssize_t n = ::pread(fd, head.data(), head.size(), 0);
    ::close(fd);
    return n == static_cast<ssize_t>(line.size()) && head == line;
  } catch (const std::exception&) {
    return false;
  }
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

namespace {

std::mutex running_lock;
std::set<std::string>& running_folders() {
  static std::set<std::string> running;
  return running;
}

}  // namespace

void write_status(const fs::path& dir, const std::string& text) {
  try {
    write_file_atomic(dir / "STATUS", text);
  } catch (const OutputError&) {
    if (!overwrite_in_place(dir / "STATUS", text)) throw;
  }
  std::lock_guard<std::mutex> g(running_lock);
  if (text == "running\n")
    running_folders().insert(dir.string());
  else
    running_folders().erase(dir.string());
}

void finish_running_folders(const std::string& failure) noexcept {
  std::set<std::string> left;
  {
    std::lock_guard<std::mutex> g(running_lock);
    left.swap(running_folders());
  }
  for (const std::string& dir : left) {
    try {
      write_status(dir, "incomplete: stopped by an error: " + failure +
                            "\nrun the same command with --resume to compute only what is missing\n");
    } catch (...) {  // best effort: the error itself is what the caller reports
    }
  }
}

namespace {

// Refuses `dir` if a folder above it is held by another process (a running reproduction or sweep
// holds its top folder only, and writes the experiment folders inside it): that process writes
// there too. Tested with a shared, non-blocking flock on each existing ancestor's .lock, released
// at once; this process holds no ancestor's lock when it locks a folder (one command per process).
void require_no_holder_above(const fs::path& dir) {
  std::error_code ec;
  fs::path above = fs::absolute(dir, ec).lexically_normal();
  if (ec) return;
  if (above.has_filename() == false) above = above.parent_path();  // a trailing '/'
  while (above.has_relative_path()) {
    above = above.parent_path();
    const fs::path lock = above / ".lock";
    const int fd = ::open(lock.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) continue;
    struct stat st {};
    const bool held = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) != 0 &&
                      errno == EWOULDBLOCK;
    char pid[32] = {};
    const ssize_t n = held ? ::pread(fd, pid, sizeof pid - 1, 0) : 0;
    ::close(fd);
    if (held)
      throw InputError("output folder '" + dir.string() + "' is inside '" + above.string() +
                       "', which is in use by another cipg process" +
                       (n > 0 ? " (pid " + std::string(pid, static_cast<size_t>(n)) + ")" : std::string()) +
                       "; wait for it to end (or stop it) before writing into it");
  }
}

}  // namespace

FolderLock::FolderLock(const fs::path& dir) {
  require_no_holder_above(dir);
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
