// `warpkit rig check` and `warpkit rig format` (docs/rig-format.md).
#include <gtest/gtest.h>

#include "support/cli.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

using test::q;
using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

const char* kRig = R"({"deformers": [{"rate": 0.5, "type": "twist", "axis": "z", "name": "spin"},
  {"type": "wires", "enabled": false, "wires": [{"radius": 0.5,
   "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
   "deformed": {"type": "polyline", "points": [[0, 0.1, 0], [1, 0.25, 0]]}},
   {"radius": 0.5, "reference": {"type": "polyline", "points": [[0, 1, 0], [1, 1, 0]]},
   "deformed": {"type": "polyline", "points": [[0, 1, 0], [1, 1.5, 0]]}}]},
  {"type": "points", "reference": [[0, 0, 0], [1, 1, 1], [2, 2, 2]], "deformed": [[0, 0, 1], [1, 1, 1], [2, 2, 2]], "radius": 1}]})";

TEST(CliRigTest, check_lists_the_stages) {
  TempDir dir;
  write_text(dir / "rig.json", kRig);
  const auto r = run_cli("rig check " + q(dir / "rig.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "deformers[0] twist \"spin\": rotates about its axis\n"
            "deformers[1] wires: points near its reference curves (2), disabled\n"
            "deformers[2] points: points near its reference points (3)\n");
  EXPECT_EQ(r.err, "");
}

TEST(CliRigTest, check_of_a_bad_rig_is_the_located_message_and_exit_1) {
  TempDir dir;
  write_text(dir / "bad.json",
             R"({"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]})");
  const auto r = run_cli("rig check " + q(dir / "bad.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            (dir / "bad.json").string() + ": deformers[0].rate: expected a number, got \"fast\"\n");
  write_text(dir / "spin.json", R"({"deformers": [{"type": "spin"}]})");
  EXPECT_EQ(run_cli("rig check " + q(dir / "spin.json")).err,
            (dir / "spin.json").string() +
                ": deformers[0].type: unknown deformer type \"spin\" (expected twist, taper, "
                "bend, shear, lattice, wires, points, surface or path)\n");
}

TEST(CliRigTest, format_writes_the_canonical_form_to_stdout_or_out) {
  TempDir dir;
  write_text(dir / "rig.json", kRig);
  const auto r = run_cli("rig format " + q(dir / "rig.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, serialize_rig(parse_rig(kRig, "rig.json")));
  const auto w = run_cli("rig format " + q(dir / "rig.json") + " " + q(dir / "out.json"));
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(w.out, "");
  EXPECT_EQ(read_text(dir / "out.json"), r.out);
  EXPECT_EQ(read_text(dir / "rig.json"), kRig);  // the input is never modified
  // Formatting the canonical form changes nothing.
  const auto again = run_cli("rig format " + q(dir / "out.json"));
  EXPECT_EQ(again.out, r.out);
}

TEST(CliRigTest, format_refuses_to_overwrite_its_input_and_writes_nothing_on_error) {
  TempDir dir;
  write_text(dir / "rig.json", kRig);
  const auto r = run_cli("rig format " + q(dir / "rig.json") + " " + q(dir / "rig.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(read_text(dir / "rig.json"), kRig);
  write_text(dir / "bad.json", R"({"deformers": [{"type": "twist"}]})");
  const auto b = run_cli("rig format " + q(dir / "bad.json") + " " + q(dir / "out.json"));
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
  EXPECT_EQ(run_cli("rig").exit_code, 2);
}

}  // namespace
}  // namespace warpkit
