// The OSMesa renderer: one off-screen compatibility-profile context per picture (llvmpipe),
// per-pixel lit meshes, overlays built as screen-space triangles, supersampling + box filter.
#include "warpkit/render/render.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <fenv.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

#include "warpkit/core/errors.h"
#include "warpkit/mesh/primitives.h"

namespace warpkit::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
constexpr int kMaxSide = 16384;         // OSMESA_MAX_WIDTH / HEIGHT of Mesa's llvmpipe
constexpr double kMaxSamples = 40.0e6;  // supersampled pixels, bounds the buffers to ~320 MB
// Overlays are pulled towards the eye by this fraction of the view height before the depth test,
// so that curves lying on a (tessellated) surface stay visible.
constexpr double kOverlayDepthBias = 0.01;
// Opacity of the faint pass that shows the hidden parts of overlays.
constexpr double kHiddenOverlayAlpha = 0.28;

/// Build messages only on failure in loops: `if (!ok) require(false, "..." + ...)`.
void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("render: " + message);
}

bool finite(const Vec3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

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

// ---------------------------------------------------------------- camera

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

/// A point the camera must see, with a radius around it (influence regions).
struct FitPoint {
  Vec3 p;
  double radius;
};

/// Checks that every point of `scene` is finite and appends them to `out` unless it is null.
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

/// Normalised device depth in [−1, 1] of a point `depth` in front of the eye (glFrustum / glOrtho).
double ndc_depth(const Camera& c, double depth) {
  const double n = c.near, f = c.far;
  const double z = c.projection == Projection::perspective
                       ? (f + n) / (f - n) - 2.0 * f * n / ((f - n) * depth)
                       : (2.0 * depth - f - n) / (f - n);
  return std::clamp(z, -1.0, 1.0);
}

// ---------------------------------------------------------------- OpenGL plumbing

/// Mesa's JIT code raises floating-point exceptions it does not care about (the test runner
/// traps them): hold them for the duration of the GL work, then restore the caller's state.
class FloatingPointHold {
 public:
  FloatingPointHold() { feholdexcept(&saved_); }
  ~FloatingPointHold() { fesetenv(&saved_); }
  FloatingPointHold(const FloatingPointHold&) = delete;
  FloatingPointHold& operator=(const FloatingPointHold&) = delete;

 private:
  fenv_t saved_;
};

class Context {
 public:
  Context(int width, int height) : buffer_(static_cast<std::size_t>(4) * width * height) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_PROFILE,
                              OSMESA_COMPAT_PROFILE,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_)
      throw Error(
          "render: OSMesa could not create an off-screen OpenGL context (Mesa llvmpipe, "
          "libosmesa6)");
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(context_);
      throw Error("render: OSMesa could not bind a " + std::to_string(width) + "x" +
                  std::to_string(height) + " buffer");
    }
  }
  ~Context() {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(context_);
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// RGBA bytes, row 0 at the bottom, premultiplied by alpha (the blend function keeps it so).
  const std::vector<std::uint8_t>& pixels() const { return buffer_; }

 private:
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

GLuint compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw Error(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

// Per-pixel lighting in eye space (the lights move with the camera, so every view is lit alike):
// a key light from the upper left, a weaker fill from the right, a sky/ground hemisphere ambient
// and a soft Blinn-Phong highlight, computed on linear colours and written back as sRGB.
// Back faces are lit with the flipped normal (two-sided). Influence regions (mode 1) are a
// translucent colour, more opaque towards their outline; output is premultiplied by alpha.
const char* kVertexShader = R"(#version 120
varying vec3 normal_eye;
varying vec3 position_eye;
void main() {
  position_eye = (gl_ModelViewMatrix * gl_Vertex).xyz;
  normal_eye = gl_NormalMatrix * gl_Normal;
  gl_FrontColor = gl_Color;
  gl_BackColor = gl_Color;
  gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

const char* kFragmentShader = R"(#version 120
varying vec3 normal_eye;
varying vec3 position_eye;
uniform int mode;
uniform float opacity;
uniform int orthographic;
void main() {
  vec3 n = normalize(normal_eye);
  if (!gl_FrontFacing) n = -n;
  vec3 v = orthographic == 1 ? vec3(0.0, 0.0, 1.0) : normalize(-position_eye);
  if (mode == 1) {
    float edge = 1.0 - abs(dot(n, v));
    float a = min(opacity * (0.3 + 2.2 * edge * edge * edge), 0.75);
    gl_FragColor = vec4(gl_Color.rgb * a, a);
    return;
  }
  vec3 albedo = pow(gl_Color.rgb, vec3(2.2));
  vec3 key_dir = normalize(vec3(-0.45, 0.70, 0.55));
  vec3 fill_dir = normalize(vec3(0.75, -0.05, 0.65));
  float key = max(dot(n, key_dir), 0.0);
  float fill = max(dot(n, fill_dir), 0.0);
  vec3 ambient = mix(vec3(0.09, 0.09, 0.10), vec3(0.26, 0.27, 0.29), 0.5 + 0.5 * n.y);
  vec3 h = normalize(key_dir + v);
  float specular = key > 0.0 ? 0.16 * pow(max(dot(n, h), 0.0), 50.0) : 0.0;
  vec3 linear = albedo * (ambient + 0.95 * key + 0.35 * fill) + vec3(specular);
  gl_FragColor = vec4(pow(clamp(linear, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";

class Program {
 public:
  Program() {
    id_ = glCreateProgram();
    glAttachShader(id_, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(id_, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(id_);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("render: shader link failed");
    mode_ = glGetUniformLocation(id_, "mode");
    opacity_ = glGetUniformLocation(id_, "opacity");
    orthographic_ = glGetUniformLocation(id_, "orthographic");
  }
  void use(int mode, double opacity, bool orthographic) const {
    glUseProgram(id_);
    glUniform1i(mode_, mode);
    glUniform1f(opacity_, static_cast<float>(opacity));
    glUniform1i(orthographic_, orthographic ? 1 : 0);
  }

 private:
  GLuint id_ = 0;
  GLint mode_ = -1, opacity_ = -1, orthographic_ = -1;
};

/// Vertices relative to the camera target, in float (GL's precision), for glDrawElements.
struct GlMesh {
  std::vector<float> positions, normals;
  std::vector<GLuint> indices;
};

void check_indices(const TriangleMesh& mesh) {
  const std::size_t count = mesh.vertex_count();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= count)
        require(false, "triangle " + std::to_string(t) + " uses vertex " + std::to_string(i) +
                           " of " + std::to_string(count));
}

/// Indexed arrays with the mesh's vertex normals (or angle-weighted ones when it has none).
GlMesh gl_mesh(const TriangleMesh& mesh, const Vec3& origin) {
  const std::size_t count = mesh.vertex_count();
  require(mesh.normals.rows() == 0 || static_cast<std::size_t>(mesh.normals.rows()) == count,
          "mesh normals must be V×3 or empty, got " + std::to_string(mesh.normals.rows()) +
              " rows for " + std::to_string(count) + " vertices");
  check_indices(mesh);
  const PointMatrix computed = mesh.normals.rows() == 0 ? vertex_normals(mesh) : PointMatrix();
  const PointMatrix& normals = mesh.normals.rows() == 0 ? computed : mesh.normals;
  GlMesh g;
  g.positions.resize(3 * count);
  g.normals.resize(3 * count);
  for (std::size_t v = 0; v < count; ++v) {
    for (int k = 0; k < 3; ++k) {
      g.positions[3 * v + k] =
          static_cast<float>(mesh.positions(static_cast<Eigen::Index>(v), k) - origin[k]);
      g.normals[3 * v + k] = static_cast<float>(normals(static_cast<Eigen::Index>(v), k));
    }
  }
  g.indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) g.indices.insert(g.indices.end(), t.begin(), t.end());
  return g;
}

/// Unindexed arrays with per-corner normals: at each corner, the angle-weighted average of the
/// normals of the triangles around the vertex that meet this triangle at no more than
/// `crease_angle` degrees; sharper edges stay sharp.
GlMesh gl_mesh_creased(const TriangleMesh& mesh, const Vec3& origin, double crease_angle) {
  check_indices(mesh);
  const std::size_t count = mesh.vertex_count(), triangles = mesh.triangles.size();
  const FaceNormals faces = face_normals(mesh);
  const std::vector<Vec3>& face = faces.normals;
  const std::vector<std::array<double, 3>>& angle = faces.angles;
  std::vector<std::size_t> start(count + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int c = 0; c < 3; ++c) ++start[tri[c] + 1];
  for (std::size_t v = 0; v < count; ++v) start[v + 1] += start[v];
  // incident[start[v] .. start[v+1]) = (triangle, corner) pairs around vertex v.
  std::vector<std::pair<std::size_t, int>> incident(start[count]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < triangles; ++t)
    for (int c = 0; c < 3; ++c) incident[fill[mesh.triangles[t][c]]++] = {t, c};

  const double cos_crease = std::cos(crease_angle * kDegree);
  GlMesh g;
  g.positions.reserve(9 * triangles);
  g.normals.reserve(9 * triangles);
  g.indices.resize(3 * triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = mesh.triangles[t][c];
      Vec3 n = Vec3::Zero();
      for (std::size_t k = start[v]; k < start[v + 1]; ++k) {
        const auto [u, corner] = incident[k];
        if (face[u].dot(face[t]) >= cos_crease) n += angle[u][corner] * face[u];
      }
      const double length = n.norm();
      if (length > 0.0) n /= length;
      for (int k = 0; k < 3; ++k) {
        g.positions.push_back(static_cast<float>(mesh.positions(v, k) - origin[k]));
        g.normals.push_back(static_cast<float>(n[k]));
      }
      g.indices[3 * t + c] = static_cast<GLuint>(3 * t + c);
    }
  }
  return g;
}

/// Reports the share of the mesh triangles submitted, mapped to [begin, end] of the caller's
/// progress: the mesh passes are nearly all of a big picture's time.
class DrawProgress {
 public:
  DrawProgress(const Progress& progress, double begin, double end, std::size_t total)
      : progress_(progress), begin_(begin), end_(end), total_(std::max<std::size_t>(total, 1)) {}
  void advance(std::size_t triangles) {
    done_ += triangles;
    report(progress_, begin_ + (end_ - begin_) * std::min(1.0, double(done_) / total_),
           "rendering");
  }
  double end() const { return end_; }

 private:
  const Progress& progress_;
  double begin_, end_;
  std::size_t total_, done_ = 0;
};

/// Draws `g` in chunks of triangles, reporting each to `progress` (if not null).
void draw(const GlMesh& g, DrawProgress* progress = nullptr) {
  if (g.indices.empty()) return;
  // Buffer objects: llvmpipe re-reads client-side arrays on every draw; one upload is faster.
  GLuint buffers[3];
  glGenBuffers(3, buffers);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, sizeof(float) * g.positions.size(), g.positions.data(),
               GL_STATIC_DRAW);
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
  glBufferData(GL_ARRAY_BUFFER, sizeof(float) * g.normals.size(), g.normals.data(), GL_STATIC_DRAW);
  glNormalPointer(GL_FLOAT, 0, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(GLuint) * g.indices.size(), g.indices.data(),
               GL_STATIC_DRAW);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  // llvmpipe shades and bins the vertices of a draw call before returning, so chunks measure
  // the work; the same triangles in the same order give the same pixels.
  constexpr std::size_t kChunk = 3 * (std::size_t(1) << 18);
  for (std::size_t first = 0; first < g.indices.size(); first += kChunk) {
    const std::size_t count = std::min(kChunk, g.indices.size() - first);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(first * sizeof(GLuint)));
    if (progress) progress->advance(count / 3);
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDeleteBuffers(3, buffers);
}

/// A tube of `radius` around a polyline, rings oriented by a parallel-transported frame, plus a
/// sphere at each end (a single point gives just the sphere).
std::vector<TriangleMesh> influence_meshes(const InfluenceRegion& region) {
  std::vector<Vec3> c;
  for (Eigen::Index i = 0; i < region.centerline.rows(); ++i) {
    const Vec3 p = region.centerline.row(i).transpose();
    if (c.empty() || (p - c.back()).norm() > 1e-12 * region.radius) c.push_back(p);
  }
  std::vector<TriangleMesh> meshes;
  if (c.empty()) return meshes;
  SphereOptions cap;
  cap.radius = region.radius;
  cap.rings = 16;
  cap.segments = 32;
  cap.center = c.front();
  meshes.push_back(uv_sphere(cap));
  if (c.size() == 1) return meshes;
  cap.center = c.back();
  meshes.push_back(uv_sphere(cap));

  constexpr int kAround = 32;
  const std::size_t n = c.size();
  TriangleMesh tube;
  tube.positions.resize(static_cast<Eigen::Index>(n * kAround), 3);
  tube.normals.resize(static_cast<Eigen::Index>(n * kAround), 3);
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 tangent = (c[std::min(i + 1, n - 1)] - c[i == 0 ? 0 : i - 1]);
    if (tangent.norm() == 0.0) tangent = Vec3::UnitZ();  // unreachable: duplicates were removed
    tangent.normalize();
    // Parallel transport: keep the previous normal, minus its tangent component.
    Vec3 candidate = normal - normal.dot(tangent) * tangent;
    if (candidate.norm() < 1e-6) {
      const Vec3 helper = std::abs(tangent.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      candidate = helper - helper.dot(tangent) * tangent;
    }
    normal = candidate.normalized();
    const Vec3 binormal = tangent.cross(normal);
    for (int j = 0; j < kAround; ++j) {
      const double phi = 2.0 * kPi * j / kAround;
      const Vec3 radial = std::cos(phi) * normal + std::sin(phi) * binormal;
      const auto row = static_cast<Eigen::Index>(i * kAround + j);
      tube.positions.row(row) = (c[i] + region.radius * radial).transpose();
      tube.normals.row(row) = radial.transpose();
    }
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < kAround; ++j) {
      auto at = [&](std::size_t ring, int k) {
        return static_cast<std::uint32_t>(ring * kAround + (k % kAround));
      };
      const std::uint32_t a = at(i, j), b = at(i, j + 1), cc = at(i + 1, j), d = at(i + 1, j + 1);
      tube.triangles.push_back({a, b, d});
      tube.triangles.push_back({a, d, cc});
    }
  }
  meshes.insert(meshes.begin(), std::move(tube));
  return meshes;
}

// ---------------------------------------------------------------- overlays in screen space

/// Triangles in normalised device coordinates with premultiplied colours, drawn with identity
/// matrices; built from points projected by the camera, so widths are exact in pixels.
class ScreenGeometry {
 public:
  ScreenGeometry(const Camera& camera) : camera_(camera) {
    const Vec3 view_centre = camera.target - camera.eye;
    const double view_height = camera.projection == Projection::perspective
                                   ? 2.0 * tan_half_fov(camera) * view_centre.norm()
                                   : 2.0 * camera.half_height;
    bias_ = kOverlayDepthBias * view_height;
  }

  /// Window position (pixels, y up) and NDC depth of a model point, pulled towards the eye.
  Vec3 window(const Vec3& p) const {
    const Vec3 to_eye = camera_.projection == Projection::perspective
                            ? Vec3((camera_.eye - p).normalized())
                            : Vec3(-camera_.forward());
    const Vec3 q = project(camera_, p + bias_ * to_eye);
    if (std::isnan(q.x())) return q;  // behind the eye
    return Vec3(q.x(), camera_.height - q.y(), ndc_depth(camera_, q.z()));
  }

  void set_colour(const Colour& c, double alpha) {
    colour_ = {static_cast<float>(c.r * alpha), static_cast<float>(c.g * alpha),
               static_cast<float>(c.b * alpha), static_cast<float>(alpha)};
  }

  void disc(const Vec3& w, double radius) {
    if (!finite(w)) return;  // behind the eye of a caller's camera
    const int sides = std::clamp(static_cast<int>(std::ceil(2.0 * radius)), 12, 64);
    for (int k = 0; k < sides; ++k) {
      const double a0 = 2.0 * kPi * k / sides, a1 = 2.0 * kPi * (k + 1) / sides;
      vertex(w.x(), w.y(), w.z());
      vertex(w.x() + radius * std::cos(a0), w.y() + radius * std::sin(a0), w.z());
      vertex(w.x() + radius * std::cos(a1), w.y() + radius * std::sin(a1), w.z());
    }
  }

  void segment(const Vec3& w0, const Vec3& w1, double half_width) {
    if (!finite(w0) || !finite(w1)) return;
    const double dx = w1.x() - w0.x(), dy = w1.y() - w0.y();
    const double length = std::hypot(dx, dy);
    if (!(length > 0.0)) return;  // end-on: the discs at the ends cover it
    const double nx = -dy / length * half_width, ny = dx / length * half_width;
    vertex(w0.x() + nx, w0.y() + ny, w0.z());
    vertex(w0.x() - nx, w0.y() - ny, w0.z());
    vertex(w1.x() - nx, w1.y() - ny, w1.z());
    vertex(w0.x() + nx, w0.y() + ny, w0.z());
    vertex(w1.x() - nx, w1.y() - ny, w1.z());
    vertex(w1.x() + nx, w1.y() + ny, w1.z());
  }

  void draw_and_clear() {
    if (!xyz_.empty()) {
      glEnableClientState(GL_VERTEX_ARRAY);
      glEnableClientState(GL_COLOR_ARRAY);
      glVertexPointer(3, GL_FLOAT, 0, xyz_.data());
      glColorPointer(4, GL_FLOAT, 0, rgba_.data());
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xyz_.size() / 3));
      glDisableClientState(GL_COLOR_ARRAY);
      glDisableClientState(GL_VERTEX_ARRAY);
    }
    xyz_.clear();
    rgba_.clear();
  }

 private:
  void vertex(double x, double y, double z) {
    xyz_.push_back(static_cast<float>(2.0 * x / camera_.width - 1.0));
    xyz_.push_back(static_cast<float>(2.0 * y / camera_.height - 1.0));
    xyz_.push_back(static_cast<float>(z));
    rgba_.insert(rgba_.end(), colour_.begin(), colour_.end());
  }

  const Camera& camera_;
  double bias_ = 0.0;
  std::array<float, 4> colour_{};
  std::vector<float> xyz_, rgba_;
};

/// Each overlay item is drawn with the stencil letting every pixel be written once, so the
/// translucent passes do not darken where the item's own pieces overlap (joins, tube ends).
void begin_single_layer() {
  glClear(GL_STENCIL_BUFFER_BIT);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
}

void end_single_layer() { glDisable(GL_STENCIL_TEST); }

/// The polylines and markers, scaled to the supersampled buffer; `alpha` < 1 for the hidden pass.
void draw_overlays(const Scene& scene, ScreenGeometry& geometry, double scale, double alpha,
                   bool single_layer) {
  for (const Polyline& line : scene.polylines) {
    require(std::isfinite(line.width) && line.width >= 0.0, "polyline width must be ≥ 0");
    const double half_width = 0.5 * line.width * scale;
    geometry.set_colour(line.colour, alpha);
    std::vector<Vec3> w;
    for (Eigen::Index i = 0; i < line.points.rows(); ++i)
      w.push_back(geometry.window(line.points.row(i).transpose()));
    for (std::size_t i = 0; i < w.size(); ++i) {
      geometry.disc(w[i], half_width);
      if (i + 1 < w.size()) geometry.segment(w[i], w[i + 1], half_width);
    }
    if (single_layer) begin_single_layer();
    geometry.draw_and_clear();
    if (single_layer) end_single_layer();
  }
  for (const PointMarkers& markers : scene.points) {
    require(std::isfinite(markers.diameter) && markers.diameter >= 0.0,
            "marker diameter must be ≥ 0");
    const double radius = 0.5 * markers.diameter * scale;
    const Colour rim{0.55 * markers.colour.r, 0.55 * markers.colour.g, 0.55 * markers.colour.b};
    for (int layer = 0; layer < (single_layer ? 1 : 2); ++layer) {
      geometry.set_colour(layer == 0 && !single_layer ? rim : markers.colour, alpha);
      const double r = layer == 0 ? radius : std::max(0.0, radius - 1.5 * scale);
      for (Eigen::Index i = 0; i < markers.points.rows(); ++i)
        geometry.disc(geometry.window(markers.points.row(i).transpose()), r);
      if (single_layer) begin_single_layer();
      geometry.draw_and_clear();
      if (single_layer) end_single_layer();
    }
  }
}

void load_matrices(const Camera& c) {
  // Eye space: x = right, y = up, z = towards the viewer; model points relative to the target.
  const Vec3 back = -c.forward();
  const Vec3 eye = c.eye - c.target;
  // clang-format off
  const double view[16] = {  // column-major: the rows of the rotation are right, up, back
      c.right.x(), c.up.x(), back.x(), 0.0,
      c.right.y(), c.up.y(), back.y(), 0.0,
      c.right.z(), c.up.z(), back.z(), 0.0,
      -c.right.dot(eye), -c.up.dot(eye), -back.dot(eye), 1.0};
  // clang-format on
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double aspect = double(c.width) / c.height;
  if (c.projection == Projection::perspective) {
    const double top = c.near * tan_half_fov(c);
    glFrustum(-top * aspect, top * aspect, -top, top, c.near, c.far);
  } else {
    glOrtho(-c.half_height * aspect, c.half_height * aspect, -c.half_height, c.half_height, c.near,
            c.far);
  }
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view);
}

void load_identity() {
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

/// Box-filters the s×s samples of each pixel (premultiplied) and composites over the background.
Image resolve(const std::vector<std::uint8_t>& samples, int width, int height, int s,
              const RenderOptions& o) {
  Image image(width, height);
  const int sample_width = width * s, sample_height = height * s;
  const double count = double(s) * s;
  for (int y = 0; y < height; ++y) {
    const double t = height > 1 ? double(y) / (height - 1) : 0.0;
    const double background[3] = {(1 - t) * o.background_top.r + t * o.background_bottom.r,
                                  (1 - t) * o.background_top.g + t * o.background_bottom.g,
                                  (1 - t) * o.background_top.b + t * o.background_bottom.b};
    for (int x = 0; x < width; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int j = 0; j < s; ++j) {
        const int row = sample_height - 1 - (y * s + j);  // GL rows run bottom to top
        const std::uint8_t* p =
            &samples[4 * (static_cast<std::size_t>(row) * sample_width + x * s)];
        for (int i = 0; i < s; ++i)
          for (int k = 0; k < 4; ++k) sum[k] += p[4 * i + k];
      }
      std::uint8_t* out = image.pixel(x, y);
      const double alpha = sum[3] / (255.0 * count);
      for (int k = 0; k < 3; ++k) {
        double value;
        if (o.transparent_background)
          value = sum[3] > 0 ? 255.0 * sum[k] / sum[3] : 0.0;  // straight alpha, as PNG stores it
        else
          value = sum[k] / count + 255.0 * background[k] * (1.0 - alpha);
        out[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
      out[3] =
          o.transparent_background ? static_cast<std::uint8_t>(std::lround(255.0 * alpha)) : 255;
    }
  }
  return image;
}

}  // namespace

Polyline reference_curve(PointMatrix points) {
  return {std::move(points), palette::reference, 1.75};
}
Polyline deformed_curve(PointMatrix points) { return {std::move(points), palette::deformed, 3.0}; }
PointMarkers reference_points(PointMatrix points) {
  return {std::move(points), palette::reference, 7.0};
}
PointMarkers deformed_points(PointMatrix points) {
  return {std::move(points), palette::deformed, 10.0};
}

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
    const double t = tan_half_fov(c);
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
  return fit({&scene}, options);
}

void check_renderer() {
  FloatingPointHold hold;
  const Context context(1, 1);
}

namespace {

/// render() with its progress mapped to [begin, end] (render_compare draws two pictures).
Image render_part(const Scene& scene, const Camera& camera_in, const RenderOptions& options,
                  const Progress& progress, double begin, double end) {
  validate(options);
  gather(scene, nullptr);  // validates the coordinates
  int s = options.supersampling;
  while (s > 1 && double(options.width) * s * options.height * s > kMaxSamples) --s;
  while (s > 1 && (options.width * s > kMaxSide || options.height * s > kMaxSide)) --s;

  // The supersampled camera: the same view, s times the pixels.
  Camera camera = camera_in;
  camera.width = options.width * s;
  camera.height = options.height * s;
  const bool orthographic = camera.projection == Projection::orthographic;

  std::vector<GlMesh> meshes;
  for (const SceneMesh& m : scene.meshes) {
    require(std::isfinite(m.crease_angle) && m.crease_angle >= 0.0 && m.crease_angle <= 180.0,
            "crease_angle must be within [0, 180] degrees");
    meshes.push_back(m.crease_angle > 0.0 ? gl_mesh_creased(m.mesh, camera.target, m.crease_angle)
                                          : gl_mesh(m.mesh, camera.target));
  }
  std::vector<std::vector<GlMesh>> influences;
  for (const InfluenceRegion& r : scene.influences) {
    require(std::isfinite(r.opacity) && r.opacity >= 0.0 && r.opacity <= 1.0,
            "influence opacity must be in [0, 1]");
    influences.emplace_back();
    for (const TriangleMesh& m : influence_meshes(r))
      influences.back().push_back(gl_mesh(m, camera.target));
  }

  std::size_t triangles = 0;
  for (const GlMesh& g : meshes) triangles += g.indices.size() / 3;
  // The last 5 % are the overlays and the resolve.
  DrawProgress drawing(progress, begin, begin + 0.95 * (end - begin),
                       options.wire_frame ? 2 * triangles : triangles);
  report(progress, begin, "rendering");

  FloatingPointHold hold;
  Context context(camera.width, camera.height);
  const Program program;
  glViewport(0, 0, camera.width, camera.height);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDisable(GL_DITHER);
  glEnable(GL_DEPTH_TEST);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"

  // Opaque meshes, pushed back a little when the wire frame is drawn on them.
  load_matrices(camera);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  if (options.wire_frame) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
  }
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Colour& c = scene.meshes[i].colour;
    program.use(0, 1.0, orthographic);
    glColor4d(c.r, c.g, c.b, 1.0);
    draw(meshes[i], &drawing);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_BLEND);
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_LEQUAL);

  if (options.wire_frame) {
    glUseProgram(0);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glLineWidth(static_cast<float>(s));
    const Colour& w = options.wire_frame_colour;
    constexpr double kWireAlpha = 0.45;
    glColor4d(w.r * kWireAlpha, w.g * kWireAlpha, w.b * kWireAlpha, kWireAlpha);
    for (const GlMesh& g : meshes) draw(g, &drawing);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }

  // Influence regions: translucent front faces, one layer per region.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  for (std::size_t i = 0; i < influences.size(); ++i) {
    const InfluenceRegion& r = scene.influences[i];
    program.use(1, r.opacity, orthographic);
    glColor4d(r.colour.r, r.colour.g, r.colour.b, 1.0);
    begin_single_layer();
    for (const GlMesh& g : influences[i]) draw(g);
    end_single_layer();
  }
  glDisable(GL_CULL_FACE);

  // Overlays: faintly everywhere (showing the hidden parts), then fully where not hidden.
  glUseProgram(0);
  load_identity();
  ScreenGeometry geometry(camera);
  if (options.show_hidden_overlays) {
    glDisable(GL_DEPTH_TEST);
    draw_overlays(scene, geometry, s, kHiddenOverlayAlpha, true);
    glEnable(GL_DEPTH_TEST);
  }
  draw_overlays(scene, geometry, s, 1.0, false);
  glFinish();
  if (glGetError() != GL_NO_ERROR) throw Error("render: OpenGL reported an error");
  Image image = resolve(context.pixels(), options.width, options.height, s, options);
  report(progress, end, "rendering");
  return image;
}

}  // namespace

Image render(const Scene& scene, const RenderOptions& options, const Progress& progress) {
  return render_part(scene, fit_camera(scene, options), options, progress, 0.0, 1.0);
}

Image render(const Scene& scene, const Camera& camera, const RenderOptions& options,
             const Progress& progress) {
  return render_part(scene, camera, options, progress, 0.0, 1.0);
}

Image render_compare(const Scene& left, const Scene& right, const RenderOptions& options,
                     const Progress& progress) {
  const Camera camera = fit({&left, &right}, options);
  const Image a = render_part(left, camera, options, progress, 0.0, 0.5);
  const Image b = render_part(right, camera, options, progress, 0.5, 1.0);
  Image out(2 * options.width, options.height);
  const std::size_t row = 4 * static_cast<std::size_t>(options.width);
  for (int y = 0; y < options.height; ++y) {
    std::copy_n(a.pixel(0, y), row, out.pixel(0, y));
    std::copy_n(b.pixel(0, y), row, out.pixel(options.width, y));
  }
  return out;
}

}  // namespace warpkit::render
