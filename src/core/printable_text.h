#pragma once
/// \file printable_text.h (internal)
/// Bytes from a file, made fit to quote in a one-line message (errors, `warpkit info`).

#include <string>
#include <string_view>

namespace warpkit {

/// `bytes` with every byte that is not part of printable UTF-8 written as `\xNN` (two lower-case
/// hex digits): control characters (U+0000–U+001F, U+007F, U+0080–U+009F), and each byte of a
/// malformed, overlong, surrogate or out-of-range sequence. Printable text, backslashes included,
/// is unchanged, so printable_text(printable_text(s)) == printable_text(s).
std::string printable_text(std::string_view bytes);

/// The length of `bytes` cut to at most `max` bytes without splitting a UTF-8 sequence.
std::size_t utf8_prefix_length(std::string_view bytes, std::size_t max);

}  // namespace warpkit
