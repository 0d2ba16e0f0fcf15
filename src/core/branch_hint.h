#pragma once
// if (WARPKIT_UNLIKELY(c)): the condition c, hinted to the compiler as rarely true (the error
// paths of the mesh parsers' per-value loops). The core is C++17, whose grammar has no
// [[unlikely]] (C++20: clang warns, and other compilers may refuse it); GCC and clang (also
// emscripten's) take __builtin_expect, anything else the plain condition.

#if defined(__GNUC__) || defined(__clang__)
#define WARPKIT_UNLIKELY(c) __builtin_expect(static_cast<bool>(c), 0)
#else
#define WARPKIT_UNLIKELY(c) static_cast<bool>(c)
#endif
