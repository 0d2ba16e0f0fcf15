// Surface files (io/surface_file.h): round trips and the catalogue of malformed files.
#include "warpkit/io/surface_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "warpkit/core/errors.h"

namespace warpkit {
namespace {

void expect_same(const Surface& a, const Surface& b, std::size_t index) {
  EXPECT_EQ(a.type(), b.type()) << "surface " << index;
  EXPECT_EQ(a.degree_u(), b.degree_u()) << "surface " << index;
  EXPECT_EQ(a.degree_v(), b.degree_v()) << "surface " << index;
  EXPECT_EQ(a.count_u(), b.count_u()) << "surface " << index;
  EXPECT_EQ(a.count_v(), b.count_v()) << "surface " << index;
  EXPECT_EQ(a.knots_u(), b.knots_u()) << "surface " << index;
  EXPECT_EQ(a.knots_v(), b.knots_v()) << "surface " << index;
  EXPECT_EQ(a.weights(), b.weights()) << "surface " << index;
  ASSERT_EQ(a.points().size(), b.points().size()) << "surface " << index;
  for (std::size_t i = 0; i < a.points().size(); ++i)
    EXPECT_EQ(a.points()[i], b.points()[i]) << "surface " << index << " point " << i;
}

std::vector<Surface> awkward_surfaces() {
  // Numbers without short decimal forms, tiny and huge magnitudes, a negative zero.
  std::vector<Vec3> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 5; ++j)
      grid.emplace_back(i / 3.0, std::sqrt(2.0) * j * 1e-300,
                        (i - j) * 0.1 * 1e150 + (i == 0 ? -0.0 : 0.0));
  std::vector<double> weights;
  for (std::size_t i = 0; i < grid.size(); ++i) weights.push_back(1.0 / (1 + i));
  std::vector<Vec3> small = {{0, 0, 0}, {0, 1, 0.1}, {1, 0, 0.2}, {1, 1, 1.0 / 7}};
  return {Surface::bspline(2, 3, 4, 5, grid, {0, 0, 0, 1.0 / 3, 1, 1, 1}, {}, weights),
          Surface::bspline(3, 3, 4, 5, grid), Surface::bezier(2, 2, small, {1, 0.3, 2, 1})};
}

TEST(SurfaceFileTest, round_trip_is_exact_and_stable) {
  const std::vector<Surface> surfaces = awkward_surfaces();
  const std::string text = serialize_surfaces(surfaces);
  const std::vector<Surface> back = parse_surfaces(text, "surf.json");
  ASSERT_EQ(back.size(), surfaces.size());
  for (std::size_t i = 0; i < back.size(); ++i) expect_same(surfaces[i], back[i], i);
  EXPECT_EQ(serialize_surfaces(back), text);
}

TEST(SurfaceFileTest, accepts_a_bare_surface_and_fills_defaults) {
  const std::vector<Surface> s = parse_surfaces(
      R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]]})",
      "surf.json");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].knots_u(), (std::vector<double>{0, 0, 1, 1}));
  EXPECT_TRUE(s[0].weights().empty());
  // Written back as a list with explicit knots.
  EXPECT_EQ(serialize_surfaces(s),
            "{\"surfaces\": [\n    {\"type\": \"bspline_surface\", \"size\": [2, 2], \"degree\": "
            "[1, 1],\n"
            "     \"knots_u\": [0, 0, 1, 1],\n     \"knots_v\": [0, 0, 1, 1],\n"
            "     \"points\": [\n       [0, 0, 0],\n       [0, 1, 0],\n       [1, 0, 0],\n       "
            "[1, 1, 0]]}\n]}\n");
}

TEST(SurfaceFileTest, docs_example_parses) {
  // The example in docs/representations.md, read from the doc itself so it cannot drift.
  const std::string here = __FILE__;
  std::ifstream in(here.substr(0, here.rfind("tests/io/")) + "docs/representations.md");
  ASSERT_TRUE(in) << "docs/representations.md not found";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::string marker = "<!-- surface-file-example -->\n```json\n";
  const std::size_t begin = doc.find(marker);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("\n```", begin + marker.size());
  const std::vector<Surface> s =
      parse_surfaces(doc.substr(begin + marker.size(), end - begin - marker.size()), "doc");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].type(), SurfaceType::bspline_surface);
  EXPECT_EQ(s[1].type(), SurfaceType::bezier_surface);
  EXPECT_FALSE(s[1].weights().empty());
}

struct BadSurfaceFile {
  const char* text;
  const char* error;
};

class SurfaceFileErrorTest : public ::testing::TestWithParam<BadSurfaceFile> {};

TEST_P(SurfaceFileErrorTest, exact_message) {
  try {
    parse_surfaces(GetParam().text, "surf.json");
    FAIL() << "no error for " << GetParam().text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().error);
  }
}

#define SQUARE \
  R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]]})"

INSTANTIATE_TEST_SUITE_P(
    Catalogue, SurfaceFileErrorTest,
    ::testing::Values(
        BadSurfaceFile{"", "surf.json: empty file, expected a JSON object"},
        BadSurfaceFile{"[1]", "surf.json: expected an object, got an array"},
        BadSurfaceFile{"{}", "surf.json: surfaces: missing required field"},
        BadSurfaceFile{R"({"surfaces": []})", "surf.json: surfaces: needs at least one surface"},
        BadSurfaceFile{R"({"surfaces": {}})",
                       "surf.json: surfaces: expected an array, got an object"},
        BadSurfaceFile{R"({"surfaces": [)" SQUARE R"(], "extra": 1})",
                       "surf.json: extra: unknown field"},
        BadSurfaceFile{R"({"surfaces": [1]})", "surf.json: surfaces[0]: expected an object, got 1"},
        BadSurfaceFile{R"({"surfaces": [{"size": [2, 2]}]})",
                       "surf.json: surfaces[0].type: missing required field"},
        BadSurfaceFile{R"({"surfaces": [{"type": "nurbs", "size": [2, 2], "points": []}]})",
                       "surf.json: surfaces[0].type: unknown surface type \"nurbs\" (expected "
                       "bspline_surface or "
                       "bezier_surface)"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2], "points": []}]})",
            "surf.json: surfaces[0].size: expected [u, v] (two whole numbers), got an array"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2.5], "points": []}]})",
            "surf.json: surfaces[0].size[1]: expected a whole number, got 2.5"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2], "degree": [1, 16], "points": []}]})",
            "surf.json: surfaces[0].degree[1]: must be between 1 and 15, got 16"},
        BadSurfaceFile{
            R"({"surfaces": [)" SQUARE
            R"(, {"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0]]}]})",
            "surf.json: surfaces[1].points: expected 4 points (size 2 x 2), got 1"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]]}]})",
            "surf.json: surfaces[0].size: degree (3, 3) needs at least 4 x 4 points, got 2 x 2"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]], "knots_u": [0, 1, 0, 1]}]})",
            "surf.json: surfaces[0].knots_u[2]: must be non-decreasing, got 0 after 1"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]], "weights": [1, 1, 0, 1]}]})",
            "surf.json: surfaces[0].weights[2]: must be finite and > 0, got 0"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bezier_surface", "size": [1, 2], "points": [[0,0,0],[0,1,0]]}]})",
            "surf.json: surfaces[0].size: a bezier surface needs 2 to 16 points in each direction, "
            "got 1 x 2"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bezier_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]]}]})",
            "surf.json: surfaces[0].degree: unknown field"},
        BadSurfaceFile{
            R"({"surfaces": [{"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,"x"]]}]})",
            "surf.json: surfaces[0].points[3][2]: expected a number, got \"x\""},
        BadSurfaceFile{
            R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0]]})",
            "surf.json: points: expected 4 points (size 2 x 2), got 1"},
        BadSurfaceFile{
            R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]], "closed": true})",
            "surf.json: closed: unknown field"},
        BadSurfaceFile{R"({"surfaces": [)" SQUARE R"(], "type": "bspline_surface"})",
                       "surf.json: type: unknown field"}));

TEST(SurfaceFileTest, unreadable_file_names_the_path) {
  try {
    read_surfaces("/nonexistent/surf.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/surf.json: cannot open file for reading");
  }
}

}  // namespace
}  // namespace warpkit
