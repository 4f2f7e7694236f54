#pragma once
// PNG frames through libpng's simplified API. Writes are atomic (temporary file + rename), so a
// failed write leaves no partial file.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace cipg {

/// An RGB8 image: rgb holds width*height*3 bytes, rows top-down, no padding.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

/// Encodes RGB8 frames to PNG, reusing one encode buffer across frames.
class PngEncoder {
 public:
  /// `fast` trades file size for speed (libpng's PNG_IMAGE_FLAG_FAST: lighter zlib effort).
  explicit PngEncoder(bool fast = false) : fast_(fast) {}
  /// Encodes `rgb` (width*height*3 bytes, top-down) and writes it to `path` atomically; throws
  /// InputError if the folder is missing or not writable, std::runtime_error if encoding fails.
  void write(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width, int height);

 private:
  bool fast_;
  std::vector<uint8_t> buffer_;
};

/// Writes one RGB8 image as a PNG file atomically (see PngEncoder::write).
void write_png(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width, int height);
/// Writes `image` as a PNG file atomically.
inline void write_png(const std::filesystem::path& path, const Image& image) {
  write_png(path, image.rgb, image.width, image.height);
}

/// Reads a PNG file of any colour type as RGB8 (alpha is dropped, composited on black); throws
/// InputError naming the file if it is missing or not a PNG.
Image read_png(const std::filesystem::path& path);

}  // namespace cipg
