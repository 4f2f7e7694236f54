#pragma once
// CPU tessellation of a Scene into coloured triangles in pixel coordinates, independent of GL, so
// the geometry (ear clipping, strokes, glyphs, edge anti-aliasing) is testable on its own. The
// renderer uploads vertices() and draws them in order as one triangle list.
//
// Anti-aliasing is analytic, in two forms:
//  - Boxes (rectangles, text strokes) and discs are one quad, half a pixel larger than the shape,
//    whose vertices carry the shape's own coordinates; the fragment shader computes the coverage
//    of a one-pixel box filter: per axis min(x + 1/2, h) - max(x - 1/2, -h) for a box of
//    half-extent h (exact for axis-aligned edges, and for bars thinner than a pixel), and
//    r + 1/2 - |p| for a disc of radius r.
//  - Other outlines (polygons, polylines, arrows) get "fringes", as in NanoVG: the outline is moved
//    half a pixel inward for the solid interior and a one-pixel strip centred on the true edge has
//    alpha falling linearly to 0, the box-filter coverage of a straight edge. Shapes thinner than
//    a pixel scale their alpha so they keep their ink.
// Either costs a few triangles, instead of the 4x fill and resolve of MSAA.
//
// Text comes from an outline font (font.h) when one is set: one pixel-aligned quad per glyph whose
// corners carry atlas texel coordinates, marked by radius < 0; the shader reads the glyph's
// coverage from the atlas texture. Without a font, text is stroked in the built-in stroke font.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "envs/scene.h"
#include "render/view.h"

namespace cipg {

/// Half-extent meaning "no edge": the box coverage is 1 on that axis.
inline constexpr float kNoEdge = 1e6f;

/// One triangle corner: pixel position (x right, y down), straight (non-premultiplied) RGBA8 and
/// the analytic-coverage shape it belongs to (see the file comment); plain triangles have none.
class Font;

struct PixelVertex {
  float x = 0, y = 0;
  std::array<uint8_t, 4> rgba{};
  float u = 0, v = 0;                        ///< this corner in the shape's frame, pixels
  float half_u = kNoEdge, half_v = kNoEdge;  ///< box half-extents along u and v, pixels
  float radius = 0;  ///< > 0: a disc of this radius around (u, v) = 0; < 0: a glyph, (u, v) = atlas texel
};

/// Triangulates the simple polygon `points` (either orientation, concave allowed, no holes) by ear
/// clipping; writes index triples into `triangles` (cleared first, n - 2 triples for n distinct
/// vertices; fewer if some are collinear). `work` is scratch space reused across calls.
void triangulate_polygon(std::span<const Vec2> points, std::vector<std::array<int, 3>>& triangles,
                         std::vector<int>& work);

/// Copies `points` into `out` without the vertices whose removal moves the path by at most
/// `tolerance` (same unit as the points): dense curves keep their shape with fewer vertices.
/// The first and last points are always kept.
void simplify_path(std::span<const Vec2> points, double tolerance, std::vector<Vec2>& out);

/// Polylines and polygons are simplified to this many pixels before tessellation: invisible
/// after anti-aliasing, and a 200-vertex hill curve drops to about 60 vertices at 640x480.
inline constexpr double kSimplifyTolerance = 0.1;

/// Scene text smaller than this cap height (pixels) is left out: it could not be read anyway.
inline constexpr double kMinTextHeight = 4.0;

/// Turns primitives into triangles; keeps its buffers between frames, so a steady stream of
/// similar scenes allocates nothing after the first.
class Tessellator {
 public:
  /// `antialias` adds the edge fringes (turn it off when the target is multisampled).
  explicit Tessellator(bool antialias = true) : antialias_(antialias) {}

  /// Draws text with `font` (not owned; nullptr = the built-in stroke font).
  void set_font(Font* font) { font_ = font; }
  /// The outline font in use, or nullptr.
  Font* font() const { return font_; }
  /// Width of the ink of `text` at cap height `height` pixels, in the font in use.
  double text_width(std::string_view text, double height) const;

  /// Drops the triangles of the previous frame (keeps capacity).
  void clear() { vertices_.clear(); }
  /// Appends every primitive of `scene`, mapped through `view`.
  void add_scene(const Scene& scene, const ViewTransform& view);
  /// Appends one primitive, mapped through `view`.
  void add_primitive(const Primitive& p, const ViewTransform& view);

  /// Appends a filled convex polygon (pixel coordinates, either orientation); `thickness` is its
  /// smallest width in pixels (alpha is scaled below one pixel).
  void convex(std::span<const Vec2> ring, double thickness, Color color);
  /// Appends a filled axis-free quadrilateral a-b-c-d (convex, pixels).
  void quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Color color);
  /// Appends a filled rectangle centred at `center` with unit direction `axis` for its u side and
  /// half-extents `half_u`, `half_v` (pixels).
  void box(Vec2 center, Vec2 axis, double half_u, double half_v, Color color);
  /// Appends a filled disc of `radius` pixels (segment count follows the radius).
  void disc(Vec2 center, double radius, Color color);
  /// Appends a polyline of `width` pixels with mitred joins (limit 2 half-widths) and butt ends.
  void stroke(std::span<const Vec2> points, double width, bool closed, Color color);
  /// Appends a filled simple polygon (pixel coordinates, concave allowed).
  void fill_polygon(std::span<const Vec2> points, Color color);
  /// Appends an arrow from `tail` to `head` with shaft `width` pixels and a triangular head.
  void arrow(Vec2 tail, Vec2 head, double width, Color color);
  /// Appends `text` with its ink's left edge and baseline at `origin` (pixels), cap height `height` px.
  void text(std::string_view text, Vec2 origin, double height, Color color);

  /// The triangles so far, three vertices each, in drawing order.
  const std::vector<PixelVertex>& vertices() const { return vertices_; }

 private:
  void triangle(Vec2 a, Vec2 b, Vec2 c, std::array<uint8_t, 4> rgba);
  void triangle(Vec2 a, std::array<uint8_t, 4> ca, Vec2 b, std::array<uint8_t, 4> cb, Vec2 c,
                std::array<uint8_t, 4> cc);
  // fills the closed ring ring_ (distinct points) with fringes; convex rings skip ear clipping
  void fill_ring(bool convex, double thickness, Color color);
  void segment(Vec2 a, Vec2 b, double width, double cap, Color color);

  void stroke_text(std::string_view text, Vec2 origin, double height, Color color);

  bool antialias_;
  Font* font_ = nullptr;
  std::vector<PixelVertex> vertices_;
  std::vector<Vec2> ring_, inner_, outer_;  // fill_ring(): outline, inset and outset
  std::vector<Vec2> points_;                // stroke(): distinct points
  std::vector<Vec2> offsets_;               // stroke(): unit miter offsets
  std::vector<Vec2> polygon_scratch_;       // add_primitive(): a primitive's points in pixels
  std::vector<Vec2> simplified_;            // add_primitive(): the same after simplify_path
  std::vector<std::array<int, 3>> triangles_;
  std::vector<int> work_;
};

/// RGBA8 of a colour (components clamped to [0, 1], rounded).
std::array<uint8_t, 4> to_rgba8(Color c);

}  // namespace cipg
