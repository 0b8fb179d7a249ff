#include "engine/robot/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw EngineError(ErrorCode::InvalidArgument, "footprint: " + what);
}

}  // namespace

Footprint::Footprint(Kind kind, ConvexPolygon body, double inner, double outer)
    : kind_(kind), body_(body), inner_(inner), outer_(outer) {}

Footprint Footprint::circle(double radius) {
  require(std::isfinite(radius) && radius >= 0.0 && radius <= 10.0, "a circle's radius must be in [0, 10] m");
  return Footprint(Kind::Circle, ConvexPolygon{}, radius, radius);
}

Footprint Footprint::rectangle(double length, double width, double offset) {
  require(std::isfinite(length) && length > 0.0 && length <= 20.0, "length must be in (0, 20] m");
  require(std::isfinite(width) && width > 0.0 && width <= 20.0, "width must be in (0, 20] m");
  require(std::isfinite(offset) && std::abs(offset) < 0.5 * length,
          "the rotation centre's offset must be less than half the length");
  const double back = -0.5 * length - offset, front = 0.5 * length - offset, side = 0.5 * width;
  const Point2 corners[4] = {{back, -side}, {front, -side}, {front, side}, {back, side}};
  Footprint f = polygon(corners);
  f.kind_ = Kind::Rectangle;
  f.length_ = length;
  f.width_ = width;
  f.offset_ = offset;
  f.back_ = back;
  f.front_ = front;
  return f;
}

double Footprint::distance_to(Point2 q) const {
  switch (kind_) {
    case Kind::Circle: return std::max(0.0, std::hypot(q.x, q.y) - outer_);
    case Kind::Rectangle: {
      const double dx = std::max(std::max(back_ - q.x, 0.0), q.x - front_);
      const double dy = std::max(std::abs(q.y) - 0.5 * width_, 0.0);
      return std::sqrt(dx * dx + dy * dy);
    }
    case Kind::Polygon: break;
  }
  return distance(body_, q);
}

Footprint Footprint::polygon(std::span<const Point2> points) {
  const ConvexPolygon body = make_convex_polygon(points, "footprint");
  const double inner = inner_radius_about_origin(body);
  require(inner > 1e-6, "the rotation centre (0, 0) must lie inside the polygon");
  return Footprint(Kind::Polygon, body, inner, outer_radius_about_origin(body));
}

bool operator==(const Footprint& a, const Footprint& b) {
  if (a.kind_ != b.kind_) return false;
  if (a.kind_ == Footprint::Kind::Circle) return a.outer_ == b.outer_;
  if (a.body_.n != b.body_.n) return false;
  for (int i = 0; i < a.body_.n; ++i) {
    if (!(a.body_.v[i] == b.body_.v[i])) return false;
  }
  return true;
}

}  // namespace drift
