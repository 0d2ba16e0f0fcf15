// Atomic file writing (temporary file beside the target + rename) and whole-file reading.
// POSIX calls live here only: the rest of the library stays portable.
#include "warpkit/io/atomic_file.h"

#include <algorithm>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "core/memory_advice.h"
#include "warpkit/core/errors.h"

namespace warpkit {
namespace {

std::string reason(int error) { return std::strerror(error); }

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes, const RunOptions& run) {
  write_file_atomically(path, [bytes](const ByteSink& sink) { sink(bytes); }, run);
}

void write_file_atomically(const std::string& path, const std::function<void(const ByteSink&)>& produce,
                           const RunOptions& run) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.empty()) throw Error("cannot write " + path + ": the path names a directory");

  struct stat existing {};
  const bool exists = ::stat(path.c_str(), &existing) == 0;
  if (exists && S_ISDIR(existing.st_mode)) throw Error("cannot write " + path + ": it is a directory");

  std::vector<char> temp(dir.begin(), dir.end());
  const std::string pattern = "." + name + ".warpkit-XXXXXX";
  temp.insert(temp.end(), pattern.begin(), pattern.end());
  temp.push_back('\0');
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw Error("cannot write " + path + ": cannot create a temporary file beside it: " + reason(errno));
  const std::string temp_path(temp.data());

  const auto fail = [&](const std::string& what, int error) {
    ::unlink(temp_path.c_str());
    throw Error("cannot write " + path + ": " + what + reason(error) + "; the previous file (if any) is unchanged");
  };

  // Mode: an existing file keeps its own; a new one gets 0666 minus the umask, as open() gives.
  mode_t mode;
  if (exists) {
    mode = existing.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd, mode) != 0) {
    const int error = errno;
    ::close(fd);
    fail("", error);
  }

  bool closed = false;  // the descriptor was closed (and the temporary file removed) on a failure
  const auto cancelled = [&] {
    if (!run.cancelled()) return false;
    ::close(fd);
    closed = true;
    ::unlink(temp_path.c_str());
    return true;
  };
  constexpr std::size_t kChunk = std::size_t{8} << 20;  // cancellation checked every 8 MiB
  const ByteSink sink = [&](std::string_view piece) {
    const char* p = piece.data();
    std::size_t left = piece.size();
    while (left > 0) {
      if (cancelled()) throw Cancelled();
      const ssize_t n = ::write(fd, p, std::min(left, kChunk));
      if (n < 0) {
        if (errno == EINTR) continue;
        const int error = errno;
        ::close(fd);
        closed = true;
        fail("", error);
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  };
  try {
    produce(sink);
  } catch (...) {
    // A failure of the producer itself (a LossError, …): the file is still open.
    if (!closed) {
      ::close(fd);
      ::unlink(temp_path.c_str());
    }
    throw;
  }
  if (run.cancelled()) {
    ::close(fd);
    ::unlink(temp_path.c_str());
    throw Cancelled();
  }
  if (::close(fd) != 0) fail("", errno);
  if (::rename(temp_path.c_str(), path.c_str()) != 0) fail("", errno);
}

std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InputError::in_file(path, "cannot open: " + reason(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode)) {
    const int error = S_ISDIR(info.st_mode) ? EISDIR : errno;
    ::close(fd);
    throw InputError::in_file(path, "cannot read: " + reason(error));
  }
  // Read through a small buffer that stays in cache into a string with room for the whole
  // file: each byte of the string is written once (a string sized first would be zeroed, then
  // overwritten by read(): twice the memory traffic of a big mesh). Reading goes on until end
  // of file, in case it is longer than stat said (a pipe, or a file still growing).
  std::string bytes;
  if (info.st_size > 0) memory::reserve_huge(bytes, static_cast<std::size_t>(info.st_size));
  constexpr std::size_t kBuffer = 256 << 10;
  const std::unique_ptr<char[]> buffer(new char[kBuffer]);
  for (;;) {
    const ssize_t n = ::read(fd, buffer.get(), kBuffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw InputError::in_file(path, "cannot read: " + reason(error));
    }
    bytes.append(buffer.get(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

}  // namespace warpkit
