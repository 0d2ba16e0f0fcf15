// Atomic writing: the target is either the complete new file or untouched; nothing is left
// behind on failure; writing onto the input file is safe.
#include "warpkit/io/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <functional>
#include <sys/resource.h>
#include <sys/stat.h>

#include "io/mesh_test_support.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

mode_t mode_of(const std::string& path) {
  struct stat s {};
  ::stat(path.c_str(), &s);
  return s.st_mode & 07777;
}

TEST(AtomicFileTest, writes_a_new_file_and_replaces_an_old_one) {
  testing::ScratchDir dir;
  const std::string path = dir.file("out.obj");
  write_file_atomically(path, "first");
  EXPECT_EQ(read_file(path), "first");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(mode_of(path), 0666 & ~mask);
  ::chmod(path.c_str(), 0640);
  write_file_atomically(path, std::string("second\0with a zero", 18));
  EXPECT_EQ(read_file(path), std::string("second\0with a zero", 18));
  EXPECT_EQ(mode_of(path), 0640u) << "an existing file keeps its mode";
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.obj"}) << "no temporary file left";
  std::string big(200001, 'x');
  for (std::size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>(i);
  write_file_atomically(path, big);
  EXPECT_EQ(read_file(path), big);
}

TEST(AtomicFileTest, unwritable_place_is_an_error_and_creates_nothing) {
  testing::ScratchDir dir;
  write_file_atomically(dir.file("plain"), "a regular file");
  // Tests run as root, so permissions cannot stop a write: a parent that is a regular file can.
  const std::string path = dir.file("plain/out.obj");
  EXPECT_EQ(error_of([&] { write_file_atomically(path, "x"); }),
            "cannot write " + path + ": cannot create a temporary file beside it: Not a directory");
  EXPECT_EQ(error_of([&] { write_file_atomically(dir.path(), "x"); }), "cannot write " + dir.path() + ": it is a directory");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"plain"});
  EXPECT_EQ(read_file(dir.file("plain")), "a regular file");
}

TEST(AtomicFileTest, failure_mid_write_leaves_the_previous_file_intact) {
  testing::ScratchDir dir;
  const std::string path = dir.file("out.ply");
  write_file_atomically(path, "previous contents");
  // A file size limit makes write() fail part way, as a full disk does (EFBIG instead of ENOSPC).
  rlimit old {};
  ::getrlimit(RLIMIT_FSIZE, &old);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string message = error_of([&] { write_file_atomically(path, std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, "cannot write " + path + ": File too large; the previous file (if any) is unchanged");
  EXPECT_EQ(read_file(path), "previous contents");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.ply"}) << "the temporary file is removed";
}

TEST(AtomicFileTest, writing_onto_the_input_file_is_safe) {
  testing::ScratchDir dir;
  const std::string path = dir.file("mesh.obj");
  write_file_atomically(path, "# in place\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Mesh m = read_mesh(path);
  const MapWarp<testing::AffineMap> warp(testing::sample_affine());
  deform_mesh(m, warp);
  const std::string expected = serialize_mesh(m, MeshFormat::obj);
  write_mesh(m, path);  // same path: the input is in memory, the rename replaces the entry
  EXPECT_EQ(read_file(path), expected);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"mesh.obj"});
}

}  // namespace
}  // namespace warpkit
