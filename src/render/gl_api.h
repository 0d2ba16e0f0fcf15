#pragma once
// Internal to the renderer: the OpenGL and OSMesa entry points it calls, resolved from libOSMesa
// the first time a picture is drawn (dlopen), not when the program starts. Linking libOSMesa
// loads Mesa's llvmpipe with libLLVM, z3 and ICU into every process that links the renderer:
// on these machines that was 63 ms of start-up for every `warpkit` command, `render` or not
// (docs/performance.md, "Mesh I/O near memory speed"), and as long for `import warpkit`.
//
// Include this after the GL headers and instead of calling them directly: each name below is
// then a macro for the loaded pointer (the prototypes of GL/gl.h give the pointers their types).

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

// X(name) for every function the renderer uses; each also needs its #define below (the
// preprocessor cannot make one from the other). A name left out of the defines calls the real
// symbol, which nothing links: the build fails, never the picture.
#define WARPKIT_GL_FUNCTIONS(X)                                                                \
  X(OSMesaCreateContextAttribs) X(OSMesaDestroyContext) X(OSMesaMakeCurrent)                   \
  X(glAttachShader) X(glBindBuffer) X(glBlendFunc) X(glBufferData) X(glClear) X(glClearColor)  \
  X(glClearDepth) X(glClearStencil) X(glColor4d) X(glColorPointer) X(glCompileShader)          \
  X(glCreateProgram) X(glCreateShader) X(glCullFace) X(glDeleteBuffers) X(glDepthFunc)         \
  X(glDepthMask) X(glDisable) X(glDisableClientState) X(glDrawArrays) X(glDrawElements)        \
  X(glEnable) X(glEnableClientState) X(glFinish) X(glFrustum) X(glGenBuffers) X(glGetError)    \
  X(glGetProgramiv) X(glGetShaderInfoLog) X(glGetShaderiv) X(glGetUniformLocation)             \
  X(glLineWidth) X(glLinkProgram) X(glLoadIdentity) X(glLoadMatrixd) X(glMatrixMode)           \
  X(glNormalPointer) X(glOrtho) X(glPolygonMode) X(glPolygonOffset) X(glShaderSource)          \
  X(glStencilFunc) X(glStencilOp) X(glUniform1f) X(glUniform1i) X(glUseProgram)                \
  X(glVertexPointer) X(glViewport)

namespace warpkit::render::detail {

struct GlFunctions {
#define WARPKIT_GL_POINTER(name) decltype(&::name) name = nullptr;
  WARPKIT_GL_FUNCTIONS(WARPKIT_GL_POINTER)
#undef WARPKIT_GL_POINTER
};

/// The entry points, loaded on the first call (thread-safe).
/// \throw Error naming libOSMesa when it or one of the functions cannot be found.
const GlFunctions& gl();

}  // namespace warpkit::render::detail

#ifndef WARPKIT_GL_API_STRUCT_ONLY
// From here on a call such as glClear(…) goes through the loaded pointer (a macro does not
// expand inside its own expansion, so the member keeps its name).
#define WARPKIT_GL_CALL(name) (::warpkit::render::detail::gl().name)
#define OSMesaCreateContextAttribs WARPKIT_GL_CALL(OSMesaCreateContextAttribs)
#define OSMesaDestroyContext WARPKIT_GL_CALL(OSMesaDestroyContext)
#define OSMesaMakeCurrent WARPKIT_GL_CALL(OSMesaMakeCurrent)
#define glAttachShader WARPKIT_GL_CALL(glAttachShader)
#define glBindBuffer WARPKIT_GL_CALL(glBindBuffer)
#define glBlendFunc WARPKIT_GL_CALL(glBlendFunc)
#define glBufferData WARPKIT_GL_CALL(glBufferData)
#define glClear WARPKIT_GL_CALL(glClear)
#define glClearColor WARPKIT_GL_CALL(glClearColor)
#define glClearDepth WARPKIT_GL_CALL(glClearDepth)
#define glClearStencil WARPKIT_GL_CALL(glClearStencil)
#define glColor4d WARPKIT_GL_CALL(glColor4d)
#define glColorPointer WARPKIT_GL_CALL(glColorPointer)
#define glCompileShader WARPKIT_GL_CALL(glCompileShader)
#define glCreateProgram WARPKIT_GL_CALL(glCreateProgram)
#define glCreateShader WARPKIT_GL_CALL(glCreateShader)
#define glCullFace WARPKIT_GL_CALL(glCullFace)
#define glDeleteBuffers WARPKIT_GL_CALL(glDeleteBuffers)
#define glDepthFunc WARPKIT_GL_CALL(glDepthFunc)
#define glDepthMask WARPKIT_GL_CALL(glDepthMask)
#define glDisable WARPKIT_GL_CALL(glDisable)
#define glDisableClientState WARPKIT_GL_CALL(glDisableClientState)
#define glDrawArrays WARPKIT_GL_CALL(glDrawArrays)
#define glDrawElements WARPKIT_GL_CALL(glDrawElements)
#define glEnable WARPKIT_GL_CALL(glEnable)
#define glEnableClientState WARPKIT_GL_CALL(glEnableClientState)
#define glFinish WARPKIT_GL_CALL(glFinish)
#define glFrustum WARPKIT_GL_CALL(glFrustum)
#define glGenBuffers WARPKIT_GL_CALL(glGenBuffers)
#define glGetError WARPKIT_GL_CALL(glGetError)
#define glGetProgramiv WARPKIT_GL_CALL(glGetProgramiv)
#define glGetShaderInfoLog WARPKIT_GL_CALL(glGetShaderInfoLog)
#define glGetShaderiv WARPKIT_GL_CALL(glGetShaderiv)
#define glGetUniformLocation WARPKIT_GL_CALL(glGetUniformLocation)
#define glLineWidth WARPKIT_GL_CALL(glLineWidth)
#define glLinkProgram WARPKIT_GL_CALL(glLinkProgram)
#define glLoadIdentity WARPKIT_GL_CALL(glLoadIdentity)
#define glLoadMatrixd WARPKIT_GL_CALL(glLoadMatrixd)
#define glMatrixMode WARPKIT_GL_CALL(glMatrixMode)
#define glNormalPointer WARPKIT_GL_CALL(glNormalPointer)
#define glOrtho WARPKIT_GL_CALL(glOrtho)
#define glPolygonMode WARPKIT_GL_CALL(glPolygonMode)
#define glPolygonOffset WARPKIT_GL_CALL(glPolygonOffset)
#define glShaderSource WARPKIT_GL_CALL(glShaderSource)
#define glStencilFunc WARPKIT_GL_CALL(glStencilFunc)
#define glStencilOp WARPKIT_GL_CALL(glStencilOp)
#define glUniform1f WARPKIT_GL_CALL(glUniform1f)
#define glUniform1i WARPKIT_GL_CALL(glUniform1i)
#define glUseProgram WARPKIT_GL_CALL(glUseProgram)
#define glVertexPointer WARPKIT_GL_CALL(glVertexPointer)
#define glViewport WARPKIT_GL_CALL(glViewport)
#endif  // WARPKIT_GL_API_STRUCT_ONLY
