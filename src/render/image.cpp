#include "warpkit/render/image.h"

#include <png.h>

#include <string>

#include "warpkit/core/errors.h"
#include "warpkit/io/atomic_file.h"

namespace warpkit::render {

std::string encode_png(const Image& image) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_RGBA;
  // First call sizes the buffer, second writes into it (libpng's simplified API).
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&img, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + img.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&img, bytes.data(), &size, 0, image.rgba.data(), 0, nullptr))
    throw Error(std::string("PNG encoding failed: ") + img.message);
  bytes.resize(size);
  return bytes;
}

void write_png(const Image& image, const std::string& path) {
  write_file_atomically(path, encode_png(image));
}

Image read_png(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw InputError::in_file(path, std::string("not a readable PNG: ") + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    png_image_free(&img);
    throw InputError::in_file(path, std::string("PNG decode failed: ") + img.message);
  }
  return out;
}

}  // namespace warpkit::render
