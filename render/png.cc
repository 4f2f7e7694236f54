#include "render/png.h"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/io.h"

namespace cipg {

void PngEncoder::write(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width, int height) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    throw std::invalid_argument("PngEncoder::write: " + std::to_string(rgb.size()) + " bytes are not a " +
                                std::to_string(width) + "x" + std::to_string(height) + " RGB image");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  if (fast_) image.flags |= PNG_IMAGE_FLAG_FAST;
  // the worst case (stored, uncompressed) size bounds every encoding: one allocation per size
  const size_t capacity = PNG_IMAGE_PNG_SIZE_MAX(image);
  if (buffer_.size() < capacity) buffer_.resize(capacity);
  png_alloc_size_t size = buffer_.size();
  const int ok = png_image_write_to_memory(&image, buffer_.data(), &size, 0, rgb.data(), 0, nullptr);
  if (!ok) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error("PNG encoding of '" + path.string() + "' failed: " + message);
  }
  AtomicFile file(path);
  file.stream().write(reinterpret_cast<const char*>(buffer_.data()), static_cast<std::streamsize>(size));
  file.commit();
}

void write_png(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width, int height) {
  PngEncoder().write(path, rgb, width, height);
}

Image read_png(const std::filesystem::path& path) {
  const std::string bytes = read_file(path, "PNG file");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    const std::string message = image.message;
    png_image_free(&image);
    throw InputError("PNG file '" + path.string() + "' cannot be decoded: " + message);
  }
  image.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  const png_color black{0, 0, 0};
  if (!png_image_finish_read(&image, &black, out.rgb.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw InputError("PNG file '" + path.string() + "' cannot be decoded: " + message);
  }
  return out;
}

}  // namespace cipg
