#pragma once
// The one writer of cipg's output files, and checked standard output.
//
// Every file cipg writes goes through AtomicFile (or write_file_atomic; AtomicPath for writers that
// need a file name, such as the video encoder), which applies one rule to
// what already sits at the path (docs/determinism.md, "Writing a path"):
//   absent, or a regular file    written to a temporary sibling ".NAME.tmp.PID.N" that is renamed
//                                over the path on commit(): complete or absent, never half-written
//   a symbolic link              followed: its final target is written as above (the link stays);
//                                a link to nothing is refused
//   a character device or FIFO   written through in place, not atomically (/dev/null, /dev/stdout,
//                                a pipe), the way `cp` and `tee` do; never replaced by a file
//   anything else                refused (exit 2) naming the path: a folder, a block device, a socket
// Write errors (a full disk, an I/O error) throw OutputError with the system's reason ("no space
// left on device"); the temporary file is removed, so no empty or partial file is left behind.

#include <sys/types.h>

#include <cstdint>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cipg {

/// Writing an output failed for a reason of the machine, not of the input (a full disk, an I/O
/// error): the message names the output and the system's reason. The executable exits 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace io_detail {
class FdBuffer;
}

/// An output file written by the rule above (atomically unless it is a device or FIFO).
class AtomicFile {
 public:
  /// Examines `path` and opens the temporary file (or the device); throws InputError if the path
  /// is refused by the rule or its folder is missing or not writable, OutputError on other failures.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  /// The stream to write to.
  std::ostream& stream() { return *out_; }
  /// Flushes and closes, then renames the temporary file over the target; throws OutputError
  /// naming the path and the reason if any write, the close or the rename failed.
  void commit();
  /// True if the output is written in place (a character device or FIFO), not replaced.
  bool in_place() const { return temp_.empty(); }

 private:
  std::filesystem::path path_, target_, temp_;
  std::unique_ptr<io_detail::FdBuffer> buf_;
  std::unique_ptr<std::ostream> out_;
  bool committed_ = false;
};

/// The same rule for writers that open their output by name (FFmpeg's avio): write_path() is
/// where to write, a fresh temporary sibling of the real target (a symbolic link's target) or, for
/// a character device or FIFO, the path itself (written in place); commit() renames the temporary
/// over the target. The writer must have closed the file before commit().
class AtomicPath {
 public:
  /// Examines `path` as AtomicFile does and creates the (empty) temporary file; throws InputError
  /// if the path is refused or its folder is missing or not writable, OutputError on other failures.
  explicit AtomicPath(std::filesystem::path path);
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicPath();

  /// The file name the writer opens and writes.
  const std::filesystem::path& write_path() const { return temp_.empty() ? path_ : temp_; }
  /// True if the output is written in place (a character device or FIFO), not replaced: the
  /// writer cannot seek or read it back.
  bool in_place() const { return temp_.empty(); }
  /// The path as given (for messages).
  const std::filesystem::path& path() const { return path_; }
  /// Renames the temporary file over the target; throws OutputError naming the path and the reason.
  void commit();

 private:
  std::filesystem::path path_, target_, temp_;
  bool committed_ = false;
};

/// Standard output as a checked stream (for subcommands that print data): writes go to file
/// descriptor 1 through a buffer that keeps the first error. Flushes std::cout first.
class StandardOutput {
 public:
  StandardOutput();
  StandardOutput(const StandardOutput&) = delete;
  StandardOutput& operator=(const StandardOutput&) = delete;
  ~StandardOutput();
  std::ostream& stream() { return *out_; }
  /// Flushes; throws OutputError "standard output: <reason>" if any write failed.
  void commit();

 private:
  std::unique_ptr<io_detail::FdBuffer> buf_;
  std::unique_ptr<std::ostream> out_;
};

/// Routes std::cout through a buffer over file descriptor 1 that keeps the first write error, so
/// check_standard_output can name its reason (std::cout's own buffer loses errno). Call once, at
/// the start of main, before anything is printed.
void use_checked_standard_output();
/// Flushes std::cout and C stdout; throws OutputError "standard output: <reason>" if a write to
/// them failed (the executable's last check before exiting).
void check_standard_output();

/// Writes `content` to `path` by the rule above.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
/// For status files only, when write_file_atomic failed for lack of space: overwrites an existing
/// regular file in place (truncating first frees its space). Returns false if that failed too.
bool overwrite_in_place(const std::filesystem::path& path, const std::string& content) noexcept;
/// Removes the temporaries ".NAME.tmp.PID.N" of processes that no longer run (left by kill -9)
/// directly inside `dir`; returns how many were removed. Temporaries of live processes are kept.
size_t remove_stale_temporaries(const std::filesystem::path& dir);
/// The system's reason for `errnum`, in the lower case of cipg's messages ("no space left on device").
std::string error_reason(int errnum);

/// Opens `path` for `flags` (O_RDONLY, O_RDWR | O_CREAT, ...) only as a regular file, the rule for
/// every file cipg needs to be one (folder locks, logs, files read): a symbolic link is never
/// followed (O_NOFOLLOW), and a FIFO, device, folder or socket is refused before anything is read
/// or written (lstat, then an O_NONBLOCK open checked with fstat, so a FIFO cannot block). The
/// descriptor is close-on-exec and never 0, 1 or 2 (so a closed standard stream cannot alias it).
/// Throws InputError naming `what`, the path and what sits there; OutputError on other failures.
/// With `follow_links` (for reading), a symbolic link to a regular file is read; its target must be one.
int open_regular_file(const std::filesystem::path& path, int flags, const std::string& what, mode_t mode = 0644,
                      bool follow_links = false);
/// Makes file descriptors 0, 1 and 2 valid if the process was started with any of them closed:
/// each missing one is taken by /dev/null opened in the direction that makes its use fail (EBADF),
/// so nothing cipg opens later lands on a standard stream and a closed stdout is still an error.
void reserve_standard_descriptors() noexcept;

/// Largest file read_file reads (1 GiB): cipg's own files are far smaller; the bound keeps a
/// crafted one from filling memory before it is validated.
inline constexpr std::uintmax_t kMaxReadBytes = std::uintmax_t{1} << 30;

/// Reads the whole of `path`, at most `max_bytes` (InputError "is larger than ..." beyond, after
/// reading no more than max_bytes + 1). `regular_only` (files cipg wrote itself: records, configs
/// and marks in its folders) refuses a FIFO, device or folder before reading anything (no FIFO
/// blocks, /dev/zero is not read); otherwise (files a user names: --config, --policy) a FIFO or
/// device is read up to the cap. Errors name `what`, the path and the system's reason: missing or
/// not permitted is the input's (InputError), anything else (EMFILE, EIO) the machine's (OutputError).
std::string read_bounded(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes,
                         bool regular_only);
/// Reads a whole file cipg wrote (read_bounded with regular_only, at most `max_bytes`).
std::string read_file(const std::filesystem::path& path, const std::string& what,
                      std::uintmax_t max_bytes = kMaxReadBytes);
/// Creates `dir` (and parents) if needed and checks it is writable; throws InputError naming `what`.
void ensure_writable_directory(const std::filesystem::path& dir, const std::string& what);
/// True if `dir` is absent, or a folder holding nothing but entries named in `ignored` (".lock");
/// false if it is something else than a folder. A folder that cannot be listed counts as empty.
bool folder_is_empty(const std::filesystem::path& dir, std::initializer_list<std::string_view> ignored = {});

}  // namespace cipg
