// The parallel OBJ parse (parse_obj_chunked): cut into any number of chunks, the file must give
// exactly what the serial parser gives (every array, record offset, name and extra datum, in
// order), and every error the same message and line whichever chunk holds it. The serial parser
// is the reference here; its own tests (obj_io_test.cpp, mesh_errors_test.cpp) check it against
// hand-written files.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "io/mesh_source.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

/// The text parsed with `chunks` chunks, the source filled as parse_mesh fills it.
Mesh parse_in_chunks(const std::string& text, std::size_t chunks) {
  auto source = std::make_shared<MeshSource>();
  source->format = MeshFormat::obj;
  source->bytes = text;
  Mesh mesh;
  mesh.format = MeshFormat::obj;
  mesh.source_name = "chunked.obj";
  mesh_io_detail::parse_obj_chunked(mesh, *source, chunks);
  mesh_io_detail::attach_source(mesh, std::move(source));  // as read_mesh finishes a parse
  return mesh;
}

/// The error message of parsing `text` in `chunks` chunks ("" when it parses).
std::string error_in_chunks(const std::string& text, std::size_t chunks) {
  try {
    parse_in_chunks(text, chunks);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Every field the parser fills, compared one by one (bit equality for the doubles: the same
/// text gives the same double).
void expect_same(const Mesh& a, const Mesh& b, std::size_t chunks) {
  SCOPED_TRACE("chunks = " + std::to_string(chunks));
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.uvs, b.uvs);
  EXPECT_EQ(a.face_offsets, b.face_offsets);
  EXPECT_EQ(a.corner_positions, b.corner_positions);
  EXPECT_EQ(a.corner_uvs, b.corner_uvs);
  EXPECT_EQ(a.corner_normals, b.corner_normals);
  EXPECT_EQ(a.normal_binding, b.normal_binding);
  EXPECT_EQ(a.uv_binding, b.uv_binding);
  EXPECT_EQ(a.comments, b.comments);
  EXPECT_EQ(a.objects, b.objects);
  EXPECT_EQ(a.groups, b.groups);
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.material_libraries, b.material_libraries);
  EXPECT_EQ(a.extra_data, b.extra_data);
  EXPECT_EQ(a.colored_vertices, b.colored_vertices);
  EXPECT_EQ(a.smoothing_statements, b.smoothing_statements);
  EXPECT_EQ(a.lines, b.lines);
  EXPECT_EQ(a.points, b.points);
  const MeshSource& s = *a.source;
  const MeshSource& t = *b.source;
  EXPECT_EQ(s.vertex_record, t.vertex_record);
  EXPECT_EQ(s.normal_record, t.normal_record);
  EXPECT_EQ(s.face_record, t.face_record);
  EXPECT_EQ(s.relative_normal_faces, t.relative_normal_faces);
  EXPECT_EQ(s.eol, t.eol);
  EXPECT_EQ(s.vertex_insert_at, t.vertex_insert_at);
  EXPECT_EQ(s.uv_insert_at, t.uv_insert_at);
  EXPECT_EQ(s.normal_insert_at, t.normal_insert_at);
}

/// A file with every statement the parallel path takes (and some it hands on): blocks of
/// v/vt/vn/f with all four corner forms, relative indices reaching back over many lines (so
/// across chunk edges), names, comments, colours, w, 3-number vt, unknown statements.
std::string sample(const std::string& eol, bool final_newline) {
  std::string s = "\xEF\xBB\xBF# sample" + eol + "mtllib a.mtl" + eol;
  int v = 0, vt = 0, vn = 0;
  for (int block = 0; block < 12; ++block) {
    s += "o part" + std::to_string(block % 3) + eol;
    s += "g left  right" + eol;
    for (int i = 0; i < 5; ++i, ++v)
      s += "v " + std::to_string(block) + "." + std::to_string(i) + " -" + std::to_string(i) +
           "e-3 " + std::to_string(v % 7) + (block == 4 && i == 0 ? " 1" : "") +
           (block == 6 && i == 1 ? " 0.5 0.5 0.5" : "") + "  \t" + eol;
    for (int i = 0; i < 3; ++i, ++vt)
      s += "vt 0." + std::to_string(i) + (block == 8 && i == 2 ? " 1 0" : " 1") + eol;
    for (int i = 0; i < 2; ++i, ++vn) s += "vn 0 0 " + std::string(i ? "-1" : "1") + eol;
    s += "usemtl m" + std::to_string(block % 2) + eol + "s " + std::to_string(block % 2) + eol;
    s += "# block " + std::to_string(block) + eol;
    s += "f " + std::to_string(v - 4) + " " + std::to_string(v - 3) + " " + std::to_string(v - 2) +
         eol;
    s += "f -5/-3 -4/-2 -3/-1 -2/-1" + eol;
    s += "f " + std::to_string(v) + "//" + std::to_string(vn) + " -2//-2 -3//-1 # tail" + eol;
    s += "f -1/-1/-1 -2/-2/-2 " + std::to_string(v - 4) + "/" + std::to_string(vt) + "/" +
         std::to_string(vn - 1) + eol;
    if (block > 0) s += "f -7 -6 -1" + eol;  // back into the previous block
    if (block == 5) s += "vp 0.5" + eol + "curv 0 1 1 2" + eol;
    s += eol + "   " + eol;
  }
  s += "f 1 2 3";
  if (final_newline) s += eol;
  return s;
}

/// Chunk counts from serial to more chunks than lines in a block: cuts land in every kind of
/// line, inside numbers, between '\r' and '\n', and chunks come out empty.
constexpr std::size_t kMaxChunks = 24;

TEST(ObjChunkedTest, same_mesh_as_the_serial_parse_for_any_chunk_count) {
  for (const std::string eol : {"\n", "\r\n"})
    for (bool final_newline : {true, false}) {
      SCOPED_TRACE((eol == "\n" ? "LF" : "CRLF") + std::string(final_newline ? "" : ", no final newline"));
      const std::string text = sample(eol, final_newline);
      const Mesh serial = parse_in_chunks(text, 1);
      ASSERT_GT(serial.face_count(), 50u);
      ASSERT_EQ(serial.source->eol, eol);
      for (std::size_t chunks = 2; chunks <= kMaxChunks; ++chunks)
        expect_same(parse_in_chunks(text, chunks), serial, chunks);
    }
}

TEST(ObjChunkedTest, positions_are_the_numbers_written) {
  // Closed form: vertex k of the 1000-line file is (k, k/8, -k) (all exact in binary).
  std::string text;
  for (int k = 0; k < 1000; ++k)
    text += "v " + std::to_string(k) + " " + std::to_string(k / 8.0) + " -" + std::to_string(k) + "\n";
  const Mesh m = parse_in_chunks(text, 7);
  ASSERT_EQ(m.vertex_count(), 1000u);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(m.positions[3 * k], k) << "vertex " << k;
    EXPECT_EQ(m.positions[3 * k + 1], k / 8.0) << "vertex " << k;
    EXPECT_EQ(m.positions[3 * k + 2], -k) << "vertex " << k;
  }
}

TEST(ObjChunkedTest, lossless_round_trip_and_deformed_output_match_the_serial_parse) {
  const std::string text = sample("\r\n", false);
  Mesh serial = parse_in_chunks(text, 1);
  for (std::size_t chunks : {2, 3, 5, 17}) {
    Mesh m = parse_in_chunks(text, chunks);
    EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), text) << chunks << " chunks";
    Mesh a = serial;
    for (std::size_t k = 0; k < m.positions.size(); k += 2) {
      m.positions[k] += 0.25;
      a.positions[k] += 0.25;
    }
    EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), serialize_mesh(a, MeshFormat::obj))
        << chunks << " chunks";
  }
}

TEST(ObjChunkedTest, statements_the_fast_path_hands_on_give_the_serial_result) {
  // l and p resolve indices line by line: the whole file goes to the serial parser.
  std::string text = sample("\n", true);
  text.insert(text.find('\n', text.size() / 2) + 1, "l 1 2 -1\np 3\n");
  const Mesh serial = parse_in_chunks(text, 1);
  EXPECT_EQ(serial.lines, 1u);
  EXPECT_EQ(serial.points, 1u);
  for (std::size_t chunks = 2; chunks <= 9; ++chunks)
    expect_same(parse_in_chunks(text, chunks), serial, chunks);
}

TEST(ObjChunkedTest, errors_name_the_same_line_from_any_chunk) {
  const std::string good = sample("\n", true);
  std::size_t lines = 0;
  for (char c : good) lines += c == '\n';
  // Each error put at the start, the middle and the end of the file: its line is then in the
  // first, a middle or the last chunk.
  const struct {
    const char* line;
    const char* message;
  } kErrors[] = {
      {"v 1 2 x", "expected a number, got \"x\""},
      {"v 1 nan 2", "vertex coordinate is not finite: \"nan\""},
      {"v 1 2", "vertex needs 3 coordinates, got 2"},
      {"vn 0 1", "normal needs 3 numbers, got 2"},
      {"f 1 2", "face needs at least 3 vertices, got 2"},
      {"f 1 0 2", "face index 0 is invalid (OBJ indices start at 1)"},
      {"f 1 2 99999", "face index 99999 out of range (60 vertices)"},
      {"f 1/ 2 3", "bad face vertex \"1/\""},
  };
  for (const auto& error : kErrors)
    for (std::size_t at_line : {std::size_t{2}, lines / 2, lines}) {
      std::string text;
      std::size_t line = 1, pos = 0;
      while (line < at_line) {
        pos = good.find('\n', pos) + 1;
        ++line;
      }
      text = good.substr(0, pos) + error.line + "\n" + good.substr(pos);
      const std::string serial = error_in_chunks(text, 1);
      ASSERT_NE(serial, "") << error.line;
      // Forward references are checked at the end: the error names the line that made it.
      EXPECT_EQ(serial, "chunked.obj:" + std::to_string(at_line) + ": " + error.message);
      for (std::size_t chunks = 2; chunks <= 12; ++chunks)
        EXPECT_EQ(error_in_chunks(text, chunks), serial) << chunks << " chunks, " << error.line;
    }
}

TEST(ObjChunkedTest, relative_index_before_the_first_vertex_is_reported_at_its_line) {
  // A relative index is resolved against the vertices before its line, which may lie in
  // earlier chunks: only the merge knows it points before the first one.
  std::string text;
  for (int k = 0; k < 200; ++k) text += "v " + std::to_string(k) + " 0 0\n";
  text += "f -1 -2 -201\n";
  for (std::size_t chunks = 1; chunks <= 9; ++chunks)
    EXPECT_EQ(error_in_chunks(text, chunks), "chunked.obj:201: face index -201 out of range (200 vertices)")
        << chunks << " chunks";
  text.replace(text.size() - 5, 4, "-200");
  for (std::size_t chunks = 1; chunks <= 9; ++chunks) {
    const Mesh m = parse_in_chunks(text, chunks);
    ASSERT_EQ(m.corner_count(), 3u);
    EXPECT_EQ(m.corner_positions[2], 0u) << chunks << " chunks";
  }
}

TEST(ObjChunkedTest, parallel_vertex_rewrite_changes_exactly_the_moved_numbers) {
  // Enough vertex lines for several chunks on every thread (write_vertex_edits): each
  // line of the output is the input line, or a vertex line whose moved numbers read back as
  // exactly the moved values and whose other tokens keep their text.
  constexpr int kVertices = 70000;  // 17 chunks of write_records (4,096 records) and part of another
  std::string text = "# many vertices\r\n";
  for (int k = 0; k < kVertices; ++k)
    text += "v " + std::to_string(k) + ".5 1.000000e+00 -" + std::to_string(k % 97) + "  # c" +
            std::to_string(k) + "\r\n";
  text += "f 1 2 3\r\nf -1 -2 -3";
  Mesh m = parse_mesh(text, MeshFormat::obj, "many.obj");
  for (int k = 0; k < kVertices; ++k) {
    if (k % 3 != 1) m.positions[3 * k] += 0.25;  // x of two vertices in three
    if (k % 5 == 0) m.positions[3 * k + 2] = -m.positions[3 * k + 2] - 1;
  }
  const std::string out = serialize_mesh(m, MeshFormat::obj);
  std::size_t a = 0, b = 0;
  int vertex = -1;
  while (a < text.size() || b < out.size()) {
    std::size_t ae = text.find('\n', a), be = out.find('\n', b);
    if (ae == std::string::npos) ae = text.size();
    if (be == std::string::npos) be = out.size();
    const std::string in_line = text.substr(a, ae - a), out_line = out.substr(b, be - b);
    if (in_line.rfind("v ", 0) == 0) {
      ++vertex;
      const Mesh one = parse_mesh(out_line.substr(0, out_line.find('#')) + "\n", MeshFormat::obj, "line.obj");
      ASSERT_EQ(one.vertex_count(), 1u) << out_line;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(one.positions[c], m.positions[3 * vertex + c]) << "vertex " << vertex << ": " << out_line;
      // The comment and, where y did not move, y's text stay.
      ASSERT_NE(out_line.find("1.000000e+00 "), std::string::npos) << out_line;
      ASSERT_EQ(out_line.substr(out_line.find('#')), in_line.substr(in_line.find('#'))) << out_line;
      if (vertex % 3 == 1)
        ASSERT_EQ(out_line.substr(0, out_line.find(' ', 2)), in_line.substr(0, in_line.find(' ', 2)));
    } else {
      ASSERT_EQ(out_line, in_line);
    }
    a = ae + 1;
    b = be + 1;
  }
  EXPECT_EQ(vertex + 1, kVertices);
}

}  // namespace
}  // namespace warpkit
