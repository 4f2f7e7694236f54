// Off-screen rendering: geometry at the pixels where the physics puts it, golden images, the edge
// anti-aliasing's coverage, PNG and video round trips, and failures that leave no file behind.
#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <tuple>

#include "core/error.h"
#include "envs/mountain_car/mountain_car.h"
#include "envs/pendulum/pendulum.h"
#include "envs/registry.h"
#include "render/font.h"
#include "render/output.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/tessellator.h"
#include "render/video.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// helpers

struct Rgb {
  int r = 0, g = 0, b = 0;
};

Rgb pixel(std::span<const uint8_t> rgb, int width, Vec2 p) {
  const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
  const size_t at = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  return {rgb[at], rgb[at + 1], rgb[at + 2]};
}

Rgb rgb8(Color c) {
  const auto q = to_rgba8(c);
  return {q[0], q[1], q[2]};
}

// Largest channel difference.
int distance(Rgb a, Rgb b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }

// Root mean square difference over every channel of two equal-size RGB8 images, in 8-bit levels.
double rms(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  EXPECT_EQ(a.size(), b.size());
  double sum = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const double d = double(a[i]) - double(b[i]);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(std::max<size_t>(a.size(), 1)));
}

// Records a measured value in the test report (and prints it, for re-deriving tolerances).
void report(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::printf("[ measured ] %s = %.4f\n", key.c_str(), value);
}

double psnr(double rms_levels) { return 20 * std::log10(255.0 / std::max(rms_levels, 1e-9)); }

std::vector<std::string> folder_listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The scene of environment `id` placed in `state` (set_state: no last action drawn).
Scene env_scene(const std::string& id, std::vector<double> state) {
  auto env = make_environment(id);
  env->set_state(state);
  Scene scene;
  env->describe(scene);
  return scene;
}

// Colours of the describe functions (envs/pendulum/pendulum.cc, mountain_car.cc, chain_walk.cc).
const Rgb kPole = rgb8({0.85f, 0.55f, 0.2f, 1});
const Rgb kCart = rgb8({0.2f, 0.35f, 0.65f, 1});
const Rgb kCarBody = rgb8({0.8f, 0.15f, 0.15f, 1});
const Rgb kGround = rgb8({0.55f, 0.7f, 0.45f, 1});
const Rgb kSky = rgb8({0.93f, 0.96f, 1.0f, 1});
const Rgb kWhite{255, 255, 255};
const Rgb kAgent = rgb8({0.85f, 0.2f, 0.2f, 1});
const Rgb kState = rgb8({0.8f, 0.82f, 0.86f, 1});
const Rgb kReward = rgb8({0.95f, 0.75f, 0.15f, 1});

// Interiors are drawn opaque and exact: only edges (fringes) carry intermediate values.
constexpr int kInteriorTolerance = 1;

// ---------------------------------------------------------------------------------------------
// view transform

TEST(View, FitsTheRectangleCentredAndKeepsTheAspect) {
  // a 4 x 1 world rectangle in a 640 x 480 frame: width-limited, 160 px per unit
  const ViewTransform t = fit_view({-2, 0}, {2, 1}, 640, 480);
  EXPECT_DOUBLE_EQ(t.scale, 160);
  EXPECT_DOUBLE_EQ(t.to_pixel({-2, 0.5}).x, 0);
  EXPECT_DOUBLE_EQ(t.to_pixel({2, 0.5}).x, 640);
  EXPECT_DOUBLE_EQ(t.to_pixel({0, 0.5}).y, 240);  // vertical centre
  EXPECT_LT(t.to_pixel({0, 1}).y, t.to_pixel({0, 0}).y);  // y up in the world is up in the image
  const Vec2 back = t.to_world(t.to_pixel({0.3, 0.7}));
  EXPECT_NEAR(back.x, 0.3, 1e-12);
  EXPECT_NEAR(back.y, 0.7, 1e-12);
  EXPECT_THROW(fit_view({0, 0}, {0, 1}, 640, 480), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// triangulation

double signed_area(std::span<const Vec2> p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
  return a / 2;
}

bool inside(std::span<const Vec2> poly, Vec2 q) {  // even-odd rule
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > q.y) != (poly[j].y > q.y) &&
        q.x < (poly[j].x - poly[i].x) * (q.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

// Ear clipping covers a concave polygon exactly: n - 2 triangles whose areas sum to the polygon's
// and whose centroids all lie inside it (a triangle across a notch would have its centroid outside).
TEST(Triangulate, ConcavePolygonsAreCoveredExactly) {
  std::vector<Vec2> comb = {{0, 0}, {10, 0}, {10, 6}, {8, 6}, {8, 2}, {6, 2}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 6}, {0, 6}};
  std::vector<Vec2> star;
  for (int k = 0; k < 10; ++k) {
    const double r = k % 2 ? 1.0 : 2.5, a = k * std::numbers::pi / 5;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  for (auto poly : {comb, star}) {
    for (int orientation = 0; orientation < 2; ++orientation) {
      if (orientation) std::reverse(poly.begin(), poly.end());
      std::vector<std::array<int, 3>> tris;
      std::vector<int> work;
      triangulate_polygon(poly, tris, work);
      ASSERT_EQ(tris.size(), poly.size() - 2);
      double area = 0;
      for (const auto& t : tris) {
        const Vec2 pts[3] = {poly[t[0]], poly[t[1]], poly[t[2]]};
        area += std::fabs(signed_area(pts));
        EXPECT_TRUE(inside(poly, {(pts[0].x + pts[1].x + pts[2].x) / 3, (pts[0].y + pts[1].y + pts[2].y) / 3}));
      }
      EXPECT_NEAR(area, std::fabs(signed_area(poly)), 1e-9);
    }
  }
}

TEST(Triangulate, DropsCollinearAndRepeatedVertices) {
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}};
  std::vector<std::array<int, 3>> tris;
  std::vector<int> work;
  triangulate_polygon(square, tris, work);
  double area = 0;
  for (const auto& t : tris) {
    const Vec2 pts[3] = {square[t[0]], square[t[1]], square[t[2]]};
    area += std::fabs(signed_area(pts));
  }
  EXPECT_NEAR(area, 4, 1e-12);
  EXPECT_LE(tris.size(), 3u);  // 4 distinct corners plus one collinear point
}

// Simplification keeps every dropped vertex within the tolerance of the kept path, keeps corners
// and ends, and removes most vertices of a densely sampled smooth curve.
TEST(Simplify, DropsOnlyVerticesWithinTheTolerance) {
  std::vector<Vec2> arc, out;
  for (int k = 0; k <= 1000; ++k) arc.push_back({200 * std::cos(k * 0.001), 200 * std::sin(k * 0.001)});
  simplify_path(arc, 0.1, out);
  EXPECT_LT(out.size(), 30u);  // sag of a chord L: L^2 / (8 r) <= 0.1 -> L <= 12.6 over an arc of 200
  EXPECT_EQ(out.front().x, arc.front().x);
  EXPECT_EQ(out.back().y, arc.back().y);
  for (const Vec2& p : arc) {
    double nearest = 1e9;
    for (size_t i = 0; i + 1 < out.size(); ++i) {
      const Vec2 a = out[i], b = out[i + 1], d{b.x - a.x, b.y - a.y};
      const double t = std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / (d.x * d.x + d.y * d.y), 0.0, 1.0);
      nearest = std::min(nearest, std::hypot(p.x - a.x - t * d.x, p.y - a.y - t * d.y));
    }
    EXPECT_LE(nearest, 0.1 + 1e-12);
  }
  const std::vector<Vec2> corner = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}};
  simplify_path(corner, 0.1, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].x, 3);
  EXPECT_EQ(out[1].y, 0);
}

// ---------------------------------------------------------------------------------------------
// renderer: pixels

// A pixel-aligned test scene: 1 world unit = 1 pixel, y flipped (world y = -pixel y).
Scene pixel_scene(int width, int height) {
  Scene s;
  s.view_min = {0, -double(height)};
  s.view_max = {double(width), 0};
  return s;
}

// Box-filter coverage: a black rect from x = 10.25 to 20.75 on white covers pixel 10 by 0.75 and
// pixel 20 by 0.75; the fringe ramp reproduces it. Tolerance: 8-bit rounding (1) plus the fringe's
// linear approximation at the corner rows (not sampled: the row is mid-height).
TEST(Renderer, EdgesAreAntialiasedByCoverage) {
  Renderer r(64, 32);
  Scene s = pixel_scene(64, 32);
  s.rect({15.5, -16}, {5.25, 10}, 0, {0, 0, 0, 1});
  const auto rgb = r.draw(s);
  EXPECT_EQ(pixel(rgb, 64, {9.5, 16.5}).r, 255);
  EXPECT_NEAR(pixel(rgb, 64, {10.5, 16.5}).r, 255 * 0.25, 2);
  EXPECT_EQ(pixel(rgb, 64, {15.5, 16.5}).r, 0);
  EXPECT_NEAR(pixel(rgb, 64, {20.5, 16.5}).r, 255 * 0.25, 2);
  EXPECT_EQ(pixel(rgb, 64, {21.5, 16.5}).r, 255);
}

// Total ink equals the shape's area: the box-filter coverage integrates to it. The remaining error
// is systematic (per-axis coverage of a rotated box; 8-bit rounding): measured at most 0.04% for
// discs and wide boxes, 0.7% for a 0.4 px bar at 63 degrees. Tolerance 2%.
TEST(Renderer, AnalyticCoverageKeepsAreas) {
  auto ink = [](std::span<const uint8_t> rgb) {
    double sum = 0;
    for (size_t i = 0; i < rgb.size(); i += 3) sum += (255.0 - rgb[i]) / 255.0;
    return sum;
  };
  Renderer r(64, 64);
  for (double radius : {2.3, 5.3, 11.7}) {
    Scene s = pixel_scene(64, 64);
    s.circle({31.7, -32.2}, radius, {0, 0, 0, 1});
    const double area = std::numbers::pi * radius * radius, got = ink(r.draw(s));
    report("disc_area_error_r" + std::to_string(radius), got / area - 1);
    EXPECT_NEAR(got, area, 0.02 * area) << radius;
  }
  for (auto [hx, hy, angle] : {std::tuple{10.0, 3.0, 0.52}, {12.0, 0.2, 1.1}, {6.3, 6.3, 0.0}}) {
    Scene s = pixel_scene(64, 64);
    s.rect({32.3, -31.6}, {hx, hy}, angle, {0, 0, 0, 1});
    const double area = 4 * hx * hy, got = ink(r.draw(s));
    report("box_area_error_" + std::to_string(hy), got / area - 1);
    EXPECT_NEAR(got, area, 0.02 * area) << hx << "x" << hy;
  }
}

// A line half a pixel wide darkens each row it crosses by half a pixel's worth in total.
TEST(Renderer, ThinLinesKeepTheirInk) {
  Renderer r(64, 32);
  Scene s = pixel_scene(64, 32);
  s.polyline({{30.3, -4}, {30.3, -28}}, 0.5, {0, 0, 0, 1});
  const auto rgb = r.draw(s);
  double ink = 0;
  for (int x = 26; x < 35; ++x) ink += (255 - pixel(rgb, 64, {x + 0.5, 16.5}).r) / 255.0;
  EXPECT_NEAR(ink, 0.5, 0.02);
}

// A concave polygon (a "U") leaves its notch empty and fills its arms.
TEST(Renderer, ConcavePolygonsLeaveTheirNotchesEmpty) {
  Renderer r(64, 48);
  Scene s = pixel_scene(64, 48);
  s.polygon({{8, -40}, {56, -40}, {56, -8}, {44, -8}, {44, -28}, {20, -28}, {20, -8}, {8, -8}}, {0, 0, 1, 1});
  const auto rgb = r.draw(s);
  EXPECT_LE(distance(pixel(rgb, 64, {32, 16}), kWhite), kInteriorTolerance);     // notch
  EXPECT_LE(distance(pixel(rgb, 64, {14, 16}), {0, 0, 255}), kInteriorTolerance);  // left arm
  EXPECT_LE(distance(pixel(rgb, 64, {50, 16}), {0, 0, 255}), kInteriorTolerance);  // right arm
  EXPECT_LE(distance(pixel(rgb, 64, {32, 34}), {0, 0, 255}), kInteriorTolerance);  // base
}

// The pole's tip is where theta puts it: pole colour 10% short of the tip, background 10% past it
// and beside the pole; the mirror-image angle does not colour the same pixel.
TEST(Renderer, CartPolePoleIsAtItsAngle) {
  const PendulumParams p;
  const double pole = 2 * p.half_length, cart_h = 0.25 * pole;
  for (double theta : {0.4, -0.9}) {
    const double x = 0.3;
    const Scene scene = env_scene("pendulum", {theta, 0, x, 0});
    Renderer r(320, 240);
    const auto rgb = r.draw(scene);
    const ViewTransform view = r.view(scene);
    const Vec2 pivot{x, cart_h / 2}, dir{std::sin(theta), std::cos(theta)};
    auto along = [&](double s, double side = 0) {
      return view.to_pixel({pivot.x + s * dir.x + side * dir.y, pivot.y + s * dir.y - side * dir.x});
    };
    EXPECT_LE(distance(pixel(rgb, 320, along(0.9 * pole)), kPole), kInteriorTolerance) << theta;
    EXPECT_LE(distance(pixel(rgb, 320, along(0.5 * pole)), kPole), kInteriorTolerance) << theta;
    EXPECT_LE(distance(pixel(rgb, 320, along(1.1 * pole)), kWhite), kInteriorTolerance) << theta;
    EXPECT_LE(distance(pixel(rgb, 320, along(0.7 * pole, 0.1 * pole)), kWhite), kInteriorTolerance) << theta;
    const Vec2 mirror = view.to_pixel({pivot.x - 0.9 * pole * dir.x, pivot.y + 0.9 * pole * dir.y});
    EXPECT_LE(distance(pixel(rgb, 320, mirror), kWhite), kInteriorTolerance) << theta;
    // the cart body at x, right of the pivot disc
    EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel({x + 0.15 * pole, 0})), kCart), kInteriorTolerance);
  }
}

// The car sits on the hill at its x: body colour at the body centre (tangent to h(x) = sin(3x)/3,
// lifted along the normal), ground a little below the curve, sky above the car.
TEST(Renderer, MountainCarSitsOnTheCurveAtItsX) {
  const MountainCarParams p;
  for (double x : {-1.0, -0.52, 0.1, 0.4}) {
    const Scene scene = env_scene("mountain_car", {x, 0});
    Renderer r(320, 240);
    const auto rgb = r.draw(scene);
    const ViewTransform view = r.view(scene);
    const double h = std::sin(3 * x) / 3, angle = std::atan(std::cos(3 * x));
    const Vec2 normal{-std::sin(angle), std::cos(angle)};
    const double lift = 0.018 + 0.02;  // wheel radius + half the body height (describe_mountain_car)
    const Vec2 body{x + normal.x * lift, h + normal.y * lift};
    EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel(body)), kCarBody), kInteriorTolerance) << x;
    EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel({x, h - 0.1})), kGround), kInteriorTolerance) << x;
    EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel({body.x + 0.12 * normal.x, body.y + 0.12 * normal.y})), kSky),
              kInteriorTolerance)
        << x;
    EXPECT_NEAR(mountain_car_hill_height(p, x), h, 1e-15);
  }
}

// The agent is drawn on its state's circle; the two rewarding ends are marked.
TEST(Renderer, ChainAgentIsAtItsState) {
  for (int s : {1, 7, 20}) {
    const Scene scene = env_scene("chain", {double(s)});
    Renderer r(320, 240);
    const auto rgb = r.draw(scene);
    const ViewTransform view = r.view(scene);
    EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel({double(s), 0})), kAgent), kInteriorTolerance) << s;
    for (int other : {1, 2, 13, 20}) {
      if (other == s) continue;
      const Rgb want = (other == 1 || other == 20) ? kReward : kState;
      EXPECT_LE(distance(pixel(rgb, 320, view.to_pixel({double(other), 0})), want), kInteriorTolerance) << other;
    }
  }
}

// The identity of a policy's run, as `cipg reproduce` writes it into its videos.
Overlay run_overlay() {
  Overlay o;
  o.environment = "pendulum / analytic";
  o.algorithm = "cipg-rrc (greedy), run 0";
  o.iteration = 30;
  o.episode = 1;
  o.step = 12;
  o.episode_return = 12;
  return o;
}

// The overlay is a band above the scene: below it the frame is the scene drawn alone into the
// rest of the frame, pixel for pixel; the band itself carries the text.
TEST(Renderer, OverlayIsABandAboveTheScene) {
  const Scene scene = env_scene("chain", {10});
  const Overlay o = run_overlay();
  const int w = 320, h = 240;
  const OverlayLayout layout = overlay_layout(o, w, h);
  ASSERT_GT(layout.band, 20);
  ASSERT_LT(layout.band, h / 3 + 1);
  EXPECT_EQ(layout.lines, 3);
  Renderer full(w, h), rest(w, h - layout.band);
  const auto with = full.draw(scene, o);
  const auto alone = rest.draw(scene);
  int worst = 0;
  for (int y = layout.band; y < h; ++y)
    for (int x = 0; x < w; ++x)
      worst = std::max(worst, distance(pixel(with, w, {x + 0.5, y + 0.5}), pixel(alone, w, {x + 0.5, y - layout.band + 0.5})));
  // Measured 0: the same triangles shifted by a whole number of pixels.
  EXPECT_LE(worst, kInteriorTolerance);
  // the view the renderer reports is the one it drew with
  const ViewTransform v = full.view(scene, o), u = rest.view(scene);
  EXPECT_DOUBLE_EQ(v.scale, u.scale);
  EXPECT_NEAR(v.to_pixel({10, 0}).y, u.to_pixel({10, 0}).y + layout.band, 1e-9);
  int ink = 0;
  for (int y = 0; y < layout.band; ++y)
    for (int x = 0; x < w / 2; ++x) ink += distance(pixel(with, w, {x + 0.5, y + 0.5}), kWhite) > 100;
  EXPECT_GT(ink, 200) << "no text in the band";
}

// The issue this layout fixes: a translucent panel over the top of an upright pole.
TEST(Renderer, OverlayLeavesThePoleTopUncovered) {
  const PendulumParams p;
  const double pole = 2 * p.half_length, cart_h = 0.25 * pole;
  for (double x : {-1.5, 0.0, 1.5}) {
    const Scene scene = env_scene("pendulum", {0, 0, x, 0});
    Renderer r(480, 360);
    Overlay o = run_overlay();
    const std::vector<double> returns(13, 1.0);
    o.returns = returns;
    const auto rgb = r.draw(scene, o);
    const Vec2 top = r.view(scene, o).to_pixel({x, cart_h / 2 + 0.97 * pole});
    EXPECT_GT(top.y, overlay_layout(o, 480, 360).band) << x;
    EXPECT_LE(distance(pixel(rgb, 480, top), kPole), kInteriorTolerance) << "pole top at x = " << x;
  }
}

// Pixels of the plot rectangle close to the curve's colour.
std::vector<Vec2> curve_pixels(std::span<const uint8_t> rgb, int width, const OverlayLayout& l) {
  const Rgb curve = rgb8({0.13f, 0.36f, 0.72f, 1});
  std::vector<Vec2> found;
  for (int y = static_cast<int>(l.plot_min.y); y < static_cast<int>(l.plot_max.y); ++y)
    for (int x = static_cast<int>(l.plot_min.x); x < static_cast<int>(l.plot_max.x); ++x)
      if (distance(pixel(rgb, width, {x + 0.5, y + 0.5}), curve) <= 8) found.push_back({x + 0.5, y + 0.5});
  return found;
}

// The plot draws the return so far: rising returns end top-right, falling ones bottom-right, and
// the curve spans the plot's width at any episode length.
TEST(Renderer, ReturnPlotFollowsTheReturns) {
  const Scene scene = env_scene("mountain_car", {-0.5, 0});
  Renderer r(480, 360);
  for (const int steps : {20, 3000}) {
    std::vector<double> up(static_cast<size_t>(steps) + 1), down(up.size());
    for (size_t k = 0; k < up.size(); ++k) {
      up[k] = static_cast<double>(k);
      down[k] = -static_cast<double>(k);
    }
    for (const bool rising : {true, false}) {
      Overlay o = run_overlay();
      o.returns = rising ? up : down;
      const OverlayLayout l = overlay_layout(o, 480, 360);
      ASSERT_GT(l.plot_max.x - l.plot_min.x, 100);
      const std::vector<uint8_t> rgb(r.draw(scene, o).begin(), r.draw(scene, o).end());
      const auto pts = curve_pixels(rgb, 480, l);
      ASSERT_GT(pts.size(), 60u) << steps;
      double x_lo = 1e9, x_hi = -1e9;
      Vec2 left{1e9, 0}, right{-1e9, 0};
      for (const Vec2& p : pts) {
        x_lo = std::min(x_lo, p.x);
        x_hi = std::max(x_hi, p.x);
        if (p.x < left.x) left = p;
        if (p.x > right.x) right = p;
      }
      EXPECT_GT(x_hi - x_lo, 0.8 * (l.plot_max.x - l.plot_min.x)) << steps;
      const double mid = 0.5 * (l.plot_min.y + l.plot_max.y);
      // y grows downward: a rising curve ends above where it starts
      if (rising) {
        EXPECT_LT(right.y, mid) << steps;
        EXPECT_GT(left.y, mid) << steps;
      } else {
        EXPECT_GT(right.y, mid) << steps;
        EXPECT_LT(left.y, mid) << steps;
      }
    }
  }
}

// Frame text comes from DejaVu Sans (fonts-dejavu-core, installed by scripts/setup.sh): lower
// case differs from upper case, and edges carry intermediate coverage (anti-aliasing).
// A white scene of 4 x 1 world units with one black label.
Scene text_scene(const char* text, Vec2 anchor, double height, double align = 0) {
  Scene s;
  s.view_min = {0, 0};
  s.view_max = {4, 1};
  s.background = {1, 1, 1, 1};
  s.label(anchor, text, height, {0, 0, 0, 1}, align);
  return s;
}

TEST(Font, TextIsMixedCaseAndAntialiased) {
  Renderer r(240, 60);
  ASSERT_NE(r.font_description().find("DejaVu Sans"), std::string::npos)
      << r.font_description() << ": install fonts-dejavu-core (scripts/setup.sh)";
  auto draw = [&](Renderer& with, const char* text) {
    const auto rgb = with.draw(text_scene(text, {0.1, 0.3}, 0.4));
    return std::vector<uint8_t>(rgb.begin(), rgb.end());
  };
  const auto lower = draw(r, "episode"), upper = draw(r, "EPISODE");
  EXPECT_GT(rms(lower, upper), 5.0);
  int ink = 0, partial = 0;
  for (size_t i = 0; i < lower.size(); i += 3) {
    ink += lower[i] < 128;
    partial += lower[i] > 20 && lower[i] < 235;
  }
  EXPECT_GT(ink, 100);
  EXPECT_GT(partial, ink / 4) << "edges are not anti-aliased";
  // deterministic: a second renderer with its own atlas draws the same pixels
  Renderer again(240, 60);
  EXPECT_EQ(draw(again, "episode"), lower);
}

// Scene labels keep their anchor: centred text is centred on its anchor within a pixel, and its
// measured width is the width of the ink drawn.
TEST(Font, LabelsAreMeasuredAndAlignedByTheirInk) {
  Renderer r(400, 100);
  const auto rgb = r.draw(text_scene("Return 42", {2.0, 0.4}, 0.3, 0.5));
  int x_lo = 400, x_hi = -1;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 400; ++x)
      if (rgb[(size_t(y) * 400 + size_t(x)) * 3] < 200) {
        x_lo = std::min(x_lo, x);
        x_hi = std::max(x_hi, x);
      }
  ASSERT_GE(x_hi, x_lo);
  EXPECT_NEAR(0.5 * (x_lo + x_hi + 1), 200, 1.5);
  Font font(default_font_paths()[0]);
  EXPECT_NEAR(x_hi + 1 - x_lo, font.text_width("Return 42", 30), 2.0);
  EXPECT_EQ(font.pixel_size(30), static_cast<int>(std::lround(30 / 0.729)));  // DejaVu: capitals 0.729 em
}

// The message of the InputError a Renderer with `options` throws ("" if it throws none).
std::string renderer_error(const RendererOptions& options) {
  try {
    Renderer r(64, 64, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Font, BadFontFilesAreClearErrors) {
  RendererOptions missing;
  missing.font = "/nonexistent/Font.ttf";
  EXPECT_NE(renderer_error(missing).find("font file '/nonexistent/Font.ttf' does not exist"), std::string::npos)
      << renderer_error(missing);
  const fs::path not_font = fs::path(testing::make_temp_dir("font")) / "notes.ttf";
  write_png(not_font, Image{2, 2, std::vector<uint8_t>(12, 0)});
  RendererOptions wrong;
  wrong.font = not_font.string();
  EXPECT_NE(renderer_error(wrong).find("is not a font FreeType can read"), std::string::npos) << renderer_error(wrong);
  RendererOptions stroke;
  stroke.stroke_font = true;
  EXPECT_EQ(Renderer(64, 64, stroke).font_description(), "built-in stroke font");
}

TEST(Font, DecodesUtf8) {
  const std::string text = "a\xc2\xb7\xce\xb2\xe2\x82\xac\xf0\x9f\x98\x80\xff";
  std::vector<char32_t> got;
  for (size_t at = 0; at < text.size();) got.push_back(next_code_point(text, at));
  EXPECT_EQ(got, (std::vector<char32_t>{U'a', 0xB7, 0x3B2, 0x20AC, 0x1F600, 0xFFFD}));
  size_t at = 0;
  EXPECT_EQ(next_code_point("\xe2\x82", at), char32_t{0xFFFD});  // truncated: one byte at a time
  EXPECT_EQ(at, 1u);
}

TEST(Renderer, CallerOwnedBufferMatchesTheOwnBuffer) {
  const Scene scene = env_scene("pendulum", {0.2, 0, 0, 0});
  Renderer r(96, 64);
  std::vector<uint8_t> mine(96 * 64 * 3);
  r.draw(scene, {}, mine);
  const auto own = r.draw(scene);
  EXPECT_TRUE(std::equal(mine.begin(), mine.end(), own.begin(), own.end()));
  std::vector<uint8_t> wrong(10);
  EXPECT_THROW(r.draw(scene, {}, wrong), std::invalid_argument);
}

TEST(Renderer, RejectsBadSizesAndImpossibleContexts) {
  for (auto [w, h] : {std::pair{0, 480}, {640, 0}, {15, 480}, {100000, 480}, {640, -3}}) {
    try {
      Renderer r(w, h);
      ADD_FAILURE() << w << "x" << h;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("must be integers in [16, 8192]"), std::string::npos) << e.what();
    }
  }
  RendererOptions impossible;
  impossible.gl_major = 9;
  impossible.gl_minor = 9;
  try {
    Renderer r(64, 64, impossible);
    ADD_FAILURE() << "a 9.9 context";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create an off-screen OpenGL 9.9 core context"), std::string::npos)
        << e.what();
  }
  RendererOptions samples;
  samples.samples = 3;
  EXPECT_THROW(Renderer(64, 64, samples), InputError);
}

TEST(Renderer, MultisamplingAgreesWithFringes) {
  // Two anti-aliasing methods of the same 160x120 scene differ only along edges. Measured RMS
  // 2.03 levels; tolerance 4, about 2x: this is a cross-check of two methods, not an oracle (the
  // coverage itself is checked in EdgesAreAntialiasedByCoverage).
  const Scene scene = env_scene("mountain_car", {-0.5, 0});
  RendererOptions msaa;
  msaa.samples = 4;
  Renderer a(160, 120), b(160, 120, msaa);
  const std::vector<uint8_t> fringe(a.draw(scene).begin(), a.draw(scene).end());
  const double d = rms(fringe, b.draw(scene));
  report("msaa_vs_fringe_rms", d);
  EXPECT_LT(d, 4.0);
}

// ---------------------------------------------------------------------------------------------
// golden images

// RMS tolerance of the golden comparisons, 8-bit levels over all channels of a 160x120 frame.
// Measured residual against the committed goldens: exactly 0 between runs, between
// LP_NUM_THREADS = 0, 1, 2 and between the release (-O3) and sanitizer (-O1, ASan) builds: llvmpipe
// is deterministic. A zero residual has no "10x above", so the tolerance is anchored on both
// sides instead: 0.3 admits about one edge pixel changed by 64 levels (sqrt(64^2 / 57600) = 0.27;
// e.g. another Mesa build rounding one fringe differently), and is a tenth of the smallest real
// change measured (GoldenSensitivity: pole angle +0.02 rad 4.9, car x +0.01 3.6, chain agent one
// state over 4.4).
constexpr double kGoldenRms = 0.3;

const fs::path kGoldenDir = fs::path(CIPG_SOURCE_DIR) / "tests" / "golden";

struct GoldenCase {
  std::string name, env;
  std::vector<double> state;
};

const std::vector<GoldenCase> kGoldenCases = {
    {"cartpole", "pendulum", {0.35, 0, 0.4, 0}},
    {"mountain_car", "mountain_car", {-0.9, 0.01}},
    {"chain", "chain", {7}},
};

Image render_case(const GoldenCase& c, int width = 160, int height = 120) {
  Renderer r(width, height);
  const auto rgb = r.draw(env_scene(c.env, c.state));
  return {width, height, std::vector<uint8_t>(rgb.begin(), rgb.end())};
}

// A primitive of every kind, with text, in one frame.
Image render_primitives() {
  Scene s;
  s.view_min = {0, 0};
  s.view_max = {4, 3};
  s.background = {0.97f, 0.97f, 0.95f, 1};
  s.polygon({{0.2, 0.2}, {1.6, 0.2}, {1.6, 1.4}, {1.2, 1.4}, {1.2, 0.6}, {0.6, 0.6}, {0.6, 1.4}, {0.2, 1.4}},
            {0.3f, 0.6f, 0.3f, 1});
  s.rect({2.5, 0.8}, {0.5, 0.25}, 0.5, {0.2f, 0.35f, 0.65f, 1});
  s.circle({3.4, 0.6}, 0.35, {0.9f, 0.3f, 0.2f, 0.8f});
  s.polyline({{0.3, 2.0}, {1.0, 2.6}, {1.7, 2.0}, {2.4, 2.6}}, 0.06, {0.1f, 0.1f, 0.1f, 1});
  s.polyline({{2.9, 1.7}, {3.7, 1.7}, {3.7, 2.5}, {2.9, 2.5}}, 0.03, {0.6f, 0.2f, 0.6f, 1}, true);
  s.arrow({0.3, 1.7}, {1.5, 1.7}, 0.06, {0.8f, 0.15f, 0.15f, 1});
  s.label({2.0, 1.25}, "CIPG 0.5 +-=%", 0.18, {0, 0, 0, 1}, 0.5);
  Renderer r(160, 120);
  const auto rgb = r.draw(s);
  return {160, 120, std::vector<uint8_t>(rgb.begin(), rgb.end())};
}

void check_golden(const std::string& name, const Image& image) {
  const fs::path path = kGoldenDir / (name + ".png");
  if (std::getenv("CIPG_UPDATE_GOLDEN")) {
    write_png(path, image);
    GTEST_SKIP() << "wrote " << path;
  }
  const Image golden = read_png(path);
  ASSERT_EQ(golden.width, image.width);
  ASSERT_EQ(golden.height, image.height);
  const double d = rms(image.rgb, golden.rgb);
  report(name + "_rms", d);
  EXPECT_LT(d, kGoldenRms) << name << ": RMS " << d << " against " << path
                           << " (regenerate with CIPG_UPDATE_GOLDEN=1 after a deliberate change)";
}

TEST(Golden, EnvironmentsMatchTheCommittedImages) {
  for (const auto& c : kGoldenCases) check_golden(c.name, render_case(c));
}

TEST(Golden, PrimitivesMatchTheCommittedImage) { check_golden("primitives", render_primitives()); }

// A cart-pole frame with the whole overlay (identity, episode line, return plot) at the size of
// `cipg reproduce`'s videos.
TEST(Golden, OverlayMatchesTheCommittedImage) {
  Renderer r(480, 360);
  Overlay o = run_overlay();
  o.status = "terminated";
  std::vector<double> returns(61);
  for (size_t k = 0; k < returns.size(); ++k) returns[k] = static_cast<double>(k) * (1 - 0.01 * static_cast<double>(k));
  o.returns = returns;
  o.episode_return = returns.back();
  o.step = 60;
  const auto rgb = r.draw(env_scene("pendulum", {0.1, 0, -0.6, 0}), o);
  check_golden("overlay", {480, 360, std::vector<uint8_t>(rgb.begin(), rgb.end())});
}

// The tolerance is not so loose that a small real change passes.
TEST(GoldenSensitivity, SmallStateChangesExceedTheTolerance) {
  const std::vector<std::pair<GoldenCase, GoldenCase>> pairs = {
      {kGoldenCases[0], {"cartpole", "pendulum", {0.37, 0, 0.4, 0}}},
      {kGoldenCases[1], {"mountain_car", "mountain_car", {-0.89, 0.01}}},
      {kGoldenCases[2], {"chain", "chain", {8}}},
  };
  for (const auto& [a, b] : pairs) {
    const double d = rms(render_case(a).rgb, render_case(b).rgb);
    report(a.name + "_change_rms", d);
    EXPECT_GT(d, 3 * kGoldenRms) << a.name;
  }
}

// ---------------------------------------------------------------------------------------------
// PNG

TEST(Png, RoundTripsExactly) {
  const fs::path dir = testing::make_temp_dir("png");
  const Image image = render_case(kGoldenCases[0], 96, 64);
  write_png(dir / "a.png", image);
  const Image back = read_png(dir / "a.png");
  EXPECT_EQ(back.width, 96);
  EXPECT_EQ(back.height, 64);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(folder_listing(dir), std::vector<std::string>{"a.png"});  // no temporary left
  EXPECT_THROW(read_png(dir / "missing.png"), InputError);
  EXPECT_THROW(write_png("/nonexistent/dir/a.png", image), InputError);
  fs::remove_all(dir);
}

TEST(Png, FramePatterns) {
  EXPECT_EQ(parse_frame_pattern("out/f_%05d.png").name(42), "out/f_00042.png");
  EXPECT_EQ(parse_frame_pattern("%d.png").name(7), "7.png");
  EXPECT_EQ(parse_frame_pattern("a%%b_%03d.PNG").name(5), "a%b_005.PNG");
  for (const char* bad : {"f.png", "f_%d_%d.png", "f_%s.png", "f_%05d.jpg", "f_%x.png", "%05d/f.png"})
    EXPECT_THROW(parse_frame_pattern(bad), InputError) << bad;
}

TEST(Png, SequenceRemovesItsFramesUnlessFinished) {
  const fs::path dir = testing::make_temp_dir("pngseq");
  const Image image = render_case(kGoldenCases[2], 32, 24);
  {
    PngSequence seq(parse_frame_pattern((dir / "f_%02d.png").string()), 32, 24);
    for (int k = 0; k < 3; ++k) seq.write(image.rgb);
    EXPECT_EQ(folder_listing(dir).size(), 3u);
  }
  EXPECT_TRUE(folder_listing(dir).empty());
  {
    PngSequence seq(parse_frame_pattern((dir / "f_%02d.png").string()), 32, 24);
    for (int k = 0; k < 3; ++k) seq.write(image.rgb);
    seq.finish();
  }
  EXPECT_EQ(folder_listing(dir), (std::vector<std::string>{"f_00.png", "f_01.png", "f_02.png"}));
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// video

struct DecodedVideo {
  int width = 0, height = 0;
  double fps = 0;
  std::vector<std::vector<uint8_t>> frames;  // RGB8, top-down
};

// Decodes every frame of a video file with libavformat/libavcodec and converts it to RGB8 with the
// colour matrix and range the stream is tagged with.
DecodedVideo decode_video(const fs::path& path) {
  DecodedVideo out;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open");
  avformat_find_stream_info(fmt, nullptr);
  const AVCodec* codec = nullptr;
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (si < 0) throw std::runtime_error("no video stream");
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, fmt->streams[si]->codecpar);
  avcodec_open2(dec, codec, nullptr);
  out.width = dec->width;
  out.height = dec->height;
  out.fps = av_q2d(fmt->streams[si]->avg_frame_rate);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* sws = nullptr;
  auto drain = [&] {
    while (avcodec_receive_frame(dec, frame) == 0) {
      if (!sws) {
        sws = sws_getContext(frame->width, frame->height, AVPixelFormat(frame->format), frame->width, frame->height,
                             AV_PIX_FMT_RGB24, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr,
                             nullptr);
        const int* coefficients =
            sws_getCoefficients(frame->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT);
        sws_setColorspaceDetails(sws, coefficients, frame->color_range == AVCOL_RANGE_JPEG, coefficients, 1, 0,
                                 1 << 16, 1 << 16);
      }
      std::vector<uint8_t> rgb(size_t(frame->width) * size_t(frame->height) * 3);
      uint8_t* dst[1] = {rgb.data()};
      const int stride[1] = {3 * frame->width};
      sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, stride);
      out.frames.push_back(std::move(rgb));
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si) {
      avcodec_send_packet(dec, pkt);
      drain();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(dec, nullptr);
  drain();
  sws_freeContext(sws);
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&fmt);
  return out;
}

// A swinging cart-pole, one frame per state.
std::vector<std::vector<uint8_t>> swing_frames(int count, int width, int height) {
  Renderer r(width, height);
  std::vector<std::vector<uint8_t>> frames;
  for (int k = 0; k < count; ++k) {
    const double theta = 0.8 * std::sin(0.3 * k), x = 0.05 * k;
    Overlay o;
    o.environment = "pendulum / analytic";
    o.step = k;
    const auto rgb = r.draw(env_scene("pendulum", {theta, 0, x, 0}), o);
    frames.emplace_back(rgb.begin(), rgb.end());
  }
  return frames;
}

// H.264 at crf 20 (yuv420p) is lossy: frames come back within an RMS derived from measurement.
// Measured on these 320x240 frames: worst RMS 1.48 levels (PSNR 44.7 dB), mostly chroma
// subsampling at coloured edges; consecutive source frames differ by at least 8.3. Tolerance 4
// (PSNR > 36 dB): 2.7x the residual, because 10x (15) would pass a decoded frame that is off by
// one; the ordering check below covers that case too.
TEST(Video, Mp4RoundTripsFramesSizeAndRate) {
  const fs::path dir = testing::make_temp_dir("mp4");
  const int w = 320, h = 240, n = 12;
  const auto frames = swing_frames(n, w, h);
  VideoOptions options;
  options.fps = 25;
  {
    VideoWriter v(dir / "swing.mp4", w, h, options);
    EXPECT_EQ(v.format(), VideoFormat::kMp4H264);
    for (const auto& f : frames) v.write(f);
    EXPECT_EQ(v.frames(), n);
    EXPECT_TRUE(folder_listing(dir).size() == 1 && folder_listing(dir)[0].starts_with(".swing.mp4.tmp."));
    v.finish();
  }
  EXPECT_EQ(folder_listing(dir), std::vector<std::string>{"swing.mp4"});
  const DecodedVideo d = decode_video(dir / "swing.mp4");
  EXPECT_EQ(d.width, w);
  EXPECT_EQ(d.height, h);
  EXPECT_DOUBLE_EQ(d.fps, 25);
  ASSERT_EQ(d.frames.size(), size_t(n));
  double worst = 0;
  for (int k = 0; k < n; ++k) worst = std::max(worst, rms(d.frames[k], frames[k]));
  report("mp4_worst_rms", worst);
  report("mp4_worst_psnr_db", psnr(worst));
  EXPECT_LT(worst, 4.0);
  // and each decoded frame is closest to its own source frame (order and timing preserved)
  double nearest_other = 1e9;
  for (int k = 1; k < n; ++k) {
    EXPECT_LT(rms(d.frames[k], frames[k]), rms(d.frames[k], frames[k - 1])) << k;
    nearest_other = std::min(nearest_other, rms(frames[k], frames[k - 1]));
  }
  report("mp4_neighbour_frame_rms", nearest_other);
  fs::remove_all(dir);
}

// The colour conversion matches the stream's BT.709 limited-range tag: flat colours through
// lossless H.264 (crf 0) come back within the 8-bit YUV round trip (measured at most 1 level;
// tolerance 2). A BT.601 matrix by mistake would move saturated red by about 15 levels.
TEST(Video, Mp4ColoursFollowTheTaggedMatrix) {
  const fs::path dir = testing::make_temp_dir("mp4colour");
  const std::vector<Rgb> colours = {{204, 38, 38}, {38, 77, 204}, {140, 179, 115}, {255, 255, 255}, {0, 0, 0}, {237, 245, 255}};
  const int w = 64, h = 64;
  std::vector<std::vector<uint8_t>> frames;
  for (const Rgb& c : colours) {
    std::vector<uint8_t> f(size_t(w) * h * 3);
    for (size_t i = 0; i < f.size(); i += 3) {
      f[i] = uint8_t(c.r);
      f[i + 1] = uint8_t(c.g);
      f[i + 2] = uint8_t(c.b);
    }
    frames.push_back(std::move(f));
  }
  VideoOptions lossless;
  lossless.crf = 0;
  {
    VideoWriter v(dir / "flat.mp4", w, h, lossless);
    for (const auto& f : frames) v.write(f);
    v.finish();
  }
  const DecodedVideo d = decode_video(dir / "flat.mp4");
  ASSERT_EQ(d.frames.size(), colours.size());
  for (size_t k = 0; k < colours.size(); ++k)
    EXPECT_LE(distance(pixel(d.frames[k], w, {32.5, 32.5}), colours[k]), 2) << k;
  fs::remove_all(dir);
}

// GIF: flat colours map exactly; edge pixels go to the nearest palette colour. Measured worst RMS
// 0.97 levels on these 160x120 frames, consecutive frames differ by at least 6.1: tolerance 3
// (3x the residual, below half the frame-to-frame difference).
TEST(Video, GifRoundTripsFramesWithinThePaletteError) {
  const fs::path dir = testing::make_temp_dir("gif");
  const int w = 160, h = 120, n = 8;
  const auto frames = swing_frames(n, w, h);
  VideoOptions options;
  options.fps = 20;
  {
    VideoWriter v(dir / "swing.gif", w, h, options);
    for (const auto& f : frames) v.write(f);
    v.finish();
  }
  const DecodedVideo d = decode_video(dir / "swing.gif");
  EXPECT_EQ(d.width, w);
  EXPECT_EQ(d.height, h);
  ASSERT_EQ(d.frames.size(), size_t(n));
  double worst = 0;
  double nearest_other = 1e9;
  for (int k = 0; k < n; ++k) worst = std::max(worst, rms(d.frames[k], frames[k]));
  for (int k = 1; k < n; ++k) nearest_other = std::min(nearest_other, rms(frames[k], frames[k - 1]));
  report("gif_worst_rms", worst);
  report("gif_neighbour_frame_rms", nearest_other);
  EXPECT_LT(worst, 3.0);
  fs::remove_all(dir);
}

// A colour that first appears after frame 0 (the force arrow of the first step) gets a palette
// entry of its own: its pixels come back within 4 levels instead of the cube's up to 42.
TEST(Video, GifPaletteAdaptsToColoursThatAppearLater) {
  const fs::path dir = testing::make_temp_dir("gifnew");
  const int w = 160, h = 120;
  auto env = make_environment("pendulum", "analytic", {{"noise_amplitude", "0"}});
  std::vector<double> obs(2);
  env->reset(1, obs);
  env->set_state(std::vector<double>{0.05, 0, 0, 0});
  Renderer r(w, h);
  std::vector<std::vector<uint8_t>> frames;
  Scene scene;
  for (int k = 0; k < 4; ++k) {
    if (k > 0) env->step(2, obs);
    scene.clear();
    env->describe(scene);
    const auto rgb = r.draw(scene);
    frames.emplace_back(rgb.begin(), rgb.end());
  }
  {
    VideoWriter v(dir / "arrow.gif", w, h);
    for (const auto& f : frames) v.write(f);
    v.finish();
  }
  const DecodedVideo d = decode_video(dir / "arrow.gif");
  ASSERT_EQ(d.frames.size(), frames.size());
  const Rgb arrow = rgb8({0.8f, 0.15f, 0.15f, 1});
  int arrow_pixels = 0, worst = 0;
  for (size_t k = 1; k < frames.size(); ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (distance(pixel(frames[k], w, {x + 0.5, y + 0.5}), arrow) == 0) {
          ++arrow_pixels;
          worst = std::max(worst, distance(pixel(d.frames[k], w, {x + 0.5, y + 0.5}), arrow));
        }
  EXPECT_GT(arrow_pixels, 30);
  EXPECT_LE(worst, 4);
  fs::remove_all(dir);
}

TEST(Video, AnUnfinishedVideoLeavesNoFile) {
  const fs::path dir = testing::make_temp_dir("unfinished");
  const auto frames = swing_frames(3, 64, 48);
  for (const char* name : {"a.mp4", "a.gif"}) {
    VideoWriter v(dir / name, 64, 48);
    for (const auto& f : frames) v.write(f);
  }
  EXPECT_TRUE(folder_listing(dir).empty());
  fs::remove_all(dir);
}

TEST(Video, RejectsBadOutputsWithClearMessages) {
  const fs::path dir = testing::make_temp_dir("badvideo");
  auto message = [&](const fs::path& p, int w, int h, VideoOptions o = {}) -> std::string {
    try {
      VideoWriter v(p, w, h, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(message(dir / "a.avi", 64, 48).find("unknown extension '.avi'; valid: .mp4 (H.264), .gif"), std::string::npos);
  EXPECT_NE(message("/nonexistent/dir/a.mp4", 64, 48).find("folder '/nonexistent/dir' does not exist"), std::string::npos);
  EXPECT_NE(message(dir / "a.mp4", 65, 48).find("needs an even width and height; got 65x48"), std::string::npos);
  EXPECT_NE(message(dir / "a.mp4", 0, 48).find("must be integers in [16, 8192]"), std::string::npos);
  VideoOptions fast;
  fast.fps = 60;
  EXPECT_NE(message(dir / "a.gif", 64, 48, fast).find("fps 60 is invalid; expected an integer in [1, 50]"), std::string::npos);
  VideoOptions preset;
  preset.preset = "warp9";
  EXPECT_NE(message(dir / "a.mp4", 64, 48, preset).find("the encoder rejects the settings (preset 'warp9'"), std::string::npos);
  EXPECT_NE(message("/proc/a.mp4", 64, 48).find("cannot write in folder '/proc'"), std::string::npos);
  EXPECT_TRUE(folder_listing(dir).empty());
  fs::remove_all(dir);
}

TEST(Output, SinksFollowTheOutputName) {
  const fs::path dir = testing::make_temp_dir("sinks");
  EXPECT_EQ(open_frame_sink((dir / "v.mp4").string(), 64, 48)->description(), (dir / "v.mp4").string());
  EXPECT_EQ(open_frame_sink((dir / "v.GIF").string(), 64, 48)->description(), (dir / "v.GIF").string());
  EXPECT_EQ(open_frame_sink((dir / "p_%03d.png").string(), 64, 48)->description(), (dir / "p_%03d.png").string());
  EXPECT_EQ(open_frame_sink((dir / "frames").string(), 64, 48)->description(), (dir / "frames" / "frame_%05d.png").string());
  EXPECT_TRUE(fs::is_directory(dir / "frames"));
  EXPECT_THROW(open_frame_sink((dir / "v.webm").string(), 64, 48), InputError);
  EXPECT_THROW(open_frame_sink((dir / "v.png").string(), 64, 48), InputError);
  EXPECT_THROW(open_frame_sink((dir / "missing" / "deeper" / "frames").string(), 64, 48), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
