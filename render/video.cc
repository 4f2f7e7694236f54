#include "render/video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "core/error.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> temp_counter{0};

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

// GIF palette: 191 entries from the first frame's most common colours (5 bits per channel bins,
// each entry the mean colour of its bin, so flat fills are exact), 64 of a uniform 4x4x4 cube as
// a fallback for colours that appear later, and entry 255 fully transparent: the GIF encoder uses
// it to skip pixels that did not change since the previous frame.
constexpr int kBins = 1 << 15;
constexpr int kPopularEntries = 191;
constexpr int kTransparentIndex = 255;
static_assert(kPopularEntries + 64 == kTransparentIndex, "the cube fills the entries up to the transparent one");

int bin_of(const uint8_t* p) { return ((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3); }

}  // namespace

VideoFormat video_format_for(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".mp4") return VideoFormat::kMp4H264;
  if (ext == ".gif") return VideoFormat::kGif;
  throw InputError("video '" + path.string() + "': unknown extension '" + path.extension().string() +
                   "'; valid: .mp4 (H.264), .gif (animated GIF)");
}

struct VideoWriter::Impl {
  fs::path path, temp;
  VideoFormat format = VideoFormat::kMp4H264;
  int width = 0, height = 0;
  AVFormatContext* muxer = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  std::array<AVFrame*, 2> frames{};  // alternated: an encoder may keep a reference to the last one
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int64_t next_pts = 0;
  bool header_written = false, finished = false;
  // GIF quantiser
  std::array<uint32_t, 256> palette{};
  std::vector<uint8_t> lut;  // bin -> palette index
  bool palette_ready = false;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    for (AVFrame*& f : frames) av_frame_free(&f);
    avcodec_free_context(&encoder);
    if (muxer) {
      // an abandoned file still gets its trailer: some muxers (GIF) free their queued packet only
      // there; the file is deleted below anyway
      if (header_written && !finished) av_write_trailer(muxer);
      if (muxer->pb) avio_closep(&muxer->pb);
      avformat_free_context(muxer);
    }
    if (!finished && !temp.empty()) {
      std::error_code ec;
      fs::remove(temp, ec);
    }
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
      check_av(av_interleaved_write_frame(muxer, packet), "writing a packet");
    }
  }

  void build_palette(std::span<const uint8_t> rgb) {
    std::vector<uint32_t> count(kBins), sum(3 * static_cast<size_t>(kBins));
    for (size_t p = 0; p < rgb.size(); p += 3) {
      const int b = bin_of(&rgb[p]);
      ++count[b];
      for (int c = 0; c < 3; ++c) sum[3 * static_cast<size_t>(b) + c] += rgb[p + c];
    }
    std::vector<int> order(kBins);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + kPopularEntries, order.end(),
                      [&](int a, int b) { return count[a] != count[b] ? count[a] > count[b] : a < b; });
    std::vector<std::array<int, 3>> colours;
    for (int k = 0; k < kPopularEntries && count[order[k]] > 0; ++k) {
      const size_t b = static_cast<size_t>(order[k]);
      std::array<int, 3> c{};
      for (int ch = 0; ch < 3; ++ch) c[ch] = static_cast<int>((sum[3 * b + ch] + count[b] / 2) / count[b]);
      colours.push_back(c);
    }
    for (int r = 0; r < 4; ++r)
      for (int g = 0; g < 4; ++g)
        for (int b = 0; b < 4; ++b) colours.push_back({85 * r, 85 * g, 85 * b});
    palette.fill(0);  // unused entries and the transparent one: alpha 0
    for (size_t k = 0; k < colours.size(); ++k)
      palette[k] = 0xFF000000u | (static_cast<uint32_t>(colours[k][0]) << 16) |
                   (static_cast<uint32_t>(colours[k][1]) << 8) | static_cast<uint32_t>(colours[k][2]);
    lut.assign(kBins, 0);
    for (int b = 0; b < kBins; ++b) {
      const int r = ((b >> 10) & 31) * 8 + 4, g = ((b >> 5) & 31) * 8 + 4, bl = (b & 31) * 8 + 4;
      int best = 0, best_d = 1 << 30;
      for (size_t k = 0; k < colours.size(); ++k) {
        const int dr = colours[k][0] - r, dg = colours[k][1] - g, db = colours[k][2] - bl;
        const int d = dr * dr + dg * dg + db * db;
        if (d < best_d) best_d = d, best = static_cast<int>(k);
      }
      lut[static_cast<size_t>(b)] = static_cast<uint8_t>(best);
    }
    palette_ready = true;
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
  require_input(options.crf >= 0 && options.crf <= 51,
                name + ": crf " + std::to_string(options.crf) + " is invalid; expected 0 to 51");
  const fs::path dir = m.path.parent_path().empty() ? fs::path(".") : m.path.parent_path();
  std::error_code ec;
  require_input(fs::is_directory(dir, ec), "output '" + m.path.string() + "': folder '" + dir.string() + "' does not exist");
  m.temp = dir / ("." + m.path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(temp_counter++));

  // muxer named explicitly: the temporary name's extension must not choose it
  check_av(avformat_alloc_output_context2(&m.muxer, nullptr, gif ? "gif" : "mp4", m.temp.c_str()),
           "creating the muxer");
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
  if (!gif) {
    m.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                           nullptr, nullptr);
    if (!m.sws) throw std::runtime_error("video: no RGB to yuv420p conversion");
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    // source full range (1), destination limited range (0); brightness, contrast, saturation neutral
    sws_setColorspaceDetails(m.sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
  }

  const int io = avio_open(&m.muxer->pb, m.temp.c_str(), AVIO_FLAG_WRITE);
  if (io < 0)
    throw InputError("output '" + m.path.string() + "': cannot write in folder '" + dir.string() +
                     "': " + av_error_text(io));
  AVDictionary* mux_options = nullptr;
  if (!gif) av_dict_set(&mux_options, "movflags", "+faststart", 0);  // index first: plays while loading
  const int header = avformat_write_header(m.muxer, &mux_options);
  av_dict_free(&mux_options);
  check_av(header, "writing the file header");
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
    const uint8_t* src[1] = {rgb.data()};
    const int src_stride[1] = {3 * m.width};
    sws_scale(m.sws, src, src_stride, 0, m.height, f->data, f->linesize);
  } else {
    if (!m.palette_ready) m.build_palette(rgb);
    for (int y = 0; y < m.height; ++y) {
      const uint8_t* row = rgb.data() + static_cast<size_t>(y) * 3 * static_cast<size_t>(m.width);
      uint8_t* out = f->data[0] + static_cast<ptrdiff_t>(y) * f->linesize[0];
      for (int x = 0; x < m.width; ++x) out[x] = m.lut[static_cast<size_t>(bin_of(row + 3 * x))];
    }
    std::copy(m.palette.begin(), m.palette.end(), reinterpret_cast<uint32_t*>(f->data[1]));
  }
  f->pts = m.next_pts++;
  m.encode(f);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.encode(nullptr);  // drain delayed frames
  check_av(av_write_trailer(m.muxer), "writing the trailer");
  const int closed = avio_closep(&m.muxer->pb);
  check_av(closed, "closing the file");
  std::error_code ec;
  fs::rename(m.temp, m.path, ec);
  if (ec) throw std::runtime_error("video: cannot rename '" + m.temp.string() + "' to '" + m.path.string() + "': " + ec.message());
  m.finished = true;
}

int VideoWriter::frames() const { return static_cast<int>(impl_->next_pts); }
VideoFormat VideoWriter::format() const { return impl_->format; }

}  // namespace cipg
