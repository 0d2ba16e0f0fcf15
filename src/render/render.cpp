// The OSMesa renderer: per-pixel lit meshes drawn in one off-screen context per picture
// (gl_context.h), overlays built as screen-space triangles (overlay_geometry.h), supersampling
// + box filter (composite.h); the camera is camera.cpp's.
#include "warpkit/render/render.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/composite.h"
#include "render/gl_context.h"
#include "render/gl_api.h"  // last: the GL names become the loaded pointers
#include "render/overlay_geometry.h"
#include "render/render_detail.h"
#include "warpkit/core/errors.h"
#include "warpkit/mesh/primitives.h"

namespace warpkit::render {

using namespace detail;

namespace {

constexpr double kMaxSamples = 40.0e6;  // supersampled pixels, bounds the buffers to ~320 MB
// Opacity of the faint pass that shows the hidden parts of overlays.
constexpr double kHiddenOverlayAlpha = 0.28;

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

struct GlMesh {
  std::vector<float> positions, normals;
  std::vector<float> colours;  ///< r g b per vertex, or empty (glColor for all)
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
void check_colours(const SceneMesh& m) {
  require(m.vertex_colours.empty() || m.vertex_colours.size() == m.mesh.vertex_count(),
          "vertex colours must be one per vertex or none, got " +
              std::to_string(m.vertex_colours.size()) + " for " +
              std::to_string(m.mesh.vertex_count()) + " vertices");
}

void push_colour(std::vector<float>& out, const Colour& c) {
  out.push_back(static_cast<float>(c.r));
  out.push_back(static_cast<float>(c.g));
  out.push_back(static_cast<float>(c.b));
}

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
GlMesh gl_mesh_creased(const TriangleMesh& mesh, const Vec3& origin, double crease_angle,
                       const std::vector<Colour>* colours) {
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
      if (colours) push_colour(g.colours, (*colours)[v]);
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
  GLuint colour_buffer = 0;
  if (!g.colours.empty()) {
    glGenBuffers(1, &colour_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, colour_buffer);
    glBufferData(GL_ARRAY_BUFFER, sizeof(float) * g.colours.size(), g.colours.data(),
                 GL_STATIC_DRAW);
    glColorPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_COLOR_ARRAY);
  }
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
  if (colour_buffer) {
    glDisableClientState(GL_COLOR_ARRAY);
    glDeleteBuffers(1, &colour_buffer);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDeleteBuffers(3, buffers);
}

/// A tube of `radius` around a polyline, rings oriented by a parallel-transported frame, plus a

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
    check_colours(m);
    const std::vector<Colour>* colours = m.vertex_colours.empty() ? nullptr : &m.vertex_colours;
    GlMesh g = m.crease_angle > 0.0
                   ? gl_mesh_creased(m.mesh, camera.target, m.crease_angle, colours)
                   : gl_mesh(m.mesh, camera.target);
    if (colours && m.crease_angle == 0.0)
      for (const Colour& c : *colours) push_colour(g.colours, c);
    meshes.push_back(std::move(g));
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
  const Camera camera = detail::fit({&left, &right}, options);
  const Image a = render_part(left, camera, options, progress, 0.0, 0.5);
  const Image b = render_part(right, camera, options, progress, 0.5, 1.0);
  return side_by_side(a, b);
}

}  // namespace warpkit::render
