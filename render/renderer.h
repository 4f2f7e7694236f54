#pragma once
// Off-screen rendering of a Scene into an RGB8 image, headless: OSMesa (Mesa's software OpenGL,
// llvmpipe), a core-profile OpenGL 3.3 context, one shader pair, a framebuffer object and
// glReadPixels. Edges are anti-aliased analytically (tessellator.h) or, optionally, by MSAA. No display, GPU or window
// is involved. The GL and OSMesa headers stay inside renderer.cc; this header exposes cipg types only.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "envs/scene.h"
#include "render/view.h"

namespace cipg {

/// What a frame shows of its run and episode, drawn in a band above the scene (the scene is fitted
/// into the rest of the frame, so the band never covers it): identity lines on the left, a plot
/// of the episode's return so far on the right. A field at its "unset" value is left out.
struct Overlay {
  std::string environment;  ///< e.g. "pendulum / bullet"; empty = no environment line
  std::string algorithm;    ///< e.g. "cipg-rrc, run 0" or "scripted actions"; empty = none
  int iteration = -1;       ///< learning iteration of the policy; < 0 = none
  int episode = -1;         ///< 1-based episode number; < 0 = none
  int step = -1;            ///< step within the episode; < 0 = none
  /// return so far; NaN = none
  double episode_return = std::numeric_limits<double>::quiet_NaN();
  std::string status;  ///< e.g. "terminated"; empty = none
  /// The return after 0, 1, ..., k steps of the episode (returns[0] = 0), plotted; empty = no plot.
  std::span<const double> returns;

  /// True when no field is set (nothing is drawn).
  bool empty() const;
};

/// Where an overlay goes in a frame, pixels.
struct OverlayLayout {
  int band = 0;              ///< height of the band above the scene; 0 = no overlay
  int lines = 0;             ///< text lines in the band
  double text_height = 0;    ///< cap height of the text before any shrinking to fit the width
  Vec2 plot_min, plot_max;   ///< the return plot's rectangle (top-left, bottom-right); empty = no plot
};

/// The layout of `overlay` in a width x height frame; it depends only on which fields are set, so
/// every frame of an episode has the same band.
OverlayLayout overlay_layout(const Overlay& overlay, int width, int height);

/// Renderer settings.
struct RendererOptions {
  /// 1: one sample per pixel with analytic edge anti-aliasing (fringes, see tessellator.h), the
  /// default: on llvmpipe a 4x MSAA resolve alone costs about 3.5 ms per 640x480 frame.
  /// 2 or 4: multisampling (fringes off), for comparison.
  int samples = 1;
  int gl_major = 3;  ///< lowest core-profile OpenGL version to ask OSMesa for (the shaders need 3.3)
  int gl_minor = 3;
  /// Font file of the frame text; "" = $CIPG_FONT if set, else DejaVu Sans from default_font_paths()
  /// (font.h), else the built-in stroke font (capitals only; a warning says so once per process).
  std::string font;
  bool stroke_font = false;  ///< true: always the built-in stroke font
};

/// Smallest and largest frame side the renderer accepts, pixels.
inline constexpr int kMinFrameSide = 16;
inline constexpr int kMaxFrameSide = 8192;

/// Draws Scenes into a width x height RGB8 image (rows top-down, 3 bytes per pixel, no padding).
/// Owns one OSMesa context; draw() makes it current on the calling thread. Not thread-safe.
/// The first Renderer raises glibc's malloc trim threshold to 32 MB for the process (renderer.cc
/// says why: it triples llvmpipe's frame rate on busy scenes).
class Renderer {
 public:
  /// Creates the context and framebuffers; throws InputError naming the size if a side is outside
  /// [kMinFrameSide, kMaxFrameSide] or the context cannot be made.
  Renderer(int width, int height, RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `scene` (and `overlay`, if not empty) into the caller's `rgb` (width*height*3 bytes).
  void draw(const Scene& scene, const Overlay& overlay, std::span<uint8_t> rgb);
  /// Renders into the renderer's own buffer and returns it (valid until the next draw).
  std::span<const uint8_t> draw(const Scene& scene, const Overlay& overlay = {});

  /// The last image drawn by the buffer-owning draw() (width*height*3 bytes, top-down rows).
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  /// Frame width, pixels.
  int width() const { return width_; }
  /// Frame height, pixels.
  int height() const { return height_; }
  /// The world-to-pixel map this renderer applies to `scene` drawn with `overlay` (below its band).
  ViewTransform view(const Scene& scene, const Overlay& overlay = {}) const;
  /// The frame text's font, e.g. "DejaVu Sans Book (/usr/share/fonts/...)" or "built-in stroke font".
  std::string font_description() const;
  /// GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile)
  /// Mesa 22.3.6".
  std::string gl_info() const;

 private:
  struct Impl;
  int width_, height_;
  std::vector<uint8_t> rgb_;
  std::unique_ptr<Impl> impl_;
};

/// Cap height (pixels) of the overlay text in a width x height frame, before shrinking to fit.
double overlay_text_height(int width, int height);

}  // namespace cipg
