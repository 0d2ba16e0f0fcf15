// The editor's WebAssembly module (docs/editor.md): one Scene holding a mesh, a rig and their
// binding, through the same library calls `warpkit deform` makes (parse_mesh, parse_rig, bind,
// deform, deform_mesh, serialize_mesh, serialize_rig, set_parameter). Nothing here computes
// geometry; it only passes buffers between JavaScript and the library.
//
// Every call that can fail returns "" or the library's one-line message (InputError::what()),
// and leaves the scene as it was before the call.
#include <emscripten/bind.h>
#include <emscripten/emscripten.h>
#include <emscripten/val.h>

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

#include "warpkit/core/binding.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/mesh/primitives.h"
#include "warpkit/io/deformer_registry.h"

namespace warpkit::web {

namespace {

template <class F>
std::string guarded(F&& f) {
  try {
    f();
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

ConstPointsView rest_view(const Mesh& mesh) {
  return points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count());
}

/// The points as a Float64Array (k×3, a copy).
emscripten::val copied(const std::vector<Vec3>& points) {
  std::vector<double> xyz;
  for (const Vec3& p : points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  return emscripten::val::global("Float64Array")
      .new_(emscripten::val(emscripten::typed_memory_view(xyz.size(), xyz.data())));
}

/// `samples` + 1 points of `curve` evenly spaced in its parameter (k×3, a copy).
emscripten::val sampled(const Curve& curve, int samples) {
  std::vector<Vec3> points;
  for (int k = 0; k <= samples; ++k)
    points.push_back(curve.point(curve.begin() + (curve.end() - curve.begin()) * k / samples));
  return copied(points);
}

template <class T>
emscripten::val view(const std::vector<T>& v) {
  return emscripten::val(emscripten::typed_memory_view(v.size(), v.data()));
}

}  // namespace

class Scene {
 public:
  /// Parses `bytes` in the format of `name`'s extension and binds the current rig to it.
  std::string load_mesh(const std::string& name, const std::string& bytes) {
    return guarded([&] {
      Mesh mesh = parse_mesh(bytes, format_from_path(name), name);
      RigBinding binding = bind(rig_, rest_view(mesh));
      std::vector<double> deformed(mesh.positions.size());
      if (!deformed.empty())
        deform(rig_, binding, points_view(deformed.data(), mesh.vertex_count()));
      mesh_ = std::move(mesh);
      binding_ = std::move(binding);
      deformed_ = std::move(deformed);
      triangles_.clear();
      for (std::size_t f = 0; f + 1 < mesh_.face_offsets.size(); ++f) {
        const std::uint32_t* c = mesh_.corner_positions.data() + mesh_.face_offsets[f];
        const std::size_t n = mesh_.face_offsets[f + 1] - mesh_.face_offsets[f];
        for (std::size_t k = 1; k + 1 < n; ++k)  // fans (corner 0, k, k+1), as triangulate()
          triangles_.insert(triangles_.end(), {c[0], c[k], c[k + 1]});
      }
    });
  }

  /// The demo objects of `warpkit demo` ("sphere", "bar", "plate"), as the bytes of the OBJ file
  /// it writes, so that the CLI reads the same mesh from that file.
  std::string demo_mesh(const std::string& name) {
    return guarded([&] {
      TriangleMesh triangles;
      if (name == "sphere") {
        SphereOptions sphere;
        sphere.axis = Axis::y;
        sphere.rings = 64;
        sphere.segments = 128;
        triangles = uv_sphere(sphere);
      } else if (name == "bar" || name == "plate") {
        BoxGridOptions box;
        if (name == "bar") {
          box.size = Vec3(0.8, 3.0, 0.4);
          box.cells_x = 16, box.cells_y = 60, box.cells_z = 8;
        } else {
          box.size = Vec3(5.0, 0.2, 5.0);
          box.cells_x = 60, box.cells_y = 2, box.cells_z = 60;
        }
        triangles = box_grid(box);
      } else {
        throw InputError::in_file(name, "no such demo object (sphere, bar, plate)");
      }
      bytes_ = serialize_mesh(mesh_from_triangles(triangles), MeshFormat::obj);
    });
  }

  /// Replaces the rig by the one in `text`, reusing the bindings of unchanged stages.
  std::string set_rig(const std::string& text) {
    return guarded([&] {
      Rig rig = parse_rig(text, "rig.json");
      redeform(rig);
      rig_ = std::move(rig);
    });
  }

  std::string rig_text() const { return serialize_rig(rig_); }
  std::size_t stage_count() const { return rig_.size(); }
  std::string stage_text(std::size_t stage) const { return serialize_stage(rig_, stage); }

  /// set_parameter on a copy of the rig, then deform through the binding.
  std::string set_parameter(std::size_t stage, const std::string& path, const std::string& value) {
    return guarded([&] {
      Rig rig = rig_;  // the stages' warps are shared; set_parameter replaces, never mutates
      warpkit::set_parameter(rig, stage, path, value, "rig.json");
      redeform(rig);
      rig_ = std::move(rig);
    });
  }

  /// The deformed mesh in the format it was read from (what `warpkit deform` writes), into the
  /// buffer bytes() shows.
  std::string export_mesh() {
    return guarded([&] {
      Mesh out = mesh_;
      deform_mesh(out, rig_, binding_);
      bytes_ = serialize_mesh(out, out.format);
    });
  }

  /// Per vertex, the largest falloff F of any bound stage at bind time (0 = no influence).
  emscripten::val influence() {
    influence_.assign(mesh_.vertex_count(), 0.0f);
    for (const Binding& b : binding_.stages)
      for (const Influence& i : b.influences)
        influence_[i.point] = std::max(influence_[i.point], static_cast<float>(i.falloff));
    return view(influence_);
  }

  /// What stage `stage` draws (io/deformer_registry.h add_controls, as `warpkit render`'s
  /// overlay): {curves: [{reference, deformed: Float64Array ((samples + 1)×3), radius}],
  /// points: [{reference, deformed: Float64Array (k×3), radius: [r]}], surfaces and lattices:
  /// [{reference, deformed: control points (k×3), size: [nu, nv] or divisions: [l, m, n]}]}.
  emscripten::val controls(std::size_t stage, int samples) const {
    DeformerControls controls;
    add_controls(rig_.warp(stage), controls);
    emscripten::val out = emscripten::val::object();
    emscripten::val curves = emscripten::val::array(), points = emscripten::val::array(),
                    surfaces = emscripten::val::array(), lattices = emscripten::val::array();
    for (const auto& c : controls.curves) {
      emscripten::val o = emscripten::val::object();
      o.set("reference", sampled(c.reference, samples));
      o.set("deformed", sampled(c.deformed, samples));
      o.set("radius", c.radius);
      curves.call<void>("push", o);
    }
    for (const auto& p : controls.points) {
      emscripten::val o = emscripten::val::object();
      o.set("reference", copied(p.reference));
      o.set("deformed", copied(p.deformed));
      o.set("radius", emscripten::val::array(p.radius));
      points.call<void>("push", o);
    }
    for (const auto& s : controls.surfaces) {
      emscripten::val o = emscripten::val::object();
      o.set("reference", copied(s.reference.points()));
      o.set("deformed", copied(s.deformed.points()));
      o.set("size", emscripten::val::array(std::vector<std::size_t>{s.reference.count_u(),
                                                                     s.reference.count_v()}));
      o.set("radius", s.radius);
      surfaces.call<void>("push", o);
    }
    for (const auto& l : controls.lattices) {
      emscripten::val o = emscripten::val::object();
      o.set("reference", copied(l.reference));
      o.set("deformed", copied(l.deformed));
      o.set("divisions", emscripten::val::array(std::vector<int>(l.divisions.begin(),
                                                                 l.divisions.end())));
      lattices.call<void>("push", o);
    }
    out.set("curves", curves);
    out.set("points", points);
    out.set("surfaces", surfaces);
    out.set("lattices", lattices);
    return out;
  }

  /// The median over `repeat` runs of deform() through the binding alone, ms (what
  /// `warpkit bench` reports as deform_ms; for `make bench-editor`).
  double bench_deform(int repeat) {
    std::vector<double> out(mesh_.positions.size()), ms;
    for (int k = 0; k < repeat; ++k) {
      const double t0 = emscripten_get_now();
      deform(rig_, binding_, points_view(out.data(), mesh_.vertex_count()));
      ms.push_back(emscripten_get_now() - t0);
    }
    std::sort(ms.begin(), ms.end());
    return ms.empty() ? 0.0 : ms[ms.size() / 2];
  }

  emscripten::val positions() const { return view(deformed_); }
  /// The deformed positions rounded to float32 (what the GPU buffer holds), in a buffer kept
  /// from call to call: a drag frame allocates nothing.
  emscripten::val positions32() {
    positions32_.resize(deformed_.size());
    std::copy(deformed_.begin(), deformed_.end(), positions32_.begin());
    return view(positions32_);
  }
  emscripten::val rest() const { return view(mesh_.positions); }
  emscripten::val triangles() const { return view(triangles_); }
  emscripten::val bytes() const {
    return emscripten::val(emscripten::typed_memory_view(
        bytes_.size(), reinterpret_cast<const unsigned char*>(bytes_.data())));
  }
  std::string format() const { return format_name(mesh_.format); }
  std::string source_name() const { return mesh_.source_name; }

 private:
  /// Deforms through the binding with `rig` into a scratch buffer; the positions are committed
  /// only when it succeeds. The binding is updated in place, not copied (a copy of a 100k-vertex,
  /// 4-wire binding cost twice the deform itself): deform() replaces a stage's binding whole when
  /// it rebinds, and checks every stage's fingerprint and input before reusing one, so after a
  /// failure the binding is still valid for the old rig (a stage rebound meanwhile is rebound
  /// back on the next deform).
  void redeform(const Rig& rig) {
    scratch_.resize(mesh_.positions.size());
    if (!scratch_.empty()) deform(rig, binding_, points_view(scratch_.data(), mesh_.vertex_count()));
    deformed_.swap(scratch_);
  }

  Mesh mesh_;
  Rig rig_;
  RigBinding binding_ = bind(Rig(), points_view(static_cast<const double*>(nullptr), 0));
  std::vector<double> deformed_;
  std::vector<double> scratch_;  ///< redeform's output until it succeeds
  std::vector<float> positions32_;  ///< positions32()'s buffer
  std::vector<std::uint32_t> triangles_;
  std::vector<float> influence_;
  std::string bytes_;
};

}  // namespace warpkit::web

EMSCRIPTEN_BINDINGS(warpkit_core) {
  using warpkit::web::Scene;
  emscripten::class_<Scene>("Scene")
      .constructor<>()
      .function("loadMesh", &Scene::load_mesh)
      .function("demoMesh", &Scene::demo_mesh)
      .function("setRig", &Scene::set_rig)
      .function("rigText", &Scene::rig_text)
      .function("stageCount", &Scene::stage_count)
      .function("stageText", &Scene::stage_text)
      .function("setParameter", &Scene::set_parameter)
      .function("exportMesh", &Scene::export_mesh)
      .function("controls", &Scene::controls)
      .function("benchDeform", &Scene::bench_deform)
      .function("influence", &Scene::influence)
      .function("positions", &Scene::positions)
      .function("positions32", &Scene::positions32)
      .function("rest", &Scene::rest)
      .function("triangles", &Scene::triangles)
      .function("bytes", &Scene::bytes)
      .function("format", &Scene::format)
      .function("sourceName", &Scene::source_name);
}
