#pragma once
// Where rendered frames go, chosen from one output argument:
//   name.mp4                  H.264 video          name.gif             animated GIF
//   dir/name_%05d.png         PNG sequence (printf-style frame number, from 0)
//   dir/ or an existing folder or a name without extension:  PNG sequence dir/frame_00000.png, ...
// Every sink either completes or leaves nothing behind: videos are renamed into place by
// finish(), and a PNG sequence destroyed before finish() removes the frames it wrote.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "render/png.h"
#include "render/video.h"

namespace cipg {

/// A destination for a stream of RGB8 frames of one size.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Writes one frame (width*height*3 bytes, rows top-down).
  virtual void write(std::span<const uint8_t> rgb) = 0;
  /// Completes the output (trailer, rename); without it the destructor discards everything.
  virtual void finish() = 0;
  /// Frames written so far.
  virtual int frames() const = 0;
  /// What was written, for messages ("out.mp4", "frames/frame_%05d.png").
  virtual std::string description() const = 0;
};

/// A PNG file name pattern: prefix, zero-padded frame number of `digits` digits, suffix.
struct FramePattern {
  std::string prefix;
  int digits = 5;
  std::string suffix = ".png";

  /// The file name of frame `index`.
  std::string name(int index) const;
};

/// Parses a pattern with exactly one "%d" or "%0Nd" (N in 1-9) and ending in ".png"; "%%" is a
/// literal '%'. Throws InputError naming the pattern and the valid form.
FramePattern parse_frame_pattern(const std::string& pattern);

/// Numbered PNG frames written atomically one by one.
class PngSequence final : public FrameSink {
 public:
  /// Frames go to `pattern`'s names; the folder must exist and be writable (InputError otherwise).
  PngSequence(FramePattern pattern, int width, int height);
  /// Removes every frame written unless finish() was called.
  ~PngSequence() override;

  void write(std::span<const uint8_t> rgb) override;
  void finish() override { finished_ = true; }
  int frames() const override { return static_cast<int>(written_.size()); }
  std::string description() const override;

 private:
  FramePattern pattern_;
  int width_, height_;
  PngEncoder encoder_{true};  // fast zlib: 2-3x the frame rate, files within +-50% (docs/rendering.md)
  std::vector<std::filesystem::path> written_;
  bool finished_ = false;
};

/// A VideoWriter as a FrameSink.
class VideoSink final : public FrameSink {
 public:
  /// See VideoWriter's constructor.
  VideoSink(const std::filesystem::path& path, int width, int height, const VideoOptions& options)
      : path_(path), writer_(path, width, height, options) {}
  void write(std::span<const uint8_t> rgb) override { writer_.write(rgb); }
  void finish() override { writer_.finish(); }
  int frames() const override { return writer_.frames(); }
  std::string description() const override { return path_.string(); }

 private:
  std::filesystem::path path_;
  VideoWriter writer_;
};

/// Opens the sink `out` names (see the file comment); throws InputError naming `out` and the valid
/// forms for an unknown extension, a missing or unwritable folder, or a bad size or rate.
std::unique_ptr<FrameSink> open_frame_sink(const std::string& out, int width, int height,
                                           const VideoOptions& options = {});

}  // namespace cipg
