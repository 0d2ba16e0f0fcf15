// glTF 2.0 (.gltf, .glb) reading and writing through tinygltf, and animations as morph targets
// (io/gltf.h; docs/mesh-formats.md "glTF", docs/animation.md).
//
// Reading: every primitive of every node of every scene becomes vertices of one warpkit::Mesh,
// in the node's world frame (the warp acts on the scene as seen); writing puts the changed
// values back in the node's local frame. The tinygltf model is kept whole in the MeshSource, so
// materials, textures, hierarchy, extras and extensions go back as they came.
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "io/mesh_source.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/gltf.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace mesh_io_detail {

/// The vertices of one POSITION accessor under one node: mesh vertex first_vertex + i is
/// element i of the accessor.
struct GltfPart {
  int node = -1;
  int mesh = -1;
  int position = -1;  ///< accessor indices; -1: none
  int normal = -1;
  int tangent = -1;
  std::vector<int> primitives;  ///< of model.meshes[mesh] that use this POSITION accessor
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();  ///< node to world
  std::size_t first_vertex = 0;
  std::size_t count = 0;
  /// A fresh model's vertex map: element i is mesh vertex position_of[i] with normal
  /// normal_of[i]. Empty: element i is vertex (and normal) first_vertex + i.
  std::vector<std::uint32_t> position_of, normal_of;
  std::size_t vertex(std::size_t i) const {
    return position_of.empty() ? first_vertex + i : position_of[i];
  }
  std::size_t normal_index(std::size_t i) const {
    return normal_of.empty() ? first_vertex + i : normal_of[i];
  }
};

struct GltfSource {
  tinygltf::Model model;
  std::vector<GltfPart> parts;
  /// Mesh positions, normals and tangents as read (world frame), to tell what changed.
  std::vector<double> positions, normals, tangents;
};

namespace {

using Matrix4 = Eigen::Matrix4d;

[[noreturn]] void fail(const std::string& file, const std::string& message) {
  throw InputError::in_file(file, message);
}

std::string mesh_label(const tinygltf::Model& model, int mesh) {
  const std::string& name = model.meshes[static_cast<std::size_t>(mesh)].name;
  return "mesh " + std::to_string(mesh) + (name.empty() ? "" : " (\"" + name + "\")");
}

Matrix4 local_matrix(const tinygltf::Node& node) {
  Matrix4 m = Matrix4::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[static_cast<std::size_t>(4 * c + r)];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3)
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1],
                                node.rotation[2]));
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

/// Byte address of element i of accessor `a` (non-sparse, in a buffer view).
struct AccessorData {
  unsigned char* base = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  unsigned char* at(std::size_t i) const { return base + stride * i; }
};

AccessorData accessor_data(tinygltf::Model& model, int index, const std::string& file) {
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  AccessorData d;
  d.count = a.count;
  if (a.bufferView < 0) return d;  // all zeros (no data); only valid with sparse
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  tinygltf::Buffer& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
  const int stride = a.ByteStride(view);
  if (stride <= 0) fail(file, "accessor " + std::to_string(index) + ": invalid byte stride");
  d.stride = static_cast<std::size_t>(stride);
  const std::size_t element = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
  const std::size_t begin = view.byteOffset + a.byteOffset;
  if (a.count > 0 &&
      (begin + d.stride * (a.count - 1) + element > view.byteOffset + view.byteLength ||
       view.byteOffset + view.byteLength > buffer.data.size()))
    fail(file, "accessor " + std::to_string(index) + " reaches past the end of its buffer");
  d.base = buffer.data.data() + begin;
  return d;
}

float load_float(const unsigned char* p) {
  float f;
  std::memcpy(&f, p, 4);
  return f;
}
void store_float(unsigned char* p, float f) { std::memcpy(p, &f, 4); }

/// Checks that accessor `index` holds `components` floats per element, not normalised, not
/// sparse: the data warpkit reads and writes back.
void require_float(const tinygltf::Model& model, int index, int type, const std::string& what,
                   int mesh, const std::string& file) {
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.type != type || a.normalized)
    fail(file, mesh_label(model, mesh) + ": quantized " + what +
                   " (not 32-bit floats, KHR_mesh_quantization) are not supported");
  if (a.sparse.isSparse)
    fail(file, mesh_label(model, mesh) + ": sparse " + what + " are not supported");
}

tinygltf::TinyGLTF loader() {
  tinygltf::TinyGLTF gltf;
  // Images are kept as they are (uri, data uri or buffer view), never decoded or re-encoded.
  gltf.SetImageLoader(
      [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
         int, void*) { return true; },
      nullptr);
  gltf.SetImageWriter([](const std::string*, const std::string*, const tinygltf::Image*, bool,
                         std::string*, void*) { return false; },
                      nullptr);
  return gltf;
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

/// The JSON text of a .gltf or the JSON chunk of a .glb (empty if it cannot be found).
std::string json_text(const std::string& bytes) {
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    if (20 + static_cast<std::size_t>(length) <= bytes.size()) return bytes.substr(20, length);
    return {};
  }
  return bytes;
}

const char* const kUnsupportedExtensions[] = {"KHR_draco_mesh_compression",
                                              "EXT_meshopt_compression", "KHR_mesh_quantization"};

}  // namespace

void parse_gltf(warpkit::Mesh& mesh, MeshSource& source) {
  const std::string& file = mesh.source_name;
  auto gltf_source = std::make_shared<GltfSource>();
  tinygltf::Model& model = gltf_source->model;
  tinygltf::TinyGLTF gltf = loader();
  std::string err, warn;
  source.binary = source.bytes.size() >= 4 && source.bytes.compare(0, 4, "glTF") == 0;
  const std::string dir = directory_of(file);
  const bool ok =
      source.binary
          ? gltf.LoadBinaryFromMemory(&model, &err, &warn,
                                      reinterpret_cast<const unsigned char*>(source.bytes.data()),
                                      static_cast<unsigned>(source.bytes.size()), dir)
          : gltf.LoadASCIIFromString(&model, &err, &warn, source.bytes.data(),
                                     static_cast<unsigned>(source.bytes.size()), dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ' ';
    fail(file, "invalid glTF: " + (err.empty() ? std::string("cannot be parsed") : err));
  }
  // tinygltf drops the data uri of an image it decoded; put them back so images are kept.
  if (!model.images.empty()) {
    const nlohmann::json j = nlohmann::json::parse(json_text(source.bytes), nullptr, false);
    if (j.is_object() && j.contains("images") && j["images"].is_array())
      for (std::size_t i = 0; i < model.images.size() && i < j["images"].size(); ++i)
        if (model.images[i].uri.empty() && j["images"][i].contains("uri") &&
            j["images"][i]["uri"].is_string())
          model.images[i].uri = j["images"][i]["uri"].get<std::string>();
  }
  for (const char* e : kUnsupportedExtensions)
    if (std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), e) !=
        model.extensionsUsed.end())
      fail(file, std::string("uses ") + e + ": compressed or quantized positions are not supported");

  // Nodes of every scene, depth first, with their world matrices.
  std::vector<std::pair<int, Matrix4>> nodes;
  std::vector<char> seen(model.nodes.size(), 0);
  const auto visit = [&](auto&& self, int node, const Matrix4& parent, int depth) -> void {
    if (node < 0 || static_cast<std::size_t>(node) >= model.nodes.size() || depth > 1000) return;
    if (seen[static_cast<std::size_t>(node)]) return;
    seen[static_cast<std::size_t>(node)] = 1;
    const Matrix4 world = parent * local_matrix(model.nodes[static_cast<std::size_t>(node)]);
    nodes.emplace_back(node, world);
    for (int child : model.nodes[static_cast<std::size_t>(node)].children)
      self(self, child, world, depth + 1);
  };
  for (const tinygltf::Scene& scene : model.scenes)
    for (int n : scene.nodes) visit(visit, n, Matrix4::Identity(), 0);
  if (model.scenes.empty())
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
      visit(visit, static_cast<int>(n), Matrix4::Identity(), 0);

  std::vector<int> mesh_node(model.meshes.size(), -1);
  std::vector<double> normals, uvs, tangents;
  bool any_normal = false, every_uv = true;
  for (const auto& [node_index, world] : nodes) {
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(node_index)];
    if (node.mesh < 0 || static_cast<std::size_t>(node.mesh) >= model.meshes.size()) continue;
    int& owner = mesh_node[static_cast<std::size_t>(node.mesh)];
    if (owner >= 0)
      fail(file, mesh_label(model, node.mesh) + " is used by nodes " + std::to_string(owner) +
                     " and " + std::to_string(node_index) +
                     " (instanced meshes are not supported: each node needs its own mesh)");
    owner = node_index;
    if (node.skin >= 0)
      fail(file, mesh_label(model, node.mesh) + " is skinned (node " +
                     std::to_string(node_index) + " has a skin): skinned meshes are not supported");
    if (std::abs(world.topLeftCorner<3, 3>().determinant()) == 0 ||
        !std::isfinite(world.topLeftCorner<3, 3>().determinant()))
      fail(file, "node " + std::to_string(node_index) + " has a singular transform");
    const tinygltf::Mesh& m = model.meshes[static_cast<std::size_t>(node.mesh)];
    const std::size_t first_part = gltf_source->parts.size();
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = m.primitives[p];
      if (!prim.targets.empty())
        fail(file, mesh_label(model, node.mesh) + " primitive " + std::to_string(p) +
                       " has morph targets (the warp would invalidate their deltas)");
      for (const char* e : kUnsupportedExtensions)
        if (prim.extensions.count(e))
          fail(file, mesh_label(model, node.mesh) + " primitive " + std::to_string(p) +
                         " uses " + e + ": compressed positions are not supported");
      if (prim.attributes.count("JOINTS_0") || prim.attributes.count("WEIGHTS_0"))
        fail(file, mesh_label(model, node.mesh) + " is skinned (JOINTS_0/WEIGHTS_0): skinned "
                                                  "meshes are not supported");
      const auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        if (it == prim.attributes.end()) return -1;
        if (it->second < 0 || static_cast<std::size_t>(it->second) >= model.accessors.size())
          fail(file, mesh_label(model, node.mesh) + ": " + name + " names no accessor");
        return it->second;
      };
      const int position = attribute("POSITION");
      if (position < 0) continue;
      const int normal = attribute("NORMAL");
      const int tangent = attribute("TANGENT");
      require_float(model, position, TINYGLTF_TYPE_VEC3, "positions", node.mesh, file);
      if (normal >= 0) require_float(model, normal, TINYGLTF_TYPE_VEC3, "normals", node.mesh, file);
      if (tangent >= 0)
        require_float(model, tangent, TINYGLTF_TYPE_VEC4, "tangents", node.mesh, file);
      // Primitives of this mesh sharing the POSITION accessor share its vertices.
      GltfPart* part = nullptr;
      for (std::size_t k = first_part; k < gltf_source->parts.size(); ++k)
        if (gltf_source->parts[k].position == position) part = &gltf_source->parts[k];
      for (std::size_t k = 0; k < first_part && !part; ++k)
        if (gltf_source->parts[k].position == position)
          fail(file, "accessor " + std::to_string(position) + " is the POSITION of " +
                         mesh_label(model, gltf_source->parts[k].mesh) + " and of " +
                         mesh_label(model, node.mesh) + " (shared vertex data is not supported)");
      const std::size_t base = mesh.vertex_count();
      if (part) {
        if (part->normal != normal || part->tangent != tangent)
          fail(file, mesh_label(model, node.mesh) + ": primitives share POSITION accessor " +
                         std::to_string(position) + " but not their NORMAL/TANGENT accessors");
      } else {
        GltfPart np;
        np.node = node_index;
        np.mesh = node.mesh;
        np.position = position;
        np.normal = normal;
        np.tangent = tangent;
        np.world = world;
        np.first_vertex = base;
        const AccessorData pd = accessor_data(model, position, file);
        np.count = pd.count;
        const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
        const Eigen::Matrix3d cofactor = linear.inverse().transpose();
        for (std::size_t i = 0; i < pd.count; ++i) {
          Eigen::Vector4d local(0, 0, 0, 1);
          for (int c = 0; c < 3; ++c)
            local[c] = pd.base ? load_float(pd.at(i) + 4 * static_cast<std::size_t>(c)) : 0.0;
          if (!local.allFinite())
            fail(file, mesh_label(model, node.mesh) + ": POSITION " + std::to_string(i) +
                           " is not finite");
          const Eigen::Vector4d w = world * local;
          mesh.positions.insert(mesh.positions.end(), {w[0], w[1], w[2]});
        }
        const auto read_vectors = [&](int accessor, int width, bool is_normal) {
          const AccessorData d = accessor_data(model, accessor, file);
          if (d.count != pd.count)
            fail(file, mesh_label(model, node.mesh) + ": " + (is_normal ? "NORMAL" : "TANGENT") +
                           " has " + std::to_string(d.count) + " elements, POSITION " +
                           std::to_string(pd.count));
          std::vector<double> out;
          for (std::size_t i = 0; i < d.count; ++i) {
            Eigen::Vector3d v;
            for (int c = 0; c < 3; ++c) v[c] = load_float(d.at(i) + 4 * static_cast<std::size_t>(c));
            // Normals go to the world frame by the cofactor matrix, tangents by the linear part.
            Eigen::Vector3d wv = is_normal ? Eigen::Vector3d(cofactor * v) : Eigen::Vector3d(linear * v);
            const double length = wv.norm();
            if (length > 0 && std::isfinite(length)) wv /= length;
            out.insert(out.end(), {wv[0], wv[1], wv[2]});
            if (width == 4) out.push_back(load_float(d.at(i) + 12));
          }
          return out;
        };
        if (normal >= 0) {
          const std::vector<double> n = read_vectors(normal, 3, true);
          normals.resize(3 * base, 0.0);
          normals.insert(normals.end(), n.begin(), n.end());
          any_normal = true;
        }
        if (tangent >= 0) {
          const std::vector<double> t = read_vectors(tangent, 4, false);
          tangents.resize(4 * base, 0.0);
          tangents.insert(tangents.end(), t.begin(), t.end());
        }
        const int uv = attribute("TEXCOORD_0");
        const tinygltf::Accessor* ua =
            uv >= 0 ? &model.accessors[static_cast<std::size_t>(uv)] : nullptr;
        if (ua && ua->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT &&
            ua->type == TINYGLTF_TYPE_VEC2 && !ua->sparse.isSparse && ua->count == pd.count &&
            ua->bufferView >= 0) {
          const AccessorData d = accessor_data(model, uv, file);
          for (std::size_t i = 0; i < d.count; ++i)
            uvs.insert(uvs.end(), {load_float(d.at(i)), load_float(d.at(i) + 4)});
        } else {
          every_uv = false;
        }
        gltf_source->parts.push_back(np);
        part = &gltf_source->parts.back();
      }
      part->primitives.push_back(static_cast<int>(p));
      // Faces: triangles, strips and fans become triangles; points and lines add none.
      std::vector<std::uint32_t> index;
      if (prim.indices >= 0) {
        if (static_cast<std::size_t>(prim.indices) >= model.accessors.size())
          fail(file, mesh_label(model, node.mesh) + ": indices name no accessor");
        const tinygltf::Accessor& ia = model.accessors[static_cast<std::size_t>(prim.indices)];
        const AccessorData d = accessor_data(model, prim.indices, file);
        for (std::size_t i = 0; i < d.count; ++i) {
          std::uint32_t v = 0;
          if (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
            v = *d.at(i);
          else if (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
            std::uint16_t s;
            std::memcpy(&s, d.at(i), 2);
            v = s;
          } else if (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            std::memcpy(&v, d.at(i), 4);
          else
            fail(file, mesh_label(model, node.mesh) + ": indices of an invalid component type");
          if (v >= part->count)
            fail(file, mesh_label(model, node.mesh) + ": index " + std::to_string(v) +
                           " is out of range (" + std::to_string(part->count) + " vertices)");
          index.push_back(v);
        }
      } else {
        for (std::size_t i = 0; i < part->count; ++i) index.push_back(static_cast<std::uint32_t>(i));
      }
      const auto face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (mesh.face_offsets.empty()) mesh.face_offsets.push_back(0);
        for (std::uint32_t v : {a, b, c})
          mesh.corner_positions.push_back(static_cast<std::uint32_t>(part->first_vertex) + v);
        mesh.face_offsets.push_back(static_cast<std::uint32_t>(mesh.corner_positions.size()));
      };
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode == TINYGLTF_MODE_TRIANGLES)
        for (std::size_t i = 0; i + 2 < index.size(); i += 3) face(index[i], index[i + 1], index[i + 2]);
      else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
        for (std::size_t i = 0; i + 2 < index.size(); ++i)
          i % 2 == 0 ? face(index[i], index[i + 1], index[i + 2])
                     : face(index[i + 1], index[i], index[i + 2]);
      else if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
        for (std::size_t i = 1; i + 1 < index.size(); ++i) face(index[0], index[i], index[i + 1]);
    }
  }
  const std::size_t n = mesh.vertex_count();
  if (any_normal) {
    normals.resize(3 * n, 0.0);
    mesh.normals = std::move(normals);
    mesh.normal_binding = AttributeBinding::per_vertex;
  }
  if (!tangents.empty()) tangents.resize(4 * n, 0.0);
  mesh.tangents = tangents;
  gltf_source->tangents = std::move(tangents);
  gltf_source->positions = mesh.positions;
  gltf_source->normals = mesh.normals;
  if (every_uv && uvs.size() == 2 * n && n > 0) {
    mesh.uvs = std::move(uvs);
    mesh.uv_binding = AttributeBinding::per_vertex;
  }
  // What only glTF holds: another format would lose it.
  if (!model.materials.empty()) mesh.materials.push_back("glTF materials");
  if (!model.animations.empty()) mesh.extra_data.push_back("glTF animations");
  if (!model.textures.empty()) mesh.extra_data.push_back("glTF textures");
  if (model.nodes.size() > 1) mesh.extra_data.push_back("glTF node hierarchy");
  if (!model.extensionsUsed.empty()) mesh.extra_data.push_back("glTF extensions");
  if (!mesh.tangents.empty()) mesh.extra_data.push_back("glTF tangents");
  source.gltf = std::move(gltf_source);
}

namespace {

std::string write_model(const tinygltf::Model& model, bool binary) {
  tinygltf::TinyGLTF gltf = loader();
  std::ostringstream out;
  tinygltf::Model copy;
  const tinygltf::Model* m = &model;
  if (binary && !model.buffers.empty() && !model.buffers[0].uri.empty()) {
    // The first buffer becomes the .glb's binary chunk.
    copy = model;
    copy.buffers[0].uri.clear();
    m = &copy;
  }
  if (!gltf.WriteGltfSceneToStream(m, out, true, binary)) throw Error("cannot write the glTF");
  return out.str();
}

/// Writes `values` (floats, `width` per element) into accessor `index` and sets its min/max to
/// the values written (as glTF requires for POSITION).
void set_min_max(tinygltf::Accessor& a, const std::vector<float>& values, int width) {
  if (values.empty()) return;
  a.minValues.assign(static_cast<std::size_t>(width), std::numeric_limits<double>::infinity());
  a.maxValues.assign(static_cast<std::size_t>(width), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t c = i % static_cast<std::size_t>(width);
    a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
    a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
  }
}

/// The local-frame values of a part from world-frame mesh arrays.
struct LocalValues {
  std::vector<float> positions, normals, tangents;
};

LocalValues local_values(const GltfPart& part, const std::vector<double>& positions,
                         const std::vector<double>& normals, const std::vector<double>& tangents) {
  LocalValues out;
  const Eigen::Matrix3d linear = part.world.topLeftCorner<3, 3>();
  const Eigen::Matrix3d linear_inverse = linear.inverse();
  // A node's world matrix is affine (glTF: decomposable to TRS), so its inverse is
  // [L⁻¹, −L⁻¹t; 0, 1] (and Eigen's vectorised 4×4 inverse raises a floating-point trap in
  // clang builds).
  Eigen::Matrix4d inverse = Eigen::Matrix4d::Identity();
  inverse.topLeftCorner<3, 3>() = linear_inverse;
  inverse.topRightCorner<3, 1>() = -linear_inverse * part.world.topRightCorner<3, 1>();
  for (std::size_t i = 0; i < part.count; ++i) {
    const std::size_t v = part.vertex(i);
    const Eigen::Vector4d w(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1.0);
    const Eigen::Vector4d l = inverse * w;
    for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(l[c]));
    const auto unit = [](Eigen::Vector3d x) {
      const double length = x.norm();
      return length > 0 && std::isfinite(length) ? Eigen::Vector3d(x / length) : Eigen::Vector3d::Zero();
    };
    if (part.normal >= 0) {
      // n_world ∝ L⁻ᵀ n_local, so n_local ∝ Lᵀ n_world.
      const std::size_t k = part.normal_index(i);
      const Eigen::Vector3d n(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]);
      const Eigen::Vector3d ln = unit(linear.transpose() * n);
      for (int c = 0; c < 3; ++c) out.normals.push_back(static_cast<float>(ln[c]));
    }
    if (part.tangent >= 0) {
      const Eigen::Vector3d t(tangents[4 * v], tangents[4 * v + 1], tangents[4 * v + 2]);
      const Eigen::Vector3d lt = unit(linear_inverse * t);
      for (int c = 0; c < 3; ++c) out.tangents.push_back(static_cast<float>(lt[c]));
      out.tangents.push_back(static_cast<float>(tangents[4 * v + 3]));
    }
  }
  return out;
}

/// The model of a mesh read from glTF with its changed values put back (a copy; untouched bytes
/// stay as they were).
tinygltf::Model updated_model(const warpkit::Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const GltfSource& g = *s.gltf;
  tinygltf::Model model = g.model;
  const std::string& file = mesh.source_name;
  for (const GltfPart& part : g.parts) {
    // Which vertices changed (bitwise, in the world frame): only those are written back, so an
    // unchanged vertex keeps its exact bytes whatever the node's transform.
    const auto changed = [&](const std::vector<double>& now, const std::vector<double>& before,
                             std::size_t width, std::size_t i) {
      const std::size_t v = part.first_vertex + i;
      return std::memcmp(&now[width * v], &before[width * v], width * sizeof(double)) != 0;
    };
    const LocalValues local = local_values(part, mesh.positions, mesh.normals, mesh.tangents);
    const AccessorData pd = accessor_data(model, part.position, file);
    bool any = false;
    for (std::size_t i = 0; i < part.count; ++i)
      if (changed(mesh.positions, g.positions, 3, i)) {
        any = true;
        for (std::size_t c = 0; c < 3; ++c) store_float(pd.at(i) + 4 * c, local.positions[3 * i + c]);
      }
    if (any) {
      std::vector<float> all;
      for (std::size_t i = 0; i < part.count; ++i)
        for (std::size_t c = 0; c < 3; ++c) all.push_back(load_float(pd.at(i) + 4 * c));
      set_min_max(model.accessors[static_cast<std::size_t>(part.position)], all, 3);
    }
    if (part.normal >= 0) {
      const AccessorData nd = accessor_data(model, part.normal, file);
      for (std::size_t i = 0; i < part.count; ++i)
        if (changed(mesh.normals, g.normals, 3, i))
          for (std::size_t c = 0; c < 3; ++c) store_float(nd.at(i) + 4 * c, local.normals[3 * i + c]);
    }
    if (part.tangent >= 0) {
      const AccessorData td = accessor_data(model, part.tangent, file);
      for (std::size_t i = 0; i < part.count; ++i)
        if (changed(mesh.tangents, g.tangents, 4, i))
          for (std::size_t c = 0; c < 3; ++c) store_float(td.at(i) + 4 * c, local.tangents[4 * i + c]);
    }
  }
  return model;
}

/// Appends `bytes` to buffer 0 (4-byte aligned) as a new buffer view; returns its index.
int append_view(tinygltf::Model& model, const void* bytes, std::size_t size, int target) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& data = model.buffers[0].data;
  while (data.size() % 4 != 0) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  if (target) view.target = target;
  const auto* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

int append_accessor(tinygltf::Model& model, const std::vector<float>& values, int type,
                    bool min_max, int target = TINYGLTF_TARGET_ARRAY_BUFFER) {
  const int width = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
  tinygltf::Accessor a;
  a.bufferView = append_view(model, values.data(), values.size() * sizeof(float), target);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / static_cast<std::size_t>(width);
  if (min_max) set_min_max(a, values, width);
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

/// A fresh model of a mesh from another format: one node, one triangle primitive; a glTF
/// vertex per distinct (position, normal, uv) of the corners (and one per vertex no face uses).
tinygltf::Model fresh_model(const warpkit::Mesh& mesh, GltfSource& parts_out) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "warpkit";
  const bool normals = mesh.normal_binding != AttributeBinding::none && !mesh.normals.empty();
  const bool uvs = mesh.uv_binding != AttributeBinding::none && !mesh.uvs.empty();
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> index;
  std::vector<std::array<std::uint32_t, 3>> sources;
  std::vector<std::uint32_t> corner_vertex(mesh.corner_count());
  const auto attribute = [&](AttributeBinding b, const std::vector<std::uint32_t>& corners,
                             std::size_t c, std::uint32_t v) {
    if (b == AttributeBinding::per_vertex) return v;
    return c < corners.size() ? corners[c] : kNoIndex;
  };
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const std::uint32_t v = mesh.corner_positions[c];
    const std::array<std::uint32_t, 3> key = {
        v, normals ? attribute(mesh.normal_binding, mesh.corner_normals, c, v) : kNoIndex,
        uvs ? attribute(mesh.uv_binding, mesh.corner_uvs, c, v) : kNoIndex};
    const auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(sources.size()));
    if (inserted) sources.push_back(key);
    corner_vertex[c] = it->second;
  }
  std::vector<char> used(mesh.vertex_count(), 0);
  for (std::uint32_t v : mesh.corner_positions) used[v] = 1;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (!used[v])
      sources.push_back({v, normals && mesh.normal_binding == AttributeBinding::per_vertex ? v : kNoIndex,
                         uvs && mesh.uv_binding == AttributeBinding::per_vertex ? v : kNoIndex});
  std::vector<float> p, n, t;
  bool every_normal = normals, every_uv = uvs;
  for (const auto& s : sources) {
    every_normal = every_normal && s[1] != kNoIndex && 3 * s[1] + 2 < mesh.normals.size();
    every_uv = every_uv && s[2] != kNoIndex && 2 * s[2] + 1 < mesh.uvs.size();
  }
  for (const auto& s : sources) {
    for (int c = 0; c < 3; ++c) p.push_back(static_cast<float>(mesh.positions[3 * s[0] + c]));
    if (every_normal)
      for (int c = 0; c < 3; ++c) n.push_back(static_cast<float>(mesh.normals[3 * s[1] + c]));
    if (every_uv)
      for (int c = 0; c < 2; ++c) t.push_back(static_cast<float>(mesh.uvs[2 * s[2] + c]));
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  if (!sources.empty()) {
    prim.attributes["POSITION"] = append_accessor(model, p, TINYGLTF_TYPE_VEC3, true);
    if (every_normal) prim.attributes["NORMAL"] = append_accessor(model, n, TINYGLTF_TYPE_VEC3, false);
    if (every_uv) prim.attributes["TEXCOORD_0"] = append_accessor(model, t, TINYGLTF_TYPE_VEC2, false);
  }
  std::vector<std::uint32_t> triangles;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t k = mesh.face_offsets[f] + 1; k + 1 < mesh.face_offsets[f + 1]; ++k)
      triangles.insert(triangles.end(), {corner_vertex[mesh.face_offsets[f]], corner_vertex[k],
                                         corner_vertex[k + 1]});
  if (!triangles.empty()) {
    tinygltf::Accessor a;
    a.bufferView = append_view(model, triangles.data(), triangles.size() * 4,
                               TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = triangles.size();
    model.accessors.push_back(a);
    prim.indices = static_cast<int>(model.accessors.size() - 1);
  } else {
    prim.mode = TINYGLTF_MODE_POINTS;
  }
  tinygltf::Mesh m;
  if (!sources.empty()) m.primitives.push_back(prim);
  model.meshes.push_back(m);
  tinygltf::Node node;
  node.mesh = sources.empty() ? -1 : 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  if (!model.buffers.empty()) model.buffers[0].uri.clear();
  // The part: glTF vertex i is mesh vertex sources[i][0], normal sources[i][1].
  GltfPart part;
  part.node = 0;
  part.mesh = 0;
  part.position = sources.empty() ? -1 : prim.attributes["POSITION"];
  part.normal = every_normal ? prim.attributes["NORMAL"] : -1;
  part.primitives = {0};
  part.count = sources.size();
  for (const auto& s : sources) {
    part.position_of.push_back(s[0]);
    part.normal_of.push_back(every_normal ? s[1] : 0);
  }
  if (!sources.empty()) parts_out.parts.push_back(part);
  return model;
}

}  // namespace

/// The glTF lossless path of mesh_io.cpp: the mesh was read from glTF with its vertices as read.
bool gltf_lossless(const warpkit::Mesh& mesh) {
  return mesh.source && mesh.source->format == MeshFormat::gltf && mesh.source->gltf &&
         mesh.face_origin.empty() && mesh.positions.size() == mesh.source->position_values &&
         mesh.normals.size() == mesh.source->normal_values;
}

std::string write_gltf_lossless(const warpkit::Mesh& mesh, bool binary) {
  return write_model(updated_model(mesh), binary);
}

std::string write_gltf_fresh(const warpkit::Mesh& mesh, bool binary) {
  GltfSource parts;
  return write_model(fresh_model(mesh, parts), binary);
}

}  // namespace mesh_io_detail

using namespace mesh_io_detail;

std::string serialize_gltf_animation(const warpkit::Mesh& rest,
                                     const std::vector<MorphFrame>& frames, bool binary) {
  if (frames.empty()) throw Error("serialize_gltf_animation: no frames");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].positions.size() != rest.positions.size() ||
        (!frames[k].normals.empty() && frames[k].normals.size() != rest.normals.size()))
      throw Error("serialize_gltf_animation: frame " + std::to_string(k) +
                  " has another size than the rest mesh");
    if (k > 0 && !(frames[k].time > frames[k - 1].time))
      throw Error("serialize_gltf_animation: frame times must increase");
    for (double v : frames[k].positions)
      if (!std::isfinite(v))
        throw Error("cannot write the animation: a deformed position of frame " +
                    std::to_string(k) + " is not finite");
  }
  GltfSource fresh;
  tinygltf::Model model;
  const std::vector<GltfPart>* parts = nullptr;
  if (gltf_lossless(rest)) {
    model = updated_model(rest);
    parts = &rest.source->gltf->parts;
  } else {
    serialize_mesh(rest, MeshFormat::gltf);  // the loss checks (LossError)
    model = fresh_model(rest, fresh);
    parts = &fresh.parts;
  }
  const std::size_t count = frames.size();
  std::vector<int> animated_nodes;
  for (const GltfPart& part : *parts) {
    // The rest values as stored (floats, local frame); each target holds frame − rest.
    const AccessorData pd = accessor_data(model, part.position, rest.source_name);
    std::vector<float> rest_normals;
    if (part.normal >= 0) {
      const AccessorData nd = accessor_data(model, part.normal, rest.source_name);
      for (std::size_t i = 0; i < part.count; ++i)
        for (std::size_t c = 0; c < 3; ++c) rest_normals.push_back(load_float(nd.at(i) + 4 * c));
    }
    std::vector<float> rest_positions;
    for (std::size_t i = 0; i < part.count; ++i)
      for (std::size_t c = 0; c < 3; ++c) rest_positions.push_back(load_float(pd.at(i) + 4 * c));
    std::vector<std::map<std::string, int>> targets;
    for (const MorphFrame& f : frames) {
      const LocalValues local =
          local_values(part, f.positions, f.normals.empty() ? rest.normals : f.normals, {});
      std::vector<float> dp(local.positions.size()), dn;
      for (std::size_t i = 0; i < dp.size(); ++i)
        dp[i] = static_cast<float>(static_cast<double>(local.positions[i]) - rest_positions[i]);
      std::map<std::string, int> target;
      target["POSITION"] = append_accessor(model, dp, TINYGLTF_TYPE_VEC3, true);
      if (part.normal >= 0) {
        dn.resize(local.normals.size());
        for (std::size_t i = 0; i < dn.size(); ++i)
          dn[i] = static_cast<float>(static_cast<double>(local.normals[i]) - rest_normals[i]);
        target["NORMAL"] = append_accessor(model, dn, TINYGLTF_TYPE_VEC3, false);
      }
      targets.push_back(std::move(target));
    }
    tinygltf::Mesh& m = model.meshes[static_cast<std::size_t>(part.mesh)];
    for (int p : part.primitives) m.primitives[static_cast<std::size_t>(p)].targets = targets;
    m.weights.assign(count, 0.0);
    if (std::find(animated_nodes.begin(), animated_nodes.end(), part.node) == animated_nodes.end())
      animated_nodes.push_back(part.node);
  }
  // Weights: frame k's target 1 at frame k's time, every other 0, LINEAR between keys.
  std::vector<float> times, weights;
  for (std::size_t k = 0; k < count; ++k) {
    times.push_back(static_cast<float>(frames[k].time));
    for (std::size_t j = 0; j < count; ++j) weights.push_back(j == k ? 1.0f : 0.0f);
  }
  for (std::size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      throw Error("cannot write the animation: frame times " + std::to_string(k - 1) + " and " +
                  std::to_string(k) + " are equal as 32-bit floats");
  if (!animated_nodes.empty()) {
    tinygltf::Animation animation;
    animation.name = "warpkit";
    tinygltf::AnimationSampler sampler;
    sampler.input = append_accessor(model, times, TINYGLTF_TYPE_SCALAR, true, 0);
    sampler.output = append_accessor(model, weights, TINYGLTF_TYPE_SCALAR, false, 0);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    for (int node : animated_nodes) {
      tinygltf::AnimationChannel channel;
      channel.sampler = 0;
      channel.target_node = node;
      channel.target_path = "weights";
      animation.channels.push_back(channel);
    }
    model.animations.push_back(animation);
  }
  return write_model(model, binary);
}

void write_gltf_animation(const warpkit::Mesh& rest, const std::vector<MorphFrame>& frames,
                          const std::string& path, const RunOptions& run) {
  const std::size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != "glb" && ext != "gltf")
    throw InputError::in_file(path, "an animation is written as .glb or .gltf");
  write_file_atomically(path, serialize_gltf_animation(rest, frames, ext == "glb"), run);
}

}  // namespace warpkit
