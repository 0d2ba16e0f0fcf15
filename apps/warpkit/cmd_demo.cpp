// `warpkit demo [DIR]` (what `make run` calls): the founding article's two figures (a sphere
// deformed by a curve, by a point), Barr's twist, taper and bend, a twisted CSG solid and two
// crossing wires, each as a picture, the deformed mesh and the rig that made it. The rigs are
// written as the JSON text that was parsed, so a user can edit one and re-run it with
// `warpkit deform` / `warpkit render` on the undeformed inputs written beside them.
#if WARPKIT_HAS_RENDER
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "picture.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/gltf.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/mesh/primitives.h"
#include "warpkit/render/image.h"

namespace warpkit::cli {

namespace {

// ---- the built-in rigs, as the JSON text written to DIR/<name>.json ----

// A cubic B-spline laid on the right front of the unit sphere; its deformed copy keeps the lower
// end in place and sweeps the rest out and up into a hook, rotation on: the founding article's
// "sphere deformed by a parametric curve".
const char* const kSphereWire = R"({
  "deformers": [
    {
      "type": "wires",
      "wires": [
        {
          "reference": {"type": "bspline", "degree": 3,
                        "points": [[0.62, -0.81, 0.29], [0.87, -0.45, 0.41], [0.96, 0, 0.45],
                                   [0.87, 0.45, 0.41], [0.62, 0.81, 0.29]]},
          "deformed":  {"type": "bspline", "degree": 3,
                        "points": [[0.62, -0.81, 0.29], [1.25, -0.3, 0.45], [1.75, 0.2, 0.5],
                                   [1.9, 0.85, 0.4], [1.5, 1.3, 0.25]]},
          "radius": 0.8,
          "rotation": 1
        }
      ]
    }
  ]
}
)";

// A wire lying over the sphere's front, its middle pulled out and up over 2 s (48 frames at
// 24 fps): the deformed curve's inner points are tracks of points (docs/animation.md).
const char* const kWirePull = R"({
  "deformers": [
    {
      "type": "wires",
      "wires": [
        {
          "reference": {"type": "bspline", "degree": 3,
                        "points": [[0.62, -0.81, 0.29], [0.87, -0.45, 0.41], [0.96, 0, 0.45],
                                   [0.87, 0.45, 0.41], [0.62, 0.81, 0.29]]},
          "deformed":  {"type": "bspline", "degree": 3,
                        "points": [[0.62, -0.81, 0.29],
                                   {"keys": [[0, [0.87, -0.45, 0.41]], [2, [1.2, -0.4, 0.6]]],
                                    "interp": "smooth"},
                                   {"keys": [[0, [0.96, 0, 0.45]], [2, [1.7, 0, 0.9]]],
                                    "interp": "smooth"},
                                   {"keys": [[0, [0.87, 0.45, 0.41]], [2, [1.2, 0.4, 0.6]]],
                                    "interp": "smooth"},
                                   [0.62, 0.81, 0.29]]},
          "radius": 0.8,
          "rotation": 1
        }
      ]
    }
  ]
}
)";

// One reference point on the sphere's top pulled straight up: a smooth bump.
const char* const kSpherePoint = R"({
  "deformers": [
    {"type": "points", "reference": [[0, 1, 0]], "deformed": [[0, 1.45, 0]], "radius": 0.75}
  ]
}
)";

const char* const kBarrTwist = R"({
  "deformers": [
    {"type": "twist", "axis": "y", "rate": 1.0, "range": [-1.5, 1.5]}
  ]
}
)";

const char* const kBarrTaper = R"({
  "deformers": [
    {"type": "taper", "axis": "y", "rate": -0.3, "range": [-1.5, 1.5]}
  ]
}
)";

const char* const kBarrBend = R"({
  "deformers": [
    {"type": "bend", "axis": "y", "toward": "x", "rate": 0.6, "range": [-1.5, 1.5]}
  ]
}
)";

// A 2 × 5 × 2 B-spline lattice around the bar: its layers slide sideways into a C and widen
// towards the top; the cage is drawn grey (undeformed) and orange (deformed).
const char* const kLatticeBar = R"({
  "deformers": [
    {"type": "lattice", "origin": [-0.5, -1.6, -0.3],
     "axes": [[1, 0, 0], [0, 3.2, 0], [0, 0, 0.6]], "divisions": [2, 5, 2],
     "points": [[0.1, -1.6, -0.3], [1.1, -1.6, -0.3], [-0.35, -0.8, -0.3], [0.65, -0.8, -0.3],
                [-0.5, 0, -0.3], [0.5, 0, -0.3], [-0.475, 0.8, -0.375], [0.775, 0.8, -0.375],
                [-0.2, 1.6, -0.48], [1.4, 1.6, -0.48],
                [0.1, -1.6, 0.3], [1.1, -1.6, 0.3], [-0.35, -0.8, 0.3], [0.65, -0.8, 0.3],
                [-0.5, 0, 0.3], [0.5, 0, 0.3], [-0.475, 0.8, 0.375], [0.775, 0.8, 0.375],
                [-0.2, 1.6, 0.48], [1.4, 1.6, 0.48]]}
  ]
}
)";

// Barr's twist limited by a gradient mask along the bar (rig field `weight`): no twist at the
// bottom, fading in to the full twist at the top.
const char* const kMaskedTwist = R"({
  "deformers": [
    {"type": "twist", "axis": "y", "rate": 1.2, "range": [-1.5, 1.5],
     "weight": {"mask": "gradient", "axis": "y", "range": [-1.2, 1.2]}}
  ]
}
)";

const char* const kImplicitTwist = R"({
  "deformers": [
    {"type": "twist", "axis": "y", "rate": 0.9, "range": [-1.5, 1.5]}
  ]
}
)";

// A rounded bar drilled through three times (CSG difference), warped in field mode.
const char* const kImplicitScene = R"({
  "field": {
    "type": "difference",
    "blend": 0.06,
    "children": [
      {"type": "box", "center": [0, 0, 0], "size": [1, 3, 1], "rounding": 0.12},
      {"type": "cylinder", "center": [0, 0.9, 0], "axis": [1, 0, 0], "radius": 0.28, "height": 2},
      {"type": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": 0.28, "height": 2},
      {"type": "cylinder", "center": [0, -0.9, 0], "axis": [1, 0, 0], "radius": 0.28, "height": 2}
    ]
  }
}
)";

// Two wires crossing on a plate, both lifted into arches, the second also bent sideways; the
// biased blend (Singh & Fiume) keeps the crossing from rising twice as far. No rotation: the
// arches' tilted ends would turn the plate's edges.
const char* const kMultiWire = R"({
  "deformers": [
    {
      "type": "wires",
      "blend": "biased",
      "localization": 1,
      "wires": [
        {
          "reference": {"type": "bspline", "degree": 3,
                        "points": [[-1.8, 0.1, 0], [-0.9, 0.1, 0], [0, 0.1, 0], [0.9, 0.1, 0], [1.8, 0.1, 0]]},
          "deformed":  {"type": "bspline", "degree": 3,
                        "points": [[-1.8, 0.1, 0], [-0.9, 0.8, 0], [0, 0.8, 0], [0.9, 0.8, 0], [1.8, 0.1, 0]]},
          "radius": 0.8,
          "rotation": 0
        },
        {
          "reference": {"type": "bspline", "degree": 3,
                        "points": [[0, 0.1, -1.8], [0, 0.1, -0.9], [0, 0.1, 0], [0, 0.1, 0.9], [0, 0.1, 1.8]]},
          "deformed":  {"type": "bspline", "degree": 3,
                        "points": [[0, 0.1, -1.8], [0.3, 0.6, -0.9], [0.5, 0.7, 0], [0.3, 0.6, 0.9], [0, 0.1, 1.8]]},
          "radius": 0.8,
          "rotation": 0
        }
      ]
    }
  ]
}
)";

// Issue 10: the bar laid along a helix (a cubic B-spline through 1¼ turns) with a quarter twist,
// fitted to the whole curve; its rotation-minimising frame does not flip.
const char* const kPathHelix = R"({
  "deformers": [
    {
      "type": "path",
      "curve": {"type": "bspline", "degree": 3,
                "points": [[1, -1.3, 0], [0.823, -1.1, 0.5681], [0.3546, -0.9, 0.935], [-0.2393, -0.7, 0.9709], [-0.7485, -0.5, 0.6631], [-0.9927, -0.3, 0.1205], [-0.8855, -0.1, -0.4647], [-0.4647, 0.1, -0.8855], [0.1205, 0.3, -0.9927], [0.6631, 0.5, -0.7485], [0.9709, 0.7, -0.2393], [0.935, 0.9, 0.3546], [0.5681, 1.1, 0.823], [3.062e-16, 1.3, 1]]},
      "axis": "y",
      "mode": "fit",
      "range": [-1.5, 1.5],
      "twist_keys": [[0, 0], [1, 1.5707963267948966]]
    }
  ]
}
)";

// Issue 10: a candy-wrapper twist, one straight wire whose twist keys roll the cylinder a full
// turn from one end to the other, fading with the distance from the wire.
const char* const kWireCandy = R"({
  "deformers": [
    {
      "type": "wires",
      "wires": [
        {
          "reference": {"type": "polyline", "points": [[0, -1.5, 0], [0, 1.5, 0]]},
          "deformed": {"type": "polyline", "points": [[0, -1.5, 0], [0, 1.5, 0]]},
          "radius": 0.9,
          "twist_keys": [[0, 0], [1, 6.283185307179586]]
        }
      ]
    }
  ]
}
)";

// Issue 10: a tube following an S-curve, fitted to it; "volume": "keep" thins the cross-section
// where the axis stretches (by 1/sqrt(dσ/dα)).
const char* const kPathS = R"({
  "deformers": [
    {
      "type": "path",
      "curve": {"type": "bspline", "degree": 3,
                "points": [[-2, -1, 0], [-0.6, -1.2, 0], [-0.4, 0, 0], [0.4, 0, 0], [0.6, 1.2, 0], [2, 1, 0]]},
      "axis": "y",
      "mode": "fit",
      "range": [-1.5, 1.5],
      "up": [0, 0, 1],
      "volume": "keep"
    }
  ]
}
)";

/// Grid cells along the longest side for the implicit demo (also printed in its command line).
constexpr int kImplicitResolution = 96;

struct DemoArgs {
  std::string dir = "out";
  std::string size = "640x480";
};

/// One picture of the demo: a rig, the input it deforms, how to look at it.
struct DemoItem {
  const char* name;   ///< output base name: NAME.png, NAME.obj, NAME.json
  const char* rig;    ///< rig JSON text
  const char* input;  ///< undeformed input file name in DIR
  const char* view;   ///< --view text
  bool influence;     ///< draw the radius of influence
  bool wire_frame;    ///< draw the mesh edges (shading alone hides low ridges seen from above)
  bool compare;       ///< undeformed beside deformed, each half as wide as high
  bool frames = false;  ///< draw the frames along wires and paths (--frames)
};

class Demo {
 public:
  Demo(const DemoArgs& args, const GlobalOptions& global)
      : dir_(args.dir), global_(global), progress_(global) {
    render::parse_size(args.size, options_.render);
  }

  void run() {
    render::check_renderer();
    std::filesystem::create_directories(dir_);
    write_inputs();
    const std::vector<DemoItem> items = {
        {"sphere_wire", kSphereWire, "sphere.obj", "20,15", false, false, true},
        {"sphere_point", kSpherePoint, "sphere.obj", "20,15", true, false, false},
        {"barr_twist", kBarrTwist, "bar.obj", "iso", false, false, false},
        {"barr_taper", kBarrTaper, "bar.obj", "iso", false, false, false},
        {"barr_bend", kBarrBend, "bar.obj", "30,25", false, false, false},
        {"multi_wire", kMultiWire, "plate.obj", "20,20", false, true, false},
        {"lattice_bar", kLatticeBar, "bar.obj", "front", false, false, false},
        {"masked_twist", kMaskedTwist, "bar.obj", "iso", false, false, false},
        {"path_helix", kPathHelix, "bar.obj", "20,20", false, false, false, true},
        {"wire_candy", kWireCandy, "cylinder.obj", "20,15", false, true, false, true},
        {"path_s", kPathS, "tube.obj", "front", false, false, false, true},
    };
    for (const DemoItem& item : items) mesh_item(item);
    implicit_item();
    animation_item();
    progress_.clear();
    const std::string rig = path("sphere_wire.json");
    std::printf(
        "Edit a rig and run it on your own mesh: warpkit deform %s my.obj out.obj"
        " (picture: warpkit render %s my.obj out.png)\n",
        rig.c_str(), rig.c_str());
  }

 private:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// One line per item: its label and the files it wrote.
  void wrote(const std::string& label, const std::vector<std::string>& names) {
    progress_.clear();
    std::printf("  %-14s", label.c_str());
    for (const std::string& name : names) std::printf(" %s", path(name).c_str());
    std::printf("\n");
    std::fflush(stdout);
  }

  void write_inputs() {
    std::printf("warpkit demo: pictures (.png), deformed meshes (.obj) and rigs (.json) in %s\n",
                dir_.string().c_str());
    SphereOptions sphere;
    sphere.axis = Axis::y;
    sphere.rings = 64;
    sphere.segments = 128;
    write_mesh(mesh_from_triangles(uv_sphere(sphere)), path("sphere.obj"));
    BoxGridOptions bar;
    bar.size = Vec3(0.8, 3.0, 0.4);
    bar.cells_x = 16;
    bar.cells_y = 60;
    bar.cells_z = 8;
    write_mesh(mesh_from_triangles(box_grid(bar)), path("bar.obj"));
    BoxGridOptions plate;
    plate.size = Vec3(5.0, 0.2, 5.0);
    plate.cells_x = 60;
    plate.cells_y = 2;
    plate.cells_z = 60;
    write_mesh(mesh_from_triangles(box_grid(plate)), path("plate.obj"));
    CylinderOptions cylinder_options;
    cylinder_options.axis = Axis::y;
    cylinder_options.segments = 24;  // coarse: its edges show the candy-wrapper twist
    cylinder_options.stacks = 30;
    write_mesh(mesh_from_triangles(cylinder(cylinder_options)), path("cylinder.obj"));
    cylinder_options.radius = 0.25;
    cylinder_options.segments = 64;
    cylinder_options.stacks = 120;
    write_mesh(mesh_from_triangles(cylinder(cylinder_options)), path("tube.obj"));
    write_file_atomically(path("implicit_scene.json"), kImplicitScene);
    wrote("inputs",
          {"sphere.obj", "bar.obj", "plate.obj", "cylinder.obj", "tube.obj", "implicit_scene.json"});
  }

  /// Writes NAME.json, then does what `warpkit deform` and `warpkit render` do with it.
  void mesh_item(const DemoItem& item) {
    progress_.stage(item.name);
    const std::string rig_path = path(std::string(item.name) + ".json");
    const Rig rig = parse_rig(item.rig, rig_path);
    write_file_atomically(rig_path, item.rig);
    Mesh mesh = read_mesh(path(item.input));
    check_rig_domain(rig, mesh, rig_path, global_);
    deform_mesh(mesh, rig);
    write_mesh(mesh, path(std::string(item.name) + ".obj"));
    PictureOptions options = options_;
    render::parse_view(item.view, options.render);
    options.overlay.influence = item.influence;
    options.overlay.frames = item.frames;
    options.render.wire_frame = item.wire_frame;
    PictureObject object{TriangleMesh{}, triangulate(mesh)};
    if (item.compare) {
      options.compare = true;
      options.render.width = options.render.height;
      object.undeformed = triangulate(read_mesh(path(item.input)));
    }
    write_picture(std::move(object), rig, options, path(std::string(item.name) + ".png"),
                  progress_);
    const std::string name = item.name;
    wrote(name, {name + ".png", name + ".obj", name + ".json"});
  }

  void implicit_item() {
    const std::string rig_path = path("implicit_twist.json");
    const auto rig = std::make_shared<const Rig>(parse_rig(kImplicitTwist, rig_path));
    write_file_atomically(rig_path, kImplicitTwist);
    PictureObject object = load_picture_object(*rig, rig_path, path("implicit_scene.json"),
                                               kImplicitResolution, false, global_, progress_);
    write_mesh(mesh_from_triangles(object.deformed), path("implicit_twist.obj"));
    PictureOptions options = options_;
    render::parse_view("iso", options.render);
    write_picture(std::move(object), *rig, options, path("implicit_twist.png"), progress_);
    wrote("implicit_twist", {"implicit_twist.png", "implicit_twist.obj", "implicit_twist.json"});
  }

  /// wire_pull.glb: 48 frames of kWirePull as morph targets (what `warpkit animate` writes),
  /// and 6 of the frames side by side in wire_pull_strip.png.
  void animation_item() {
    progress_.stage("wire_pull");
    const std::string rig_path = path("wire_pull.json");
    write_file_atomically(rig_path, kWirePull);
    const AnimatedRig rig = parse_animated_rig(kWirePull, rig_path);
    constexpr int kFrames = 48;
    constexpr double kFps = 24;
    MeshAnimator animator(rig, read_mesh(path("sphere.obj")), 1 / kFps);
    std::vector<MorphFrame> frames;
    const int shown[] = {1, 10, 20, 29, 39, 48};
    std::vector<render::Image> pictures;
    PictureOptions options = options_;
    render::parse_view("20,15", options.render);
    options.render.width = options.render.height = std::max(120, options_.render.height / 2);
    for (int f = 1; f <= kFrames; ++f) {
      const Rig at = animator.rig_at(f / kFps);
      check_rig_domain(at, animator.rest(), rig_path, global_, &animator.binding());
      Mesh mesh = animator.deform(at);
      if (std::find(std::begin(shown), std::end(shown), f) != std::end(shown))
        pictures.push_back(
            render::render_rig(triangulate(mesh), at, options.overlay, options.render));
      frames.push_back({f / kFps, std::move(mesh.positions), std::move(mesh.normals)});
    }
    write_gltf_animation(animator.rest(), frames, path("wire_pull.glb"));
    render::Image strip(pictures[0].width * static_cast<int>(pictures.size()), pictures[0].height);
    for (std::size_t k = 0; k < pictures.size(); ++k)
      for (int y = 0; y < strip.height; ++y)
        std::copy(pictures[k].pixel(0, y), pictures[k].pixel(0, y) + 4 * pictures[k].width,
                  strip.pixel(static_cast<int>(k) * pictures[k].width, y));
    render::write_png(strip, path("wire_pull_strip.png"));
    wrote("wire_pull", {"wire_pull.glb", "wire_pull_strip.png", "wire_pull.json"});
  }

  std::filesystem::path dir_;
  const GlobalOptions& global_;
  ProgressPrinter progress_;
  PictureOptions options_;
};

}  // namespace

void add_demo_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo",
                                     "Write the demo pictures, meshes and rigs (sphere + wire, "
                                     "sphere + point, Barr's warps, ...)");
  cmd->add_option("DIR", args->dir, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--size", args->size, "Picture size WxH in pixels")
      ->capture_default_str()
      ->check(size_check());
  cmd->callback([args, &global] {
    Demo demo(*args, global);
    demo.run();
  });
}

}  // namespace warpkit::cli
#endif  // WARPKIT_HAS_RENDER
