// Keyframed rigs (io/animation.h): tracks read by the rig parser at a time, the located errors
// where a track may not be, frame ranges and patterns, and the bound frame loop against a fresh
// bind of each frame's static rig.
#include "warpkit/io/animation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "core/number_text.h"
#include "error_of.h"
#include "support/cli.h"
#include "warpkit/core/keys.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/primitives.h"

namespace warpkit {
namespace {

using test::error_of;

std::string rig_text(const std::string& deformers) { return "{\"deformers\": [" + deformers + "]}"; }

/// The canonical text of `rig` (serialize_rig): two rigs with the same text deform bit for bit
/// alike (rig.h), so comparing texts compares every parameter exactly.
std::string canonical(const std::string& deformers) {
  return serialize_rig(parse_rig(rig_text(deformers), "rig.json"));
}

TEST(AnimatedRigTest, rig_without_tracks_is_the_static_rig_at_every_time) {
  const std::string d = R"({"type": "twist", "axis": "z", "rate": 0.7})";
  const AnimatedRig rig = parse_animated_rig(rig_text(d), "rig.json");
  EXPECT_FALSE(rig.animated());
  for (double t : {-3.0, 0.0, 12.5}) EXPECT_EQ(serialize_rig(rig.at(t)), canonical(d)) << t;
}

TEST(AnimatedRigTest, linear_track_interpolates_and_is_constant_outside_the_keys) {
  const AnimatedRig rig = parse_animated_rig(
      rig_text(R"({"type": "twist", "axis": "z", "rate": {"keys": [[1, 0.25], [3, 1.25]]}})"),
      "rig.json");
  ASSERT_EQ(rig.tracks(), std::vector<std::string>{"deformers[0].rate"});
  EXPECT_EQ(rig.first_key_time(), 1.0);
  EXPECT_EQ(rig.last_key_time(), 3.0);
  // Closed form: 0.25 + (t − 1)/2 between the keys (exact in binary at these times).
  const std::pair<double, double> cases[] = {{0, 0.25}, {1, 0.25}, {2, 0.75}, {2.5, 1.0},
                                             {3, 1.25}, {9, 1.25}};
  for (const auto& [t, rate] : cases)
    EXPECT_EQ(serialize_rig(rig.at(t)),
              canonical(R"({"type": "twist", "axis": "z", "rate": )" + std::to_string(rate) + "}"))
        << "t = " << t;
}

TEST(AnimatedRigTest, smooth_and_step_tracks_follow_the_keys_interpolation) {
  // The same keys as a KeyTrack over time (keys.h: the same shape and interpolations).
  const std::vector<Key> keys = {{0, 0.0}, {1, 1.0}, {2, 1.5}, {4, 0.5}};
  for (const KeyInterp interp : {KeyInterp::smooth, KeyInterp::step}) {
    const AnimatedRig rig = parse_animated_rig(
        rig_text(std::string(R"({"type": "bend", "axis": "z", "toward": "x", "rate": {"keys": [[0, 0], [1, 1],
          [2, 1.5], [4, 0.5]], "interp": ")") + key_interp_name(interp) + "\"}}"),
        "rig.json");
    const KeyTrack track(keys, interp, -10, 10);
    for (double t : {0.3, 1.0, 1.7, 3.2}) {
      const std::string expected = serialize_rig(parse_rig(
          rig_text(R"({"type": "bend", "axis": "z", "toward": "x", "rate": )" + number_text(track.value(t)) + "}"),
          "rig.json"));
      EXPECT_EQ(serialize_rig(rig.at(t)), expected) << key_interp_name(interp) << " t = " << t;
    }
  }
}

TEST(AnimatedRigTest, point_tracks_and_coordinate_tracks) {
  const AnimatedRig rig = parse_animated_rig(rig_text(R"({"type": "wires", "wires": [{
      "radius": {"keys": [[0, 0.5], [2, 1.5]]},
      "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
      "deformed": {"type": "polyline", "points": [
        {"keys": [[0, [-1, 0, 0]], [2, [-1, 0, 2]]]},
        [1, {"keys": [[0, 0], [2, -4]]}, 0]]}}]})"),
                                             "rig.json");
  // In the parser's reading order.
  EXPECT_EQ(rig.tracks(), (std::vector<std::string>{"deformers[0].wires[0].deformed.points[0]",
                                                    "deformers[0].wires[0].deformed.points[1][1]",
                                                    "deformers[0].wires[0].radius"}));
  EXPECT_EQ(serialize_rig(rig.at(1)), canonical(R"({"type": "wires", "wires": [{"radius": 1,
      "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
      "deformed": {"type": "polyline", "points": [[-1, 0, 1], [1, -2, 0]]}}]})"));
}

struct TrackErrorCase {
  const char* deformer;
  const char* message;
};

TEST(AnimatedRigTest, tracks_where_none_may_be_are_located_errors) {
  const TrackErrorCase cases[] = {
      {R"({"type": "path", "axis": "z", "curve": {"type": "bspline", "degree": {"keys": [[0, 2]]},
         "points": [[0, 0, 0], [0, 0, 1], [0, 1, 2]]}})",
       "rig.json: deformers[0].curve.degree: cannot be animated (a whole number)"},
      {R"({"type": "path", "axis": "z", "curve": {"type": "bspline", "degree": 1,
         "points": [[0, 0, 0], [0, 0, 1]], "knots": [0, 0, {"keys": [[0, 1]]}, 1]}})",
       "rig.json: deformers[0].curve.knots[2]: cannot be animated (knots)"},
      {R"({"type": "path", "axis": "z", "curve": {"type": "polyline", "points": [[0, 0, 0],
         [0, 0, 1]]}, "twist_keys": [[0, 0], [{"keys": [[0, 0.5]]}, 1]]})",
       "rig.json: deformers[0].twist_keys[1][0]: cannot be animated (a key position)"},
      {R"({"type": "twist", "axis": {"keys": [[0, 1]]}, "rate": 1})",
       "rig.json: deformers[0].axis: cannot be animated (expected \"x\", \"y\" or \"z\" here; "
       "tracks are for numbers and points)"},
      {R"({"type": "twist", "axis": "z", "rate": {"keys": [[1, 0], [1, 2]]}})",
       "rig.json: deformers[0].rate.keys[1][0]: t must increase from key to key, got 1 after 1"},
      {R"({"type": "twist", "axis": "z", "rate": {"keys": [[0, 0]], "interp": "cubic"}})",
       "rig.json: deformers[0].rate.interp: unknown interp \"cubic\" (expected linear, smooth or "
       "step)"},
      {R"({"type": "twist", "axis": "z", "rate": {"keys": [[0, [1, 2, 3]]]}})",
       "rig.json: deformers[0].rate.keys[0][1]: expected a number (a track of points where one "
       "number is read)"},
      {R"({"type": "twist", "axis": "z", "rate": {"keys": [[0, 1]], "ease": 2}})",
       "rig.json: deformers[0].rate.ease: unknown field"},
      // A radius keyed through 0: the parser's own message, at the first key time.
      {R"({"type": "wires", "wires": [{"radius": {"keys": [[0, -1], [1, 1]]},
         "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
         "deformed": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]}}]})",
       "rig.json: deformers[0].wires[0].radius: must be > 0, got -1"},
  };
  for (const TrackErrorCase& c : cases)
    EXPECT_EQ(error_of([&] { parse_animated_rig(rig_text(c.deformer), "rig.json"); }), c.message)
        << c.deformer;
}

TEST(AnimatedRigTest, the_static_parser_names_a_track_it_finds) {
  EXPECT_EQ(error_of([] {
              parse_rig(rig_text(R"({"type": "twist", "axis": "z", "rate": {"keys": [[0, 1]]}})"),
                        "rig.json");
            }),
            "rig.json: deformers[0].rate: is a track (a value keyed over time): only an animated "
            "rig reads tracks (warpkit animate)");
}

TEST(AnimatedRigTest, value_out_of_range_between_keys_is_reported_at_that_time) {
  // Smooth keys stay within the key values (monotone), linear too; a key inside the range
  // that is invalid is found at load time; here the middle key makes the radius 0 at t = 1.
  const std::string d = R"({"type": "wires", "wires": [{"radius": {"keys": [[0, 1], [1, 0],
      [2, 1]], "interp": "step"},
      "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
      "deformed": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]}}]})";
  const AnimatedRig rig = parse_animated_rig(rig_text(d), "rig.json");
  EXPECT_EQ(error_of([&] { rig.at(1.5); }),
            "rig.json: deformers[0].wires[0].radius: must be > 0, got 0");
}

// The rig examples of docs/animation.md read as animated rigs (docs cannot drift).
TEST(AnimatedRigTest, docs_examples_parse) {
  const std::string data = WARPKIT_TEST_DATA;
  std::ifstream in(data.substr(0, data.rfind("/tests/data")) + "/docs/animation.md");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  int parsed = 0;
  for (std::size_t at = all.find("```json\n"); at != std::string::npos;
       at = all.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8, end = all.find("```", begin);
    EXPECT_NO_THROW(EXPECT_TRUE(parse_animated_rig(all.substr(begin, end - begin), "animation.md")
                                    .animated()));
    ++parsed;
  }
  EXPECT_EQ(parsed, 1);
}

TEST(FrameRangeTest, parses_start_end_step_and_times) {
  const FrameRange r = parse_frame_range("2:11:3", 24, "--frames");
  EXPECT_EQ(r.frames(), (std::vector<long long>{2, 5, 8, 11}));
  EXPECT_EQ(r.time(12), 0.5);
  EXPECT_EQ(parse_frame_range("-2:1", 10, "--frames").frames(),
            (std::vector<long long>{-2, -1, 0, 1}));
  EXPECT_EQ(error_of([] { parse_frame_range("5:1", 24, "--frames"); }),
            "--frames: END is before START (expected START:END[:STEP], whole numbers, e.g. 1:48 "
            "or 0:96:2), got \"5:1\"");
  EXPECT_EQ(error_of([] { parse_frame_range("1:x", 24, "--frames"); }),
            "--frames: not a whole number: \"x\" (expected START:END[:STEP], whole numbers, e.g. "
            "1:48 or 0:96:2), got \"1:x\"");
  EXPECT_EQ(error_of([] { parse_frame_range("1:4:0", 24, "--frames"); }),
            "--frames: STEP must be at least 1 (expected START:END[:STEP], whole numbers, e.g. "
            "1:48 or 0:96:2), got \"1:4:0\"");
}

TEST(FrameRangeTest, patterns_format_as_printf) {
  char expected[64];
  for (long long f : {0LL, 7LL, 12345LL, -3LL})
    for (const char* p : {"f_%04d.obj", "f_%d.obj", "f_%3d.obj", "100%%_%02d.ply"}) {
      std::snprintf(expected, sizeof expected, p, static_cast<int>(f));
      EXPECT_EQ(frame_path(p, f), expected) << p << " " << f;
    }
  EXPECT_FALSE(has_frame_pattern("out.obj"));
  EXPECT_FALSE(has_frame_pattern("100%%.obj"));
  EXPECT_EQ(error_of([] { frame_path("a_%d_%d.obj", 1); }),
            "a_%d_%d.obj: holds two frame numbers (%d); one is expected");
  EXPECT_EQ(error_of([] { frame_path("a_%s.obj", 1); }),
            "a_%s.obj: a frame pattern is %d, %4d or %04d (write %% for a percent sign)");
}

/// Bitwise equality of two meshes' positions and normals, naming the first differing value.
::testing::AssertionResult same_geometry(const Mesh& a, const Mesh& b) {
  if (a.positions.size() != b.positions.size() || a.normals.size() != b.normals.size())
    return ::testing::AssertionFailure() << "sizes differ";
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    if (std::memcmp(&a.positions[i], &b.positions[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "position value " << i << ": " << a.positions[i]
                                           << " vs " << b.positions[i];
  for (std::size_t i = 0; i < a.normals.size(); ++i)
    if (std::memcmp(&a.normals[i], &b.normals[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "normal value " << i;
  return ::testing::AssertionSuccess();
}

Mesh sphere_mesh() {
  SphereOptions o;
  o.rings = 8;
  o.segments = 12;
  return mesh_from_triangles(uv_sphere(o));
}

TEST(MeshAnimatorTest, each_frame_equals_a_fresh_bind_of_the_static_rig_and_rebinds_only_when_needed) {
  // A twist before a wire: animating the wire's deformed curve rebinds nothing; animating the
  // twist's rate changes the wire stage's input, so that stage is rebound.
  const std::string moving_wire = rig_text(R"({"type": "twist", "axis": "z", "rate": 0.3},
      {"type": "wires", "wires": [{"radius": 0.8,
        "reference": {"type": "polyline", "points": [[-1.5, 0, 0], [1.5, 0, 0]]},
        "deformed": {"type": "polyline", "points": [[-1.5, 0, 0],
          {"keys": [[0, [1.5, 0, 0]], [1, [1.5, 0, 0.6]]], "interp": "smooth"}]}}]})");
  const std::string moving_twist = rig_text(R"({"type": "twist", "axis": "z",
        "rate": {"keys": [[0, 0], [1, 0.8]]}},
      {"type": "wires", "wires": [{"radius": 0.8,
        "reference": {"type": "polyline", "points": [[-1.5, 0, 0], [1.5, 0, 0]]},
        "deformed": {"type": "polyline", "points": [[-1.5, 0, 0], [1.5, 0, 0.4]]}}]})");
  for (const auto& [text, rebinds] : {std::pair{moving_wire, false}, std::pair{moving_twist, true}}) {
    const AnimatedRig rig = parse_animated_rig(text, "rig.json");
    MeshAnimator animator(rig, sphere_mesh(), 0.0);
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
      const Rig at = animator.rig_at(t);
      const Mesh frame = animator.deform(at);
      EXPECT_EQ(!animator.binding().rebound.empty(), rebinds && t > 0) << "t = " << t;
      if (rebinds && t > 0) EXPECT_EQ(animator.binding().rebound, std::vector<std::size_t>{1});
      Mesh fresh = sphere_mesh();
      deform_mesh(fresh, parse_rig(serialize_rig(at), "static.json"));
      EXPECT_TRUE(same_geometry(frame, fresh)) << "t = " << t;
    }
  }
}

TEST(MeshAnimatorTest, write_frame_writes_a_fresh_deform_of_the_static_rig_at_frame_over_fps) {
  // What `warpkit animate` and warpkit.dask write per frame, against its definition: the rig at
  // frame / fps written out and read back, a fresh bind and deform_mesh, serialize_mesh.
  const AnimatedRig rig = parse_animated_rig(rig_text(R"({"type": "twist", "axis": "z",
        "rate": {"keys": [[0, 0], [1, 0.8]], "interp": "smooth"}},
      {"type": "wires", "wires": [{"radius": 0.8,
        "reference": {"type": "polyline", "points": [[-1.5, 0, 0], [1.5, 0, 0]]},
        "deformed": {"type": "polyline", "points": [[-1.5, 0, 0],
          {"keys": [[0, [1.5, 0, 0]], [1, [1.5, 0, 0.6]]]}]}}]})"),
                                             "rig.json");
  const test::TempDir dir;
  const std::string pattern = (dir / "frame_%03d.obj").string();
  const FrameRange range{0, 0, 1, 30};
  MeshAnimator animator(rig, sphere_mesh(), 0.0);
  for (long long frame : {0LL, 7LL, 30LL, 12LL}) {
    const std::string path = animator.write_frame(frame, range, pattern);
    EXPECT_EQ(path, frame_path(pattern, frame));
    Mesh fresh = sphere_mesh();
    deform_mesh(fresh, parse_rig(serialize_rig(rig.at(static_cast<double>(frame) / 30)), "s.json"));
    EXPECT_EQ(read_file(path), serialize_mesh(fresh, MeshFormat::obj)) << "frame " << frame;
  }
  EXPECT_NE(read_file(frame_path(pattern, 0)), read_file(frame_path(pattern, 30)));
}

TEST(MeshAnimatorTest, write_frame_refuses_a_frame_where_a_stage_is_undefined_and_writes_nothing) {
  // Taper scale 1 + k·z on the unit sphere: negative at z = −1 once k > 1, i.e. after t = 0.5.
  const AnimatedRig rig = parse_animated_rig(
      rig_text(R"({"type": "taper", "axis": "z", "rate": {"keys": [[0, 0], [1, 2]]}})"), "rig.json");
  const test::TempDir dir;
  const std::string pattern = (dir / "f_%d.obj").string();
  MeshAnimator animator(rig, sphere_mesh(), 0.0);
  const FrameRange range{0, 0, 1, 10};
  animator.write_frame(4, range, pattern);
  const std::string message = error_of([&] { animator.write_frame(8, range, pattern); });
  EXPECT_EQ(message.rfind("rig.json: deformers[0]: taper scale 1 + k*a is negative", 0), 0u)
      << message;
  EXPECT_NE(message.find("(at frame 8)"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::exists(frame_path(pattern, 4)));
  EXPECT_FALSE(std::filesystem::exists(frame_path(pattern, 8)));
}

}  // namespace
}  // namespace warpkit
