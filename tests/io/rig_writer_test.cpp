// serialize_rig, set_parameter and the `name` / `enabled` stage fields (issue 9 §3, §4).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "error_of.h"
#include "support/rig_checks.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

using test::error_of;
using test::expect_round_trip;

std::string source_root() {
  const std::string data = WARPKIT_TEST_DATA;  // <root>/tests/data
  return data.substr(0, data.rfind("/tests/data"));
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The canonical form, spelled out: documented key order, defaults omitted, scalar arrays on one
// line, shortest numbers, a final newline (docs/rig-format.md "Canonical form").
TEST(RigWriterTest, canonical_form_of_a_small_rig) {
  const Rig rig = parse_rig(R"({"deformers": [
    {"rate": 0.8, "origin": [0, 0, 0], "axis": "z", "type": "twist", "name": "spin",
     "range": [-1, 1.5]},
    {"type": "wires", "enabled": false, "blend": "biased", "wires": [{"radius": 0.5,
     "scale": 1, "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
     "deformed": {"type": "polyline", "points": [[0, 0.1, 0], [1, 0.25, 0]]},
     "falloff": "wyvill"}]}]})",
                            "rig.json");
  EXPECT_EQ(serialize_rig(rig), R"({
  "deformers": [
    {
      "type": "twist",
      "name": "spin",
      "axis": "z",
      "rate": 0.8,
      "range": [-1, 1.5]
    },
    {
      "type": "wires",
      "enabled": false,
      "wires": [
        {
          "reference": {
            "type": "polyline",
            "points": [
              [0, 0, 0],
              [1, 0, 0]
            ]
          },
          "deformed": {
            "type": "polyline",
            "points": [
              [0, 0.1, 0],
              [1, 0.25, 0]
            ]
          },
          "radius": 0.5,
          "falloff": "wyvill"
        }
      ]
    }
  ]
}
)");
}

// Every rig in docs/rig-format.md and examples/ survives the round trip bit for bit.
TEST(RigWriterTest, docs_and_examples_round_trip) {
  const std::string all = read_all(source_root() + "/docs/rig-format.md");
  ASSERT_FALSE(all.empty());
  int checked = 0;
  for (std::size_t at = all.find("```json\n"); at != std::string::npos;
       at = all.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8, end = all.find("```", begin);
    const std::string block = all.substr(begin, end - begin);
    std::string text;
    if (block.rfind("{\"type\": ", 0) == 0)
      text = "{\"deformers\": [" + block + "]}";
    else if (block.find("\"deformers\"") != std::string::npos)
      text = block;
    else
      continue;
    expect_round_trip(parse_rig(text, "rig-format.md"),
                      "rig-format.md block at " + std::to_string(at));
    ++checked;
  }
  EXPECT_GE(checked, 8);
  int examples = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(source_root() + "/examples")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = read_all(e.path().string());
    if (text.find("\"deformers\"") == std::string::npos) continue;
    expect_round_trip(parse_rig(text, e.path().string()), e.path().string());
    ++examples;
  }
  EXPECT_GE(examples, 3);
}

// ---- randomly generated valid rigs ------------------------------------------------------------

class RandomRigs {
 public:
  explicit RandomRigs(unsigned seed) : rng_(seed) {}

  std::string rig() {
    std::string s = "{\"deformers\": [";
    const int stages = 1 + pick(3);
    for (int i = 0; i < stages; ++i) s += (i ? ", " : "") + weighted(stage());
    return s + "]}";
  }

 private:
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  bool coin() { return pick(2) == 1; }
  std::string num(double lo, double hi) {
    std::ostringstream o;
    o.precision(17);
    o << real(lo, hi);
    return o.str();
  }
  std::string point() { return "[" + num(-1, 1) + ", " + num(-1, 1) + ", " + num(-1, 1) + "]"; }
  std::string points(int n) {
    std::string s = "[";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + point();
    return s + "]";
  }
  std::string axis() { return std::string("\"") + "xyz"[pick(3)] + "\""; }

  /// A reference and a deformed curve of one random structure.
  std::pair<std::string, std::string> curves() {
    const int kind = pick(3);
    if (kind == 0) {
      const int n = 3 + pick(3);
      const std::string closed = coin() ? ", \"closed\": true" : "";
      return {"{\"type\": \"polyline\", \"points\": " + points(n) + closed + "}",
              "{\"type\": \"polyline\", \"points\": " + points(n) + closed + "}"};
    }
    if (kind == 1) {
      const int n = 2 + pick(4);
      std::string w;
      if (coin()) {
        w = ", \"weights\": [";
        for (int i = 0; i < n; ++i) w += (i ? ", " : "") + num(0.5, 2);
        w += "]";
      }
      return {"{\"type\": \"bezier\", \"points\": " + points(n) + w + "}",
              "{\"type\": \"bezier\", \"points\": " + points(n) + w + "}"};
    }
    const int degree = 1 + pick(3), n = degree + 1 + pick(4);
    std::string extra = degree != 3 || coin() ? ", \"degree\": " + std::to_string(degree) : "";
    if (coin()) {
      extra += ", \"closed\": true";
    } else if (coin()) {  // explicit clamped knots with a random interior
      std::vector<double> k(static_cast<std::size_t>(n + degree + 1));
      for (int i = 0; i <= degree; ++i) k[static_cast<std::size_t>(i)] = 0;
      for (int i = n; i < n + degree + 1; ++i) k[static_cast<std::size_t>(i)] = 2;
      double at = 0;
      for (int i = degree + 1; i < n; ++i)
        k[static_cast<std::size_t>(i)] = at += real(0.1, 2.0 / n);
      extra += ", \"knots\": [";
      for (std::size_t i = 0; i < k.size(); ++i) {
        std::ostringstream o;
        o.precision(17);
        o << k[i];
        extra += (i ? ", " : "") + o.str();
      }
      extra += "]";
    }
    return {"{\"type\": \"bspline\", \"points\": " + points(n) + extra + "}",
            "{\"type\": \"bspline\", \"points\": " + points(n) + extra + "}"};
  }

  std::string local_options() {
    std::string s;
    if (coin()) s += ", \"scale\": " + num(0.2, 2);
    if (coin()) s += ", \"rotation\": " + num(0, 1);
    if (coin()) s += std::string(", \"falloff\": \"") + (coin() ? "smoothstep" : "wyvill") + "\"";
    return s;
  }

  /// Issue 10 §1's optional wire fields (twist, frame, radius and scale keys), each sometimes;
  /// scale keys only where `options` gave no scale.
  std::string wire_keys(const std::string& options) {
    const char* interps[] = {"linear", "smooth", "step"};
    std::string s;
    if (coin())
      s += ", \"twist_keys\": [[0, " + num(-3, 3) + "], [" + num(0.2, 0.8) + ", " + num(-7, 7) +
           "]]";
    if (pick(3) == 0) {
      s += ", \"frame\": \"rmf\"";
      if (coin()) s += ", \"up\": " + point();
      if (coin()) s += ", \"deformed_up\": " + point();
    }
    if (coin())
      s += std::string(", \"radius_keys\": {\"keys\": [[0, ") + num(0.5, 2) + "], [1, " +
           num(0.5, 2) + "]], \"interp\": \"" + interps[pick(3)] + "\"}";
    if (options.find("scale") == std::string::npos && coin())
      s += ", \"scale_keys\": [[" + num(0, 0.5) + ", " + num(0.2, 2) + "], [1, " + num(0.2, 2) +
           "]]";
    return s;
  }

  std::string stage() {
    std::string head = "{";
    if (coin()) head += "\"name\": \"s" + std::to_string(serial_++) + "\", ";
    if (pick(4) == 0) head += "\"enabled\": false, ";
    switch (pick(8)) {
      case 0:
      case 1: {
        const char* types[] = {"twist", "taper", "bend", "shear"};
        const std::string type = types[pick(4)];
        std::string s =
            head + "\"type\": \"" + type + "\", \"axis\": \"z\", \"rate\": " + num(-0.5, 0.5);
        if (type == "bend") s += ", \"toward\": \"x\"";
        if (type == "shear") s += ", \"direction\": \"y\"";
        if (coin()) s += ", \"origin\": " + point();
        if (coin()) s += ", \"range\": [" + num(-2, -0.1) + ", " + num(0.1, 2) + "]";
        return s + "}";
      }
      case 2:
      case 3: {
        std::string s = head + "\"type\": \"wires\", \"wires\": [";
        const int n = 1 + pick(2);
        for (int i = 0; i < n; ++i) {
          const auto [r, w] = curves();
          const std::string options = local_options();
          s += (i ? ", " : "") + std::string("{\"reference\": ") + r + ", \"deformed\": " + w +
               ", \"radius\": " + num(0.2, 1.5) + options + wire_keys(options);
          if (pick(4) == 0) s += ", \"holder\": " + curves().first;
          s += "}";
        }
        s += "]";
        if (coin()) s += std::string(", \"blend\": \"") + (coin() ? "sum" : "max") + "\"";
        if (coin()) s += ", \"localization\": " + num(0.5, 4);
        return s + "}";
      }
      case 4: {
        const int n = 1 + pick(4);
        std::string s = head + "\"type\": \"points\", \"reference\": " + points(n) +
                        ", \"deformed\": " + points(n) + ", \"radius\": " + num(0.2, 1.5) +
                        local_options();
        if (coin()) s += ", \"mode\": \"blend\", \"localization\": " + num(0.5, 3);
        if (coin())
          s += ", \"reference_tangents\": " + points(n) + ", \"deformed_tangents\": " + points(n);
        return s + "}";
      }
      case 5: {  // path: a random open or closed curve, every optional field sometimes
        std::string s =
            head + "\"type\": \"path\", \"curve\": " + curves().first + ", \"axis\": " + axis();
        if (coin()) s += ", \"origin\": " + point();
        if (coin())
          s += ", \"mode\": \"fit\", \"range\": [" + num(-2, -0.1) + ", " + num(0.1, 2) + "]";
        if (coin()) s += ", \"offset\": " + num(-0.5, 0.5);
        if (coin()) s += ", \"stretch\": " + num(0.5, 2);
        const int frame = pick(3);
        if (frame == 1) s += ", \"frame\": \"up\"";
        if (frame == 2) s += ", \"frame\": \"frenet\"";
        if (frame != 2 && coin()) s += ", \"up\": " + point();
        const char* interps[] = {"linear", "smooth", "step"};
        if (coin())
          s += ", \"twist_keys\": [[0, " + num(-3, 3) + "], [" + num(0.2, 0.8) + ", " + num(-3, 3) +
               "], [1, " + num(-7, 7) + "]]";
        if (coin())
          s += std::string(", \"scale_keys\": {\"keys\": [[0, ") + num(0.5, 2) + "], [1, " +
               num(0.5, 2) + "]], \"interp\": \"" + interps[pick(3)] + "\"}";
        if (coin()) s += ", \"volume\": \"keep\"";
        return s + "}";
      }
      case 6: {  // lattice: random divisions, skewed axes, every interpolation
        const char* kinds[] = {"bezier", "bspline", "cardinal", "catmull_rom", "linear"};
        const int l = 2 + pick(3), m = 2 + pick(3), n = 2 + pick(3);
        std::string s = head + "\"type\": \"lattice\", \"origin\": " + point() +
                        ", \"axes\": [[" + num(1, 2) + ", " + num(-0.3, 0.3) + ", 0], [" +
                        num(-0.3, 0.3) + ", " + num(1, 2) + ", " + num(-0.3, 0.3) + "], [0, " +
                        num(-0.3, 0.3) + ", " + num(1, 2) + "]], \"divisions\": [" +
                        std::to_string(l) + ", " + std::to_string(m) + ", " + std::to_string(n) +
                        "]";
        if (coin()) s += ", \"points\": " + points(l * m * n);
        if (coin()) s += std::string(", \"interpolation\": \"") + kinds[pick(5)] + "\"";
        return s + "}";
      }
      default: {
        const std::string grid = points(16);
        std::string s = head +
                        "\"type\": \"surface\", \"reference\": {\"type\": \"bezier_surface\", "
                        "\"size\": [4, 4], \"points\": " +
                        grid +
                        "}, \"deformed\": {\"type\": "
                        "\"bezier_surface\", \"size\": [4, 4], \"points\": " +
                        points(16) + "}, \"radius\": " + num(0.2, 1.5) + local_options();
        return s + "}";
      }
    }
  }

  /// `stage` with a random weight (core/weight.h) one time in two: a constant, per-vertex
  /// weights, or each mask with its optional fields sometimes.
  std::string weighted(const std::string& stage) {
    if (coin()) return stage;
    std::string w;
    const std::string profile =
        std::string(coin() ? std::string(", \"falloff\": \"") + (coin() ? "smoothstep" : "wyvill") + "\"" : "") +
        (coin() ? ", \"invert\": true" : "");
    switch (pick(7)) {
      case 0:
        w = coin() ? num(0, 1) : (coin() ? "0" : "1");
        break;
      case 1:
        w = coin() ? R"({"vertex_property": "w"})" : R"({"file": "weights.txt"})";
        break;
      case 2:
        w = R"({"mask": "sphere", "center": )" + point() + ", \"radius\": " + num(0.2, 2) + profile + "}";
        break;
      case 3: {
        const Vec3 lo(real(-1, 0), real(-1, 0), real(-1, 0));
        w = R"({"mask": "box", "min": [)" + std::to_string(lo.x()) + ", " + std::to_string(lo.y()) +
            ", " + std::to_string(lo.z()) + "], \"max\": [" + num(0, 1) + ", " + num(0, 1) + ", " +
            num(0, 1) + "], \"margin\": " + num(0.1, 1) + profile + "}";
        break;
      }
      case 4: {
        const std::string axis = coin() ? this->axis() : "[0.6, 0, 0.8]";
        w = R"({"mask": "gradient", "axis": )" + axis + ", \"range\": [" + num(-1, 0) + ", " +
            num(0.1, 1) + "]" + profile + "}";
        break;
      }
      default:
        w = R"({"mask": "curve", "curve": )" + curves().first + ", \"radius\": " + num(0.2, 1.5) +
            profile + "}";
    }
    return stage.substr(0, stage.size() - 1) + ", \"weight\": " + w + "}";
  }

  std::mt19937 rng_;
  int serial_ = 0;
};

TEST(RigWriterTest, random_valid_rigs_round_trip) {
  RandomRigs gen(20261214);
  int made = 0;
  for (int i = 0; i < 120; ++i) {
    const std::string text = gen.rig();
    Rig rig;
    try {
      rig = parse_rig(text, "random.json");
    } catch (const InputError&) {
      continue;  // e.g. a random polyline with a repeated point: not a valid rig
    }
    expect_round_trip(rig, "random rig " + std::to_string(i) + ": " + text);
    ++made;
  }
  EXPECT_GE(made, 100);  // the generator makes valid rigs almost always
}

// ---- stage names and muting -------------------------------------------------------------------

TEST(RigStagesTest, names_address_stages_and_must_be_unique) {
  const Rig rig =
      parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "name": "a"},
      {"type": "taper", "axis": "z", "rate": 0.1}, {"type": "bend", "axis": "z", "rate": 0.1,
      "toward": "x", "name": "b"}]})",
                "rig.json");
  EXPECT_EQ(rig.index_of("b"), 2u);
  EXPECT_EQ(rig.find("a"), std::optional<std::size_t>(0));
  EXPECT_FALSE(rig.find("c"));
  EXPECT_THROW(rig.index_of("c"), std::out_of_range);
  EXPECT_EQ(error_of([] {
              parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "name": "a"},
                  {"type": "twist", "axis": "x", "rate": 1, "name": "a"}]})",
                        "rig.json");
            }),
            "rig.json: deformers[1].name: \"a\" is already the name of deformers[0]");
  EXPECT_EQ(error_of([] {
              parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "name": ""}]})",
                        "rig.json");
            }),
            "rig.json: deformers[0].name: must not be empty (leave the field out for no name)");
  EXPECT_EQ(error_of([] {
              parse_rig(
                  R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "enabled": 0}]})",
                  "rig.json");
            }),
            "rig.json: deformers[0].enabled: expected true or false, got 0");
}

TEST(RigStagesTest, a_disabled_stage_is_skipped_everywhere) {
  const Rig muted = parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1},
      {"type": "bend", "axis": "z", "toward": "x", "rate": 0.7, "enabled": false}]})",
                              "rig.json");
  const Rig alone =
      parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1}]})", "rig.json");
  const PointMatrix p = test::points_around(alone, 50, 3);
  PointMatrix a(p.rows(), 3), b(p.rows(), 3), ia(p.rows(), 3), ib(p.rows(), 3);
  std::vector<Mat3> ja(50), jb(50);
  std::vector<std::uint8_t> oa(50), ob(50);
  muted.apply(test::view_of(p), PointsView(a.data(), 50, 3));
  alone.apply(test::view_of(p), PointsView(b.data(), 50, 3));
  muted.jacobian(test::view_of(p), ja.data());
  alone.jacobian(test::view_of(p), jb.data());
  muted.inverse(test::view_of(p), PointsView(ia.data(), 50, 3), oa.data());
  alone.inverse(test::view_of(p), PointsView(ib.data(), 50, 3), ob.data());
  EXPECT_TRUE(test::same_bits(a.data(), b.data(), 150));
  EXPECT_TRUE(test::same_bits(ia.data(), ib.data(), 150));
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(ja[i], jb[i]) << "point " << i;
}

// ---- set_parameter ----------------------------------------------------------------------------

const char* kTwoStages = R"({"deformers": [
  {"type": "twist", "axis": "z", "rate": 0.5, "name": "spin"},
  {"type": "wires", "name": "w", "wires": [{"radius": 0.5,
   "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
   "deformed": {"type": "polyline", "points": [[0, 0.1, 0], [1, 0.25, 0]]}}]}]})";

TEST(SetParameterTest, changes_the_value_like_a_file_would) {
  Rig rig = parse_rig(kTwoStages, "rig.json");
  set_parameter(rig, 0, "rate", "1.25");
  set_parameter(rig, 1, "wires[0].radius", "0.75");
  set_parameter(rig, 1, "wires[0].deformed.points[1]", "[1, 0.5, 0]");
  set_parameter(rig, 1, "wires[0].falloff", "\"wyvill\"");
  set_parameter(rig, 1, "enabled", "false");
  const Rig expected = parse_rig(R"({"deformers": [
    {"type": "twist", "axis": "z", "rate": 1.25, "name": "spin"},
    {"type": "wires", "name": "w", "enabled": false, "wires": [{"radius": 0.75, "falloff": "wyvill",
     "reference": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
     "deformed": {"type": "polyline", "points": [[0, 0.1, 0], [1, 0.5, 0]]}}]}]})",
                                 "rig.json");
  EXPECT_EQ(serialize_rig(rig), serialize_rig(expected));
}

TEST(SetParameterTest, a_bad_value_gets_the_parsers_message_and_changes_nothing) {
  Rig rig = parse_rig(kTwoStages, "rig.json");
  const std::string before = serialize_rig(rig);
  // The same values in a file, for the messages to compare with.
  const auto file_error = [](const std::string& from, const std::string& to) {
    std::string text = kTwoStages;
    text.replace(text.find(from), from.size(), to);
    return error_of([&] { parse_rig(text, "<rig>"); });
  };
  const std::vector<std::tuple<std::size_t, std::string, std::string, std::string, std::string>>
      cases = {
          {1, "wires[0].radius", "-1", "\"radius\": 0.5", "\"radius\": -1"},
          {0, "rate", "\"fast\"", "\"rate\": 0.5", "\"rate\": \"fast\""},
          {0, "axis", "\"w\"", "\"axis\": \"z\"", "\"axis\": \"w\""},
          {1, "wires[0].rotation", "2", "\"radius\": 0.5", "\"radius\": 0.5, \"rotation\": 2"},
          {1, "wires[0].deformed.points[1]", "[1, 0]", "[1, 0.25, 0]", "[1, 0]"},
          {0, "name", "\"w\"", "\"name\": \"spin\"", "\"name\": \"w\""},
      };
  for (const auto& [stage_index, path, value, from, to] : cases) {
    // Copies: a lambda cannot capture structured bindings in C++17 (clang says so).
    const std::size_t stage = stage_index;
    const std::string p = path, v = value;
    const std::string got = error_of([&] { set_parameter(rig, stage, p, v); });
    std::string want = file_error(from, to);
    if (path == "name")
      want = "<rig>: deformers[0].name: \"w\" is already the name of deformers[1]";
    EXPECT_EQ(got, want) << path;
    EXPECT_EQ(serialize_rig(rig), before) << path;
  }
  EXPECT_EQ(error_of([&] { set_parameter(rig, 1, "wires[3].radius", "1"); }),
            "<rig>: deformers[1].wires[3]: no such element");
  EXPECT_EQ(error_of([&] { set_parameter(rig, 1, "wires[0]..radius", "1"); }),
            "<rig>: deformers[1]: malformed parameter path \"wires[0]..radius\"");
  EXPECT_EQ(error_of([&] { set_parameter(rig, 0, "spin", "1"); }),
            "<rig>: deformers[0].spin: unknown field");
  EXPECT_THROW(set_parameter(rig, 2, "rate", "1"), std::out_of_range);
}

}  // namespace
}  // namespace warpkit
