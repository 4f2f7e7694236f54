#include "core/io.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <streambuf>
#include <vector>

#include "core/error.h"

namespace cipg {
namespace fs = std::filesystem;

namespace io_detail {

/// A write-only stream buffer over a file descriptor that keeps the first error (errno) instead
/// of losing it the way std::ofstream does.
class FdBuffer : public std::streambuf {
 public:
  FdBuffer(int fd, bool owned) : fd_(fd), owned_(owned), buffer_(size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ~FdBuffer() override { close(); }

  int error() const { return error_; }

  /// Flushes and closes an owned descriptor; returns the first error (0 if none).
  int close() {
    drain();
    if (owned_ && fd_ >= 0) {
      if (::close(fd_) != 0 && error_ == 0 && errno != EINTR) error_ = errno;
      fd_ = -1;
    }
    return error_;
  }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (error_) return 0;
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!drain() || !write_all(s, static_cast<size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    if (error_) return false;
    const size_t n = static_cast<size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return n == 0 || write_all(buffer_.data(), n);
  }
  bool write_all(const char* s, size_t n) {
    if (fd_ < 0) {
      error_ = EBADF;
      return false;
    }
    while (n > 0) {
      const ssize_t w = ::write(fd_, s, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      s += w;
      n -= static_cast<size_t>(w);
    }
    return true;
  }

  int fd_;
  bool owned_;
  int error_ = 0;
  std::vector<char> buffer_;
};

}  // namespace io_detail

namespace {

std::atomic<unsigned> temp_counter{0};

// The temporaries this process has open, so remove_stale_temporaries never takes a live one for
// a dead process's (a resumed process may reuse the killed one's PID, in a container).
std::mutex live_lock;
std::set<std::string>& live_temporaries() {
  static std::set<std::string> live;
  return live;
}

std::string kind_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

std::string error_reason(int errnum) {
  std::string s = std::strerror(errnum);
  if (s.size() > 1 && std::isupper(static_cast<unsigned char>(s[0])) && std::islower(static_cast<unsigned char>(s[1])))
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

namespace {

// The rule of io.h applied to `path`: fills `target` (the file to replace: the path itself, or a
// symbolic link's final target) and either opens the device or FIFO in place (`fd`, when
// `open_in_place`; `in_place` true) or creates the temporary sibling `temp` of the target with the
// kept permissions (`fd` open on it). Throws InputError for refused paths, OutputError otherwise.
struct Destination {
  fs::path target, temp;
  int fd = -1;
  bool in_place = false;
};

Destination open_destination(const fs::path& path, bool open_in_place) {
  Destination d;
  d.target = path;
  const std::string name = "output '" + path.string() + "'";
  if (path.empty() || path.filename().empty()) throw InputError(name + " is not a file path");
  mode_t keep_mode = 0;
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) throw InputError(name + " cannot be examined: " + error_reason(errno));
  } else {
    if (S_ISLNK(st.st_mode)) {
      std::error_code ec;
      const fs::path to = fs::read_symlink(path, ec);
      if (::stat(path.c_str(), &st) != 0)
        throw InputError(name + " is a symbolic link to '" + to.string() + "', which " +
                         (errno == ENOENT ? std::string("does not exist") : error_reason(errno)) +
                         "; give the path of the file itself");
      if (S_ISREG(st.st_mode)) {
        d.target = fs::canonical(path, ec);
        if (ec) throw InputError(name + " is a symbolic link that cannot be resolved: " + ec.message());
      }
    }
    if (S_ISREG(st.st_mode)) {
      keep_mode = st.st_mode & 07777;
    } else if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      d.in_place = true;
      if (open_in_place) {
        d.fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);  // a FIFO waits for its reader, as with tee
        if (d.fd < 0) throw InputError(name + " (" + (S_ISFIFO(st.st_mode) ? "a FIFO" : "a character device") +
                                       ") cannot be opened for writing: " + error_reason(errno));
      }
      return d;
    } else {
      throw InputError(name + " exists and is " + kind_name(st.st_mode) +
                       "; cipg replaces regular files and writes through character devices (/dev/null) and FIFOs only");
    }
  }
  // a regular file, or none yet: a temporary sibling of the target
  const fs::path dir = d.target.parent_path().empty() ? fs::path(".") : d.target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(name + ": folder '" + dir.string() + "' does not exist");
  for (;;) {
    d.temp = dir / ("." + d.target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                    std::to_string(temp_counter++));
    d.fd = ::open(d.temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (d.fd >= 0 || errno != EEXIST) break;
  }
  if (d.fd < 0) {
    const int e = errno;
    // a folder that takes no new files (read-only, not permitted, or a pseudo file system such as
    // /proc, where creating one gives ENOENT) is the input's fault: exit 2
    if (e == EACCES || e == EPERM || e == EROFS || e == ENOENT)
      throw InputError(name + ": cannot write in folder '" + dir.string() + "' (" + error_reason(e) + ")");
    throw OutputError("cannot write '" + path.string() + "': " + error_reason(e));
  }
  // a replaced file keeps its permissions (best effort: on failure the temporary's default mode)
  if (keep_mode != 0) (void)::fchmod(d.fd, keep_mode);
  std::lock_guard<std::mutex> g(live_lock);
  live_temporaries().insert(d.temp.string());
  return d;
}

// Forgets a temporary (removing it unless it was renamed into place).
void release_temporary(const fs::path& temp, bool remove) {
  if (temp.empty()) return;
  if (remove) ::unlink(temp.c_str());
  std::lock_guard<std::mutex> g(live_lock);
  live_temporaries().erase(temp.string());
}

// Renames the temporary over the target; returns 0 or the errno of the failure (the temporary is
// then removed).
int commit_temporary(const fs::path& temp, const fs::path& target) {
  if (temp.empty()) return 0;
  if (::rename(temp.c_str(), target.c_str()) == 0) return 0;
  const int e = errno;
  ::unlink(temp.c_str());
  return e;
}

}  // namespace

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)) {
  Destination d = open_destination(path_, true);
  target_ = std::move(d.target);
  temp_ = std::move(d.temp);
  buf_ = std::make_unique<io_detail::FdBuffer>(d.fd, true);
  out_ = std::make_unique<std::ostream>(buf_.get());
}

AtomicFile::~AtomicFile() {
  if (buf_) buf_->close();
  release_temporary(temp_, !committed_);
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit called twice for " + path_.string());
  out_->flush();
  int err = buf_->close();
  if (err == 0 && out_->bad()) err = EIO;
  if (err == 0) err = commit_temporary(temp_, target_);
  if (err != 0) {
    if (!temp_.empty()) ::unlink(temp_.c_str());  // no partial or empty file stays behind
    throw OutputError("cannot write '" + path_.string() + "': " + error_reason(err));
  }
  committed_ = true;
}

AtomicPath::AtomicPath(fs::path path) : path_(std::move(path)) {
  Destination d = open_destination(path_, false);
  if (d.fd >= 0) ::close(d.fd);  // the writer opens the temporary by name
  target_ = std::move(d.target);
  temp_ = std::move(d.temp);
}

AtomicPath::~AtomicPath() { release_temporary(temp_, !committed_); }

void AtomicPath::commit() {
  if (committed_) throw std::logic_error("AtomicPath::commit called twice for " + path_.string());
  if (const int err = commit_temporary(temp_, target_); err != 0)
    throw OutputError("cannot write '" + path_.string() + "': " + error_reason(err));
  committed_ = true;
}

StandardOutput::StandardOutput() {
  std::cout.flush();
  std::fflush(stdout);
  buf_ = std::make_unique<io_detail::FdBuffer>(STDOUT_FILENO, false);
  out_ = std::make_unique<std::ostream>(buf_.get());
}

StandardOutput::~StandardOutput() { out_->flush(); }

void StandardOutput::commit() {
  out_->flush();
  int err = buf_->error();
  if (err == 0 && out_->bad()) err = EIO;
  if (err != 0) throw OutputError("standard output: " + error_reason(err));
}

namespace {
io_detail::FdBuffer* checked_cout = nullptr;  // never destroyed: std::cout is flushed at exit
}

void reserve_standard_descriptors() noexcept {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    // the opposite direction: reading a closed stdin or writing a closed stdout still fails (EBADF)
    const int got = ::open("/dev/null", fd == 0 ? O_WRONLY : O_RDONLY);
    if (got >= 0 && got != fd) {
      ::dup2(got, fd);
      ::close(got);
    }
  }
}

void use_checked_standard_output() {
  reserve_standard_descriptors();
  if (checked_cout) return;
  std::cout.flush();
  checked_cout = new io_detail::FdBuffer(STDOUT_FILENO, false);
  std::cout.rdbuf(checked_cout);
}

void check_standard_output() {
  std::cout.flush();
  if (checked_cout && checked_cout->error() != 0)
    throw OutputError("standard output: " + error_reason(checked_cout->error()));
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || std::cout.bad();
  if (failed) throw OutputError("standard output: " + (errno ? error_reason(errno) : std::string("write error")));
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  AtomicFile f(path);
  f.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  f.commit();
}

bool overwrite_in_place(const fs::path& path, const std::string& content) noexcept {
  int fd = -1;
  try {
    fd = open_regular_file(path, O_WRONLY | O_TRUNC, "status file");
  } catch (const std::exception&) {
    return false;
  }
  io_detail::FdBuffer buf(fd, true);
  buf.sputn(content.data(), static_cast<std::streamsize>(content.size()));
  return buf.close() == 0;
}

size_t remove_stale_temporaries(const fs::path& dir) {
  size_t removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const size_t tmp = name.rfind(".tmp.");
    if (name.size() < 2 || name[0] != '.' || tmp == std::string::npos || tmp == 0) continue;
    const std::string_view tail = std::string_view(name).substr(tmp + 5);
    const size_t dot = tail.find('.');
    if (dot == std::string_view::npos || !all_digits(tail.substr(0, dot)) || !all_digits(tail.substr(dot + 1))) continue;
    if (tail.size() - dot > 12 || dot > 9) continue;  // not a PID and counter of ours
    std::error_code type_ec;
    if (!e.is_regular_file(type_ec)) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(std::string(tail.substr(0, dot))));
    if (pid == ::getpid()) {
      std::lock_guard<std::mutex> g(live_lock);
      if (live_temporaries().count(e.path().string())) continue;
    } else if (pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM)) {
      continue;  // that process still runs: its temporary is live
    }
    std::error_code rm;
    if (fs::remove(e.path(), rm)) ++removed;
  }
  return removed;
}

int open_regular_file(const fs::path& path, int flags, const std::string& what, mode_t mode, bool follow_links) {
  const std::string name = what + " '" + path.string() + "'";
  const auto refuse = [&](mode_t m) {
    const std::string kind = S_ISLNK(m)    ? "a symbolic link"
                             : S_ISFIFO(m) ? "a FIFO"
                             : S_ISCHR(m)  ? "a character device"
                                           : kind_name(m);
    throw InputError(name + " is " + kind + ", not a regular file; cipg " +
                     (S_ISLNK(m) ? "follows no link there" : "reads and writes only regular files there") +
                     " (remove it or choose another path)");
  };
  struct stat st {};
  if ((follow_links ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) == 0 && !S_ISREG(st.st_mode))
    refuse(st.st_mode);
  int fd = ::open(path.c_str(), flags | (follow_links ? 0 : O_NOFOLLOW) | O_NONBLOCK | O_NOCTTY | O_CLOEXEC, mode);
  if (fd < 0) {
    const int e = errno;
    if (e == ELOOP || e == ENXIO) {  // replaced by a link, or a FIFO without reader, since the lstat
      if ((follow_links ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) == 0 && !S_ISREG(st.st_mode))
        refuse(st.st_mode);
    }
    if (e == ENOENT || e == EACCES || e == EPERM || e == EROFS || e == ENOTDIR || e == EISDIR || e == ELOOP)
      throw InputError(name + " cannot be opened: " + error_reason(e));
    throw OutputError(name + " cannot be opened: " + error_reason(e));
  }
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const mode_t m = st.st_mode;
    ::close(fd);
    refuse(m);
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  if (fd <= 2) {  // a standard stream was closed: keep it free, so it cannot alias this file
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
    const int e = errno;
    ::close(fd);
    if (moved < 0) throw OutputError(name + " cannot be opened: " + error_reason(e));
    fd = moved;
  }
  return fd;
}

std::string read_bounded(const fs::path& path, const std::string& what, std::uintmax_t max_bytes, bool regular_only) {
  const std::string name = what + " '" + path.string() + "'";
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(name + " is a folder; expected a file");
  int fd = -1;
  if (regular_only) {
    fd = open_regular_file(path, O_RDONLY, what, 0, /*follow_links=*/true);
  } else {
    fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC);  // a FIFO waits for its writer, as cat does
    if (fd < 0) {
      const int e = errno;
      const std::string reason = name + " cannot be read: " + error_reason(e);
      if (e == ENOENT || e == EACCES || e == EPERM || e == ENOTDIR || e == ELOOP || e == ENXIO) throw InputError(reason);
      throw OutputError(reason);
    }
  }
  std::string text;
  std::vector<char> buffer(size_t{1} << 16);
  int error = 0;
  for (;;) {
    const size_t want = static_cast<size_t>(std::min<std::uintmax_t>(buffer.size(), max_bytes + 1 - text.size()));
    const ssize_t n = ::read(fd, buffer.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    if (n == 0) break;
    text.append(buffer.data(), static_cast<size_t>(n));
    if (text.size() > max_bytes) break;
  }
  ::close(fd);
  if (error != 0) throw OutputError(name + " cannot be read: " + error_reason(error));
  if (text.size() > max_bytes) {
    const std::uintmax_t mib = max_bytes >> 20;
    throw InputError(name + " is larger than " +
                     (mib << 20 == max_bytes ? std::to_string(mib) + " MiB" : std::to_string(max_bytes) + " bytes") +
                     ", the limit for a " + what + "; it cannot be one cipg wrote");
  }
  return text;
}

std::string read_file(const fs::path& path, const std::string& what, std::uintmax_t max_bytes) {
  return read_bounded(path, what, max_bytes, true);
}

void ensure_writable_directory(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(what + " '" + dir.string() + "' exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(what + " '" + dir.string() + "' cannot be created: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(what + " '" + dir.string() + "' is not writable");
}

bool folder_is_empty(const fs::path& dir, std::initializer_list<std::string_view> ignored) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    // an ignored name counts only as the regular file cipg writes there: a link or FIFO named
    // .lock is not cipg's, so the folder is not empty
    std::error_code type_ec;
    if (std::find(ignored.begin(), ignored.end(), e.path().filename().string()) == ignored.end() ||
        e.symlink_status(type_ec).type() != fs::file_type::regular)
      return false;
  }
  return true;
}

}  // namespace cipg
