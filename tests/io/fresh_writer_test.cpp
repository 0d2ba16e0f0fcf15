// The fresh OBJ and ASCII PLY writers (a mesh built in code: every record written from the
// arrays) stream their records and format them on all threads (write_records): the bytes must
// be those of one thread, and the file must read back as the mesh, number for number.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <stdexcept>
#include <string>

#include "io/mesh_source.h"
#include "support/mesh_checks.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {
namespace {

/// A mesh of `n` vertices with random coordinates of every magnitude, per-corner uvs and
/// normals, and n − 2 faces of 3 to 5 corners: more records than several chunks of
/// write_records (4,096 records each).
Mesh random_mesh(std::size_t n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const auto number = [&] { return std::ldexp(mantissa(rng), exponent(rng)); };
  Mesh m;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) m.positions.push_back(i % 7 == 0 ? double(i + a) : number());
    for (int a = 0; a < 3; ++a) m.normals.push_back(number());
    for (int a = 0; a < 2; ++a) m.uvs.push_back(number());
  }
  m.normal_binding = m.uv_binding = AttributeBinding::per_corner;
  m.face_offsets.push_back(0);
  for (std::size_t f = 0; f + 2 < n; ++f) {
    const std::size_t corners = 3 + f % 3;
    for (std::size_t k = 0; k < corners; ++k) {
      const auto v = static_cast<std::uint32_t>((f + k) % n);
      m.corner_positions.push_back(v);
      m.corner_normals.push_back(static_cast<std::uint32_t>((v * 7) % n));
      m.corner_uvs.push_back(static_cast<std::uint32_t>((v * 13) % n));
    }
    m.face_offsets.push_back(static_cast<std::uint32_t>(m.corner_positions.size()));
  }
  return m;
}

std::string written_on(int threads, const Mesh& m, MeshFormat format) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  std::string bytes = serialize_mesh(m, format);
  omp_set_num_threads(before);
  return bytes;
}

/// `m` written as `format` on 1, 2 and 3 threads gives one file, which reads back as `m`.
void expect_one_file_that_reads_back(const Mesh& m, MeshFormat format, const std::string& name) {
  const std::string one = written_on(1, m, format);
  ASSERT_EQ(written_on(2, m, format), one);
  ASSERT_EQ(written_on(3, m, format), one);
  expect_same_geometry(parse_mesh(one, format, name), m);
}

TEST(FreshWriterTest, obj_on_any_thread_count_is_one_file_and_reads_back_exactly) {
  expect_one_file_that_reads_back(random_mesh(70001), MeshFormat::obj, "fresh.obj");
}

TEST(FreshWriterTest, ascii_ply_on_any_thread_count_is_one_file_and_reads_back_exactly) {
  Mesh m = random_mesh(70001);
  // PLY holds per-vertex attributes: the same normals and uvs bound per vertex.
  m.normal_binding = m.uv_binding = AttributeBinding::per_vertex;
  m.corner_normals.clear();
  m.corner_uvs.clear();
  expect_one_file_that_reads_back(m, MeshFormat::ply, "fresh.ply");
}

TEST(FreshWriterTest,
     records_on_two_threads_are_the_one_thread_bytes_and_a_failing_sink_stops_them) {
  // write_records hands each chunk on in order while the threads format the next ones: the
  // bytes must be those of one thread, and a sink that fails mid-file must surface its exception with only
  // a prefix of those bytes handed on.
  const std::size_t count = 500'001;  // 123 chunks, the last one partial
  const auto format = [](std::size_t i, std::string& text) {
    text += "r ";
    mesh_io_detail::append_unsigned(text, i * 2654435761u % 1000003);
    text += '\n';
  };
  const auto write = [&](int threads, std::size_t fail_after) {
    std::string bytes;
    const ByteSink sink = [&](std::string_view piece) {
      if (bytes.size() + piece.size() > fail_after) throw std::runtime_error("disk full");
      bytes.append(piece);
    };
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    try {
      mesh_io_detail::Output out(sink);
      mesh_io_detail::write_records(count, format, out);
      out.flush();
    } catch (const std::runtime_error& e) {
      omp_set_num_threads(before);
      EXPECT_STREQ(e.what(), "disk full");
      return std::make_pair(bytes, true);
    }
    omp_set_num_threads(before);
    return std::make_pair(bytes, false);
  };
  const auto [one, one_failed] = write(1, std::string::npos);
  ASSERT_FALSE(one_failed);
  ASSERT_GT(one.size(), 3 * mesh_io_detail::Output::kFlush);
  for (int threads : {2, 3}) {
    const auto [all, failed] = write(threads, std::string::npos);
    EXPECT_FALSE(failed);
    EXPECT_EQ(all, one) << threads << " threads";
    const auto [part, stopped] = write(threads, one.size() / 2);
    EXPECT_TRUE(stopped) << threads << " threads";
    EXPECT_LE(part.size(), one.size() / 2);
    EXPECT_EQ(part, one.substr(0, part.size())) << threads << " threads";
  }
}

}  // namespace
}  // namespace warpkit
