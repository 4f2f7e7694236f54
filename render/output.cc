#include "render/output.h"

#include <unistd.h>

#include <cctype>
#include <cstdio>

#include "core/error.h"
#include "core/io.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* kValidOutputs =
    "valid: a .mp4 file (H.264 video), a .gif file (animated GIF), a PNG pattern such as "
    "'frames/step_%05d.png', or a folder for PNG frames (e.g. 'frames/')";

void require_folder(const fs::path& file, const std::string& out) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  require_input(fs::is_directory(dir, ec), "output '" + out + "': folder '" + dir.string() + "' does not exist");
  require_input(::access(dir.c_str(), W_OK) == 0,
                "output '" + out + "': folder '" + dir.string() + "' is not writable");
}

}  // namespace

std::string FramePattern::name(int index) const {
  char number[32];
  std::snprintf(number, sizeof number, "%0*d", digits, index);
  return prefix + number + suffix;
}

FramePattern parse_frame_pattern(const std::string& pattern) {
  const std::string error = "PNG pattern '" + pattern +
                            "' is invalid; expected one frame number '%d' or '%0Nd' (N = 1-9) and the "
                            "extension .png, e.g. 'frames/step_%05d.png'";
  FramePattern p;
  std::string* part = &p.prefix;
  bool seen = false;
  p.suffix.clear();
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      *part += pattern[i];
      continue;
    }
    const std::string rest = pattern.substr(i + 1, 3);
    if (!rest.empty() && rest[0] == '%') {
      *part += '%';
      i += 1;
    } else if (!rest.empty() && rest[0] == 'd' && !seen) {
      p.digits = 1;
      seen = true;
      part = &p.suffix;
      i += 1;
    } else if (rest.size() >= 3 && rest[0] == '0' && rest[1] >= '1' && rest[1] <= '9' && rest[2] == 'd' && !seen) {
      p.digits = rest[1] - '0';
      seen = true;
      part = &p.suffix;
      i += 3;
    } else {
      throw InputError(error);
    }
  }
  const std::string suffix = lower(p.suffix);
  require_input(seen && suffix.size() >= 4 && suffix.ends_with(".png") && p.suffix.find('/') == std::string::npos,
                error);
  return p;
}

PngSequence::PngSequence(FramePattern pattern, int width, int height)
    : pattern_(std::move(pattern)), width_(width), height_(height) {
  require_input(width >= 1 && height >= 1 && width <= 8192 && height <= 8192,
                "PNG frames: size " + std::to_string(width) + "x" + std::to_string(height) + " is invalid");
  require_folder(fs::path(pattern_.name(0)), description());
}

PngSequence::~PngSequence() {
  if (finished_) return;
  std::error_code ec;
  for (const fs::path& p : written_) fs::remove(p, ec);
}

void PngSequence::write(std::span<const uint8_t> rgb) {
  fs::path path = pattern_.name(frames());
  encoder_.write(path, rgb, width_, height_);
  written_.push_back(std::move(path));
}

std::string PngSequence::description() const {
  std::string escaped;
  for (char c : pattern_.prefix) escaped += c == '%' ? std::string("%%") : std::string(1, c);
  escaped += "%0" + std::to_string(pattern_.digits) + "d";
  for (char c : pattern_.suffix) escaped += c == '%' ? std::string("%%") : std::string(1, c);
  return escaped;
}

std::unique_ptr<FrameSink> open_frame_sink(const std::string& out, int width, int height, const VideoOptions& options) {
  require_input(!out.empty(), std::string("output is empty; ") + kValidOutputs);
  require_input(out != "-", std::string("output '-': frames cannot go to standard output; ") + kValidOutputs);
  const fs::path path(out);
  if (out.find('%') != std::string::npos) return std::make_unique<PngSequence>(parse_frame_pattern(out), width, height);
  std::error_code ec;
  const bool folder = out.back() == '/' || fs::is_directory(path, ec) || !path.has_extension();
  if (folder) {
    const fs::path dir = path.has_filename() ? path : path.parent_path();
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    require_input(fs::is_directory(parent, ec),
                  "output folder '" + out + "': its parent folder '" + parent.string() + "' does not exist");
    ensure_writable_directory(dir, "output folder");
    FramePattern p;
    p.prefix = (dir / "frame_").string();
    return std::make_unique<PngSequence>(p, width, height);
  }
  const std::string ext = lower(path.extension().string());
  if (ext == ".png")
    throw InputError("output '" + out + "': a PNG output is a sequence; give a frame-number pattern such as '" +
                     (path.parent_path() / (path.stem().string() + "_%05d.png")).string() + "' or a folder");
  if (ext != ".mp4" && ext != ".gif")
    throw InputError("output '" + out + "': unknown extension '" + path.extension().string() + "'; " + kValidOutputs);
  require_folder(path, out);
  return std::make_unique<VideoSink>(path, width, height, options);
}

}  // namespace cipg
