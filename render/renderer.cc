#include "render/renderer.h"

// All GL entry points come from libOSMesa itself (it exports the whole GL API); libGL must not be
// linked as well, or glGetString returns NULL. GL_GLEXT_PROTOTYPES declares the 3.x functions.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>  // includes GL/gl.h, which glext.h needs first
// (kept apart so that include sorting cannot swap them)
#include <GL/glext.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <stdexcept>

#include "core/error.h"
#include "render/font.h"
#include "render/tessellator.h"

namespace cipg {
namespace {

// Positions arrive in pixels (x right, y down, origin top-left). Mapping pixel y straight to GL
// window y puts image row 0 in GL row 0, which glReadPixels returns first: the read-back buffer is
// then already top-down and needs no flip.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position;  // pixels
layout(location = 1) in vec4 color;
layout(location = 2) in vec2 local;     // the corner in its shape's frame, pixels
layout(location = 3) in vec3 shape;     // box half-extents (u, v), disc radius (0: a box)
uniform vec2 pixel_to_ndc;              // (2 / width, 2 / height)
out vec4 v_color;
out vec2 v_local;
flat out vec3 v_shape;
void main() {
  gl_Position = vec4(position * pixel_to_ndc - 1.0, 0.0, 1.0);
  v_color = color;
  v_local = local;
  v_shape = shape;
}
)";

// Coverage of the pixel by its shape under a one-pixel box filter (tessellator.h): per axis, the
// length of [x - 1/2, x + 1/2] inside [-h, h]; for a disc, a one-pixel ramp across its rim. A ramp
// centred on radius c integrates to pi (c^2 + 1/12), so it is centred on c = sqrt(r^2 - 1/12) to
// keep the disc's area pi r^2; discs smaller than a pixel are scaled down further. A glyph
// (radius < 0) is pixel-aligned: the interpolated atlas coordinate at the pixel centre is
// (texel + 1/2), and the texel holds FreeType's coverage.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec4 v_color;
in vec2 v_local;
flat in vec3 v_shape;
uniform sampler2D glyphs;
out vec4 frag_color;
float span(float x, float h) { return clamp(min(x + 0.5, h) - max(x - 0.5, -h), 0.0, 1.0); }
void main() {
  float coverage;
  if (v_shape.z < 0.0)
    coverage = texelFetch(glyphs, ivec2(v_local), 0).r;
  else if (v_shape.z > 0.0)
    coverage = clamp(sqrt(max(v_shape.z * v_shape.z - 1.0 / 12.0, 0.0)) + 0.5 - length(v_local), 0.0, 1.0) *
               min(1.0, 1.5707963 * v_shape.z);
  else
    coverage = span(v_local.x, v_shape.x) * span(v_local.y, v_shape.y);
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("renderer: shader does not compile: ") + log);
  }
  return s;
}

// llvmpipe allocates its per-frame bin and vertex memory (about a megabyte for a busy 640x480
// frame) and frees it after each frame. With glibc's default trim threshold (128 kB) that memory
// goes back to the kernel every frame and comes back as page faults: measured 5-6 ms instead of
// 1.5-2 ms per frame of the text-heavy chain scene. Keeping up to 32 MB of free heap avoids it.
// This is a process-wide malloc setting, applied once, by the first Renderer.
void keep_freed_heap() {
  static std::once_flag once;
  std::call_once(once, [] { mallopt(M_TRIM_THRESHOLD, 32 << 20); });
}

std::string frame_size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// Fork safety. Mesa's llvmpipe keeps one rasterizer, with its worker threads, for the whole
// process; a child forked after the parent created a context inherits that state without the
// threads, and its first frame (in a new context or an inherited one) waits for them forever.
// Nothing can restart them, so a child refuses to render, with a message, instead of hanging. The
// process that created the first context is remembered; any other process is a forked child.
std::atomic<pid_t> g_gl_process{0};

void require_unforked_gl() {
  const pid_t owner = g_gl_process.load();
  if (owner != 0 && owner != ::getpid())
    throw std::runtime_error(
        "renderer: this process was forked from process " + std::to_string(owner) +
        " after it had rendered; Mesa's llvmpipe threads do not survive fork, so a frame here would wait for them "
        "forever. Render in the parent, or start the worker with the 'spawn' or 'forkserver' method "
        "(multiprocessing, gymnasium.vector.AsyncVectorEnv(context=...)) or before the parent renders");
}

// Exiting a forked child: Mesa's own exit handler joins llvmpipe's threads, which exist in the
// parent only, and exit() crashed there (SIGSEGV in pthread_join). This handler is registered
// after Mesa's (when the first context exists) and exit handlers run in reverse order, so in a
// forked child it runs first: it flushes stdio and ends the child with its exit status, skipping
// the handlers registered before it (Mesa's, and C++ static destructors). The parent is untouched.
void end_forked_child_before_mesa(int status, void*) {
  const pid_t owner = g_gl_process.load();
  if (owner == 0 || owner == ::getpid()) return;
  std::fflush(nullptr);
  ::_exit(status);
}

// GALLIUM_DRIVER names Mesa's driver; one this OSMesa lacks made Mesa dereference a null screen
// (SIGSEGV) inside OSMesaCreateContextAttribs. Only the software drivers OSMesa has are accepted.
void require_known_gallium_driver() {
  const char* driver = std::getenv("GALLIUM_DRIVER");
  if (driver == nullptr || *driver == '\0') return;
  const std::string name = driver;
  if (name == "llvmpipe" || name == "softpipe") return;
  throw InputError("environment variable GALLIUM_DRIVER='" + name +
                   "' names no driver of this off-screen Mesa (OSMesa); valid: llvmpipe (the default), softpipe, "
                   "or unset it");
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// OSMesaMakeCurrent keeps its framebuffer records in a global list that Mesa 22 never frees (a
// bounded, one-per-format allocation). Tell LeakSanitizer, so sanitizer builds of every program
// that renders stay clean without a suppressions file.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

bool Overlay::empty() const {
  return environment.empty() && algorithm.empty() && iteration < 0 && episode < 0 && step < 0 &&
         std::isnan(episode_return) && status.empty() && returns.empty();
}

double overlay_text_height(int width, int height) {
  return std::clamp(std::round(std::min(height, width * 3 / 4) / 32.0), 7.0, 48.0);
}

namespace {

// Overlay proportions, in units of the text's cap height h.
constexpr double kPad = 0.6;        // band margins
constexpr double kPitch = 1.6;      // baseline to baseline
constexpr double kPlotLines = 3.2;  // the plot's height when there are fewer text lines
constexpr double kPlotWidth = 0.25;  // the plot's share of the frame width

int overlay_lines(const Overlay& o) {
  return int(!o.environment.empty()) + int(!o.algorithm.empty() || o.iteration >= 0) +
         int(o.episode >= 0 || o.step >= 0 || !std::isnan(o.episode_return) || !o.status.empty());
}

// The scene's view in the part of the frame below a band of `band` pixels.
ViewTransform view_below(const Scene& scene, int width, int height, int band) {
  ViewTransform t = fit_view(scene, width, height - band);
  t.top += band / t.scale;
  return t;
}

}  // namespace

OverlayLayout overlay_layout(const Overlay& o, int width, int height) {
  OverlayLayout l;
  if (o.empty()) return l;
  const double h = overlay_text_height(width, height);
  l.text_height = h;
  l.lines = overlay_lines(o);
  const double text_block = 2 * kPad * h + h + std::max(l.lines - 1, 0) * kPitch * h;
  const bool plot = !o.returns.empty();
  const double block = plot ? std::max(text_block, (2 * kPad + kPlotLines) * h) : text_block;
  // a band of at most a third of the frame: the scene keeps the rest
  l.band = std::min(static_cast<int>(std::ceil(block)), height / 3);
  if (plot) {
    const double inset = 0.5 * kPad * h;
    l.plot_max = {width - kPad * h, l.band - inset};
    l.plot_min = {l.plot_max.x - std::round(kPlotWidth * width), inset};
  }
  return l;
}

struct Renderer::Impl {
  OSMesaContext context = nullptr;
  // OSMesa wants a default framebuffer; every frame goes to the FBOs below, so 1x1 suffices.
  uint8_t default_buffer[4] = {};
  GLuint program = 0, vao = 0, vbo = 0;
  GLint pixel_to_ndc = -1;
  GLuint fbo_msaa = 0, rb_msaa = 0, fbo_resolve = 0, rb_resolve = 0;
  int samples = 1;
  size_t vbo_bytes = 0;
  Tessellator tessellator;
  std::unique_ptr<Font> font;
  GLuint atlas = 0;
  uint64_t atlas_uploaded = ~uint64_t{0};
  char lines[3][192] = {};
  char probe[192] = {};  // add_overlay(): the episode line with stand-in numbers
  char labels[1][64] = {};
  std::vector<Vec2> plot_points;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // Also runs when the Renderer constructor throws half-way, so nothing leaks.
  ~Impl() {
    if (!context) return;
    if (g_gl_process.load() != ::getpid()) return;  // a forked child's copy: Mesa would wait for the parent's threads
    if (OSMesaMakeCurrent(context, default_buffer, GL_UNSIGNED_BYTE, 1, 1)) {
      glDeleteFramebuffers(1, &fbo_msaa);
      glDeleteRenderbuffers(1, &rb_msaa);
      glDeleteFramebuffers(1, &fbo_resolve);
      glDeleteRenderbuffers(1, &rb_resolve);
      glDeleteBuffers(1, &vbo);
      glDeleteTextures(1, &atlas);
      glDeleteVertexArrays(1, &vao);
      glDeleteProgram(program);
    }
    OSMesaDestroyContext(context);
  }

  void make_current() {
    require_unforked_gl();  // an inherited renderer in a forked child would hang in its next frame
    if (OSMesaGetCurrentContext() != context && !OSMesaMakeCurrent(context, default_buffer, GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }
  void add_overlay(const Overlay& o, const OverlayLayout& layout, int width);
  void add_return_plot(std::span<const double> returns, const OverlayLayout& layout);
  void upload_atlas();
};

Renderer::Renderer(int width, int height, RendererOptions options)
    : width_(width), height_(height), impl_(std::make_unique<Impl>()) {
  require_input(width >= kMinFrameSide && width <= kMaxFrameSide && height >= kMinFrameSide && height <= kMaxFrameSide,
                "frame size " + frame_size_text(width, height) + " is invalid; width and height must be integers in [" +
                    std::to_string(kMinFrameSide) + ", " + std::to_string(kMaxFrameSide) + "]");
  require_input(options.samples == 1 || options.samples == 2 || options.samples == 4,
                "renderer samples = " + std::to_string(options.samples) + " is invalid; expected 1, 2 or 4");
  require_input(options.gl_major > 3 || (options.gl_major == 3 && options.gl_minor >= 3),
                "renderer needs OpenGL 3.3 or later; asked for " + std::to_string(options.gl_major) + "." +
                    std::to_string(options.gl_minor));
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            options.gl_major,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            options.gl_minor,
                            0};
  Impl& m = *impl_;
  keep_freed_heap();
  require_known_gallium_driver();
  require_unforked_gl();
  m.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (m.context) {
    pid_t none = 0;
    if (g_gl_process.compare_exchange_strong(none, ::getpid())) ::on_exit(end_forked_child_before_mesa, nullptr);
  }
  require_input(m.context != nullptr,
                "cannot create an off-screen OpenGL " + std::to_string(options.gl_major) + "." +
                    std::to_string(options.gl_minor) + " core context (OSMesa) for a " +
                    frame_size_text(width, height) +
                    " frame; rendering needs Mesa's libOSMesa with llvmpipe (OpenGL 3.3 to 4.5), no display or GPU");
  m.make_current();

  GLint max_samples = 1, max_side = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_side);
  require_input(width <= max_side && height <= max_side, "frame size " + frame_size_text(width, height) +
                                                             " exceeds this OpenGL's limit of " +
                                                             std::to_string(max_side) + " pixels per side");
  m.samples = std::min(options.samples, std::max(1, max_samples));
  m.tessellator = Tessellator(m.samples == 1);  // MSAA smooths edges itself: no fringes
  if (!options.stroke_font) {
    m.font = options.font.empty() ? Font::open_default() : std::make_unique<Font>(options.font);
    if (!m.font) {
      static std::once_flag warned;
      std::call_once(warned, [] {
        std::cerr << "cipg: warning: no font file for frame text (looked for $" << kFontEnvironmentVariable
                  << " and DejaVu Sans in";
        for (const char* p : default_font_paths()) std::cerr << ' ' << p;
        std::cerr << "); frames use the built-in stroke font (capitals only). Install fonts-dejavu-core or set "
                  << kFontEnvironmentVariable << " to a .ttf file\n";
      });
    }
  }
  m.tessellator.set_font(m.font.get());

  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  m.program = glCreateProgram();
  glAttachShader(m.program, vs);
  glAttachShader(m.program, fs);
  glLinkProgram(m.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(m.program, GL_LINK_STATUS, &linked);
  if (!linked) throw std::runtime_error("renderer: shader program does not link");
  m.pixel_to_ndc = glGetUniformLocation(m.program, "pixel_to_ndc");
  glUseProgram(m.program);
  glUniform1i(glGetUniformLocation(m.program, "glyphs"), 0);
  // the glyph atlas (one channel, read texel by texel); 1x1 until a font adds glyphs
  glGenTextures(1, &m.atlas);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, m.atlas);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  const uint8_t blank = 0;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, 1, 1, 0, GL_RED, GL_UNSIGNED_BYTE, &blank);

  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  static_assert(sizeof(PixelVertex) == 32, "PixelVertex: 2 floats, 4 bytes, 5 floats");
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(PixelVertex),
                        reinterpret_cast<void*>(offsetof(PixelVertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(PixelVertex),
                        reinterpret_cast<void*>(offsetof(PixelVertex, rgba)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(PixelVertex),
                        reinterpret_cast<void*>(offsetof(PixelVertex, u)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, sizeof(PixelVertex),
                        reinterpret_cast<void*>(offsetof(PixelVertex, half_u)));

  auto make_target = [&](GLuint& fbo, GLuint& rb, int samples) {
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 1)
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    else
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
    require_input(glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE,
                  "cannot create a " + frame_size_text(width, height) + " off-screen framebuffer with " +
                      std::to_string(samples) + " samples");
  };
  make_target(m.fbo_resolve, m.rb_resolve, 1);
  if (m.samples > 1) make_target(m.fbo_msaa, m.rb_msaa, m.samples);

  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  // straight alpha "over" for colour; alpha accumulates coverage (it is never read back)
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("renderer: OpenGL set-up failed");
  rgb_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
}

Renderer::~Renderer() = default;

std::string Renderer::gl_info() const {
  impl_->make_current();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

std::string Renderer::font_description() const {
  return impl_->font ? impl_->font->name() + " (" + impl_->font->path() + ")" : std::string("built-in stroke font");
}

ViewTransform Renderer::view(const Scene& scene, const Overlay& overlay) const {
  return view_below(scene, width_, height_, overlay_layout(overlay, width_, height_).band);
}

void Renderer::Impl::upload_atlas() {
  if (!font || font->atlas_version() == atlas_uploaded) return;
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, atlas);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, font->atlas_width(), font->atlas_height(), 0, GL_RED, GL_UNSIGNED_BYTE,
               font->atlas().data());
  atlas_uploaded = font->atlas_version();
}

void Renderer::Impl::add_overlay(const Overlay& o, const OverlayLayout& layout, int width) {
  constexpr Color kInk{0.1f, 0.1f, 0.13f, 1}, kMuted{0.35f, 0.37f, 0.42f, 1};
  // the band: opaque, with a hairline rule above the scene
  const double band = layout.band;
  tessellator.box({0.5 * width, 0.5 * band}, {1, 0}, 0.5 * width, 0.5 * band, {0.985f, 0.985f, 0.98f, 1});
  tessellator.box({0.5 * width, band - 0.5}, {1, 0}, 0.5 * width, 0.5, {0.78f, 0.79f, 0.82f, 1});

  const char* sep = font ? " \u00b7 " : "  ";  // a middle dot where the font has one
  int count = 0;
  auto line = [&]() -> char* { return lines[count++]; };
  constexpr size_t kLen = sizeof lines[0];
  auto append = [&](char* l, size_t& n, const char* format, auto... args) {
    if (n >= kLen) return;
    const int w = std::snprintf(l + n, kLen - n, "%s", n > 0 ? sep : "");
    n = std::min(kLen, n + static_cast<size_t>(std::max(w, 0)));
    if (n >= kLen) return;
    const int v = std::snprintf(l + n, kLen - n, format, args...);
    n = std::min(kLen, n + static_cast<size_t>(std::max(v, 0)));
  };
  if (!o.environment.empty()) std::snprintf(line(), kLen, "%s", o.environment.c_str());
  if (!o.algorithm.empty() || o.iteration >= 0) {
    char* l = line();
    size_t n = 0;
    l[0] = 0;
    if (!o.algorithm.empty()) append(l, n, "%s", o.algorithm.c_str());
    if (o.iteration >= 0) append(l, n, "iteration %d", o.iteration);
  }
  if (o.episode >= 0 || o.step >= 0 || !std::isnan(o.episode_return) || !o.status.empty()) {
    char* l = line();
    size_t n = 0;
    l[0] = 0;
    if (o.episode >= 0) append(l, n, "episode %d", o.episode);
    if (o.step >= 0) append(l, n, "step %d", o.step);
    if (!std::isnan(o.episode_return)) append(l, n, "return %.4g", o.episode_return);
    if (!o.status.empty()) append(l, n, "%s", o.status.c_str());
  }
  const double h0 = layout.text_height, pad = kPad * h0;
  const double right = layout.plot_max.x > layout.plot_min.x ? layout.plot_min.x - pad : width - pad;
  // The widest line sets the size: shrink to the room left of the plot if it must. The episode
  // line is measured as a stand-in with wide numbers and a status, so the size stays the same
  // through an episode whose step count and return grow.
  double widest = 0;
  for (int k = 0; k < count; ++k) {
    const bool episode_line = k == count - 1 && (o.episode >= 0 || o.step >= 0 || !std::isnan(o.episode_return));
    if (!episode_line) {
      widest = std::max(widest, tessellator.text_width(lines[k], h0));
      continue;
    }
    size_t n = 0;
    probe[0] = 0;
    if (o.episode >= 0) append(probe, n, "episode %d", std::max(o.episode, 10));
    if (o.step >= 0) append(probe, n, "step %d", std::max(o.step, 1000));
    if (!std::isnan(o.episode_return)) append(probe, n, "return %s", "-00.00");
    append(probe, n, "%s", o.status.size() > 10 ? o.status.c_str() : "terminated");
    widest = std::max(widest, tessellator.text_width(probe, h0));
  }
  const double h = widest > right - pad && widest > 0 ? h0 * (right - pad) / widest : h0;
  // lines centred in the band as a block
  const double block = h + (count - 1) * kPitch * h;
  const double first = 0.5 * (band - block) + h;
  for (int k = 0; k < count; ++k)
    tessellator.text(lines[k], {pad, first + k * kPitch * h}, h, k == 0 ? kInk : kMuted);
  if (!o.returns.empty()) add_return_plot(o.returns, layout);
}

void Renderer::Impl::add_return_plot(std::span<const double> returns, const OverlayLayout& layout) {
  const Vec2 lo = layout.plot_min, hi = layout.plot_max;
  if (!(hi.x - lo.x > 8) || !(hi.y - lo.y > 8)) return;  // no room
  const double h = layout.text_height;
  tessellator.box({0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y)}, {1, 0}, 0.5 * (hi.x - lo.x), 0.5 * (hi.y - lo.y),
                  {0.93f, 0.945f, 0.97f, 1});
  // value range: always including 0, so the sign of the return reads at a glance
  double ymin = 0, ymax = 0;
  for (double r : returns)
    if (std::isfinite(r)) {
      ymin = std::min(ymin, r);
      ymax = std::max(ymax, r);
    }
  // an all-zero return so far: the line at mid-height, captioned "0"
  const bool flat = ymax - ymin < 1e-12;
  if (flat) {
    ymin -= 1;
    ymax += 1;
  }
  const double label_h = std::max(0.72 * h, kMinTextHeight);
  const double inset = 0.35 * h;
  // the curve's area: below the caption line, inside the inset
  const double x0 = lo.x + inset, x1 = hi.x - inset;
  const double y0 = lo.y + inset + 1.5 * label_h, y1 = hi.y - inset;
  if (!(y1 - y0 > 2)) return;
  auto px = [&](size_t k, double r) {
    const double u = returns.size() > 1 ? static_cast<double>(k) / static_cast<double>(returns.size() - 1) : 1.0;
    return Vec2{x0 + u * (x1 - x0), y1 - (r - ymin) / (ymax - ymin) * (y1 - y0)};
  };
  if (!flat && ymin < 0 && ymax > 0) {  // the zero line
    const double yz = px(0, 0).y;
    tessellator.box({0.5 * (x0 + x1), yz}, {1, 0}, 0.5 * (x1 - x0), 0.5, {0.62f, 0.64f, 0.7f, 1});
  }
  // at most about two points per pixel column
  const size_t n = returns.size();
  const size_t columns = static_cast<size_t>(std::max(1.0, 2 * (x1 - x0)));
  const size_t stride = std::max<size_t>(1, (n + columns - 1) / columns);
  plot_points.clear();
  for (size_t k = 0; k < n; k += stride)
    if (std::isfinite(returns[k])) plot_points.push_back(px(k, returns[k]));
  if ((n - 1) % stride != 0 && std::isfinite(returns[n - 1])) plot_points.push_back(px(n - 1, returns[n - 1]));
  // before the first step: a level line across the plot, so the first frame already shows the
  // curve's colours (a GIF's palette is built from its first frame)
  if (n == 1 && plot_points.size() == 1) plot_points.insert(plot_points.begin(), Vec2{x0, plot_points[0].y});
  constexpr Color kCurve{0.13f, 0.36f, 0.72f, 1};
  if (plot_points.size() >= 2) tessellator.stroke(plot_points, std::max(1.5, h / 6), false, kCurve);
  if (!plot_points.empty()) tessellator.disc(plot_points.back(), std::max(1.5, h / 4.5), kCurve);
  // caption, and the range at the right
  constexpr Color kLabel{0.3f, 0.32f, 0.38f, 1};
  tessellator.text("return", {lo.x + inset, lo.y + inset + label_h}, label_h, kLabel);
  if (flat)
    std::snprintf(labels[0], sizeof labels[0], "0");
  else
    std::snprintf(labels[0], sizeof labels[0], "%.4g to %.4g", ymin, ymax);
  const double range_w = tessellator.text_width(labels[0], label_h);
  if (lo.x + inset + tessellator.text_width("return", label_h) + label_h + range_w < x1)
    tessellator.text(labels[0], {x1 - range_w, lo.y + inset + label_h}, label_h, kLabel);
}

void Renderer::draw(const Scene& scene, const Overlay& overlay, std::span<uint8_t> rgb) {
  const size_t bytes = static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3;
  if (rgb.size() != bytes)
    throw std::invalid_argument("Renderer::draw: output buffer has " + std::to_string(rgb.size()) + " bytes; a " +
                                frame_size_text(width_, height_) + " RGB frame needs " + std::to_string(bytes));
  Impl& m = *impl_;
  m.make_current();
  m.tessellator.clear();
  const OverlayLayout layout = overlay_layout(overlay, width_, height_);
  m.tessellator.add_scene(scene, view_below(scene, width_, height_, layout.band));
  if (layout.band > 0) m.add_overlay(overlay, layout, width_);
  m.upload_atlas();
  const auto& vertices = m.tessellator.vertices();

  glBindFramebuffer(GL_FRAMEBUFFER, m.samples > 1 ? m.fbo_msaa : m.fbo_resolve);
  glViewport(0, 0, width_, height_);
  const Color& bg = scene.background;
  glClearColor(bg.r, bg.g, bg.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!vertices.empty()) {
    glUseProgram(m.program);
    glUniform2f(m.pixel_to_ndc, 2.0f / static_cast<float>(width_), 2.0f / static_cast<float>(height_));
    glBindVertexArray(m.vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
    const size_t need = vertices.size() * sizeof(PixelVertex);
    if (need > m.vbo_bytes) {
      m.vbo_bytes = std::max(need, 2 * m.vbo_bytes);  // grow geometrically, then reuse
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vbo_bytes), nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(need), vertices.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size()));
  }
  if (m.samples > 1) {  // resolve the samples into the single-sample framebuffer
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_msaa);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo_resolve);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_resolve);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("renderer: OpenGL error " + std::to_string(e) + " while drawing");
}

std::span<const uint8_t> Renderer::draw(const Scene& scene, const Overlay& overlay) {
  draw(scene, overlay, std::span<uint8_t>(rgb_));
  return rgb_;
}

}  // namespace cipg
