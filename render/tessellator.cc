#include "render/tessellator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "render/font.h"
#include "render/stroke_font.h"

namespace cipg {
namespace {

Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2 a) { return std::hypot(a.x, a.y); }
// Twice the signed area of triangle abc (positive when a -> b -> c turns toward +cross).
double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

// Unit left normal of the direction a -> b, or (0, 0) for coincident points.
Vec2 left_normal(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len = norm(d);
  if (len == 0) return {0, 0};
  return {-d.y / len, d.x / len};
}

// p inside or on the boundary of triangle abc, given the triangle's orientation sign.
bool in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double sign) {
  return sign * orient(a, b, p) >= 0 && sign * orient(b, c, p) >= 0 && sign * orient(c, a, p) >= 0;
}

bool same_point(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

void require_points(const Primitive& p, size_t count, const char* kind) {
  if (p.points.size() < count)
    throw std::invalid_argument(std::string("scene primitive ") + kind + " needs at least " + std::to_string(count) +
                                " points, has " + std::to_string(p.points.size()));
}

}  // namespace

std::array<uint8_t, 4> to_rgba8(Color c) {
  auto q = [](float v) {
    const float clamped = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
    return static_cast<uint8_t>(std::lround(clamped * 255.0f));
  };
  return {q(c.r), q(c.g), q(c.b), q(c.a)};
}

void triangulate_polygon(std::span<const Vec2> points, std::vector<std::array<int, 3>>& triangles,
                         std::vector<int>& work) {
  triangles.clear();
  int n = static_cast<int>(points.size());
  while (n > 1 && same_point(points[0], points[n - 1])) --n;  // an explicitly closed ring
  if (n < 3) return;
  // Doubly linked ring of the vertices still to be clipped: next = work[0, n), prev = work[n, 2n).
  work.resize(2 * static_cast<size_t>(n));
  int* next = work.data();
  int* prev = work.data() + n;
  double area2 = 0, extent = 0;
  for (int i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
    area2 += cross(points[i], points[next[i]]);
    extent = std::max({extent, std::fabs(points[i].x - points[0].x), std::fabs(points[i].y - points[0].y)});
  }
  if (area2 == 0 || !std::isfinite(area2)) return;
  const double sign = area2 > 0 ? 1.0 : -1.0;
  // Turns smaller than this (twice a triangle area, squared length units) count as collinear.
  const double flat = 1e-12 * extent * extent;

  int remaining = n, i = 0, since_progress = 0;
  while (remaining > 3) {
    const int a = prev[i], c = next[i];
    const double turn = sign * orient(points[a], points[i], points[c]);
    bool clip = false, emit = false;
    if (std::fabs(turn) <= flat) {
      clip = true;  // collinear or repeated vertex: drop it, the outline is unchanged
    } else if (turn > 0) {
      // a convex corner is an ear when no other remaining vertex lies in the triangle (a, i, c);
      // only reflex vertices can, but testing all is simpler and cheap at scene sizes
      emit = true;
      for (int v = next[c]; v != a; v = next[v]) {
        const Vec2 p = points[v];
        if (same_point(p, points[a]) || same_point(p, points[i]) || same_point(p, points[c])) continue;
        if (in_triangle(p, points[a], points[i], points[c], sign)) {
          emit = false;
          break;
        }
      }
      clip = emit;
    }
    if (clip) {
      if (emit) triangles.push_back({a, i, c});
      next[a] = c;
      prev[c] = a;
      --remaining;
      i = a;  // the neighbours' corners changed: look at them first
      since_progress = 0;
      continue;
    }
    i = next[i];
    if (++since_progress > remaining) {
      // No ear in a full turn: the outline self-intersects or is numerically degenerate. A fan
      // over the rest keeps the output finite and covers the region approximately.
      for (int v = next[i]; next[v] != i; v = next[v]) triangles.push_back({i, v, next[v]});
      return;
    }
  }
  if (std::fabs(orient(points[prev[i]], points[i], points[next[i]])) > flat) triangles.push_back({prev[i], i, next[i]});
}

namespace {
// Distance from p to the segment a-b.
double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * d));
}
}  // namespace

void simplify_path(std::span<const Vec2> points, double tolerance, std::vector<Vec2>& out) {
  out.clear();
  const size_t n = points.size();
  if (n <= 2) {
    out.assign(points.begin(), points.end());
    return;
  }
  // Greedy: extend the chord from the last kept vertex while every skipped vertex stays within
  // `tolerance` of it; a chord spans at most 64 vertices, so the cost stays linear.
  constexpr size_t kMaxSpan = 64;
  size_t anchor = 0;
  out.push_back(points[0]);
  size_t end = 1;
  while (end + 1 < n) {
    const size_t next = end + 1;
    bool fits = next - anchor <= kMaxSpan;
    for (size_t k = anchor + 1; fits && k < next; ++k)
      fits = segment_distance(points[k], points[anchor], points[next]) <= tolerance;
    if (!fits) {
      out.push_back(points[end]);
      anchor = end;
    }
    end = next;
  }
  out.push_back(points[n - 1]);
}

void Tessellator::triangle(Vec2 a, Vec2 b, Vec2 c, std::array<uint8_t, 4> rgba) {
  vertices_.push_back({static_cast<float>(a.x), static_cast<float>(a.y), rgba, 0, 0, kNoEdge, kNoEdge, 0});
  vertices_.push_back({static_cast<float>(b.x), static_cast<float>(b.y), rgba, 0, 0, kNoEdge, kNoEdge, 0});
  vertices_.push_back({static_cast<float>(c.x), static_cast<float>(c.y), rgba, 0, 0, kNoEdge, kNoEdge, 0});
}

void Tessellator::triangle(Vec2 a, std::array<uint8_t, 4> ca, Vec2 b, std::array<uint8_t, 4> cb, Vec2 c,
                           std::array<uint8_t, 4> cc) {
  vertices_.push_back({static_cast<float>(a.x), static_cast<float>(a.y), ca, 0, 0, kNoEdge, kNoEdge, 0});
  vertices_.push_back({static_cast<float>(b.x), static_cast<float>(b.y), cb, 0, 0, kNoEdge, kNoEdge, 0});
  vertices_.push_back({static_cast<float>(c.x), static_cast<float>(c.y), cc, 0, 0, kNoEdge, kNoEdge, 0});
}

namespace {

constexpr double kMiterLimit = 3.0;  // longest miter of a fill outline, in offset distances
constexpr double kStrokeMiterLimit = 2.0;

// Opacity that keeps the integrated coverage of a shape `thickness` px across (< 1) whose fringe
// ramps fall from the centre to thickness/2 + 1/2 on either side: a (t/2 + 1/2) = t.
double thin_alpha(double thickness) { return thickness >= 1 ? 1.0 : 2 * thickness / (thickness + 1); }

std::array<uint8_t, 4> with_alpha(std::array<uint8_t, 4> c, double scale) {
  c[3] = static_cast<uint8_t>(std::lround(c[3] * std::clamp(scale, 0.0, 1.0)));
  return c;
}

}  // namespace

void Tessellator::fill_ring(bool is_convex, double thickness, Color color) {
  const int n = static_cast<int>(ring_.size());
  if (n < 3) return;
  double area2 = 0;
  for (int i = 0; i < n; ++i) area2 += cross(ring_[i], ring_[(i + 1) % n]);
  if (area2 == 0 || !std::isfinite(area2)) return;
  const auto rgba = to_rgba8(color);
  auto emit_interior = [&](const std::vector<Vec2>& ring, std::array<uint8_t, 4> c) {
    if (is_convex) {
      for (int i = 1; i + 1 < n; ++i) triangle(ring[0], ring[i], ring[i + 1], c);
    } else {
      triangulate_polygon(ring, triangles_, work_);
      for (const auto& t : triangles_) triangle(ring[t[0]], ring[t[1]], ring[t[2]], c);
    }
  };
  if (!antialias_) {
    emit_interior(ring_, rgba);
    return;
  }
  // Outward miter directions, scaled so that moving a vertex by d * m moves both of its edges by d.
  // With positive area (counter-clockwise in the ring's own axes) the interior is left of each
  // edge, so the outward normal of edge e is (e.y, -e.x) / |e|; negative area flips it.
  const double sign = area2 > 0 ? 1.0 : -1.0;
  auto outward = [&](Vec2 a, Vec2 b) {
    const Vec2 l = left_normal(a, b);
    return Vec2{-sign * l.x, -sign * l.y};
  };
  const double inset = thickness >= 1 ? 0.5 : 0.5 * std::max(thickness, 0.0), outset = 0.5;
  inner_.resize(ring_.size());
  outer_.resize(ring_.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 p = ring_[i];
    const Vec2 na = outward(ring_[(i + n - 1) % n], p), nb = outward(p, ring_[(i + 1) % n]);
    const Vec2 sum = na + nb;
    const double len = norm(sum);
    Vec2 m = na;
    if (len > 1e-9) {
      m = (1 / len) * sum;
      m = std::min(1 / std::max(dot(m, na), 1e-9), kMiterLimit) * m;
    }
    inner_[i] = p - inset * m;
    outer_[i] = p + outset * m;
  }
  const auto solid = with_alpha(rgba, thin_alpha(thickness)), clear = with_alpha(rgba, 0);
  emit_interior(inner_, solid);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    triangle(inner_[i], solid, inner_[j], solid, outer_[j], clear);
    triangle(inner_[i], solid, outer_[j], clear, outer_[i], clear);
  }
}

void Tessellator::convex(std::span<const Vec2> ring, double thickness, Color color) {
  ring_.clear();
  for (const Vec2& p : ring)
    if (ring_.empty() || !same_point(ring_.back(), p)) ring_.push_back(p);
  while (ring_.size() > 1 && same_point(ring_.front(), ring_.back())) ring_.pop_back();
  fill_ring(true, thickness, color);
}

void Tessellator::quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Color color) {
  const Vec2 ring[4] = {a, b, c, d};
  convex(ring, std::min(norm(b - a), norm(c - b)), color);
}

void Tessellator::box(Vec2 center, Vec2 axis, double half_u, double half_v, Color color) {
  if (!(half_u > 0) || !(half_v > 0)) return;
  const double len = norm(axis);
  const Vec2 a = len > 0 ? (1 / len) * axis : Vec2{1, 0};
  const Vec2 b{-a.y, a.x};
  const auto rgba = to_rgba8(color);
  // With analytic coverage the quad reaches half a pixel past the edges, where coverage ends.
  const double grow = antialias_ ? 0.5 : 0.0;
  const double eu = half_u + grow, ev = half_v + grow;
  const float hu = antialias_ ? static_cast<float>(half_u) : kNoEdge;
  const float hv = antialias_ ? static_cast<float>(half_v) : kNoEdge;
  auto corner = [&](double su, double sv) {
    const Vec2 p = center + (su * eu) * a + (sv * ev) * b;
    return PixelVertex{static_cast<float>(p.x),
                       static_cast<float>(p.y),
                       rgba,
                       static_cast<float>(su * eu),
                       static_cast<float>(sv * ev),
                       hu,
                       hv,
                       0.0f};
  };
  const PixelVertex c0 = corner(-1, -1), c1 = corner(1, -1), c2 = corner(1, 1), c3 = corner(-1, 1);
  vertices_.insert(vertices_.end(), {c0, c1, c2, c0, c2, c3});
}

void Tessellator::disc(Vec2 center, double radius, Color color) {
  if (!(radius > 0)) return;
  if (antialias_) {
    // one square, the shader cuts the disc out of it
    const auto rgba = to_rgba8(color);
    const double e = radius + 0.5;
    auto corner = [&](double su, double sv) {
      return PixelVertex{static_cast<float>(center.x + su * e),
                         static_cast<float>(center.y + sv * e),
                         rgba,
                         static_cast<float>(su * e),
                         static_cast<float>(sv * e),
                         kNoEdge,
                         kNoEdge,
                         static_cast<float>(radius)};
    };
    const PixelVertex c0 = corner(-1, -1), c1 = corner(1, -1), c2 = corner(1, 1), c3 = corner(-1, 1);
    vertices_.insert(vertices_.end(), {c0, c1, c2, c0, c2, c3});
    return;
  }
  // chords of about 2.5 px keep the outline round at any size (multisampled targets)
  const int segments = std::clamp(static_cast<int>(std::ceil(2 * std::numbers::pi * radius / 2.5)), 12, 256);
  const double step = 2 * std::numbers::pi / segments;
  const double cs = std::cos(step), sn = std::sin(step);
  ring_.clear();
  Vec2 r{radius, 0};
  for (int k = 0; k < segments; ++k) {
    ring_.push_back(center + r);
    r = {r.x * cs - r.y * sn, r.x * sn + r.y * cs};
  }
  fill_ring(true, 2 * radius, color);
}

void Tessellator::segment(Vec2 a, Vec2 b, double width, double cap, Color color) {
  const double len = norm(b - a);
  const Vec2 axis = len > 0 ? (1 / len) * (b - a) : Vec2{1, 0};
  box(0.5 * (a + b), axis, 0.5 * len + cap, 0.5 * width, color);
}

void Tessellator::stroke(std::span<const Vec2> points, double width, bool closed, Color color) {
  points_.clear();
  for (const Vec2& p : points)
    if (points_.empty() || !same_point(points_.back(), p)) points_.push_back(p);
  if (closed && points_.size() > 2 && same_point(points_.front(), points_.back())) points_.pop_back();
  const int n = static_cast<int>(points_.size());
  if (n < 2 || !(width > 0)) return;
  if (closed && n < 3) closed = false;
  // per vertex: left offset for a half-width of 1, mitred (clamped at kStrokeMiterLimit)
  offsets_.resize(points_.size());
  for (int k = 0; k < n; ++k) {
    const bool has_prev = closed || k > 0, has_next = closed || k < n - 1;
    const Vec2 n_in = has_prev ? left_normal(points_[(k + n - 1) % n], points_[k]) : Vec2{};
    const Vec2 n_out = has_next ? left_normal(points_[k], points_[(k + 1) % n]) : Vec2{};
    if (!has_prev) {
      offsets_[k] = n_out;
    } else if (!has_next) {
      offsets_[k] = n_in;
    } else {
      const Vec2 sum = n_in + n_out;
      const double len = norm(sum);
      if (len < 1e-9) {
        offsets_[k] = n_in;  // the line folds back on itself
      } else {
        const Vec2 m = (1 / len) * sum;
        offsets_[k] = std::min(1 / std::max(dot(m, n_in), 1e-9), kStrokeMiterLimit) * m;
      }
    }
  }
  const auto rgba = to_rgba8(color);
  const int segments = closed ? n : n - 1;
  const double hw = 0.5 * width;
  if (!antialias_) {
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % n;
      const Vec2 a = points_[k], b = points_[k1], oa = hw * offsets_[k], ob = hw * offsets_[k1];
      triangle(a + oa, b + ob, b - ob, rgba);
      triangle(a + oa, b - ob, a - oa, rgba);
    }
    return;
  }
  // bands across the line: fringe [hw_in, hw_out] on each side around a solid core [-hw_in, hw_in]
  const double hw_in = std::max(hw - 0.5, 0.0), hw_out = hw + 0.5;
  const auto solid = with_alpha(rgba, thin_alpha(width)), clear = with_alpha(rgba, 0);
  for (int k = 0; k < segments; ++k) {
    const int k1 = (k + 1) % n;
    const Vec2 a = points_[k], b = points_[k1], ua = offsets_[k], ub = offsets_[k1];
    if (hw_in > 0) {
      triangle(a + hw_in * ua, b + hw_in * ub, b - hw_in * ub, solid);
      triangle(a + hw_in * ua, b - hw_in * ub, a - hw_in * ua, solid);
    }
    for (double side : {1.0, -1.0}) {
      const Vec2 a_in = a + (side * hw_in) * ua, b_in = b + (side * hw_in) * ub;
      const Vec2 a_out = a + (side * hw_out) * ua, b_out = b + (side * hw_out) * ub;
      triangle(a_in, solid, b_in, solid, b_out, clear);
      triangle(a_in, solid, b_out, clear, a_out, clear);
    }
  }
  if (closed) return;
  // butt ends: a half-pixel ramp beyond each end, joined to the side fringes by corner triangles
  for (int end = 0; end < 2; ++end) {
    const int k = end == 0 ? 0 : n - 1, k_in = end == 0 ? 1 : n - 2;
    const Vec2 p = points_[k], u = offsets_[k];
    // unit direction from the line out past this end
    const Vec2 dir = (1 / std::max(norm(p - points_[k_in]), 1e-12)) * (p - points_[k_in]);
    const Vec2 l_in = p + hw_in * u, r_in = p - hw_in * u;
    const Vec2 l_far = l_in + 0.5 * dir, r_far = r_in + 0.5 * dir;
    triangle(l_in, solid, r_in, solid, r_far, clear);
    triangle(l_in, solid, r_far, clear, l_far, clear);
    triangle(l_in, solid, l_far, clear, p + hw_out * u, clear);
    triangle(r_in, solid, p - hw_out * u, clear, r_far, clear);
  }
}

void Tessellator::fill_polygon(std::span<const Vec2> points, Color color) {
  ring_.clear();
  for (const Vec2& p : points)
    if (ring_.empty() || !same_point(ring_.back(), p)) ring_.push_back(p);
  while (ring_.size() > 1 && same_point(ring_.front(), ring_.back())) ring_.pop_back();
  fill_ring(false, std::numeric_limits<double>::infinity(), color);
}

void Tessellator::arrow(Vec2 tail, Vec2 head, double width, Color color) {
  const double len = norm(head - tail);
  if (!(len > 1e-9) || !(width > 0)) return;
  const Vec2 d = (1 / len) * (head - tail);
  const Vec2 n{-d.y, d.x};
  const double head_len = std::min(3 * width, 0.5 * len);
  const double head_half = std::max(0.6 * head_len, 0.75 * width);
  const Vec2 base = head - head_len * d;
  const Vec2 h = (0.5 * width) * n, hh = head_half * n;
  // one outline (concave at the shoulders), so the fringe runs round the whole arrow
  ring_.assign({tail - h, base - h, base - hh, head, base + hh, base + h, tail + h});
  fill_ring(false, width, color);
}

double Tessellator::text_width(std::string_view text, double height) const {
  return font_ ? font_->text_width(text, height) : cipg::text_width(text, height);
}

void Tessellator::text(std::string_view text, Vec2 origin, double height, Color color) {
  if (!(height > 0)) return;
  if (!font_) {
    stroke_text(text, origin, height, color);
    return;
  }
  // whole-pixel pen and baseline: each glyph quad covers its atlas bitmap texel for pixel
  const int size = font_->pixel_size(height);
  const auto rgba = to_rgba8(color);
  int pen = static_cast<int>(std::lround(origin.x)) - font_->measure(text, size).left;
  const int baseline = static_cast<int>(std::lround(origin.y));
  unsigned previous = 0;
  for (size_t at = 0; at < text.size();) {
    const AtlasGlyph& g = font_->glyph(next_code_point(text, at), size);
    pen += font_->kerning(previous, g.index, size);
    previous = g.index;
    if (g.width > 0) {
      const float x0 = static_cast<float>(pen + g.left), y0 = static_cast<float>(baseline + g.top);
      const float w = static_cast<float>(g.width), h = static_cast<float>(g.height);
      const float u0 = static_cast<float>(g.atlas_x), v0 = static_cast<float>(g.atlas_y);
      auto corner = [&](float dx, float dy) {
        return PixelVertex{x0 + dx, y0 + dy, rgba, u0 + dx, v0 + dy, kNoEdge, kNoEdge, -1.0f};
      };
      const PixelVertex c0 = corner(0, 0), c1 = corner(w, 0), c2 = corner(w, h), c3 = corner(0, h);
      vertices_.insert(vertices_.end(), {c0, c1, c2, c0, c2, c3});
    }
    pen += g.advance;
  }
}

void Tessellator::stroke_text(std::string_view text, Vec2 origin, double height, Color color) {
  const double unit = height / kFontCapHeight;
  const double width = kFontStroke * unit;
  for (size_t k = 0; k < text.size(); ++k) {
    const double x0 = origin.x + 0.5 * width + kFontAdvance * unit * static_cast<double>(k);  // ink starts at origin.x
    const std::string_view g = glyph_strokes(text[k]);
    auto point = [&](size_t at) {
      return Vec2{x0 + glyph_coordinate(g[at]) * unit, origin.y - glyph_coordinate(g[at + 1]) * unit};
    };
    size_t s = 0;
    while (s < g.size()) {
      size_t e = g.find(' ', s);
      if (e == std::string_view::npos) e = g.size();
      for (size_t p = s; p + 3 < e; p += 2) segment(point(p), point(p + 2), width, 0.5 * width, color);
      s = e + 1;
    }
  }
}

void Tessellator::add_primitive(const Primitive& p, const ViewTransform& view) {
  using Kind = Primitive::Kind;
  switch (p.kind) {
    case Kind::kRect: {
      require_points(p, 1, "rect");
      // the world x axis rotated by angle (counter-clockwise), in pixels (y down)
      const Vec2 axis{std::cos(p.angle), -std::sin(p.angle)};
      box(view.to_pixel(p.points[0]), axis, std::fabs(p.half_size.x) * view.scale,
          std::fabs(p.half_size.y) * view.scale, p.color);
      break;
    }
    case Kind::kCircle:
      require_points(p, 1, "circle");
      disc(view.to_pixel(p.points[0]), p.radius * view.scale, p.color);
      break;
    case Kind::kPolyline: {
      require_points(p, 2, "polyline");
      std::vector<Vec2>& px = polygon_scratch_;
      px.clear();
      for (const Vec2& w : p.points) px.push_back(view.to_pixel(w));
      simplify_path(px, kSimplifyTolerance, simplified_);
      stroke(simplified_, p.width * view.scale, p.closed, p.color);
      break;
    }
    case Kind::kPolygon: {
      require_points(p, 3, "polygon");
      std::vector<Vec2>& px = polygon_scratch_;
      px.clear();
      for (const Vec2& w : p.points) px.push_back(view.to_pixel(w));
      simplify_path(px, kSimplifyTolerance, simplified_);
      fill_polygon(simplified_, p.color);
      break;
    }
    case Kind::kArrow:
      require_points(p, 2, "arrow");
      arrow(view.to_pixel(p.points[0]), view.to_pixel(p.points[1]), p.width * view.scale, p.color);
      break;
    case Kind::kText: {
      require_points(p, 1, "text");
      const Vec2 anchor = view.to_pixel(p.points[0]);
      const double height = p.height * view.scale;
      if (height < kMinTextHeight) break;  // an illegible smudge at this frame size
      text(p.text, {anchor.x - p.align * text_width(p.text, height), anchor.y}, height, p.color);
      break;
    }
  }
}

void Tessellator::add_scene(const Scene& scene, const ViewTransform& view) {
  for (const Primitive& p : scene.primitives) add_primitive(p, view);
}

}  // namespace cipg
