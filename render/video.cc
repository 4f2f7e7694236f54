#include "render/video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <array>
#include <cctype>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/error.h"
#include "core/io.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

std::string av_error_text(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

void check_av(int code, const char* what) {
  if (code < 0) throw std::runtime_error(std::string("video: ") + what + " failed: " + av_error_text(code));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// GIF palette: 191 entries from a frame's most common colours (5 bits per channel bins, each
// entry the mean colour of its bin, so flat fills are exact), 64 of a uniform 4x4x4 cube for
// anything else, and entry 255 fully transparent: the GIF encoder uses it to skip pixels that did
// not change since the previous frame. The palette is built from the first frame and rebuilt (as
// a local palette) when a later frame shows a new flat colour, e.g. an arrow that appears after
// the first step: enough pixels of one bin (new_colour_pixels) mapped more than kPoorError away.
constexpr int kBins = 1 << 15;
constexpr int kPopularEntries = 191;
constexpr int kTransparentIndex = 255;
static_assert(kPopularEntries + 64 == kTransparentIndex, "the cube fills the entries up to the transparent one");
constexpr int kPoorError = 24;  // max channel difference, 8-bit levels
// pixels of one badly mapped bin that trigger a new palette: 1/2000 of the frame, at least 8 (long
// anti-aliased edges spread their blends over many bins and stay below it)
int new_colour_pixels(int width, int height) { return std::max(8, width * height / 2000); }
// Rebuilds are rationed: a budget of up to 4, refilled by 1/8 per frame, so a video whose colours
// keep changing spends at most an eighth of its frames on them.
constexpr double kRebuildBudget = 4, kRebuildRefill = 1.0 / 8;

int bin_of(const uint8_t* p) { return ((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3); }

// The adaptive GIF palette and its bin -> index lookup; all tables are allocated once.
class GifPalette {
 public:
  GifPalette()
      : count_(kBins),
        sum_(3 * static_cast<size_t>(kBins)),
        order_(kBins),
        lut_(kBins),
        poor_(kBins),
        poor_count_(kBins) {
    colours_.reserve(256);
    touched_.reserve(kBins);
  }

  /// Writes the palette indices of `rgb` (width x height) into `out` (row stride `stride`) and the
  /// palette into `palette`; returns true when the palette changed with this frame.
  bool quantise(std::span<const uint8_t> rgb, int width, int height, uint8_t* out, int stride, uint32_t* palette) {
    bool rebuilt = false;
    if (frames_ == 0) {
      build(rgb);
      rebuilt = true;
    }
    map(rgb, width, height, out, stride);
    budget_ = std::min(kRebuildBudget, budget_ + kRebuildRefill);
    if (!rebuilt && new_colour_seen_ && budget_ >= 1) {
      budget_ -= 1;
      build(rgb);
      map(rgb, width, height, out, stride);
      rebuilt = true;
    }
    ++frames_;
    std::copy(palette_.begin(), palette_.end(), palette);
    return rebuilt;
  }

 private:
  void map(std::span<const uint8_t> rgb, int width, int height, uint8_t* out, int stride) {
    new_colour_seen_ = false;
    const int threshold = new_colour_pixels(width, height);
    for (int y = 0; y < height; ++y) {
      const uint8_t* row = rgb.data() + static_cast<size_t>(y) * 3 * static_cast<size_t>(width);
      uint8_t* dst = out + static_cast<ptrdiff_t>(y) * stride;
      for (int x = 0; x < width; ++x) {
        const int b = bin_of(row + 3 * x);
        if (lut_[static_cast<size_t>(b)] == kUnknown) resolve(b);
        dst[x] = static_cast<uint8_t>(lut_[static_cast<size_t>(b)]);
        if (poor_[static_cast<size_t>(b)]) {
          uint16_t& c = poor_count_[static_cast<size_t>(b)];
          if (c == 0) touched_.push_back(b);
          if (c < UINT16_MAX) ++c;
          new_colour_seen_ = new_colour_seen_ || c >= threshold;
        }
      }
    }
    for (int b : touched_) poor_count_[static_cast<size_t>(b)] = 0;
    touched_.clear();
  }

  void build(std::span<const uint8_t> rgb) {
    std::fill(count_.begin(), count_.end(), 0u);
    std::fill(sum_.begin(), sum_.end(), 0u);
    for (size_t p = 0; p < rgb.size(); p += 3) {
      const size_t b = static_cast<size_t>(bin_of(&rgb[p]));
      ++count_[b];
      for (size_t c = 0; c < 3; ++c) sum_[3 * b + c] += rgb[p + c];
    }
    std::iota(order_.begin(), order_.end(), 0);
    std::partial_sort(order_.begin(), order_.begin() + kPopularEntries, order_.end(),
                      [&](int a, int b) { return count_[a] != count_[b] ? count_[a] > count_[b] : a < b; });
    colours_.clear();
    for (int k = 0; k < kPopularEntries && count_[order_[k]] > 0; ++k) {
      const size_t b = static_cast<size_t>(order_[k]);
      std::array<int, 3> c{};
      for (size_t ch = 0; ch < 3; ++ch) c[ch] = static_cast<int>((sum_[3 * b + ch] + count_[b] / 2) / count_[b]);
      colours_.push_back(c);
    }
    for (int r = 0; r < 4; ++r)
      for (int g = 0; g < 4; ++g)
        for (int b = 0; b < 4; ++b) colours_.push_back({85 * r, 85 * g, 85 * b});
    palette_.fill(0);  // unused entries and the transparent one: alpha 0
    for (size_t k = 0; k < colours_.size(); ++k)
      palette_[k] = 0xFF000000u | (static_cast<uint32_t>(colours_[k][0]) << 16) |
                    (static_cast<uint32_t>(colours_[k][1]) << 8) | static_cast<uint32_t>(colours_[k][2]);
    // nearest entries are found on first use (a frame touches a few hundred of the 32768 bins)
    std::fill(lut_.begin(), lut_.end(), kUnknown);
  }

  // Nearest palette entry of bin b's centre colour, and whether even that is a poor match.
  void resolve(int b) {
    const int r = ((b >> 10) & 31) * 8 + 4, g = ((b >> 5) & 31) * 8 + 4, bl = (b & 31) * 8 + 4;
    int best = 0, best_d = 1 << 30;
    for (size_t k = 0; k < colours_.size(); ++k) {
      const int dr = colours_[k][0] - r, dg = colours_[k][1] - g, db = colours_[k][2] - bl;
      const int d = dr * dr + dg * dg + db * db;
      if (d < best_d) best_d = d, best = static_cast<int>(k);
    }
    lut_[static_cast<size_t>(b)] = static_cast<uint16_t>(best);
    const auto& c = colours_[static_cast<size_t>(best)];
    poor_[static_cast<size_t>(b)] =
        std::max({std::abs(c[0] - r), std::abs(c[1] - g), std::abs(c[2] - bl)}) > kPoorError;
  }

  static constexpr uint16_t kUnknown = 0xFFFF;
  std::vector<uint32_t> count_, sum_;
  std::vector<int> order_;
  std::vector<std::array<int, 3>> colours_;
  std::array<uint32_t, 256> palette_{};
  std::vector<uint16_t> lut_;  // bin -> palette index, kUnknown until first used
  std::vector<uint8_t> poor_;
  std::vector<uint16_t> poor_count_;
  std::vector<int> touched_;
  int frames_ = 0;
  double budget_ = kRebuildBudget;
  bool new_colour_seen_ = false;
};

// RGB8 (full range) to yuv420p with the BT.709 matrix in limited range, as tagged on the stream:
//   Y' = Kr R + Kg G + Kb B (R, G, B in [0, 1]),  Kr = 0.2126, Kb = 0.0722, Kg = 1 - Kr - Kb
//   Y = 16 + 219 Y',  Cb = 128 + 224 (B - Y') / (2 (1 - Kb)),  Cr = 128 + 224 (R - Y') / (2 (1 - Kr))
// Chroma is the mean of each 2x2 block. Fixed point with 16 fractional bits, rounded. Written out
// because swscale's generic RGB24 path took 1.1-1.3 ms per 640x480 frame here, as long as x264's
// ultrafast encode itself; this takes about a quarter of that. Even width and height.
constexpr double kKr = 0.2126, kKb = 0.0722, kKg = 1 - kKr - kKb;
constexpr int fixed16(double v) { return static_cast<int>(v * 65536.0 + (v < 0 ? -0.5 : 0.5)); }
constexpr int kYr = fixed16(219.0 / 255 * kKr), kYg = fixed16(219.0 / 255 * kKg), kYb = fixed16(219.0 / 255 * kKb);
constexpr double kCbScale = 224.0 / 255 / (2 * (1 - kKb)), kCrScale = 224.0 / 255 / (2 * (1 - kKr));
constexpr int kUr = fixed16(-kCbScale * kKr), kUg = fixed16(-kCbScale * kKg), kUb = fixed16(kCbScale * (1 - kKb));
constexpr int kVr = fixed16(kCrScale * (1 - kKr)), kVg = fixed16(-kCrScale * kKg), kVb = fixed16(-kCrScale * kKb);

void rgb_to_yuv420(const uint8_t* rgb, int width, int height, uint8_t* const planes[], const int strides[]) {
  const size_t row_bytes = 3 * static_cast<size_t>(width);
  for (int y = 0; y < height; y += 2) {
    const uint8_t* r0 = rgb + static_cast<size_t>(y) * row_bytes;
    const uint8_t* r1 = r0 + row_bytes;
    uint8_t* y0 = planes[0] + static_cast<ptrdiff_t>(y) * strides[0];
    uint8_t* y1 = y0 + strides[0];
    uint8_t* u = planes[1] + static_cast<ptrdiff_t>(y / 2) * strides[1];
    uint8_t* v = planes[2] + static_cast<ptrdiff_t>(y / 2) * strides[2];
    for (int x = 0; x < width; ++x) {
      const uint8_t* a = r0 + 3 * x;
      const uint8_t* b = r1 + 3 * x;
      y0[x] = static_cast<uint8_t>(((16 << 16) + kYr * a[0] + kYg * a[1] + kYb * a[2] + (1 << 15)) >> 16);
      y1[x] = static_cast<uint8_t>(((16 << 16) + kYr * b[0] + kYg * b[1] + kYb * b[2] + (1 << 15)) >> 16);
    }
    for (int x = 0; x < width / 2; ++x) {
      const uint8_t* a = r0 + 6 * x;
      const uint8_t* b = r1 + 6 * x;
      // sums of the 2x2 block: the /4 of the mean goes into the final shift
      const int sr = a[0] + a[3] + b[0] + b[3], sg = a[1] + a[4] + b[1] + b[4], sb = a[2] + a[5] + b[2] + b[5];
      u[x] = static_cast<uint8_t>(((128 << 18) + kUr * sr + kUg * sg + kUb * sb + (1 << 17)) >> 18);
      v[x] = static_cast<uint8_t>(((128 << 18) + kVr * sr + kVg * sg + kVb * sb + (1 << 17)) >> 18);
    }
  }
}

}  // namespace

VideoFormat video_format_for(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".mp4") return VideoFormat::kMp4H264;
  if (ext == ".gif") return VideoFormat::kGif;
  throw InputError("video '" + path.string() + "': unknown extension '" + path.extension().string() +
                   "'; valid: .mp4 (H.264), .gif (animated GIF)");
}

struct VideoWriter::Impl {
  fs::path path;
  std::optional<AtomicPath> file;  // the write rule of core/io.h: a temporary beside the target, or in place
  VideoFormat format = VideoFormat::kMp4H264;
  int width = 0, height = 0;
  AVFormatContext* muxer = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  std::array<AVFrame*, 2> frames{};  // alternated: an encoder may keep a reference to the last one
  AVPacket* packet = nullptr;
  int64_t next_pts = 0;
  bool header_written = false, trailer_written = false, finished = false;
  std::unique_ptr<GifPalette> gif;  // GIF only

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    av_packet_free(&packet);
    for (AVFrame*& f : frames) av_frame_free(&f);
    avcodec_free_context(&encoder);
    if (muxer) {
      // an abandoned file still gets its trailer: some muxers (GIF) free their queued packet only
      // there; the file is deleted below anyway
      if (header_written && !trailer_written) av_write_trailer(muxer);
      if (muxer->pb) avio_closep(&muxer->pb);
      avformat_free_context(muxer);
    }
    // `file` removes its temporary unless it was committed
  }

  // A failed write of the muxer: a system error (a full disk) is an OutputError naming the video
  // and the reason ("no space left on device"), like every other output; anything else is FFmpeg's.
  void check_write(int code, const char* what) const {
    if (code < 0 && code > -4096)  // AVERROR(errno); FFmpeg's own codes are tags far below
      throw OutputError("cannot write '" + path.string() + "': " + error_reason(AVUNERROR(code)));
    check_av(code, what);
  }

  void encode(AVFrame* frame) {
    check_av(avcodec_send_frame(encoder, frame), "sending a frame to the encoder");
    while (true) {
      const int r = avcodec_receive_packet(encoder, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check_av(r, "encoding a frame");
      if (packet->duration == 0) packet->duration = 1;  // one frame, in the encoder's time base
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check_write(av_interleaved_write_frame(muxer, packet), "writing a packet");
    }
  }
};

VideoWriter::VideoWriter(fs::path path, int width, int height, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  av_log_set_level(AV_LOG_WARNING);  // keeps x264's banner and per-file statistics quiet
  Impl& m = *impl_;
  m.format = video_format_for(path);
  m.path = std::move(path);
  m.width = width;
  m.height = height;
  const std::string name = "video '" + m.path.string() + "'";
  const bool gif = m.format == VideoFormat::kGif;
  require_input(width >= 16 && height >= 16 && width <= 8192 && height <= 8192,
                name + ": frame size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is invalid; width and height must be integers in [16, 8192]");
  require_input(gif || (width % 2 == 0 && height % 2 == 0),
                name + ": H.264 (yuv420p) needs an even width and height; got " + std::to_string(width) + "x" +
                    std::to_string(height));
  const int max_fps = gif ? 50 : 240;
  require_input(options.fps >= 1 && options.fps <= max_fps,
                name + ": fps " + std::to_string(options.fps) + " is invalid; expected an integer in [1, " +
                    std::to_string(max_fps) + "]" + (gif ? " (GIF frame delays are in 1/100 s)" : ""));
  require_input(gif || (options.crf >= 0 && options.crf <= 51),
                name + ": crf " + std::to_string(options.crf) + " is invalid; expected 0 to 51");
  // the write rule (symbolic links followed, devices and FIFOs written through, others refused)
  m.file.emplace(m.path);
  // an output is a file, nothing else: FFmpeg gets it as a "file:" URL and may open no other
  // protocol, so "pipe:v.gif" or "http://host/v.gif" name files, never standard output or a socket
  const std::string write_url = "file:" + m.file->write_path().string();

  // muxer named explicitly: the temporary name's extension must not choose it
  check_av(avformat_alloc_output_context2(&m.muxer, nullptr, gif ? "gif" : "mp4", write_url.c_str()),
           "creating the muxer");
  check_av(av_opt_set(m.muxer, "protocol_whitelist", "file", 0), "restricting the muxer to files");  // its own opens (faststart)
  const AVCodec* codec = gif ? avcodec_find_encoder(AV_CODEC_ID_GIF) : avcodec_find_encoder_by_name("libx264");
  if (!codec)
    throw std::runtime_error(std::string("video: this FFmpeg has no ") + (gif ? "GIF" : "libx264") + " encoder");
  m.stream = avformat_new_stream(m.muxer, nullptr);
  m.encoder = avcodec_alloc_context3(codec);
  if (!m.stream || !m.encoder) throw std::bad_alloc();
  AVCodecContext* e = m.encoder;
  e->width = width;
  e->height = height;
  e->time_base = AVRational{1, options.fps};
  e->framerate = AVRational{options.fps, 1};
  e->sample_aspect_ratio = AVRational{1, 1};
  e->pix_fmt = gif ? AV_PIX_FMT_PAL8 : AV_PIX_FMT_YUV420P;
  e->thread_count = options.threads;
  AVDictionary* codec_options = nullptr;
  if (!gif) {
    // BT.709 matrix, limited range, tagged in the stream so players convert back the same way
    e->color_range = AVCOL_RANGE_MPEG;
    e->colorspace = AVCOL_SPC_BT709;
    e->color_primaries = AVCOL_PRI_BT709;
    e->color_trc = AVCOL_TRC_BT709;
    av_dict_set(&codec_options, "preset", options.preset.c_str(), 0);
    if (!options.tune.empty()) av_dict_set(&codec_options, "tune", options.tune.c_str(), 0);
    av_dict_set(&codec_options, "crf", std::to_string(options.crf).c_str(), 0);
  }
  if (m.muxer->oformat->flags & AVFMT_GLOBALHEADER) e->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  const int opened = avcodec_open2(e, codec, &codec_options);
  av_dict_free(&codec_options);
  if (opened < 0)
    throw InputError(name + ": the encoder rejects the settings (preset '" + options.preset + "', tune '" +
                     options.tune + "'): " + av_error_text(opened));
  check_av(avcodec_parameters_from_context(m.stream->codecpar, e), "copying codec parameters");
  m.stream->time_base = e->time_base;
  m.stream->avg_frame_rate = e->framerate;

  for (AVFrame*& f : m.frames) {
    f = av_frame_alloc();
    if (!f) throw std::bad_alloc();
    f->format = e->pix_fmt;
    f->width = width;
    f->height = height;
    check_av(av_frame_get_buffer(f, 0), "allocating a frame");
    f->color_range = e->color_range;
    f->colorspace = e->colorspace;
  }
  m.packet = av_packet_alloc();
  if (!m.packet) throw std::bad_alloc();
  if (gif) m.gif = std::make_unique<GifPalette>();

  AVDictionary* io_options = nullptr;
  av_dict_set(&io_options, "protocol_whitelist", "file", 0);
  const int io = avio_open2(&m.muxer->pb, write_url.c_str(), AVIO_FLAG_WRITE, nullptr, &io_options);
  av_dict_free(&io_options);
  if (io < 0) throw InputError("output '" + m.path.string() + "' cannot be opened for writing: " + av_error_text(io));
  AVDictionary* mux_options = nullptr;
  // index first, so it plays while loading; written in place (a FIFO, /dev/null) the file cannot be
  // sought back into, so it is a fragmented MP4 instead, which needs no seek
  if (!gif)
    av_dict_set(&mux_options, "movflags", m.file->in_place() ? "frag_keyframe+empty_moov" : "+faststart", 0);
  const int header = avformat_write_header(m.muxer, &mux_options);
  av_dict_free(&mux_options);
  m.check_write(header, "writing the file header");
  m.header_written = true;
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(std::span<const uint8_t> rgb) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoWriter::write after finish");
  const size_t bytes = static_cast<size_t>(m.width) * static_cast<size_t>(m.height) * 3;
  if (rgb.size() != bytes)
    throw std::invalid_argument("VideoWriter::write: frame has " + std::to_string(rgb.size()) + " bytes, expected " +
                                std::to_string(bytes));
  AVFrame* f = m.frames[static_cast<size_t>(m.next_pts % 2)];
  check_av(av_frame_make_writable(f), "making a frame writable");
  if (m.format == VideoFormat::kMp4H264) {
    rgb_to_yuv420(rgb.data(), m.width, m.height, f->data, f->linesize);
  } else {
    m.gif->quantise(rgb, m.width, m.height, f->data[0], f->linesize[0], reinterpret_cast<uint32_t*>(f->data[1]));
  }
  f->pts = m.next_pts++;
  m.encode(f);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.encode(nullptr);  // drain delayed frames
  m.check_write(av_write_trailer(m.muxer), "writing the trailer");
  m.trailer_written = true;
  const int closed = avio_closep(&m.muxer->pb);
  m.check_write(closed, "closing the file");
  m.file->commit();
  m.finished = true;
}

int VideoWriter::frames() const { return static_cast<int>(impl_->next_pts); }
VideoFormat VideoWriter::format() const { return impl_->format; }

}  // namespace cipg
