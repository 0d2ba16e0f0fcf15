#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"warpkit: space warps for meshes, parametric and implicit surfaces"};
  app.set_version_flag("--version", std::string("warpkit ") + WARPKIT_VERSION);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
