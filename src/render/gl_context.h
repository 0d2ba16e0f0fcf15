#pragma once
// Internal to the renderer: the OSMesa off-screen OpenGL context (llvmpipe) one picture is drawn
// in.

#include <GL/osmesa.h>
#include <fenv.h>

#include <cstdint>
#include <vector>

namespace warpkit::render::detail {

/// Mesa's JIT code raises floating-point exceptions it does not care about (the test runner
/// traps them): hold them for the duration of the GL work, then restore the caller's state.
class FloatingPointHold {
 public:
  FloatingPointHold() { feholdexcept(&saved_); }
  ~FloatingPointHold() { fesetenv(&saved_); }
  FloatingPointHold(const FloatingPointHold&) = delete;
  FloatingPointHold& operator=(const FloatingPointHold&) = delete;

 private:
  fenv_t saved_;
};

class Context {
 public:
  /// An off-screen RGBA buffer of width × height with depth and stencil, made current.
  /// \throw Error naming OSMesa when no context can be made or bound.
  Context(int width, int height);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// RGBA bytes, row 0 at the bottom, premultiplied by alpha (the blend function keeps it so).
  const std::vector<std::uint8_t>& pixels() const { return buffer_; }

 private:
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

}  // namespace warpkit::render::detail
