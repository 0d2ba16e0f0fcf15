#include "warpkit/implicit/field.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "warpkit/core/errors.h"

namespace warpkit::implicit {

namespace {

// Eigen's allFinite() computes x − x, which raises FE_INVALID on ±∞: test componentwise.
bool all_finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

constexpr double infinity = std::numeric_limits<double>::infinity();

// One tight loop per batch over a per-point function `eval(p, gradient_or_null) -> value`.
template <class Eval>
void loop_values(ConstPointsView points, double* values, const Eval& eval) {
  const Eigen::Index n = points.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) values[i] = eval(points.row(i).transpose(), nullptr);
}

template <class Eval>
void loop_gradients(ConstPointsView points, double* values, PointsView gradients, const Eval& eval) {
  const Eigen::Index n = points.rows();
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) {
    Vec3 g;
    values[i] = eval(points.row(i).transpose(), &g);
    gradients.row(i) = g.transpose();
  }
}

/// `message` is "node: what is wrong"; thrown as the library's constructor error (docs/errors.md),
/// InputError with the file "<node>": `<sphere>: radius must be > 0`.
void require(bool condition, const std::string& message) {
  if (condition) return;
  const std::size_t colon = message.find(": ");
  throw InputError::in_file("<" + message.substr(0, colon) + ">", message.substr(colon + 2));
}

Vec3 unit_axis(const Vec3& axis, const char* node) {
  const double len = axis.norm();
  require(std::isfinite(len) && len > 0, std::string(node) + ": axis must not be the zero vector");
  return axis / len;
}

// A unit vector perpendicular to the unit vector a.
Vec3 perpendicular(const Vec3& a) {
  const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(helper).normalized();
}

double sign_of(double x) { return x < 0 ? -1.0 : 1.0; }

// Cylindrical coordinates of d about the unit axis a: height h along a, distance rho from the
// axis and the unit radial direction u (`perp` on the axis, where every direction is radial).
struct Axial {
  double h, rho;
  Vec3 u;
};
Axial axial(const Vec3& d, const Vec3& a, const Vec3& perp) {
  const double h = d.dot(a);
  const Vec3 radial = d - h * a;
  const double rho = radial.norm();
  return {h, rho, rho > 0 ? Vec3(radial / rho) : perp};
}

// Half-extent along each world axis of a circle of radius 1 perpendicular to the unit axis a.
Vec3 circle_extent(const Vec3& a) { return (Vec3::Ones() - a.cwiseProduct(a)).cwiseMax(0.0).cwiseSqrt(); }

Bounds box_around(const Vec3& center, const Vec3& half) { return {center - half, center + half}; }

// --- Eberly's closest point on an ellipse/ellipsoid, first octant, semi-axes sorted e0 ≥ e1 ≥ e2.
// ("Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid", D. Eberly, 2013.)
// The closest point is x_i = r_i y_i / (s + r_i) where s is the unique root of
// F(s) = Σ (r_i z_i / (s + r_i))² − 1 on (−1, ∞); F is decreasing there, so bisection is exact.
constexpr int ellipsoid_bisections = 1100;  // more than enough to exhaust double precision
constexpr double bisection_stop = 2.0 * std::numeric_limits<double>::epsilon();

double ellipse_root(double r0, double z0, double z1, double g) {
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0, s1 = g < 0 ? 0.0 : std::hypot(n0, z1) - 1.0, s = 0.0;
  for (int i = 0; i < ellipsoid_bisections; ++i) {
    s = 0.5 * (s0 + s1);
    // x_i = r_i y_i / (s + r_i) needs s only to rounding relative to s + 1 (the smallest s + r_i).
    if (s == s0 || s == s1 || s1 - s0 <= bisection_stop * (s0 + 1.0)) break;
    const double a = n0 / (s + r0), b = z1 / (s + 1.0);
    const double f = a * a + b * b - 1.0;
    if (f > 0) s0 = s;
    else if (f < 0) s1 = s;
    else break;
  }
  return s;
}

double ellipsoid_root(double r0, double r1, double z0, double z1, double z2, double g) {
  const double n0 = r0 * z0, n1 = r1 * z1;
  double s0 = z2 - 1.0, s1 = g < 0 ? 0.0 : Vec3(n0, n1, z2).norm() - 1.0, s = 0.0;
  for (int i = 0; i < ellipsoid_bisections; ++i) {
    s = 0.5 * (s0 + s1);
    // x_i = r_i y_i / (s + r_i) needs s only to rounding relative to s + 1 (the smallest s + r_i).
    if (s == s0 || s == s1 || s1 - s0 <= bisection_stop * (s0 + 1.0)) break;
    const double a = n0 / (s + r0), b = n1 / (s + r1), c = z2 / (s + 1.0);
    const double f = a * a + b * b + c * c - 1.0;
    if (f > 0) s0 = s;
    else if (f < 0) s1 = s;
    else break;
  }
  return s;
}

// Closest point (x0, x1) on the ellipse with semi-axes e0 ≥ e1 to (y0, y1), y ≥ 0.
void closest_on_ellipse(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0) {
        const double r0 = (e0 / e1) * (e0 / e1);
        const double s = ellipse_root(r0, z0, z1, g);
        x0 = r0 * y0 / (s + r0);
        x1 = y1 / (s + 1.0);
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {
      x0 = 0;
      x1 = e1;
    }
    return;
  }
  // y1 = 0: on the major axis; inside the evolute the closest point leaves the axis.
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    x0 = e0 * xde0;
    x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
  } else {
    x0 = e0;
    x1 = 0;
  }
}

// Closest point on the ellipsoid with semi-axes e0 ≥ e1 ≥ e2 to y ≥ 0 (componentwise).
Vec3 closest_on_ellipsoid(const Vec3& e, const Vec3& y) {
  Vec3 x;
  if (y[2] > 0) {
    if (y[1] > 0) {
      if (y[0] > 0) {
        const Vec3 z = y.cwiseQuotient(e);
        const double g = z.squaredNorm() - 1.0;
        if (g != 0) {
          const double r0 = (e[0] / e[2]) * (e[0] / e[2]), r1 = (e[1] / e[2]) * (e[1] / e[2]);
          const double s = ellipsoid_root(r0, r1, z[0], z[1], z[2], g);
          x = Vec3(r0 * y[0] / (s + r0), r1 * y[1] / (s + r1), y[2] / (s + 1.0));
        } else {
          x = y;
        }
      } else {
        x[0] = 0;
        closest_on_ellipse(e[1], e[2], y[1], y[2], x[1], x[2]);
      }
    } else if (y[0] > 0) {
      x[1] = 0;
      closest_on_ellipse(e[0], e[2], y[0], y[2], x[0], x[2]);
    } else {
      x = Vec3(0, 0, e[2]);
    }
    return x;
  }
  // y2 = 0: in the plane of the two larger axes; near the medial disk the closest point leaves it.
  const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
  const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0) return Vec3(e[0] * xde0, e[1] * xde1, e[2] * std::sqrt(discr));
  }
  x[2] = 0;
  closest_on_ellipse(e[0], e[1], y[0], y[1], x[0], x[1]);
  return x;
}

// Polynomial smooth minimum (Quilez) of a and b with blend k, with the weight w of b's gradient.
double smooth_min(double a, double b, double k, double& w_b) {
  if (k <= 0 || std::isinf(a) || std::isinf(b)) {
    w_b = b < a ? 1.0 : 0.0;
    return std::min(a, b);
  }
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  // d smin / d(larger) = h/2, d smin / d(smaller) = 1 − h/2.
  w_b = b < a ? 1.0 - 0.5 * h : 0.5 * h;
  return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

// --- Bounds --------------------------------------------------------------------------------

Bounds Bounds::infinite() { return {Vec3::Constant(-infinity), Vec3::Constant(infinity)}; }

bool Bounds::finite() const { return !empty() && all_finite(min) && all_finite(max); }

Bounds Bounds::merged(const Bounds& other) const {
  if (empty()) return other;
  if (other.empty()) return *this;
  return {min.cwiseMin(other.min), max.cwiseMax(other.max)};
}

Bounds Bounds::intersected(const Bounds& other) const {
  return {min.cwiseMax(other.min), max.cwiseMin(other.max)};
}

Bounds Bounds::padded(double margin) const {
  if (empty()) return *this;
  return {min.array() - margin, max.array() + margin};
}

// --- Field ---------------------------------------------------------------------------------

double Field::value(const Vec3& p) const {
  double v;
  values(ConstPointsView(p.data(), 1, 3), &v);
  return v;
}

Vec3 Field::gradient(const Vec3& p) const {
  double v;
  Vec3 g;
  gradients(ConstPointsView(p.data(), 1, 3), &v, PointsView(g.data(), 1, 3));
  return g;
}

// --- Sphere --------------------------------------------------------------------------------

Sphere::Sphere(const Vec3& center, double radius) : center_(center), radius_(radius) {
  require(radius > 0 && std::isfinite(radius), "sphere: radius must be > 0");
}

namespace {
struct SphereEval {
  Vec3 c;
  double r;
  double operator()(const Vec3& p, Vec3* g) const {
    const Vec3 d = p - c;
    const double len = d.norm();
    if (g) *g = len > 0 ? Vec3(d / len) : Vec3::UnitZ();
    return len - r;
  }
};
}  // namespace

void Sphere::values(ConstPointsView points, double* values) const {
  loop_values(points, values, SphereEval{center_, radius_});
}
void Sphere::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, SphereEval{center_, radius_});
}
Bounds Sphere::bounds() const { return box_around(center_, Vec3::Constant(radius_)); }

// --- Ellipsoid -----------------------------------------------------------------------------

Ellipsoid::Ellipsoid(const Vec3& center, const Vec3& radii) : center_(center), radii_(radii) {
  require(all_finite(radii) && radii.minCoeff() > 0, "ellipsoid: every radius must be > 0");
}

namespace {
struct EllipsoidEval {
  Vec3 c;
  Vec3 e;                  // semi-axes sorted e0 ≥ e1 ≥ e2
  std::array<int, 3> axis; // e[k] is the radius along world axis axis[k]
  double operator()(const Vec3& p, Vec3* g) const {
    const Vec3 d = p - c;
    Vec3 y, s;
    for (int k = 0; k < 3; ++k) {
      y[k] = std::abs(d[axis[k]]);
      s[k] = sign_of(d[axis[k]]);
    }
    const Vec3 x = closest_on_ellipsoid(e, y);
    const double dist = (x - y).norm();
    const bool inside = y.cwiseQuotient(e).squaredNorm() < 1.0;
    if (g) {
      // The signed distance's gradient is the outward unit normal at the closest point.
      const Vec3 n = x.cwiseQuotient(e.cwiseProduct(e)).normalized();
      for (int k = 0; k < 3; ++k) (*g)[axis[k]] = s[k] * n[k];
    }
    return inside ? -dist : dist;
  }
};

EllipsoidEval ellipsoid_eval(const Vec3& center, const Vec3& radii) {
  EllipsoidEval ev{center, Vec3::Zero(), {0, 1, 2}};
  std::stable_sort(ev.axis.begin(), ev.axis.end(), [&](int a, int b) { return radii[a] > radii[b]; });
  for (int k = 0; k < 3; ++k) ev.e[k] = radii[ev.axis[k]];
  return ev;
}
}  // namespace

void Ellipsoid::values(ConstPointsView points, double* values) const {
  loop_values(points, values, ellipsoid_eval(center_, radii_));
}
void Ellipsoid::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, ellipsoid_eval(center_, radii_));
}
Bounds Ellipsoid::bounds() const { return box_around(center_, radii_); }

// --- Box -----------------------------------------------------------------------------------

Box::Box(const Vec3& center, const Vec3& size, double rounding)
    : center_(center), half_core_(0.5 * size.array() - rounding), rounding_(rounding) {
  require(all_finite(size) && size.minCoeff() > 0, "box: every size must be > 0");
  require(rounding >= 0 && rounding <= 0.5 * size.minCoeff(),
          "box: rounding must be in [0, min(size)/2]");
}

namespace {
struct BoxEval {
  Vec3 c, half_core;
  double rounding;
  double operator()(const Vec3& p, Vec3* g) const {
    const Vec3 d = p - c;
    const Vec3 q = d.cwiseAbs() - half_core;
    const Vec3 outside = q.cwiseMax(0.0);
    const double out_len = outside.norm();
    Eigen::Index k;
    const double q_max = q.maxCoeff(&k);
    if (g) {
      if (out_len > 0) {
        for (int a = 0; a < 3; ++a) (*g)[a] = sign_of(d[a]) * outside[a] / out_len;
      } else {
        *g = Vec3::Zero();
        (*g)[k] = sign_of(d[k]);  // inside the core: the nearest face's normal
      }
    }
    return out_len + std::min(q_max, 0.0) - rounding;
  }
};
}  // namespace

void Box::values(ConstPointsView points, double* values) const {
  loop_values(points, values, BoxEval{center_, half_core_, rounding_});
}
void Box::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, BoxEval{center_, half_core_, rounding_});
}
Bounds Box::bounds() const { return box_around(center_, half_core_.array() + rounding_); }

// --- Torus ---------------------------------------------------------------------------------

Torus::Torus(const Vec3& center, const Vec3& axis, double major, double minor)
    : center_(center), axis_(unit_axis(axis, "torus")), major_(major), minor_(minor) {
  require(major > 0 && std::isfinite(major), "torus: major radius must be > 0");
  require(minor > 0 && std::isfinite(minor), "torus: minor radius must be > 0");
}

namespace {
struct TorusEval {
  Vec3 c, a, perp;
  double major, minor;
  double operator()(const Vec3& p, Vec3* g) const {
    const auto [h, rho, u] = axial(p - c, a, perp);
    const double s = rho - major;
    const double len = std::hypot(s, h);
    if (g) *g = len > 0 ? Vec3((s * u + h * a) / len) : u;
    return len - minor;
  }
};
}  // namespace

void Torus::values(ConstPointsView points, double* values) const {
  loop_values(points, values, TorusEval{center_, axis_, perpendicular(axis_), major_, minor_});
}
void Torus::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, TorusEval{center_, axis_, perpendicular(axis_), major_, minor_});
}
Bounds Torus::bounds() const {
  // The core circle spans major·sqrt(1 − aᵢ²) along world axis i; the tube adds minor.
  return box_around(center_, (major_ * circle_extent(axis_)).array() + minor_);
}

// --- Cylinder ------------------------------------------------------------------------------

Cylinder::Cylinder(const Vec3& center, const Vec3& axis, double radius, double height)
    : center_(center), axis_(unit_axis(axis, "cylinder")), radius_(radius), half_height_(0.5 * height) {
  require(radius > 0 && std::isfinite(radius), "cylinder: radius must be > 0");
  require(height > 0 && std::isfinite(height), "cylinder: height must be > 0");
}

namespace {
struct CylinderEval {
  Vec3 c, a, perp;
  double radius, half_height;
  double operator()(const Vec3& p, Vec3* g) const {
    const auto [h, rho, u] = axial(p - c, a, perp);
    const double dr = rho - radius, dh = std::abs(h) - half_height;
    const double wr = std::max(dr, 0.0), wh = std::max(dh, 0.0);
    const double out_len = std::hypot(wr, wh);
    if (g) {
      if (out_len > 0) *g = (wr * u + wh * sign_of(h) * a) / out_len;
      else *g = dr > dh ? u : Vec3(sign_of(h) * a);
    }
    return std::min(std::max(dr, dh), 0.0) + out_len;
  }
};
}  // namespace

void Cylinder::values(ConstPointsView points, double* values) const {
  loop_values(points, values, CylinderEval{center_, axis_, perpendicular(axis_), radius_, half_height_});
}
void Cylinder::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients,
                 CylinderEval{center_, axis_, perpendicular(axis_), radius_, half_height_});
}
Bounds Cylinder::bounds() const {
  // Disk of radius r perpendicular to a spans r·sqrt(1 − aᵢ²); the caps add h/2·|aᵢ|.
  return box_around(center_, radius_ * circle_extent(axis_) + half_height_ * axis_.cwiseAbs());
}

// --- Capsule -------------------------------------------------------------------------------

Capsule::Capsule(const Vec3& a, const Vec3& b, double radius) : a_(a), b_(b), radius_(radius) {
  require(radius > 0 && std::isfinite(radius), "capsule: radius must be > 0");
}

namespace {
struct CapsuleEval {
  Vec3 a, ab;
  double ab2, radius;
  double operator()(const Vec3& p, Vec3* g) const {
    const Vec3 ap = p - a;
    const double t = ab2 > 0 ? std::clamp(ap.dot(ab) / ab2, 0.0, 1.0) : 0.0;
    const Vec3 d = ap - t * ab;
    const double len = d.norm();
    if (g) *g = len > 0 ? Vec3(d / len) : Vec3::UnitZ();
    return len - radius;
  }
};
}  // namespace

void Capsule::values(ConstPointsView points, double* values) const {
  loop_values(points, values, CapsuleEval{a_, b_ - a_, (b_ - a_).squaredNorm(), radius_});
}
void Capsule::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, CapsuleEval{a_, b_ - a_, (b_ - a_).squaredNorm(), radius_});
}
Bounds Capsule::bounds() const {
  return Bounds{a_.cwiseMin(b_), a_.cwiseMax(b_)}.padded(radius_);
}

// --- Plane ---------------------------------------------------------------------------------

Plane::Plane(const Vec3& normal, double offset) : normal_(unit_axis(normal, "plane")), offset_(offset) {
  require(std::isfinite(offset), "plane: offset must be finite");
}

void Plane::values(ConstPointsView points, double* values) const {
  const Eigen::Index n = points.rows();
  for (Eigen::Index i = 0; i < n; ++i) values[i] = points.row(i).dot(normal_.transpose()) - offset_;
}
void Plane::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  const Eigen::Index n = points.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    values[i] = points.row(i).dot(normal_.transpose()) - offset_;
    gradients.row(i) = normal_.transpose();
  }
}
Bounds Plane::bounds() const { return Bounds::infinite(); }

// --- Blob ----------------------------------------------------------------------------------

Blob::Blob(std::vector<Vec3> centers, std::vector<double> radii, double iso)
    : centers_(std::move(centers)), radii_(std::move(radii)), iso_(iso) {
  require(!centers_.empty(), "blob: needs at least one centre");
  require(centers_.size() == radii_.size(), "blob: needs as many radii as centres");
  for (double r : radii_) require(r > 0 && std::isfinite(r), "blob: every radius must be > 0");
  require(iso > 0 && std::isfinite(iso), "blob: iso must be > 0");
}

namespace {
struct BlobEval {
  const std::vector<Vec3>* centers;
  const std::vector<double>* radii;
  double iso;
  double operator()(const Vec3& p, Vec3* g) const {
    double density = 0;
    Vec3 grad = Vec3::Zero();
    for (std::size_t c = 0; c < centers->size(); ++c) {
      const Vec3 d = p - (*centers)[c];
      const double r2 = (*radii)[c] * (*radii)[c];
      const double t = d.squaredNorm() / r2;  // (r/R)²
      if (t >= 1.0) continue;
      // Wyvill kernel C = 1 − 4/9 t³ + 17/9 t² − 22/9 t, t = (r/R)²; ∇C = C'(t)·2d/R².
      density += 1.0 + t * (-22.0 / 9.0 + t * (17.0 / 9.0 - 4.0 / 9.0 * t));
      if (g) grad += (-22.0 / 9.0 + t * (34.0 / 9.0 - 12.0 / 9.0 * t)) * (2.0 / r2) * d;
    }
    if (g) *g = -grad;
    return iso - density;
  }
};
}  // namespace

void Blob::values(ConstPointsView points, double* values) const {
  loop_values(points, values, BlobEval{&centers_, &radii_, iso_});
}
void Blob::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  loop_gradients(points, values, gradients, BlobEval{&centers_, &radii_, iso_});
}
std::optional<double> Blob::lipschitz() const {
  // |dC/dr| = (1/R)·|44/9 s − 68/9 s³ + 24/9 s⁵|, s = r/R, peaks at 1.5834297/R where
  // 120 s⁴ − 204 s² + 44 = 0 (C'' = 0); 1.5835 rounds it up. The gradients of overlapping
  // kernels add, so their bounds do.
  constexpr double steepest_slope = 1.5835;
  double sum = 0;
  for (double r : radii_) sum += steepest_slope / r;
  return sum;
}

Bounds Blob::bounds() const {
  // f ≤ 0 needs density ≥ iso > 0, which happens only within some centre's radius.
  Bounds b;
  for (std::size_t c = 0; c < centers_.size(); ++c)
    b = b.merged(box_around(centers_[c], Vec3::Constant(radii_[c])));
  return b;
}

// --- Csg -----------------------------------------------------------------------------------

Csg::Csg(CsgOperation operation, std::vector<FieldPtr> children, double blend)
    : operation_(operation), children_(std::move(children)), blend_(blend) {
  require(!children_.empty(), type() + ": needs at least one child");
  for (const FieldPtr& c : children_) require(c != nullptr, type() + ": null child");
  require(blend >= 0 && std::isfinite(blend), type() + ": blend must be >= 0");
}

std::string Csg::type() const {
  switch (operation_) {
    case CsgOperation::union_: return "union";
    case CsgOperation::intersection: return "intersection";
    case CsgOperation::difference: return "difference";
  }
  return "csg";
}

void Csg::values(ConstPointsView points, double* values) const {
  const Eigen::Index n = points.rows();
  children_.front()->values(points, values);
  if (children_.size() == 1) return;
  std::vector<double> child(static_cast<std::size_t>(n));
  const bool is_union = operation_ == CsgOperation::union_;
  const double s = is_union ? 1.0 : -1.0;  // max(a, b) = −min(−a, −b)
  for (std::size_t c = 1; c < children_.size(); ++c) {
    children_[c]->values(points, child.data());
    // Difference subtracts: max(acc, −f_c) = −min(−acc, f_c).
    const double sc = operation_ == CsgOperation::difference ? 1.0 : s;
    for (Eigen::Index i = 0; i < n; ++i) {
      double w;
      values[i] = s * smooth_min(s * values[i], sc * child[static_cast<std::size_t>(i)], blend_, w);
    }
  }
}

void Csg::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  const Eigen::Index n = points.rows();
  children_.front()->gradients(points, values, gradients);
  if (children_.size() == 1) return;
  std::vector<double> child(static_cast<std::size_t>(n));
  PointMatrix child_gradients(n, 3);
  const bool is_union = operation_ == CsgOperation::union_;
  const double s = is_union ? 1.0 : -1.0;
  for (std::size_t c = 1; c < children_.size(); ++c) {
    children_[c]->gradients(points, child.data(), PointsView(child_gradients.data(), n, 3));
    const double sc = operation_ == CsgOperation::difference ? 1.0 : s;
    for (Eigen::Index i = 0; i < n; ++i) {
      double w;
      values[i] = s * smooth_min(s * values[i], sc * child[static_cast<std::size_t>(i)], blend_, w);
      // The child enters as s·sc·f_c: negated for difference.
      gradients.row(i) = (1.0 - w) * gradients.row(i) + w * (s * sc) * child_gradients.row(i);
    }
  }
}

std::optional<double> Csg::lipschitz() const {
  // min, max and the polynomial smooth min/max have partial derivatives w, 1 − w ∈ [0, 1]:
  // |Δ smin(a, b)| ≤ max(|Δa|, |Δb|), so the fold keeps the largest constant.
  double largest = 0;
  for (const FieldPtr& c : children_) {
    const std::optional<double> l = c->lipschitz();
    if (!l) return std::nullopt;
    largest = std::max(largest, *l);
  }
  return largest;
}

Bounds Csg::bounds() const {
  Bounds b = children_.front()->bounds();
  if (operation_ == CsgOperation::difference) return b;  // max(f₀, …) ≥ f₀: inside ⊂ f₀'s inside
  for (std::size_t c = 1; c < children_.size(); ++c) {
    const Bounds bc = children_[c]->bounds();
    b = operation_ == CsgOperation::union_ ? b.merged(bc) : b.intersected(bc);
  }
  // A smooth union grows the inside where the children are within `blend` of each other; for
  // distance-like children by at most blend/4, padded by the whole blend to be safe.
  if (operation_ == CsgOperation::union_ && blend_ > 0 && children_.size() > 1) b = b.padded(blend_);
  return b;
}

// --- Transform -----------------------------------------------------------------------------

Transform::Transform(FieldPtr child, const Vec3& translate, const Vec3& axis, double angle, double scale)
    : child_(std::move(child)), translate_(translate), scale_(scale) {
  require(child_ != nullptr, "transform: null child");
  require(scale > 0 && std::isfinite(scale), "transform: scale must be > 0");
  require(all_finite(translate) && std::isfinite(angle), "transform: values must be finite");
  rotation_ = angle == 0 ? Mat3::Identity()
                         : Mat3(Eigen::AngleAxisd(angle, unit_axis(axis, "transform")).toRotationMatrix());
}

namespace {
// y = Rᵀ(x − t)/s row by row, each point on its own (the same bits in any batch, so the sparse
// polygoniser's samples equal the dense ones).
PointMatrix to_child(ConstPointsView points, const Vec3& translate, const Mat3& rotation, double scale) {
  const Eigen::Index n = points.rows();
  PointMatrix local(n, 3);
  const Mat3 rt = rotation.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 d = points.row(i).transpose() - translate;
    local.row(i) = ((rt * d) / scale).transpose();
  }
  return local;
}
}  // namespace

void Transform::values(ConstPointsView points, double* values) const {
  const Eigen::Index n = points.rows();
  const PointMatrix local = to_child(points, translate_, rotation_, scale_);
  child_->values(ConstPointsView(local.data(), n, 3), values);
  for (Eigen::Index i = 0; i < n; ++i) values[i] *= scale_;
}

void Transform::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  const Eigen::Index n = points.rows();
  const PointMatrix local = to_child(points, translate_, rotation_, scale_);
  PointMatrix local_gradients(n, 3);
  child_->gradients(ConstPointsView(local.data(), n, 3), values, PointsView(local_gradients.data(), n, 3));
  for (Eigen::Index i = 0; i < n; ++i) {
    values[i] *= scale_;
    gradients.row(i) = (rotation_ * local_gradients.row(i).transpose()).transpose();
  }
}

std::optional<double> Transform::lipschitz() const { return child_->lipschitz(); }

Bounds Transform::bounds() const {
  const Bounds b = child_->bounds();
  if (b.empty()) return b;
  if (!b.finite()) return Bounds::infinite();
  Bounds out;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 y((corner & 1) ? b.max.x() : b.min.x(), (corner & 2) ? b.max.y() : b.min.y(),
                 (corner & 4) ? b.max.z() : b.min.z());
    const Vec3 x = scale_ * (rotation_ * y) + translate_;
    out = out.merged({x, x});
  }
  return out;
}

// --- WarpedField ---------------------------------------------------------------------------

WarpedField::WarpedField(FieldPtr field, std::shared_ptr<const Warp> warp)
    : field_(std::move(field)), warp_(std::move(warp)) {
  require(field_ != nullptr, "warped field: null field");
  require(warp_ != nullptr, "warped field: null warp");
}

namespace {
// q = D⁻¹(P) for the points that have a preimage, gathered contiguously; index[k] is the row
// of P that compact row k came from.
struct Preimages {
  PointMatrix compact;
  std::vector<Eigen::Index> index;
};

// The rows of q with ok[i] set, gathered.
Preimages gather(const PointMatrix& q, const std::vector<std::uint8_t>& ok) {
  const Eigen::Index n = q.rows();
  Preimages out;
  out.index.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (ok[static_cast<std::size_t>(i)]) out.index.push_back(i);
  out.compact.resize(static_cast<Eigen::Index>(out.index.size()), 3);
  for (std::size_t k = 0; k < out.index.size(); ++k) out.compact.row(static_cast<Eigen::Index>(k)) = q.row(out.index[k]);
  return out;
}

Preimages preimages(const Warp& warp, ConstPointsView points) {
  const Eigen::Index n = points.rows();
  PointMatrix q(n, 3);
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(n));
  warp.inverse(points, PointsView(q.data(), n, 3), ok.data());
  return gather(q, ok);
}
}  // namespace

void WarpedField::values(ConstPointsView points, double* values) const {
  // The common case, every point with a preimage: f on D⁻¹(P) directly, nothing gathered.
  const Eigen::Index n = points.rows();
  PointMatrix q(n, 3);
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(n));
  warp_->inverse(points, PointsView(q.data(), n, 3), ok.data());
  if (std::all_of(ok.begin(), ok.end(), [](std::uint8_t o) { return o != 0; })) {
    field_->values(ConstPointsView(q.data(), n, 3), values);
    return;
  }
  const Preimages pre = gather(q, ok);
  const Eigen::Index m = pre.compact.rows();
  std::vector<double> v(static_cast<std::size_t>(m));
  field_->values(ConstPointsView(pre.compact.data(), m, 3), v.data());
  std::fill(values, values + points.rows(), infinity);
  for (std::size_t k = 0; k < pre.index.size(); ++k) values[pre.index[k]] = v[k];
}

void WarpedField::gradients(ConstPointsView points, double* values, PointsView gradients) const {
  const Preimages pre = preimages(*warp_, points);
  const Eigen::Index m = pre.compact.rows();
  const ConstPointsView q(pre.compact.data(), m, 3);
  std::vector<double> v(static_cast<std::size_t>(m));
  PointMatrix g(m, 3);
  field_->gradients(q, v.data(), PointsView(g.data(), m, 3));
  std::vector<Mat3> jacobians(static_cast<std::size_t>(m));
  warp_->jacobian(q, jacobians.data());
  std::fill(values, values + points.rows(), infinity);
  gradients.setZero();
  for (std::size_t k = 0; k < pre.index.size(); ++k) {
    const Mat3& j = jacobians[k];
    const Vec3 gf = g.row(static_cast<Eigen::Index>(k)).transpose();
    // ∇g = J⁻ᵀ∇f = cof(J)∇f / det J (Wyvill & van Overveld 1997); at a fold keep cof(J)∇f.
    const double det = j.determinant();
    Vec3 gw = cofactor(j) * gf;
    if (std::abs(det) > 1e-300) gw /= det;
    values[pre.index[k]] = v[k];
    gradients.row(pre.index[k]) = gw.transpose();
  }
}

}  // namespace warpkit::implicit
