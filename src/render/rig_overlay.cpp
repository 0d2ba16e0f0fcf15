#include "warpkit/render/rig_overlay.h"

#include <array>
#include <stdexcept>

#include "warpkit/io/deformer_registry.h"

namespace warpkit::render {

namespace {

PointMatrix to_matrix(const std::vector<Vec3>& points) {
  PointMatrix m(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return m;
}

/// Line width of the thin grey segments joining a reference point to its deformed position.
constexpr double kDisplacementWidth = 1.5;
/// Influence tubes are drawn fainter than InfluenceRegion's default: a rig of several wires
/// overlaps them, and the object must stay the subject of the picture.
constexpr double kInfluenceOpacity = 0.14;

void add_curve_pair(const Curve& reference, const Curve& deformed, double radius,
                    const RigOverlayOptions& options, Scene& scene, std::vector<Polyline>& on_top) {
  PointMatrix rest = sample_curve(reference, options.samples_per_span);
  if (options.influence)
    scene.influences.push_back({rest, radius, palette::influence, kInfluenceOpacity});
  if (options.reference) scene.polylines.push_back(reference_curve(std::move(rest)));
  if (options.deformed)
    on_top.push_back(deformed_curve(sample_curve(deformed, options.samples_per_span)));
}

void add_surface_pair(const DeformerControls::SurfacePair& s, const RigOverlayOptions& options,
                      Scene& scene, std::vector<Polyline>& on_top) {
  const int samples = 2 + 2 * options.samples_per_span;
  if (options.reference)
    for (PointMatrix& line : sample_surface_lines(s.reference, options.surface_lines, samples)) {
      Polyline p = reference_curve(std::move(line));
      p.width = 1.5;
      scene.polylines.push_back(std::move(p));
    }
  if (options.deformed)
    for (PointMatrix& line : sample_surface_lines(s.deformed, options.surface_lines, samples)) {
      Polyline p = deformed_curve(std::move(line));
      p.width = 2.0;
      on_top.push_back(std::move(p));
    }
}

void add_points_pair(const DeformerControls::PointSet& d, const RigOverlayOptions& options,
                     Scene& scene, std::vector<PointMarkers>& on_top) {
  const std::vector<Vec3>& rest = d.reference;
  const std::vector<Vec3>& moved = d.deformed;
  const std::vector<double>& radius = d.radius;
  for (std::size_t j = 0; j < rest.size(); ++j) {
    if (options.influence)
      scene.influences.push_back({to_matrix({rest[j]}), radius.size() == 1 ? radius[0] : radius[j],
                                  palette::influence, kInfluenceOpacity});
    if (options.reference && options.deformed) {
      Polyline joint = reference_curve(to_matrix({rest[j], moved[j]}));
      joint.width = kDisplacementWidth;
      scene.polylines.push_back(std::move(joint));
    }
  }
  if (options.reference) scene.points.push_back(reference_points(to_matrix(rest)));
  if (options.deformed) on_top.push_back(deformed_points(to_matrix(moved)));
}

/// The lines of a lattice cage: every row of points along each of its three axes.
std::vector<PointMatrix> cage_lines(const std::array<int, 3>& n, const std::vector<Vec3>& points) {
  std::vector<PointMatrix> lines;
  const int stride[3] = {1, n[0], n[0] * n[1]};
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int j = 0; j < n[static_cast<std::size_t>(b)]; ++j)
      for (int k = 0; k < n[static_cast<std::size_t>(c)]; ++k) {
        PointMatrix line(n[static_cast<std::size_t>(a)], 3);
        for (int i = 0; i < n[static_cast<std::size_t>(a)]; ++i)
          line.row(i) =
              points[static_cast<std::size_t>(i * stride[a] + j * stride[b] + k * stride[c])]
                  .transpose();
        lines.push_back(std::move(line));
      }
  }
  return lines;
}

/// A lattice: its undeformed cage grey, its deformed cage orange on top.
void add_lattice_cage(const DeformerControls::LatticeCage& l, const RigOverlayOptions& options,
                      Scene& scene, std::vector<Polyline>& on_top) {
  if (options.reference)
    for (PointMatrix& line : cage_lines(l.divisions, l.reference)) {
      Polyline p = reference_curve(std::move(line));
      p.width = 1.5;
      scene.polylines.push_back(std::move(p));
    }
  if (options.deformed)
    for (PointMatrix& line : cage_lines(l.divisions, l.deformed)) {
      Polyline p = deformed_curve(std::move(line));
      p.width = 2.0;
      on_top.push_back(std::move(p));
    }
}

/// Frame ticks along one curve: N of 6% of the curve's length (the polyline through the
/// tick points), B half as long; grey on a reference curve, orange on a deformed one.
void add_frame_ticks(const DeformerControls::FrameTicks& f, const RigOverlayOptions& options,
                     Scene& scene, std::vector<Polyline>& on_top) {
  if (f.deformed ? !options.deformed : !options.reference) return;
  double length = 0;
  for (std::size_t i = 1; i < f.points.size(); ++i) length += (f.points[i] - f.points[i - 1]).norm();
  const double tick = 0.06 * length;
  for (std::size_t i = 0; i < f.points.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const Vec3 end = f.points[i] + (k == 0 ? tick : tick / 2) * (k == 0 ? f.normals[i] : f.binormals[i]);
      Polyline p = f.deformed ? deformed_curve(to_matrix({f.points[i], end}))
                              : reference_curve(to_matrix({f.points[i], end}));
      p.width = 2.0;
      (f.deformed ? on_top : scene.polylines).push_back(std::move(p));
    }
}

/// The handles of every enabled stage, from the deformer registry (io/deformer_registry.h), in
/// rig order.
void collect(const Rig& rig, const RigOverlayOptions& options, Scene& scene,
             std::vector<Polyline>& curves_on_top, std::vector<PointMarkers>& points_on_top) {
  for (const Stage& stage : rig.stages()) {
    if (!stage.enabled) continue;
    DeformerControls c;
    add_controls(*stage.warp, c);
    for (const DeformerControls::CurvePair& w : c.curves)
      add_curve_pair(w.reference, w.deformed, w.radius, options, scene, curves_on_top);
    for (const DeformerControls::PointSet& p : c.points)
      add_points_pair(p, options, scene, points_on_top);
    for (const DeformerControls::SurfacePair& s : c.surfaces)
      add_surface_pair(s, options, scene, curves_on_top);
    for (const DeformerControls::LatticeCage& l : c.lattices)
      add_lattice_cage(l, options, scene, curves_on_top);
    if (options.frames)
      for (const DeformerControls::FrameTicks& f : c.frames)
        add_frame_ticks(f, options, scene, curves_on_top);
  }
}

}  // namespace

PointMatrix sample_curve(const Curve& curve, int samples_per_span) {
  if (samples_per_span < 2)
    throw std::invalid_argument("sample_curve: samples_per_span must be >= 2");
  std::vector<Vec3> points;
  const std::vector<BezierSpan>& spans = curve.spans();
  for (std::size_t s = 0; s < spans.size(); ++s) {
    const int n = spans[s].degree <= 1 ? 2 : samples_per_span;
    // Each span contributes its start and interior samples; the last one also its end.
    const int last = s + 1 == spans.size() ? n : n - 1;
    for (int i = 0; i < last; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      const double u = spans[s].begin + t * (spans[s].end - spans[s].begin);
      points.push_back(curve.point(u));
    }
  }
  return to_matrix(points);
}

std::vector<PointMatrix> sample_surface_lines(const Surface& surface, int lines, int samples) {
  if (lines < 0 || samples < 2)
    throw std::invalid_argument("sample_surface_lines: needs lines >= 0 and samples >= 2");
  std::vector<PointMatrix> out;
  for (const BezierPatch& patch : surface.patches()) {
    for (int k = 0; k <= lines + 1; ++k) {
      const double c = static_cast<double>(k) / (lines + 1);
      PointMatrix along_s(samples, 3), along_t(samples, 3);
      for (int i = 0; i < samples; ++i) {
        const double t = static_cast<double>(i) / (samples - 1);
        along_s.row(i) = patch_point(patch, t, c).transpose();
        along_t.row(i) = patch_point(patch, c, t).transpose();
      }
      out.push_back(std::move(along_s));
      out.push_back(std::move(along_t));
    }
  }
  return out;
}

void add_rig_overlay(const Rig& rig, const RigOverlayOptions& options, Scene& scene) {
  if (options.samples_per_span < 2 || options.surface_lines < 0)
    throw std::invalid_argument(
        "add_rig_overlay: needs samples_per_span >= 2 and surface_lines >= 0");
  std::vector<Polyline> curves_on_top;
  std::vector<PointMarkers> points_on_top;
  collect(rig, options, scene, curves_on_top, points_on_top);
  for (Polyline& p : curves_on_top) scene.polylines.push_back(std::move(p));
  for (PointMarkers& p : points_on_top) scene.points.push_back(std::move(p));
}

Image render_rig(TriangleMesh deformed, const Rig& rig, const RigOverlayOptions& overlay,
                 const RenderOptions& options, const Progress& progress) {
  Scene scene;
  scene.meshes.push_back({std::move(deformed)});
  add_rig_overlay(rig, overlay, scene);
  return render(scene, options, progress);
}

Image render_rig_compare(TriangleMesh undeformed, TriangleMesh deformed, const Rig& rig,
                         const RigOverlayOptions& overlay, const RenderOptions& options,
                         const Progress& progress) {
  Scene left, right;
  left.meshes.push_back({std::move(undeformed)});
  right.meshes.push_back({std::move(deformed)});
  RigOverlayOptions rest = overlay;
  rest.deformed = false;
  add_rig_overlay(rig, rest, left);
  add_rig_overlay(rig, overlay, right);
  return render_compare(left, right, options, progress);
}

}  // namespace warpkit::render
