#pragma once
/// \file render.h
/// Headless pictures of (deformed) objects: smooth-shaded triangle meshes with the rig drawn
/// over them, through Mesa's off-screen OpenGL (OSMesa, llvmpipe: no display, no GPU). The
/// camera is fitted to everything drawn; antialiasing is supersampling with a box filter; the
/// same scene and options give the same pixels. See docs/rendering.md.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "warpkit/core/progress.h"
#include "warpkit/core/types.h"
#include "warpkit/mesh/triangle_mesh.h"
#include "warpkit/render/image.h"

namespace warpkit::render {

/// An sRGB colour, each component in [0, 1].
struct Colour {
  double r = 0.0, g = 0.0, b = 0.0;
};

/// The colours of warpkit's pictures.
namespace palette {
inline constexpr Colour object{0.60, 0.69, 0.80};      ///< default mesh colour: soft blue clay
inline constexpr Colour reference{0.42, 0.43, 0.46};   ///< reference (bind-time) rig: grey
inline constexpr Colour deformed{0.97, 0.48, 0.05};    ///< deformed rig: orange
inline constexpr Colour influence{0.98, 0.60, 0.22};   ///< radius-of-influence tubes and spheres
inline constexpr Colour wire_frame{0.16, 0.19, 0.24};  ///< mesh edges (RenderOptions::wire_frame)
inline constexpr Colour background_top{0.985, 0.987, 0.992};  ///< light background, top row
inline constexpr Colour background_bottom{0.86, 0.88, 0.91};  ///< light background, bottom row
}  // namespace palette

/// A triangle mesh to draw, smooth-shaded from its vertex normals (angle-weighted normals are
/// computed when mesh.normals has 0 rows). Both sides are lit.
struct SceneMesh {
  TriangleMesh mesh;
  Colour colour = palette::object;
  /// One colour per vertex of `mesh` (a heat map, heat_colour), or empty: `colour` everywhere.
  std::vector<Colour> vertex_colours = {};
  /// Degrees, in [0, 180]. 0: shade with the vertex normals. > 0: shade with normals recomputed
  /// per triangle corner from the faces around the vertex that meet the triangle at no more than
  /// this angle, so sharper edges stay sharp (45 suits boxes and capped cylinders).
  double crease_angle = 0.0;
};

/// The heat map of `warpkit render --weights`: Moreland's diverging cool-warm map, blue
/// (0.230, 0.299, 0.754) at w = 0 through grey (0.865, 0.865, 0.865) at 0.5 to red
/// (0.706, 0.016, 0.150) at 1, linear between (w clamped to [0, 1]).
Colour heat_colour(double w);

/// A 3D polyline drawn over the meshes (a rig curve): round joins and ends, flat colour.
struct Polyline {
  PointMatrix points;  ///< N×3 model coordinates, N ≥ 1 (one point draws a dot)
  Colour colour = palette::deformed;
  double width = 3.0;  ///< line width, pixels of the output image
};

/// Dots drawn over the meshes (rig points), each a disc with a darker rim.
struct PointMarkers {
  PointMatrix points;  ///< N×3 model coordinates
  Colour colour = palette::deformed;
  double diameter = 10.0;  ///< pixels of the output image
};

/// A faint translucent region of influence: a tube of `radius` around a polyline (round ends),
/// or a sphere when the centreline is one point. More opaque towards its outline, so it reads as a
/// glass tube (or ball) around the curve (or point); hidden where a mesh is in front of it.
struct InfluenceRegion {
  PointMatrix centerline;  ///< N×3 model coordinates, N ≥ 1
  double radius = 1.0;     ///< model units, > 0
  Colour colour = palette::influence;
  double opacity = 0.2;  ///< in [0, 1]: opacity where the surface is seen face-on
};

/// Everything one picture shows, held by value (move big meshes in). Overlays are drawn in the
/// order: influence regions, polylines, points, each in vector order (later ones on top).
struct Scene {
  std::vector<SceneMesh> meshes;
  std::vector<InfluenceRegion> influences;
  std::vector<Polyline> polylines;
  std::vector<PointMarkers> points;
};

/// A reference (bind-time) rig curve: thin grey. `points` N×3.
Polyline reference_curve(PointMatrix points);
/// A deformed rig curve: orange, wider than the reference.
Polyline deformed_curve(PointMatrix points);
/// Reference rig points: small grey dots.
PointMarkers reference_points(PointMatrix points);
/// Deformed rig points: orange dots.
PointMarkers deformed_points(PointMatrix points);

/// Where the camera looks from. Directions are in the frame of RenderOptions::up: with up = y,
/// front looks from +z, side from +x, top from +y (front towards the bottom of the image), iso
/// from (+x, +y, +z) (azimuth 45°, elevation 35.26°).
enum class View { iso, front, side, top, orbit };
enum class Projection { perspective, orthographic };

struct RenderOptions {
  int width = 800;   ///< output pixels, in [1, 16384]; render_compare's image is twice as wide
  int height = 600;  ///< output pixels, in [1, 16384]
  View view = View::iso;
  double azimuth = 0.0;    ///< degrees, View::orbit only: 0 = front, 90 = side (from +right)
  double elevation = 0.0;  ///< degrees, View::orbit only: 90 = from above, −90 = from below
  Axis up = Axis::y;       ///< model axis shown pointing up (z-up: front looks from −y)
  Projection projection = Projection::perspective;
  double field_of_view = 30.0;  ///< vertical, degrees, in (0, 120); perspective only
  double margin = 0.06;     ///< fraction of the width/height left free on each side, in [0, 0.4]
  bool wire_frame = false;  ///< draw the mesh edges over the shading
  Colour wire_frame_colour = palette::wire_frame;
  Colour background_top = palette::background_top;  ///< vertical gradient, top row
  /// Bottom row of the gradient (equal to background_top for a flat background).
  Colour background_bottom = palette::background_bottom;
  bool transparent_background = false;  ///< alpha = coverage instead of the background colours
  bool show_hidden_overlays = true;     ///< draw overlay parts hidden behind meshes faintly
  int supersampling = 3;  ///< samples per pixel along each axis, in [1, 4]: 1 = no antialiasing
};

/// Sets options.view, and for "AZ,EL" also azimuth and elevation (degrees, View::orbit), from
/// the text of the CLI's --view: "iso", "front", "side", "top" or two numbers such as "30,-15".
/// \throw std::invalid_argument naming the accepted forms.
void parse_view(const std::string& text, RenderOptions& options);

/// Sets options.width and options.height from the text of the CLI's --size, "WxH" such as
/// "1024x768". \throw std::invalid_argument unless both are integers in [1, 16384].
void parse_size(const std::string& text, RenderOptions& options);

/// A fitted camera: a pinhole (or orthographic) camera with square pixels.
struct Camera {
  Vec3 eye = Vec3::Zero();
  Vec3 target = Vec3::Zero();  ///< looked-at point, at the image centre
  Vec3 right = Vec3::UnitX();  ///< unit image x axis in model coordinates
  Vec3 up = Vec3::UnitY();     ///< unit image y axis (pointing up), orthogonal to right
  Projection projection = Projection::perspective;
  double field_of_view = 30.0;  ///< vertical, degrees (perspective)
  double half_height = 1.0;  ///< half the visible height at the target, model units (orthographic;
                             ///< for perspective fits distance·tan(fov/2), informative only)
  double near = 0.1, far = 10.0;  ///< clip distances along the view direction, model units
  int width = 1, height = 1;      ///< pixels

  /// Unit view direction, from the eye towards the target.
  Vec3 forward() const { return up.cross(right); }
};

/// Projects a model point: (x, y, depth) with x pixels right of the image's left edge, y pixels
/// down from its top edge (pixel (i, j) covers [i, i+1)×[j, j+1)), depth the distance in front of
/// the eye along forward(), model units. With perspective, a point at or behind the eye gives
/// x = y = NaN (quiet, test with std::isnan).
Vec3 project(const Camera& camera, const Vec3& point);

/// The camera for `scene` seen as options.view says: looking at the centre of the projected
/// extent of every mesh vertex, overlay point and influence region, at the distance (perspective)
/// or scale (orthographic) where all of them fit inside the image less its margins.
/// \throw std::invalid_argument when the scene draws nothing, holds a non-finite coordinate, or
/// the options are out of range.
Camera fit_camera(const Scene& scene, const RenderOptions& options);

/// Makes and drops a tiny OSMesa context, so a command can fail early, before long work whose
/// result it would render. \throw warpkit::Error naming OSMesa when no context can be made.
void check_renderer();

/// Renders `scene` with the camera fit_camera gives. Returns options.width × options.height RGBA
/// pixels (alpha 255 unless transparent_background). Deterministic: the same scene and options
/// give the same bytes, whatever LP_NUM_THREADS says.
/// \throw std::invalid_argument for an empty scene, triangle indices out of range, normals that
/// are neither V×3 nor empty, non-finite coordinates or options out of range.
/// \throw warpkit::Error when no OSMesa context can be made.
/// `progress` (stage "rendering") follows the mesh triangles drawn: a few million take seconds.
Image render(const Scene& scene, const RenderOptions& options, const Progress& progress = {});

/// Renders `scene` with a given camera (its width and height are replaced by the options'); an
/// empty scene gives the background. Overlay points behind the eye are left out.
Image render(const Scene& scene, const Camera& camera, const RenderOptions& options,
             const Progress& progress = {});

/// The two scenes side by side in one (2·width) × height image, `left` (undeformed) on the left,
/// `right` (deformed) on the right, both seen by the one camera fitted to the two together, so
/// positions and sizes compare directly. \throw as render().
Image render_compare(const Scene& left, const Scene& right, const RenderOptions& options,
                     const Progress& progress = {});

}  // namespace warpkit::render
