#pragma once
// Video files from RGB8 frames over libavcodec/libavformat: H.264 in MP4 (libx264, yuv420p) or an
// animated GIF (one 255-colour palette per video), chosen by the file extension. The output path
// follows cipg's write rule (core/io.h, AtomicPath): the file is written under a temporary name
// beside the target (a symbolic link's target: the link stays) and renamed on finish(), so a failed
// or interrupted video leaves no truncated file; a character device or FIFO is written through (an
// MP4 then is fragmented, as it cannot be sought back into); anything else is refused. A write error
// of the system (a full disk) is an OutputError naming the path and the reason. FFmpeg headers stay
// inside video.cc.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace cipg {

/// Container and codec of a video file.
enum class VideoFormat {
  kMp4H264,  ///< .mp4: H.264 (libx264), yuv420p, BT.709 limited range
  kGif,      ///< .gif: animated GIF, palette from the first frame, looping
};

/// The format of `path` from its extension (.mp4, .gif, any case); throws InputError naming the
/// path and the valid extensions otherwise.
VideoFormat video_format_for(const std::filesystem::path& path);

/// Encoder settings (the defaults are the measured speed/quality choice of docs/rendering.md).
struct VideoOptions {
  int fps = 30;                      ///< frames per second, 1-240 (GIF: 1-50, delays are in 1/100 s)
  int crf = 20;                      ///< H.264 constant rate factor, 0 (lossless) to 51; lower is better
  std::string preset = "ultrafast";  ///< x264 speed preset (ultrafast ... veryslow)
  std::string tune = "";             ///< x264 tune ("animation", "stillimage", ...); empty = none
  int threads = 0;                   ///< encoder threads; 0 = the encoder's choice
};

/// Writes width x height RGB8 frames (rows top-down) into a video file.
class VideoWriter {
 public:
  /// Opens the encoder and a temporary file beside `path`; throws InputError for an unknown
  /// extension, a path the write rule refuses, a missing or unwritable folder, a size the codec cannot take (H.264 needs even
  /// sides) or options out of range.
  VideoWriter(std::filesystem::path path, int width, int height, const VideoOptions& options = {});
  /// Removes the temporary file unless finish() succeeded.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Encodes one frame of width*height*3 bytes; allocates nothing per frame on our side.
  void write(std::span<const uint8_t> rgb);
  /// Flushes the encoder, writes the trailer and renames the file into place; throws on failure.
  void finish();

  /// Frames written so far.
  int frames() const;
  /// The format chosen from the extension.
  VideoFormat format() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cipg
