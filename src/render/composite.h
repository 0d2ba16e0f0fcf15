#pragma once
// Internal to the renderer: compositing — the supersampled buffer box-filtered onto the
// background, and two pictures side by side.

#include <cstdint>
#include <vector>

#include "warpkit/render/image.h"
#include "warpkit/render/render.h"

namespace warpkit::render::detail {

/// Box-filters the s×s samples of each pixel (premultiplied) and composites over the background.
Image resolve(const std::vector<std::uint8_t>& samples, int width, int height, int s,
              const RenderOptions& o);

/// `left` and `right` (of equal height) side by side in one image.
Image side_by_side(const Image& left, const Image& right);

}  // namespace warpkit::render::detail
