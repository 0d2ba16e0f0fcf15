// glTF 2.0 reading and writing (docs/mesh-formats.md "glTF"): files built here with tinygltf
// (a node hierarchy with transforms, normals, tangents, uvs, a material with a texture in a
// buffer view, extras), read into world coordinates, written back equivalent, deformed, and
// the unsupported cases as located errors. Every file written goes to $WARPKIT_GLTF_OUT when it
// is set, where the `gltf.validator` ctest test runs the Khronos validator on them.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "error_of.h"
#include "support/cli.h"
#include "support/gltf_checks.h"
#include "warpkit/io/gltf.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/barr.h"

namespace warpkit {
namespace {

using test::accessor_floats;

using test::error_of;

/// Rounding of a float: written positions are floats of the exact local values.
constexpr double kFloatRelative = 1.2e-7;
/// World positions are two 4×4 products of doubles away from the closed form.
constexpr double kWorld = 1e-12;

/// Where a test's glTF file goes: $WARPKIT_GLTF_OUT (validated by ctest) or a temporary dir.
std::string out_path(const std::string& name) {
  static test::TempDir temp;
  const char* dir = std::getenv("WARPKIT_GLTF_OUT");
  return ((dir && *dir) ? std::filesystem::path(dir) : temp.path()) / name;
}

int add_view(tinygltf::Model& m, const void* data, std::size_t size, int target) {
  auto& b = m.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = size;
  v.target = target;
  b.insert(b.end(), static_cast<const unsigned char*>(data),
           static_cast<const unsigned char*>(data) + size);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size() - 1);
}

int add_floats(tinygltf::Model& m, const std::vector<float>& v, int type, bool min_max) {
  const int width = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
  tinygltf::Accessor a;
  a.bufferView = add_view(m, v.data(), 4 * v.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = v.size() / static_cast<std::size_t>(width);
  if (min_max) {
    a.minValues.assign(static_cast<std::size_t>(width), 1e30);
    a.maxValues.assign(static_cast<std::size_t>(width), -1e30);
    for (std::size_t i = 0; i < v.size(); ++i) {
      a.minValues[i % width] = std::min(a.minValues[i % width], double(v[i]));
      a.maxValues[i % width] = std::max(a.maxValues[i % width], double(v[i]));
    }
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size() - 1);
}

// A 1×1 RGBA PNG.
const unsigned char kPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
    0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1f,
    0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8,
    0xcf, 0xc0, 0xf0, 0x1f, 0x00, 0x05, 0x00, 0x01, 0xff, 0x89, 0x99, 0x3d, 0x1d, 0x00, 0x00,
    0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

/// Node 0 "root" (translation, rotation, scale; extras) with mesh 0, a textured quad with
/// normals, tangents and uvs; its child node 1 (translation) with mesh 1, a triangle without
/// normals and without indices.
tinygltf::Model test_model() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "warpkit tests";
  m.buffers.emplace_back();
  const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<float> up = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> tangent = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
  const std::vector<float> uv = {0, 0, 1, 0, 1, 1, 0, 1};
  const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  tinygltf::Primitive quad_prim;
  quad_prim.attributes["POSITION"] = add_floats(m, quad, TINYGLTF_TYPE_VEC3, true);
  quad_prim.attributes["NORMAL"] = add_floats(m, up, TINYGLTF_TYPE_VEC3, false);
  quad_prim.attributes["TANGENT"] = add_floats(m, tangent, TINYGLTF_TYPE_VEC4, false);
  quad_prim.attributes["TEXCOORD_0"] = add_floats(m, uv, TINYGLTF_TYPE_VEC2, false);
  tinygltf::Accessor ia;
  ia.bufferView = add_view(m, indices, sizeof indices, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  ia.type = TINYGLTF_TYPE_SCALAR;
  ia.count = 6;
  m.accessors.push_back(ia);
  quad_prim.indices = static_cast<int>(m.accessors.size() - 1);
  quad_prim.mode = TINYGLTF_MODE_TRIANGLES;
  quad_prim.material = 0;
  tinygltf::Mesh quad_mesh;
  quad_mesh.name = "plate";
  quad_mesh.primitives.push_back(quad_prim);
  m.meshes.push_back(quad_mesh);

  tinygltf::Primitive tri;
  tri.attributes["POSITION"] =
      add_floats(m, {0, 0, 0, 0.5f, 0, 0, 0, 0.5f, 0.25f}, TINYGLTF_TYPE_VEC3, true);
  tri.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh tri_mesh;
  tri_mesh.name = "stick";
  tri_mesh.primitives.push_back(tri);
  m.meshes.push_back(tri_mesh);

  tinygltf::Image image;
  image.bufferView = add_view(m, kPng, sizeof kPng, 0);
  m.bufferViews.back().target = 0;
  image.mimeType = "image/png";
  m.images.push_back(image);
  tinygltf::Texture texture;
  texture.source = 0;
  m.textures.push_back(texture);
  tinygltf::Material material;
  material.name = "paint";
  material.pbrMetallicRoughness.baseColorTexture.index = 0;
  material.pbrMetallicRoughness.baseColorFactor = {0.8, 0.2, 0.1, 1.0};
  m.materials.push_back(material);

  tinygltf::Node root;
  root.name = "root";
  root.mesh = 0;
  root.translation = {1, 2, 3};
  const double s = std::sqrt(0.5);
  root.rotation = {0, 0, s, s};  // 90° about z
  root.scale = {2, 2, 2};
  root.children = {1};
  root.extras = tinygltf::Value(tinygltf::Value::Object{{"note", tinygltf::Value(std::string("kept"))}});
  tinygltf::Node child;
  child.name = "child";
  child.mesh = 1;
  child.translation = {0, 0, 1};
  m.nodes = {root, child};
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  m.buffers[0].data.resize((m.buffers[0].data.size() + 3) / 4 * 4, 0);
  return m;
}

std::string to_bytes(const tinygltf::Model& m, bool binary) {
  tinygltf::TinyGLTF gltf;
  std::ostringstream out;
  EXPECT_TRUE(gltf.WriteGltfSceneToStream(&m, out, true, binary));
  return out.str();
}

/// Writes `model` to `name` (validated too) and reads it with warpkit.
Mesh write_and_read(const tinygltf::Model& m, const std::string& name) {
  const std::string path = out_path(name);
  test::write_text(path, to_bytes(m, name.size() > 4 && name.substr(name.size() - 4) == ".glb"));
  return read_mesh(path);
}

tinygltf::Model load(const std::string& path) {
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                         const unsigned char*, int, void*) { return true; },
                      nullptr);
  tinygltf::Model m;
  std::string err, warn;
  const bool binary = path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? gltf.LoadBinaryFromFile(&m, &err, &warn, path)
                         : gltf.LoadASCIIFromFile(&m, &err, &warn, path);
  EXPECT_TRUE(ok) << err;
  return m;
}

Eigen::Affine3d root_transform() {
  return Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
         Eigen::Scaling(2.0);
}

TEST(GltfIoTest, reads_every_primitive_in_world_coordinates) {
  const Mesh mesh = write_and_read(test_model(), "input.glb");
  ASSERT_EQ(mesh.vertex_count(), 7u);
  EXPECT_EQ(mesh.face_count(), 3u);
  const Eigen::Affine3d root = root_transform();
  const Eigen::Affine3d child = root * Eigen::Translation3d(0, 0, 1);
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Affine3d>> expected = {
      {{0, 0, 0}, root},     {{1, 0, 0}, root},     {{1, 1, 0}, root},       {{0, 1, 0}, root},
      {{0, 0, 0}, child},    {{0.5, 0, 0}, child},  {{0, 0.5, 0.25}, child}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Eigen::Vector3d w = expected[i].second * expected[i].first;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mesh.positions[3 * i + c], w[c], kWorld * 10) << "vertex " << i;
  }
  // Normals by the cofactor of the linear part (here a rotation times 2: rotated), unit.
  ASSERT_EQ(mesh.normal_binding, AttributeBinding::per_vertex);
  EXPECT_NEAR(mesh.normals[2], 1.0, kWorld);
  // Tangents by the linear part: x rotated 90° about z is y.
  ASSERT_EQ(mesh.tangents.size(), 28u);
  EXPECT_NEAR(mesh.tangents[1], 1.0, kWorld);
  EXPECT_EQ(mesh.tangents[3], 1.0);
}

/// The JSON tree of a glTF file with default-valued properties removed and buffer uris
/// dropped (a .gltf embeds its buffers, a .glb holds buffer 0 in its binary chunk).
nlohmann::json normalised_json(const std::string& path) {
  const std::string bytes = test::read_text(path);
  std::string text = bytes;
  if (bytes.compare(0, 4, "glTF") == 0) {
    std::uint32_t length;
    std::memcpy(&length, bytes.data() + 12, 4);
    text = bytes.substr(20, length);
  }
  nlohmann::json j = nlohmann::json::parse(text);
  const auto strip = [](auto&& self, nlohmann::json& v) -> void {
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end();) {
        const std::string& k = it.key();
        const nlohmann::json& x = it.value();
        const bool default_value =
            (k == "byteOffset" && x == 0) || (k == "normalized" && x == false) ||
            (k == "mode" && x == 4) || (k == "interpolation" && x == "LINEAR") ||
            (k == "scale" && x == 1.0) || (k == "strength" && x == 1.0) ||
            (k == "texCoord" && x == 0) || (x.is_object() && x.empty()) ||
            (x.is_array() && x.empty()) || k == "generator";
        if (default_value)
          it = v.erase(it);
        else
          self(self, *it++);
      }
    } else if (v.is_array()) {
      for (auto& e : v) self(self, e);
    }
  };
  strip(strip, j);
  if (j.contains("buffers"))
    for (auto& b : j["buffers"]) b.erase("uri");
  return j;
}

TEST(GltfIoTest, read_then_written_unchanged_is_the_same_tree_and_accessor_data) {
  const tinygltf::Model model = test_model();
  for (const char* in_name : {"roundtrip_in.glb", "roundtrip_in.gltf"}) {
    const Mesh mesh = write_and_read(model, in_name);
    for (const char* out_name : {"roundtrip_out.glb", "roundtrip_out.gltf"}) {
      const std::string out = out_path(std::string(in_name).substr(13, 4) + "_" + out_name);
      Mesh copy = mesh;
      deform_mesh(copy, parse_rig(R"({"deformers": []})", "empty.json"));
      write_mesh(copy, out);
      EXPECT_EQ(normalised_json(out), normalised_json(out_path(in_name))) << in_name << " → " << out;
      const tinygltf::Model a = load(out_path(in_name)), b = load(out);
      ASSERT_EQ(a.accessors.size(), b.accessors.size());
      for (std::size_t i = 0; i < a.accessors.size(); ++i)
        EXPECT_EQ(accessor_floats(a, static_cast<int>(i)).size(), accessor_floats(b, static_cast<int>(i)).size());
      // The untouched buffer byte for byte (positions included: nothing moved).
      EXPECT_TRUE(a.buffers[0].data == b.buffers[0].data) << out;
    }
  }
}

TEST(GltfIoTest, deformed_positions_go_back_in_the_local_frame) {
  Mesh mesh = write_and_read(test_model(), "twist_in.glb");
  Twist::Options o;
  o.axis = Axis::z;
  o.rate = 0.3;
  const Twist twist(o);
  const Mesh rest = mesh;
  deform_mesh(mesh, MapWarp<Twist>(twist));
  const std::string out = out_path("twist_out.glb");
  write_mesh(mesh, out);
  const tinygltf::Model m = load(out);
  const std::vector<float> quad = accessor_floats(m, m.meshes[0].primitives[0].attributes.at("POSITION"));
  const std::vector<float> tri = accessor_floats(m, m.meshes[1].primitives[0].attributes.at("POSITION"));
  const Eigen::Affine3d root = root_transform();
  const Eigen::Affine3d child = root * Eigen::Translation3d(0, 0, 1);
  for (std::size_t i = 0; i < 7; ++i) {
    const Eigen::Affine3d& t = i < 4 ? root : child;
    const Eigen::Vector3d w(rest.positions[3 * i], rest.positions[3 * i + 1], rest.positions[3 * i + 2]);
    const Vec3 moved = twist.apply(Vec3(w));
    const Eigen::Vector3d local = t.inverse() * Eigen::Vector3d(moved);
    for (int c = 0; c < 3; ++c) {
      const float written = i < 4 ? quad[3 * i + c] : tri[3 * (i - 4) + c];
      EXPECT_NEAR(written, local[c], kFloatRelative * 4 + kWorld) << "vertex " << i;
    }
  }
}

TEST(GltfIoTest, unsupported_cases_are_errors_naming_the_mesh) {
  tinygltf::Model instanced = test_model();
  instanced.nodes[1].mesh = 0;
  EXPECT_EQ(error_of([&] { write_and_read(instanced, "bad_instanced.glb"); }),
            out_path("bad_instanced.glb") +
                ": mesh 0 (\"plate\") is used by nodes 0 and 1 (instanced meshes are not "
                "supported: each node needs its own mesh)");
  tinygltf::Model morphed = test_model();
  morphed.meshes[1].primitives[0].targets.push_back(
      {{"POSITION", morphed.meshes[1].primitives[0].attributes["POSITION"]}});
  morphed.meshes[1].weights = {0};
  EXPECT_EQ(error_of([&] { write_and_read(morphed, "bad_morph.glb"); }),
            out_path("bad_morph.glb") +
                ": mesh 1 (\"stick\") primitive 0 has morph targets (the warp would invalidate "
                "their deltas)");
  tinygltf::Model skinned = test_model();
  tinygltf::Skin skin;
  skin.joints = {1};
  skinned.skins.push_back(skin);
  skinned.nodes[0].skin = 0;
  EXPECT_EQ(error_of([&] { write_and_read(skinned, "bad_skin.glb"); }),
            out_path("bad_skin.glb") +
                ": mesh 0 (\"plate\") is skinned (node 0 has a skin): skinned meshes are not "
                "supported");
  tinygltf::Model quantized = test_model();
  quantized.accessors[static_cast<std::size_t>(
                          quantized.meshes[1].primitives[0].attributes["POSITION"])]
      .componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  EXPECT_EQ(error_of([&] { write_and_read(quantized, "bad_quantized.glb"); }),
            out_path("bad_quantized.glb") +
                ": mesh 1 (\"stick\"): quantized positions (not 32-bit floats, "
                "KHR_mesh_quantization) are not supported");
  tinygltf::Model draco = test_model();
  draco.extensionsUsed.push_back("KHR_draco_mesh_compression");
  EXPECT_EQ(error_of([&] { write_and_read(draco, "bad_draco.glb"); }),
            out_path("bad_draco.glb") +
                ": uses KHR_draco_mesh_compression: compressed or quantized positions are not "
                "supported");
}

TEST(GltfIoTest, other_formats_convert_to_a_fresh_gltf) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\n"
                          "vt 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
  const Mesh mesh = parse_mesh(obj, MeshFormat::obj, "quad.obj");
  const std::string out = out_path("fresh_quad.glb");
  write_mesh(mesh, out);
  const Mesh back = read_mesh(out);
  ASSERT_EQ(back.vertex_count(), 4u);
  EXPECT_EQ(back.face_count(), 2u);  // the quad fan-triangulated
  EXPECT_EQ(back.positions, mesh.positions);  // small integers: exact as floats
  EXPECT_EQ(back.normal_binding, AttributeBinding::per_vertex);
  EXPECT_EQ(back.uv_count(), 4u);
}

}  // namespace
}  // namespace warpkit
