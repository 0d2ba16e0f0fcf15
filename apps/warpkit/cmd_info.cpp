// `warpkit info IN`: counts of vertices, faces and attributes, and the bounding box.
#include <iostream>

#include "commands.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit::cli {

void add_info_command(CLI::App& app, const GlobalOptions& global) {
  auto input = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("info", "Counts of vertices, faces, attributes and the bounding box");
  cmd->add_option("IN", *input, "Mesh file: .obj .ply .stl .off")->required();
  cmd->callback([input, &global]() {
    const Mesh mesh = read_mesh(*input);
    warn_if_empty(mesh, global);
    std::cout << describe(mesh_info(mesh));
  });
}

}  // namespace warpkit::cli
