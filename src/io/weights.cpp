#include "warpkit/io/weights.h"

#include <filesystem>

#include "core/number_text.h"
#include "io/mesh_source.h"
#include "io/ply_codec.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {

namespace {

using namespace mesh_io_detail;

std::string weight_path(std::size_t stage, const StageWeight& w) {
  return "deformers[" + std::to_string(stage) + "].weight." +
         (w.source == WeightSource::file ? "file" : "vertex_property");
}

const char* format_title(MeshFormat f) {
  switch (f) {
    case MeshFormat::obj:
      return "an OBJ";
    case MeshFormat::ply:
      return "a PLY";
    case MeshFormat::stl:
      return "an STL";
    case MeshFormat::off:
      return "an OFF";
    case MeshFormat::gltf:
      return "a glTF";
  }
  return "a";
}

}  // namespace

std::vector<double> vertex_property(const Mesh& mesh, const std::string& name) {
  const std::string file = mesh.source_name.empty() ? "<mesh>" : mesh.source_name;
  if (mesh.format != MeshFormat::ply)
    throw InputError::in_file(file, std::string("is ") + format_title(mesh.format) +
                                        " file, which cannot hold vertex properties (only PLY "
                                        "can; or give the weights as {\"file\": …})");
  if (!mesh.source) throw InputError::in_file(file, "has no PLY file behind it to read \"" + name + "\" from");
  const MeshSource& s = *mesh.source;
  const PlyElement& vertex = s.elements[s.vertex_element];
  std::size_t index = vertex.properties.size();
  std::string names;
  for (std::size_t p = 0; p < vertex.properties.size(); ++p) {
    if (vertex.properties[p].name == name) index = p;
    names += (p ? ", " : "") + vertex.properties[p].name;
  }
  if (index == vertex.properties.size())
    throw InputError::in_file(file, "has no vertex property \"" + name + "\" (it has " + names + ")");
  const PlyProperty& prop = vertex.properties[index];
  if (prop.is_list)
    throw InputError::in_file(file, "vertex property \"" + name + "\" is a list, not one number per vertex");
  std::vector<double> values;
  values.reserve(vertex.count);
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  const auto* base = reinterpret_cast<const unsigned char*>(s.bytes.data());
  std::size_t at = next_record(s, data_begin(s));
  for (std::size_t k = 0; k <= s.vertex_element; ++k) {
    const PlyElement& el = s.elements[k];
    for (std::uint64_t i = 0; i < el.count; ++i) {
      const std::size_t end = walk_record(s, el, at, k == s.vertex_element ? &spans : nullptr);
      if (k == s.vertex_element) {
        const auto [b, e] = spans[index];
        double v = 0;
        if (s.binary)
          v = load_value(base + b, prop.type, s.big_endian);
        else
          parse_number(std::string_view(s.bytes.data() + b, e - b), v);  // checked by the reader
        values.push_back(v);
      }
      at = next_record(s, end);
    }
  }
  return values;
}

std::vector<double> parse_weights(std::string_view text, const std::string& source_name) {
  std::vector<double> values;
  LineReader reader(text);
  Line line;
  while (reader.next(line)) {
    const char* p = skip_space(line.begin, line.end);
    while (p < line.end) {
      const char* e = token_end(p, line.end);
      const std::string_view token(p, static_cast<std::size_t>(e - p));
      double v = 0;
      if (!parse_number(token, v))
        throw InputError::at_line(source_name, line.number, "expected a weight, got " + quoted(token));
      if (!(v >= 0 && v <= 1))
        throw InputError::at_line(source_name, line.number,
                                  "weight must be in [0, 1], got " + std::string(token));
      values.push_back(v);
      p = skip_space(e, line.end);
    }
  }
  return values;
}

VertexWeights read_vertex_weights(const Rig& rig, const Mesh& mesh, const std::string& rig_file) {
  VertexWeights weights;
  weights.stages.resize(rig.size());
  const std::size_t n = mesh.vertex_count();
  const std::string mesh_name = mesh.source_name.empty() ? "the mesh" : mesh.source_name;
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    if (!stage.enabled || !stage.weight || !stage.weight->per_vertex()) continue;
    const StageWeight& w = *stage.weight;
    const std::string path = weight_path(s, w);
    std::vector<double> values;
    if (w.source == WeightSource::vertex_property) {
      try {
        values = vertex_property(mesh, w.name);
      } catch (const InputError& e) {
        throw InputError::at_path(rig_file, path, e.what());
      }
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!(values[i] >= 0 && values[i] <= 1))
          throw InputError::at_path(rig_file, path,
                                    "vertex " + std::to_string(i) + " of " + mesh_name + " has " +
                                        w.name + " = " + number_text(values[i]) +
                                        ", outside [0, 1]");
    } else {
      const std::string file = w.file_path();
      std::string text;
      try {
        text = read_file(file);
      } catch (const InputError& e) {
        throw InputError::at_path(rig_file, path, e.what());
      }
      values = parse_weights(text, file);
    }
    if (values.size() != n)
      throw InputError::at_path(rig_file, path,
                                (w.source == WeightSource::file ? w.file_path() : w.name) +
                                    " holds " + std::to_string(values.size()) + " weights but " +
                                    mesh_name + " has " + std::to_string(n) + " vertices");
    weights.stages[s] = std::move(values);
  }
  return weights;
}

void refuse_vertex_weights(const Rig& rig, const std::string& rig_file, const std::string& what) {
  if (const std::optional<std::size_t> s = rig.first_per_vertex_stage())
    throw InputError::at_path(rig_file, "deformers[" + std::to_string(*s) + "].weight",
                              "per-vertex weights exist only when deforming a mesh; " + what +
                                  " has no vertices to carry them (use a mask)");
}

void relocate_weight_files(Rig& rig, const std::string& rig_path) {
  namespace fs = std::filesystem;
  const fs::path target = fs::path(rig_path).parent_path();
  for (std::size_t s = 0; s < rig.size(); ++s) {
    const Stage& stage = rig.stage(s);
    if (!stage.weight || stage.weight->source != WeightSource::file) continue;
    StageWeight w = *stage.weight;
    if (fs::path(w.name).is_absolute()) continue;
    const fs::path from = fs::absolute(w.file_path()).lexically_normal();
    const fs::path to = fs::absolute(target.empty() ? fs::path(".") : target).lexically_normal();
    w.name = from.lexically_relative(to).generic_string();
    w.directory = target.string();
    rig.set_weight(s, std::move(w));
  }
}

}  // namespace warpkit
