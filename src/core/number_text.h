#pragma once
/// \file number_text.h (internal)
/// The one number formatter and the one number parser of warpkit's text (messages, mesh and
/// surface files, `warpkit info`, the CLI), on {fmt} and fast_float so they build where the C++
/// library has no floating-point std::to_chars / std::from_chars (Emscripten 3.1.6's libc++ 13).
///
/// Format (docs/errors.md, "Numbers"): the shortest digits that read back as exactly the same
/// value (round to nearest), in fixed notation unless scientific notation is strictly shorter;
/// scientific is `d[.ddd]e±XX` with at least two exponent digits. This is the text of C++17's
/// `std::to_chars(first, last, value)`: 100 → "100", 0.1 → "0.1", 100000 → "1e+05",
/// 0.0001 → "1e-04", 1e-300 → "1e-300", -0.0 → "-0", and "inf", "-inf", "nan", "-nan".

#include <string>
#include <string_view>

namespace warpkit {

/// The shortest text that reads back as exactly `v` (the format above).
std::string number_text(double v);
/// Appends number_text(v) to `out`.
void append_number(std::string& out, double v);
/// Appends the shortest text that reads back as exactly the float `v` (as a float).
void append_number(std::string& out, float v);

/// Parses the whole of `text` as a decimal number: an optional '+' or '-', digits with an optional
/// '.' and exponent (`1`, `-2.5`, `.5`, `5.`, `1e-3`), or `inf`, `infinity`, `nan`, `nan(...)` in
/// any case. No whitespace, no hexadecimal. A number beyond the double range reads as ±inf (or ±0
/// below it), as strtod gives, so the caller's finiteness check reports it. Returns false, leaving
/// `out` unchanged, when the text is not such a number.
bool parse_number(std::string_view text, double& out);

}  // namespace warpkit
