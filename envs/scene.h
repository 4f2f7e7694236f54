#pragma once
// What an environment wants drawn, in its own world coordinates (metres or model units), as a
// flat list of 2-D primitives painted in order. It knows nothing of GL: render/ turns a Scene
// into pixels, and any other consumer (a test, an SVG writer) may read it too.

#include <string>
#include <vector>

namespace cipg {

/// A point or vector in world coordinates.
struct Vec2 {
  double x = 0;
  double y = 0;
};

/// RGBA colour, components in [0, 1].
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
};

/// One drawing primitive. Which fields matter depends on `kind`:
///   kRect:     points[0] centre, half_size, angle (rad, counter-clockwise), filled
///   kCircle:   points[0] centre, radius, filled
///   kPolyline: points (open, or closed if `closed`), stroked with line `width`
///   kPolygon:  points of a simple polygon, filled
///   kArrow:    points[0] tail, points[1] head, shaft `width`, filled
///   kText:     points[0] baseline anchor, text, capital `height`, horizontal `align`
struct Primitive {
  enum class Kind { kRect, kCircle, kPolyline, kPolygon, kArrow, kText };
  Kind kind = Kind::kRect;
  std::vector<Vec2> points;
  Vec2 half_size;
  double angle = 0;
  double radius = 0;
  double width = 0;
  double height = 0;
  bool closed = false;
  double align = 0;  ///< kText: anchor at the text's left edge (0), centre (0.5) or right edge (1)
  std::string text;
  Color color;
};

/// An ordered list of primitives plus the world rectangle that should fill the frame.
struct Scene {
  Vec2 view_min{-1, -1};  ///< lower-left corner of the visible world rectangle
  Vec2 view_max{1, 1};    ///< upper-right corner of the visible world rectangle
  Color background{1, 1, 1, 1};
  std::vector<Primitive> primitives;

  /// Removes every primitive; keeps the view.
  void clear() { primitives.clear(); }
  /// Appends a filled rectangle.
  void rect(Vec2 center, Vec2 half_size, double angle, Color fill);
  /// Appends a filled disc.
  void circle(Vec2 center, double radius, Color fill);
  /// Appends a stroked polyline.
  void polyline(std::vector<Vec2> points, double width, Color stroke, bool closed = false);
  /// Appends a filled polygon.
  void polygon(std::vector<Vec2> points, Color fill);
  /// Appends an arrow from `tail` to `head`.
  void arrow(Vec2 tail, Vec2 head, double width, Color fill);
  /// Appends a text label; `align` places the anchor at its left edge (0), centre (0.5) or right edge (1).
  void label(Vec2 anchor, std::string text, double height, Color fill, double align = 0);
};

}  // namespace cipg
