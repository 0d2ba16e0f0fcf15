// The renderer's OpenGL entry points, loaded from libOSMesa on first use (render/gl_api.h).
// Defines no macro for the names: it fills the pointers from the real symbols.
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>
#include <type_traits>

#include "warpkit/core/errors.h"

// The struct only (render/gl_api.h would also define the call macros).
#define WARPKIT_GL_API_STRUCT_ONLY 1
#include "render/gl_api.h"

namespace warpkit::render::detail {

namespace {

GlFunctions load() {
  // Debian's libosmesa6 ships the runtime library under its soname; the unversioned name is
  // the development symlink (libosmesa6-dev), tried second.
  void* library = nullptr;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"})
    if ((library = dlopen(name, RTLD_NOW | RTLD_LOCAL))) break;
  if (!library) {
    const char* why = dlerror();
    throw Error(std::string("render: cannot load OSMesa (libOSMesa.so.8, Debian package "
                            "libosmesa6): ") + (why ? why : "not found"));
  }
  using GetProcAddress = OSMESAproc (*)(const char*);
  const auto get_proc_address =
      reinterpret_cast<GetProcAddress>(dlsym(library, "OSMesaGetProcAddress"));
  GlFunctions f;
  const auto resolve = [&](auto& pointer, const char* name) {
    void* symbol = dlsym(library, name);
    if (!symbol && get_proc_address) symbol = reinterpret_cast<void*>(get_proc_address(name));
    if (!symbol) throw Error(std::string("render: OSMesa has no ") + name);
    pointer = reinterpret_cast<std::remove_reference_t<decltype(pointer)>>(symbol);
  };
#define WARPKIT_GL_RESOLVE(name) resolve(f.name, #name);
  WARPKIT_GL_FUNCTIONS(WARPKIT_GL_RESOLVE)
#undef WARPKIT_GL_RESOLVE
  return f;  // the library stays loaded for the life of the process
}

}  // namespace

const GlFunctions& gl() {
  static const GlFunctions functions = load();  // a failed load throws, and is tried again next time
  return functions;
}

}  // namespace warpkit::render::detail
