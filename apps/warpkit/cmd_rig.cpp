// `warpkit rig check RIG` and `warpkit rig format RIG [OUT]` (docs/rig-format.md): validate a rig
// and list its stages; write it in canonical form.
#include <iostream>

#include "commands.h"
#include "core/number_text.h"
#include "core/printable_text.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/deformer_registry.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/weights.h"

namespace warpkit::cli {

namespace {

struct RigArgs {
  std::string rig, output;
};

/// `weighted by mask sphere`, `weighted by vertex property "w"`, `weighted 0.5`.
std::string weight_text(const StageWeight& w) {
  switch (w.source) {
    case WeightSource::constant:
      return "weighted " + number_text(w.value);
    case WeightSource::vertex_property:
      return "weighted by vertex property \"" + printable_text(w.name) + "\"";
    case WeightSource::file:
      return "weighted by file \"" + printable_text(w.name) + "\"";
    case WeightSource::mask:
      return "weighted by mask " + w.mask->type();
  }
  return "weighted";
}

/// `deformers[1] wires "brow": points near its reference curves (2)`, `, disabled` if muted.
std::string stage_line(const Rig& rig, std::size_t i) {
  const Stage& s = rig.stage(i);
  const std::string type = s.warp->type();
  std::string line = "deformers[" + std::to_string(i) + "] " + type;
  if (!s.name.empty()) line += " \"" + printable_text(s.name) + "\"";
  const DeformerTypeInfo* info = find_deformer_type(type);
  line += ": " + (info ? info->acts_on : std::string("?"));
  DeformerControls c;
  add_controls(*s.warp, c);
  const std::size_t handles = c.curves.size() + c.surfaces.size();
  std::size_t points = 0;
  for (const DeformerControls::PointSet& p : c.points) points += p.reference.size();
  if (handles + points > 0) line += " (" + std::to_string(handles + points) + ")";
  if (s.weight) line += ", " + weight_text(*s.weight);
  if (!s.enabled) line += ", disabled";
  return line;
}

}  // namespace

void add_rig_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* rig = app.add_subcommand("rig", "Check or format a rig file (docs/rig-format.md)");
  rig->require_subcommand(1);

  auto check_args = std::make_shared<RigArgs>();
  CLI::App* check =
      rig->add_subcommand("check", "Validate a rig and print one line per stage (exit 1 if bad)");
  check->add_option("RIG", check_args->rig, "Rig file (JSON)")->required();
  check->callback([check_args]() {
    const Rig r = read_rig(check_args->rig);
    for (std::size_t i = 0; i < r.size(); ++i) std::cout << stage_line(r, i) << "\n";
  });

  auto format_args = std::make_shared<RigArgs>();
  CLI::App* format = rig->add_subcommand(
      "format", "Write a rig in canonical form, to OUT (atomically) or to stdout");
  format->add_option("RIG", format_args->rig, "Rig file (JSON)")->required();
  format->add_option("OUT", format_args->output, "Output file (default: stdout)");
  format->callback([format_args]() {
    Rig r = read_rig(format_args->rig);
    // Weight files resolve from the rig file's directory: from OUT's once written there.
    if (!format_args->output.empty()) relocate_weight_files(r, format_args->output);
    const std::string text = serialize_rig(r);
    if (format_args->output.empty()) {
      std::cout << text;
      return;
    }
    refuse_to_overwrite_inputs(format_args->output, {format_args->rig});
    write_file_atomically(format_args->output, text);
  });
}

}  // namespace warpkit::cli
