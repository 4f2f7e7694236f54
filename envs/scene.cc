#include "envs/scene.h"

namespace cipg {

void Scene::rect(Vec2 center, Vec2 half_size, double angle, Color fill) {
  Primitive p;
  p.kind = Primitive::Kind::kRect;
  p.points = {center};
  p.half_size = half_size;
  p.angle = angle;
  p.color = fill;
  primitives.push_back(std::move(p));
}

void Scene::circle(Vec2 center, double radius, Color fill) {
  Primitive p;
  p.kind = Primitive::Kind::kCircle;
  p.points = {center};
  p.radius = radius;
  p.color = fill;
  primitives.push_back(std::move(p));
}

void Scene::polyline(std::vector<Vec2> points, double width, Color stroke, bool closed) {
  Primitive p;
  p.kind = Primitive::Kind::kPolyline;
  p.points = std::move(points);
  p.width = width;
  p.closed = closed;
  p.color = stroke;
  primitives.push_back(std::move(p));
}

void Scene::polygon(std::vector<Vec2> points, Color fill) {
  Primitive p;
  p.kind = Primitive::Kind::kPolygon;
  p.points = std::move(points);
  p.color = fill;
  primitives.push_back(std::move(p));
}

void Scene::arrow(Vec2 tail, Vec2 head, double width, Color fill) {
  Primitive p;
  p.kind = Primitive::Kind::kArrow;
  p.points = {tail, head};
  p.width = width;
  p.color = fill;
  primitives.push_back(std::move(p));
}

void Scene::label(Vec2 anchor, std::string text, double height, Color fill, double align) {
  Primitive p;
  p.kind = Primitive::Kind::kText;
  p.points = {anchor};
  p.text = std::move(text);
  p.height = height;
  p.align = align;
  p.color = fill;
  primitives.push_back(std::move(p));
}

}  // namespace cipg
