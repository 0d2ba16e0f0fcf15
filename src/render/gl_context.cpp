#include "render/gl_context.h"
#include "render/gl_api.h"  // last: the GL names become the loaded pointers

#include <GL/gl.h>

#include <string>

#include "warpkit/core/errors.h"
#include "warpkit/render/render.h"

namespace warpkit::render {

namespace detail {

Context::Context(int width, int height) : buffer_(static_cast<std::size_t>(4) * width * height) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_)
    throw Error(
        "render: OSMesa could not create an off-screen OpenGL context (Mesa llvmpipe, "
        "libosmesa6)");
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context_);
    throw Error("render: OSMesa could not bind a " + std::to_string(width) + "x" +
                std::to_string(height) + " buffer");
  }
}
Context::~Context() {
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(context_);
}

}  // namespace detail

void check_renderer() {
  detail::FloatingPointHold hold;
  const detail::Context context(1, 1);
}

}  // namespace warpkit::render
