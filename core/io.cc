#include "core/io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <sstream>

#include "core/error.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> temp_counter{0};
}

AtomicFile::AtomicFile(fs::path path) : path_(std::move(path)) {
  const fs::path dir = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError("output '" + path_.string() + "': folder '" + dir.string() + "' does not exist");
  temp_ = dir / ("." + path_.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                 std::to_string(temp_counter++));
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError("output '" + path_.string() + "': cannot write in folder '" + dir.string() + "'");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || out_.fail()) throw std::runtime_error("write failed: " + path_.string());
  fs::rename(temp_, path_);
  committed_ = true;
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

std::string read_file(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " '" + path.string() + "' cannot be read (missing or not permitted)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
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
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (std::find(ignored.begin(), ignored.end(), e.path().filename().string()) == ignored.end()) return false;
  return true;
}

}  // namespace cipg
