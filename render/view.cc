#include "render/view.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cipg {

ViewTransform fit_view(Vec2 view_min, Vec2 view_max, int width, int height) {
  const double w = view_max.x - view_min.x, h = view_max.y - view_min.y;
  if (!(w > 0) || !(h > 0) || !std::isfinite(w) || !std::isfinite(h))
    throw std::invalid_argument("scene view rectangle [" + std::to_string(view_min.x) + ", " +
                                std::to_string(view_max.x) + "] x [" + std::to_string(view_min.y) + ", " +
                                std::to_string(view_max.y) + "] is empty or not finite");
  if (width <= 0 || height <= 0) throw std::invalid_argument("fit_view: frame size must be positive");
  ViewTransform t;
  t.scale = std::min(width / w, height / h);
  const double cx = 0.5 * (view_min.x + view_max.x), cy = 0.5 * (view_min.y + view_max.y);
  t.left = cx - 0.5 * width / t.scale;
  t.top = cy + 0.5 * height / t.scale;
  return t;
}

}  // namespace cipg
