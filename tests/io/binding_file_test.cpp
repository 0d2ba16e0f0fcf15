// Binding files (io/binding_file.h, docs/binding-format.md): the bytes against an independent
// FNV-1a and the documented header layout; write → read gives the same binding bit for bit;
// deforming through a read binding is bit-identical to a fresh bind; every mismatch kind, every
// truncation and every flipped byte is an InputError with its message.
#include "warpkit/io/binding_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "error_of.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

using test::error_of;

/// FNV-1a 64 written out from its definition (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3), independent of the library's.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}
std::uint64_t le64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}
/// `file` with its header checksum recomputed over the (edited) payload: a forged file.
std::string resealed(std::string file) {
  const std::uint64_t h = fnv1a(file.substr(32));
  for (int k = 0; k < 8; ++k) file[24 + k] = static_cast<char>((h >> (8 * k)) & 0xff);
  return file;
}

/// A twist, a wires stage, a points stage and a surface stage: every bound deformer, one bound
/// after a pure map.
const char* kRig = R"({"deformers": [
  {"type": "twist", "axis": "x", "rate": 0.3, "name": "turn"},
  {"type": "wires", "name": "pull", "wires": [{"radius": 0.6,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [0, 0.1, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0], [0, 0.4, 0.2], [1, 0, 0.5]]}}]},
  {"type": "points", "reference": [[0, 0, 0], [0.5, 0.5, 0]], "deformed": [[0, 0, 0.3],
    [0.5, 0.7, 0]], "radius": [0.5, 0.4]},
  {"type": "surface",
   "reference": {"type": "bspline_surface", "size": [2, 2], "degree": [1, 1],
                 "points": [[-1,-1,0],[-1,1,0],[1,-1,0],[1,1,0]]},
   "deformed":  {"type": "bspline_surface", "size": [2, 2], "degree": [1, 1],
                 "points": [[-1,-1,0],[-1,1,0.5],[1,-1,0],[1,1,0.5]]},
   "radius": 0.4}]})";

/// An n × n grid over [-1, 1]² at z = 0.1.
PointMatrix grid(int n) {
  PointMatrix p(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      p.row(i * n + j) << -1 + 2.0 * i / (n - 1), -1 + 2.0 * j / (n - 1), 0.1;
  return p;
}
ConstPointsView view(const PointMatrix& p) { return ConstPointsView(p.data(), p.rows(), 3); }

bool same_bits(const PointMatrix& a, const PointMatrix& b) {
  if (a.rows() != b.rows()) return false;
  // An empty matrix (a stage that binds nothing) has no data pointer: memcmp's arguments must
  // not be null even for 0 bytes.
  return a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

struct Fixture {
  Rig rig = parse_rig(kRig, "rig.json");
  PointMatrix points = grid(9);
  RigBinding binding = bind(rig, view(points));
  std::string file = serialize_binding(rig, binding);
};

TEST(BindingFileTest, points_hash_is_fnv1a_of_the_little_endian_doubles) {
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cull);  // the published FNV-1a 64 test vector
  PointMatrix p(2, 3);
  p << 1, 2, 3, -0.5, 1e-300, 7;
  std::string bytes;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 3; ++c) {
      const double v = p(i, c);
      std::uint64_t bits;
      std::memcpy(&bits, &v, 8);
      for (int k = 0; k < 8; ++k) bytes.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
    }
  EXPECT_EQ(points_hash(view(p)), fnv1a(bytes));
}

TEST(BindingFileTest, header_is_magic_version_flags_size_checksum) {
  const Fixture f;
  ASSERT_GT(f.file.size(), 32u);
  EXPECT_EQ(f.file.substr(0, 8), std::string("WKBIND\r\n"));
  EXPECT_EQ(le64(f.file, 8), 1u);  // version 1, flags 0
  EXPECT_EQ(le64(f.file, 16), f.file.size() - 32);
  EXPECT_EQ(le64(f.file, 24), fnv1a(f.file.substr(32)));
  EXPECT_EQ(le64(f.file, 32), 81u);  // point count
  EXPECT_EQ(le64(f.file, 40), points_hash(view(f.points)));
}

TEST(BindingFileTest, write_then_read_gives_the_same_binding_bit_for_bit) {
  const Fixture f;
  const StoredBinding s = parse_binding(f.file, "b.wkb");
  EXPECT_EQ(s.source_name, "b.wkb");
  EXPECT_TRUE(same_bits(s.binding.rest, f.binding.rest));
  ASSERT_EQ(s.binding.stages.size(), 4u);
  ASSERT_EQ(s.stages.size(), 4u);
  const char* types[] = {"twist", "wires", "points", "surface"};
  const char* names[] = {"turn", "pull", "", ""};
  std::size_t bound = 0;
  for (std::size_t st = 0; st < 4; ++st) {
    EXPECT_EQ(s.stages[st].type, types[st]);
    EXPECT_EQ(s.stages[st].name, names[st]);
    const Binding& a = f.binding.stages[st];
    const Binding& b = s.binding.stages[st];
    EXPECT_EQ(s.stages[st].bound, !a.offsets.empty()) << "stage " << st;
    EXPECT_EQ(b.fingerprint, a.fingerprint) << "stage " << st;
    EXPECT_TRUE(same_bits(b.rest, a.rest)) << "stage " << st;
    EXPECT_EQ(b.offsets, a.offsets) << "stage " << st;
    ASSERT_EQ(b.influences.size(), a.influences.size()) << "stage " << st;
    bound += s.stages[st].bound;
    for (std::size_t k = 0; k < a.influences.size(); ++k) {
      const Influence &x = a.influences[k], &y = b.influences[k];
      const double xs[] = {x.u, x.v, x.falloff, x.corner, x.arc};
      const double ys[] = {y.u, y.v, y.falloff, y.corner, y.arc};
      EXPECT_TRUE(x.point == y.point && x.source == y.source && x.span == y.span &&
                  x.held == y.held && std::memcmp(xs, ys, sizeof xs) == 0 &&
                  std::memcmp(x.closest.data(), y.closest.data(), 24) == 0 &&
                  std::memcmp(x.direction.data(), y.direction.data(), 24) == 0 &&
                  std::memcmp(x.falloff_gradient.data(), y.falloff_gradient.data(), 24) == 0 &&
                  std::memcmp(x.normal.data(), y.normal.data(), 24) == 0)
          << "stage " << st << " influence " << k;
    }
  }
  EXPECT_EQ(bound, 3u);
  // Written again, the same bytes.
  EXPECT_EQ(serialize_binding(f.rig, s.binding), f.file);
}

TEST(BindingFileTest, deforming_through_a_read_binding_is_bit_identical_to_a_fresh_bind) {
  Fixture f;
  const std::size_t n = f.binding.point_count();
  PointMatrix fresh(n, 3), reused(n, 3);
  std::vector<Mat3> jf(n), jr(n);
  deform(f.rig, f.binding, PointsView(fresh.data(), fresh.rows(), 3), jf.data());
  RigBinding b = reuse_binding(parse_binding(f.file, "b.wkb"), f.rig, view(f.points));
  EXPECT_EQ(b.reuse_only, "b.wkb");
  deform(f.rig, b, PointsView(reused.data(), reused.rows(), 3), jr.data());
  EXPECT_TRUE(b.rebound.empty());
  EXPECT_TRUE(same_bits(fresh, reused));
  EXPECT_FALSE(same_bits(fresh, f.points));  // the rig moves the grid
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_EQ(std::memcmp(jf[i].data(), jr[i].data(), sizeof(Mat3)), 0) << "point " << i;
}

TEST(BindingFileTest, every_truncation_is_an_error) {
  const Rig rig = parse_rig(kRig, "rig.json");
  const PointMatrix p = grid(2);
  const std::string file = serialize_binding(rig, bind(rig, view(p)));
  for (std::size_t len = 0; len < file.size(); ++len) {
    const std::string e = error_of([&] { parse_binding(file.substr(0, len), "b.wkb"); });
    EXPECT_EQ(e.rfind("b.wkb: ", 0), 0u) << "length " << len << ": " << e;
  }
  EXPECT_EQ(error_of([&] { parse_binding("", "b.wkb"); }), "b.wkb: empty file");
  EXPECT_EQ(error_of([&] { parse_binding(file.substr(0, 20), "b.wkb"); }),
            "b.wkb: byte 20: truncated header: 32 bytes needed, the file has 20");
  EXPECT_EQ(error_of([&] { parse_binding(file.substr(0, 100), "b.wkb"); }),
            "b.wkb: byte 100: truncated: the header announces " + std::to_string(file.size() - 32) +
                " payload bytes, the file has 68");
}

TEST(BindingFileTest, a_flipped_byte_anywhere_is_an_error) {
  const Rig rig = parse_rig(kRig, "rig.json");
  const PointMatrix p = grid(2);
  const std::string file = serialize_binding(rig, bind(rig, view(p)));
  for (std::size_t i = 0; i < file.size(); ++i) {
    std::string bad = file;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    const std::string e = error_of([&] { parse_binding(bad, "b.wkb"); });
    if (i >= 32 || (i >= 24 && i < 32))  // payload or the checksum itself
      EXPECT_EQ(e,
                "b.wkb: byte 24: checksum mismatch: the file is corrupt (changed after "
                "`warpkit bind` wrote it)")
          << "byte " << i;
    else
      EXPECT_EQ(e.rfind("b.wkb: byte ", 0), 0u) << "byte " << i << ": " << e;
  }
}

TEST(BindingFileTest, header_errors) {
  const Fixture f;
  std::string bad = f.file;
  bad[0] = 'X';
  EXPECT_EQ(error_of([&] { parse_binding(bad, "b.wkb"); }),
            "b.wkb: byte 0: not a warpkit binding file (wrong magic; written by `warpkit bind`)");
  EXPECT_EQ(error_of([&] { parse_binding("v 0 0 0\n", "b.wkb"); }),
            "b.wkb: byte 0: not a warpkit binding file (wrong magic; written by `warpkit bind`)");
  bad = f.file;
  bad[8] = 2;
  EXPECT_EQ(error_of([&] { parse_binding(bad, "b.wkb"); }),
            "b.wkb: byte 8: format version 2 is not supported (this warpkit reads version 1)");
  bad = f.file;
  bad[12] = 1;
  EXPECT_EQ(error_of([&] { parse_binding(bad, "b.wkb"); }),
            "b.wkb: byte 12: unknown flags 1 (version 1 defines none)");
  EXPECT_EQ(error_of([&] { parse_binding(f.file + "x", "b.wkb"); }),
            "b.wkb: byte " + std::to_string(f.file.size()) +
                ": 1 bytes after the payload the header announces");
}

TEST(BindingFileTest, a_forged_file_with_a_valid_checksum_is_still_checked) {
  const Fixture f;
  // The positions hash (payload byte 8) no longer covers the positions.
  std::string bad = f.file;
  bad[40] ^= 1;
  EXPECT_EQ(error_of([&] { parse_binding(resealed(bad), "b.wkb"); }),
            "b.wkb: byte 40: corrupt binding: the positions hash does not match the positions");
  // A huge point count cannot allocate: it must fit in the bytes left.
  bad = f.file;
  bad[39] = 0x7f;
  EXPECT_EQ(error_of([&] {
              parse_binding(resealed(bad), "b.wkb");
            }).rfind("b.wkb: byte 40: corrupt binding: ", 0),
            0u);
  // An influence naming a wire the stage does not have.
  const StoredBinding s = parse_binding(f.file, "b.wkb");
  RigBinding forged = s.binding;
  forged.stages[1].influences.at(0).source = 5;
  const StoredBinding read = parse_binding(serialize_binding(f.rig, forged), "b.wkb");
  EXPECT_EQ(error_of([&] { reuse_binding(read, f.rig, view(f.points)); }),
            "b.wkb: deformers[1]: the wires stage \"pull\": influence 0 names wire 5: the binding "
            "does not fit the stage's reference set");
}

/// reuse_binding's (or deform's) message for `rig` and `points` against the fixture's file.
std::string mismatch(const Fixture& f, const std::string& rig_text, const PointMatrix& points) {
  const Rig rig = parse_rig(rig_text, "rig.json");
  return error_of([&] {
    RigBinding b = reuse_binding(parse_binding(f.file, "b.wkb"), rig, view(points));
    PointMatrix out(points.rows(), 3);
    deform(rig, b, PointsView(out.data(), out.rows(), 3));
  });
}
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(BindingFileTest, every_mismatch_names_what_differs) {
  const Fixture f;
  EXPECT_EQ(mismatch(f, kRig, f.points), "no error");
  EXPECT_EQ(mismatch(f, kRig, grid(8)),
            "b.wkb: the binding was made for a mesh of 81 points, this one has 64 (another mesh)");
  PointMatrix moved = f.points;
  moved(40, 2) += 1e-9;
  EXPECT_EQ(mismatch(f, kRig, moved),
            "b.wkb: input positions hash differs: the binding was made for another mesh (or other "
            "vertex positions or order); bind again (warpkit bind)");
  const std::string fingerprint =
      ": bind fingerprint differs: its bind-time parameters (reference set, radius, falloff, "
      "mode, ...) are not the ones it was bound with; bind again (warpkit bind)";
  // Another reference set, an edited bind-time field.
  EXPECT_EQ(mismatch(f, edited(kRig, "[0, 0.1, 0]", "[0, 0.2, 0]"), f.points),
            "b.wkb: deformers[1]: the wires stage \"pull\"" + fingerprint);
  EXPECT_EQ(
      mismatch(f, edited(kRig, "\"radius\": [0.5, 0.4]", "\"radius\": [0.5, 0.45]"), f.points),
      "b.wkb: deformers[2]: the points stage" + fingerprint);
  // W is not bind-time: moving the last bound stage's W reuses the binding; moving an earlier
  // one's moves the input of the bound stages after it.
  EXPECT_EQ(mismatch(f, edited(kRig, "[-1,1,0.5]", "[-1,1,0.7]"), f.points), "no error");
  EXPECT_EQ(mismatch(f, edited(kRig, "[1, 0, 0.5]", "[1, 0.3, 0.9]"), f.points),
            "b.wkb: deformers[2]: the points stage: input points hash differs: its input (the "
            "output of the stages before it) is not the one it was bound on; bind again (warpkit "
            "bind)");
  // Another input of a bound stage: the twist before the wires turns further.
  EXPECT_EQ(mismatch(f, edited(kRig, "\"rate\": 0.3", "\"rate\": 0.31"), f.points),
            "b.wkb: deformers[1]: the wires stage \"pull\": input points hash differs: its input "
            "(the output of the stages before it) is not the one it was bound on; bind again "
            "(warpkit bind)");
  // Another stage order, another stage count, a renamed or disabled stage.
  Rig swapped = parse_rig(kRig, "rig.json");
  const Rig original = swapped;
  swapped.set_warp(2, original.stage(3).warp);
  swapped.set_warp(3, original.stage(2).warp);
  EXPECT_EQ(
      error_of([&] { reuse_binding(parse_binding(f.file, "b.wkb"), swapped, view(f.points)); }),
      "b.wkb: deformers[2]: the binding was made with the points stage here, the rig has "
      "the surface stage (another rig or another stage order)");
  EXPECT_EQ(
      mismatch(f, R"({"deformers": [{"type": "twist", "axis": "x", "rate": 0.3}]})", f.points),
      "b.wkb: the binding was made for a rig of 4 stages, this rig has 1");
  EXPECT_EQ(mismatch(f, edited(kRig, "\"name\": \"pull\"", "\"name\": \"tug\""), f.points),
            "b.wkb: deformers[1]: the binding was made with the wires stage \"pull\" here, the rig "
            "has the wires stage \"tug\" (another stage order?)");
  EXPECT_EQ(
      mismatch(f, edited(kRig, "\"name\": \"pull\"", "\"name\": \"pull\", \"enabled\": false"),
               f.points),
      "b.wkb: deformers[1]: the wires stage \"pull\": the binding file holds a binding for "
      "it, but the rig does not bind it (disabled)");
}

TEST(BindingFileTest, frames_must_keep_bind_time_parameters_and_stage_inputs) {
  const Rig rig = parse_rig(kRig, "rig.json");
  const PointMatrix p = grid(5);
  const StoredBinding stored = parse_binding(serialize_binding(rig, bind(rig, view(p))), "b.wkb");
  const std::vector<double> times = {0, 0.5, 1};
  const std::vector<long long> frames = {0, 12, 24};
  auto frames_error = [&](const std::string& text) {
    return error_of(
        [&] { check_binding_frames(stored, parse_animated_rig(text, "rig.json"), times, frames); });
  };
  // W animated, R fixed: the normal case reuses the binding at every frame (the last bound
  // stage's W: an earlier one's would move the later stages' inputs).
  EXPECT_EQ(frames_error(
                edited(kRig, "[-1,1,0.5]", R"({"keys": [[0, [-1, 1, 0.5]], [1, [-1, 1, 0.9]]]})")),
            "no error");
  EXPECT_EQ(
      frames_error(edited(kRig, "[1, 0, 0.5]", R"({"keys": [[0, [1, 0, 0.5]], [1, [1, 0, 1]]]})")),
      "b.wkb: deformers[2]: the points stage: its input changes: deformers[1] before it is "
      "animated (at frame 12); a stored binding serves only frames whose bound stages keep "
      "their input and bind-time parameters (animate without --binding rebinds it)");
  // A radius animated: bind-time, refused at the first frame where it differs.
  EXPECT_EQ(
      frames_error(edited(kRig, "\"radius\": 0.4", R"("radius": {"keys": [[0, 0.4], [1, 0.5]]})")),
      "b.wkb: deformers[3]: the surface stage: bind fingerprint differs: its bind-time "
      "parameters (reference set, radius, falloff, mode, ...) are not the ones it was bound "
      "with; bind again (warpkit bind) (at frame 12)");
  // The twist before the bound stages animated: their inputs change.
  EXPECT_EQ(
      frames_error(edited(kRig, "\"rate\": 0.3", R"("rate": {"keys": [[0, 0.3], [1, 0.5]]})")),
      "b.wkb: deformers[1]: the wires stage \"pull\": its input changes: deformers[0] before "
      "it is animated (at frame 12); a stored binding serves only frames whose bound stages "
      "keep their input and bind-time parameters (animate without --binding rebinds it)");
}

}  // namespace
}  // namespace warpkit
