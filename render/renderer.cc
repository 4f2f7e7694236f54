#include "render/renderer.h"

// All GL entry points come from libOSMesa itself (it exports the whole GL API); libGL must not be
// linked as well, or glGetString returns NULL. GL_GLEXT_PROTOTYPES declares the 3.x functions.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>  // includes GL/gl.h, which glext.h needs first
// (kept apart so that include sorting cannot swap them)
#include <GL/glext.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "core/error.h"
#include "render/stroke_font.h"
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
// keep the disc's area pi r^2; discs smaller than a pixel are scaled down further.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec4 v_color;
in vec2 v_local;
flat in vec3 v_shape;
out vec4 frag_color;
float span(float x, float h) { return clamp(min(x + 0.5, h) - max(x - 0.5, -h), 0.0, 1.0); }
void main() {
  float coverage;
  if (v_shape.z > 0.0)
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

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// OSMesaMakeCurrent keeps its framebuffer records in a global list that Mesa 22 never frees (a
// bounded, one-per-format allocation). Tell LeakSanitizer, so sanitizer builds of every program
// that renders stay clean without a suppressions file.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

bool Overlay::empty() const {
  return environment.empty() && algorithm.empty() && iteration < 0 && episode < 0 && step < 0 &&
         std::isnan(episode_return) && status.empty();
}

double overlay_text_height(int width, int height) {
  return std::clamp(std::round(std::min(height, width * 3 / 4) / 32.0), 7.0, 48.0);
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
  char lines[4][192] = {};

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // Also runs when the Renderer constructor throws half-way, so nothing leaks.
  ~Impl() {
    if (!context) return;
    if (OSMesaMakeCurrent(context, default_buffer, GL_UNSIGNED_BYTE, 1, 1)) {
      glDeleteFramebuffers(1, &fbo_msaa);
      glDeleteRenderbuffers(1, &rb_msaa);
      glDeleteFramebuffers(1, &fbo_resolve);
      glDeleteRenderbuffers(1, &rb_resolve);
      glDeleteBuffers(1, &vbo);
      glDeleteVertexArrays(1, &vao);
      glDeleteProgram(program);
    }
    OSMesaDestroyContext(context);
  }

  void make_current() {
    if (OSMesaGetCurrentContext() != context && !OSMesaMakeCurrent(context, default_buffer, GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }
  void add_overlay(const Overlay& o, int width, int height);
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
  m.context = OSMesaCreateContextAttribs(attributes, nullptr);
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

void Renderer::Impl::add_overlay(const Overlay& o, int width, int height) {
  int count = 0;
  auto line = [&]() -> char* { return lines[count++]; };
  constexpr size_t kLen = sizeof lines[0];
  if (!o.environment.empty()) std::snprintf(line(), kLen, "%s", o.environment.c_str());
  if (!o.algorithm.empty() || o.iteration >= 0) {
    char* l = line();
    int n = std::snprintf(l, kLen, "%s", o.algorithm.c_str());
    if (o.iteration >= 0)
      std::snprintf(l + n, kLen - static_cast<size_t>(n), "%sITERATION %d", n > 0 ? "  " : "", o.iteration);
  }
  if (o.episode >= 0 || o.step >= 0) {
    char* l = line();
    int n = 0;
    if (o.episode >= 0) n = std::snprintf(l, kLen, "EPISODE %d", o.episode);
    if (o.step >= 0) std::snprintf(l + n, kLen - static_cast<size_t>(n), "%sSTEP %d", n > 0 ? "  " : "", o.step);
  }
  if (!std::isnan(o.episode_return) || !o.status.empty()) {
    char* l = line();
    int n = 0;
    if (!std::isnan(o.episode_return)) n = std::snprintf(l, kLen, "RETURN %.4g", o.episode_return);
    if (!o.status.empty())
      std::snprintf(l + n, kLen - static_cast<size_t>(n), "%s%s", n > 0 ? "  " : "", o.status.c_str());
  }
  if (count == 0) return;
  // widest line at unit height; the text shrinks to fit the frame's width if it must
  double unit_w = 0;
  for (int k = 0; k < count; ++k) unit_w = std::max(unit_w, text_width(lines[k], 1.0));
  // the panel spans a margin, two paddings and the text: (unit_w + 1.8) h; keep 0.6 h to spare
  const double h = std::min(overlay_text_height(width, height), width / (unit_w + 2.4));
  const double pad = 0.6 * h, pitch = 1.7 * h;
  const double text_w = unit_w * h;
  const double x0 = pad, y0 = pad;
  const double x1 = std::min(x0 + text_w + 2 * pad, static_cast<double>(width));
  const double y1 = y0 + 2 * pad + (count - 1) * pitch + h;
  tessellator.box({0.5 * (x0 + x1), 0.5 * (y0 + y1)}, {1, 0}, 0.5 * (x1 - x0), 0.5 * (y1 - y0), {1, 1, 1, 0.78f});
  for (int k = 0; k < count; ++k)
    tessellator.text(lines[k], {x0 + pad, y0 + pad + h + k * pitch}, h, {0.1f, 0.1f, 0.13f, 1});
}

void Renderer::draw(const Scene& scene, const Overlay& overlay, std::span<uint8_t> rgb) {
  const size_t bytes = static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3;
  if (rgb.size() != bytes)
    throw std::invalid_argument("Renderer::draw: output buffer has " + std::to_string(rgb.size()) + " bytes; a " +
                                frame_size_text(width_, height_) + " RGB frame needs " + std::to_string(bytes));
  Impl& m = *impl_;
  m.make_current();
  m.tessellator.clear();
  m.tessellator.add_scene(scene, fit_view(scene, width_, height_));
  if (!overlay.empty()) m.add_overlay(overlay, width_, height_);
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
