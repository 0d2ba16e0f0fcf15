#pragma once
/// \file image.h
/// An 8-bit RGBA image and PNG output (libpng).

#include <cstdint>
#include <string>
#include <vector>

namespace warpkit::render {

/// Row-major RGBA pixels, row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< 4·width·height bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(4) * w * h, 0) {}
  std::uint8_t* pixel(int x, int y) { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
};

/// The bytes of `image` as an 8-bit RGBA PNG file. \throw warpkit::Error when libpng fails.
std::string encode_png(const Image& image);

/// Writes `image` as an 8-bit RGBA PNG, atomically (io/atomic_file.h: a complete new file or
/// none; whatever was at `path` stays on failure). \throw warpkit::Error when it cannot be written.
void write_png(const Image& image, const std::string& path);

/// Reads an 8-bit RGB or RGBA PNG (for tests and comparisons). \throw warpkit::InputError.
Image read_png(const std::string& path);

}  // namespace warpkit::render
