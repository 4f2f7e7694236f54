#pragma once
// The world-to-pixel map of a frame: a Scene's view rectangle fitted into a width x height image.

#include "envs/scene.h"

namespace cipg {

/// Uniform (aspect-preserving) map from world coordinates to pixel coordinates of a frame.
/// Pixel coordinates: x to the right, y down, origin at the top-left corner of the image; pixel
/// (column i, row j) covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
///   pixel.x = (world.x - left) * scale,   pixel.y = (top - world.y) * scale
struct ViewTransform {
  double scale = 1;  ///< pixels per world unit (the same on both axes)
  double left = 0;   ///< world x of the image's left edge
  double top = 0;    ///< world y of the image's top edge

  /// Pixel coordinates of world point `w`.
  Vec2 to_pixel(Vec2 w) const { return {(w.x - left) * scale, (top - w.y) * scale}; }
  /// World coordinates of pixel-space point `p`.
  Vec2 to_world(Vec2 p) const { return {left + p.x / scale, top - p.y / scale}; }
};

/// Fits the rectangle [view_min, view_max] into a width x height frame, centred, keeping the aspect
/// ratio: the view is expanded along the shorter side (never cropped), so the scene's background
/// fills the whole frame. Throws std::invalid_argument on an empty or non-finite rectangle.
ViewTransform fit_view(Vec2 view_min, Vec2 view_max, int width, int height);

/// fit_view of `scene`'s view rectangle.
inline ViewTransform fit_view(const Scene& scene, int width, int height) {
  return fit_view(scene.view_min, scene.view_max, width, height);
}

}  // namespace cipg
