# The editor's WebAssembly module (docs/editor.md): the warpkit library and a thin embind layer,
# one ES module (warpkit_core.mjs + warpkit_core.wasm) loaded by the editor's Web Worker; Node
# (web/tests/core_vs_cli.test.mjs) loads it by passing the .wasm bytes as `wasmBinary`.
add_executable(warpkit_core warpkit_core.cpp)
target_link_libraries(warpkit_core PRIVATE warpkit)
target_compile_options(warpkit_core PRIVATE -Wall -Wextra)
set_target_properties(warpkit_core PROPERTIES SUFFIX ".mjs")
target_link_options(warpkit_core PRIVATE
  --bind -fexceptions
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createWarpkitCore
  -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  -sFILESYSTEM=0 -sDYNAMIC_EXECUTION=0)
