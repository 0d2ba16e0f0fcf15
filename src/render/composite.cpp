#include "render/composite.h"

#include <algorithm>
#include <cmath>

namespace warpkit::render::detail {

/// Box-filters the s×s samples of each pixel (premultiplied) and composites over the background.
Image resolve(const std::vector<std::uint8_t>& samples, int width, int height, int s,
              const RenderOptions& o) {
  Image image(width, height);
  const int sample_width = width * s, sample_height = height * s;
  const double count = double(s) * s;
  for (int y = 0; y < height; ++y) {
    const double t = height > 1 ? double(y) / (height - 1) : 0.0;
    const double background[3] = {(1 - t) * o.background_top.r + t * o.background_bottom.r,
                                  (1 - t) * o.background_top.g + t * o.background_bottom.g,
                                  (1 - t) * o.background_top.b + t * o.background_bottom.b};
    for (int x = 0; x < width; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int j = 0; j < s; ++j) {
        const int row = sample_height - 1 - (y * s + j);  // GL rows run bottom to top
        const std::uint8_t* p =
            &samples[4 * (static_cast<std::size_t>(row) * sample_width + x * s)];
        for (int i = 0; i < s; ++i)
          for (int k = 0; k < 4; ++k) sum[k] += p[4 * i + k];
      }
      std::uint8_t* out = image.pixel(x, y);
      const double alpha = sum[3] / (255.0 * count);
      for (int k = 0; k < 3; ++k) {
        double value;
        if (o.transparent_background)
          value = sum[3] > 0 ? 255.0 * sum[k] / sum[3] : 0.0;  // straight alpha, as PNG stores it
        else
          value = sum[k] / count + 255.0 * background[k] * (1.0 - alpha);
        out[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
      out[3] =
          o.transparent_background ? static_cast<std::uint8_t>(std::lround(255.0 * alpha)) : 255;
    }
  }
  return image;
}

Image side_by_side(const Image& left, const Image& right) {
  Image out(left.width + right.width, left.height);
  const std::size_t a = 4 * static_cast<std::size_t>(left.width),
                    b = 4 * static_cast<std::size_t>(right.width);
  for (int y = 0; y < left.height; ++y) {
    std::copy_n(left.pixel(0, y), a, out.pixel(0, y));
    std::copy_n(right.pixel(0, y), b, out.pixel(left.width, y));
  }
  return out;
}

}  // namespace warpkit::render::detail
