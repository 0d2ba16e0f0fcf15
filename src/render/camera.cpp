// Camera fitting and projection: no OpenGL, so it is built and tested without a GL context.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

#include "render/render_detail.h"
#include "warpkit/render/render.h"

namespace warpkit::render {

using detail::kDegree;
using detail::kMaxSide;
using detail::require;

namespace {

/// (right, up, toward the viewer) of the model frame for RenderOptions::up, right-handed.
std::array<Vec3, 3> model_frame(Axis up) {
  if (up == Axis::z) return {Vec3::UnitX(), Vec3::UnitZ(), Vec3(-Vec3::UnitY())};
  if (up == Axis::x) return {Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY()};
  return {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
}

/// The camera's orientation: unit direction from the target to the eye, and the image axes.
struct Orientation {
  Vec3 to_eye, right, up;
};

Orientation orientation(const RenderOptions& o) {
  double azimuth = 0.0, elevation = 0.0;  // degrees
  switch (o.view) {
    case View::iso:
      azimuth = 45.0, elevation = std::atan(1.0 / std::sqrt(2.0)) / kDegree;
      break;
    case View::front:
      break;
    case View::side:
      azimuth = 90.0;
      break;
    case View::top:
      elevation = 90.0;
      break;
    case View::orbit:
      azimuth = o.azimuth, elevation = std::clamp(o.elevation, -90.0, 90.0);
      break;
  }
  const auto [r, u, t] = model_frame(o.up);
  const double az = azimuth * kDegree, el = elevation * kDegree;
  Orientation result;
  result.to_eye =
      (std::cos(el) * (std::sin(az) * r + std::cos(az) * t) + std::sin(el) * u).normalized();
  const Vec3 across = u.cross(result.to_eye);
  // Looking straight down or up the image right is the azimuth's tangent direction.
  result.right =
      across.norm() > 1e-6 ? across.normalized() : Vec3(std::cos(az) * r - std::sin(az) * t);
  result.up = result.to_eye.cross(result.right).normalized();
  return result;
}

}  // namespace

namespace detail {

void validate(const RenderOptions& o) {
  require(o.width >= 1 && o.width <= kMaxSide && o.height >= 1 && o.height <= kMaxSide,
          "size must be within 1..16384 pixels, got " + std::to_string(o.width) + "x" +
              std::to_string(o.height));
  require(o.supersampling >= 1 && o.supersampling <= 4,
          "supersampling must be within 1..4, got " + std::to_string(o.supersampling));
  require(std::isfinite(o.field_of_view) && o.field_of_view > 0.0 && o.field_of_view < 120.0,
          "field_of_view must be within (0, 120) degrees, got " + std::to_string(o.field_of_view));
  require(std::isfinite(o.margin) && o.margin >= 0.0 && o.margin <= 0.4,
          "margin must be within [0, 0.4], got " + std::to_string(o.margin));
  require(std::isfinite(o.azimuth) && std::isfinite(o.elevation),
          "azimuth and elevation must be finite");
}

void gather(const Scene& scene, std::vector<FitPoint>* out) {
  auto add_rows = [&](const PointMatrix& m, double radius, const char* what) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const Vec3 p = m.row(i).transpose();
      if (!finite(p))
        require(false, std::string(what) + " point " + std::to_string(i) + " is not finite");
      if (out) out->push_back({p, radius});
    }
  };
  for (const SceneMesh& m : scene.meshes) add_rows(m.mesh.positions, 0.0, "mesh");
  for (const InfluenceRegion& r : scene.influences) {
    require(std::isfinite(r.radius) && r.radius > 0.0, "influence radius must be positive");
    add_rows(r.centerline, r.radius, "influence centreline");
  }
  for (const Polyline& l : scene.polylines) add_rows(l.points, 0.0, "polyline");
  for (const PointMarkers& m : scene.points) add_rows(m.points, 0.0, "marker");
}

Camera fit(const std::vector<const Scene*>& scenes, const RenderOptions& o) {
  validate(o);
  std::vector<FitPoint> points;
  for (const Scene* s : scenes) gather(*s, &points);
  require(!points.empty(),
          "the scene draws nothing (no mesh vertices, overlay points or influence regions)");
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const FitPoint& f : points) {
    lo = lo.cwiseMin(f.p - Vec3::Constant(f.radius));
    hi = hi.cwiseMax(f.p + Vec3::Constant(f.radius));
  }
  const Vec3 centre = 0.5 * (lo + hi);
  double extent = 0.5 * (hi - lo).maxCoeff();
  if (!(extent > 0.0)) {  // a single point: frame a unit cube around it
    for (FitPoint& f : points) f.radius = 0.5;
    extent = 0.5;
  }

  const Orientation v = orientation(o);
  // Image-plane coordinates relative to the box centre; recentre on the projected extent.
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  double z_lo = x_lo, z_hi = -x_lo;
  for (const FitPoint& f : points) {
    const Vec3 q = f.p - centre;
    x_lo = std::min(x_lo, q.dot(v.right) - f.radius),
    x_hi = std::max(x_hi, q.dot(v.right) + f.radius);
    y_lo = std::min(y_lo, q.dot(v.up) - f.radius), y_hi = std::max(y_hi, q.dot(v.up) + f.radius);
    z_lo = std::min(z_lo, q.dot(v.to_eye) - f.radius),
    z_hi = std::max(z_hi, q.dot(v.to_eye) + f.radius);
  }
  const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
  const double aspect = double(o.width) / o.height;
  const double fill = 1.0 - 2.0 * o.margin;

  Camera c;
  c.projection = o.projection;
  c.field_of_view = o.field_of_view;
  c.width = o.width;
  c.height = o.height;
  c.right = v.right;
  c.up = v.up;
  c.target = centre + cx * v.right + cy * v.up;
  double distance = 0.0;
  if (o.projection == Projection::perspective) {
    // Every point must satisfy |x| ≤ (d − z)·tan(fov/2)·aspect·fill and likewise for y, with z
    // its height towards the eye: d ≥ z + |x| / (tan·fill) for each point and axis.
    const double tan_v = std::tan(0.5 * o.field_of_view * kDegree), tan_h = tan_v * aspect;
    for (const FitPoint& f : points) {
      const Vec3 q = f.p - centre;
      const double x = std::abs(q.dot(v.right) - cx) + f.radius,
                   y = std::abs(q.dot(v.up) - cy) + f.radius;
      const double z = q.dot(v.to_eye) + f.radius;
      distance = std::max({distance, z + x / (tan_h * fill), z + y / (tan_v * fill)});
    }
    distance = std::max(distance, z_hi + 0.05 * extent);
    c.half_height = distance * tan_v;
  } else {
    c.half_height = std::max({0.5 * (y_hi - y_lo), 0.5 * (x_hi - x_lo) / aspect, 1e-300}) / fill;
    distance = z_hi + extent;
  }
  c.eye = c.target + distance * v.to_eye;
  // Everything lies between the distances d − z_hi and d − z_lo in front of the eye.
  c.near = 0.5 * (distance - z_hi);
  c.far = (distance - z_lo) + 0.5 * (distance - z_hi);
  return c;
}

double tan_half_fov(const Camera& c) { return std::tan(0.5 * c.field_of_view * kDegree); }

double ndc_depth(const Camera& c, double depth) {
  const double n = c.near, f = c.far;
  const double z = c.projection == Projection::perspective
                       ? (f + n) / (f - n) - 2.0 * f * n / ((f - n) * depth)
                       : (2.0 * depth - f - n) / (f - n);
  return std::clamp(z, -1.0, 1.0);
}

}  // namespace detail

Vec3 project(const Camera& c, const Vec3& point) {
  const Vec3 e = point - c.eye;
  const double x = e.dot(c.right), y = e.dot(c.up), depth = e.dot(c.forward());
  const double aspect = double(c.width) / c.height;
  double nx, ny;
  if (c.projection == Projection::perspective) {
    if (!(depth > 0.0)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return Vec3(nan, nan, depth);
    }
    const double t = detail::tan_half_fov(c);
    nx = x / (depth * t * aspect);
    ny = y / (depth * t);
  } else {
    nx = x / (c.half_height * aspect);
    ny = y / c.half_height;
  }
  return Vec3(0.5 * (nx + 1.0) * c.width, 0.5 * (1.0 - ny) * c.height, depth);
}

void parse_view(const std::string& text, RenderOptions& options) {
  if (text == "iso")
    options.view = View::iso;
  else if (text == "front")
    options.view = View::front;
  else if (text == "side")
    options.view = View::side;
  else if (text == "top")
    options.view = View::top;
  else {
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double azimuth = 0.0, elevation = 0.0;
    char comma = 0;
    if (!(in >> azimuth >> comma >> elevation) || comma != ',' || !(in >> std::ws).eof() ||
        !std::isfinite(azimuth) || !std::isfinite(elevation))
      throw std::invalid_argument(
          "view \"" + text + "\": expected iso, front, side, top or AZIMUTH,ELEVATION in degrees");
    options.view = View::orbit;
    options.azimuth = azimuth;
    options.elevation = elevation;
  }
}

void parse_size(const std::string& text, RenderOptions& options) {
  std::istringstream in(text);
  long width = 0, height = 0;
  char times = 0;
  if (!(in >> width >> times >> height) || (times != 'x' && times != 'X') ||
      !(in >> std::ws).eof() || width < 1 || height < 1 || width > kMaxSide || height > kMaxSide ||
      text.find_first_of("+-") != std::string::npos)
    throw std::invalid_argument("size \"" + text +
                                "\": expected WIDTHxHEIGHT in pixels, each 1..16384");
  options.width = static_cast<int>(width);
  options.height = static_cast<int>(height);
}

Camera fit_camera(const Scene& scene, const RenderOptions& options) {
  return detail::fit({&scene}, options);
}

}  // namespace warpkit::render

namespace warpkit::render {

Colour heat_colour(double w) {
  // Moreland, "Diverging Color Maps for Scientific Visualization" (2009): the cool-warm map's
  // ends and middle; linear in between is close enough for a weight map's reading.
  constexpr Colour cool{0.230, 0.299, 0.754}, middle{0.865, 0.865, 0.865},
      warm{0.706, 0.016, 0.150};
  if (!(w > 0)) return cool;  // NaN too
  if (w >= 1) return warm;
  const Colour& a = w < 0.5 ? cool : middle;
  const Colour& b = w < 0.5 ? middle : warm;
  const double t = w < 0.5 ? 2 * w : 2 * w - 1;
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

}  // namespace warpkit::render
