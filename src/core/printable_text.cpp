#include "core/printable_text.h"

namespace warpkit {

namespace {

bool continuation(unsigned char c) { return (c & 0xC0) == 0x80; }

/// Length of the well-formed UTF-8 sequence of a printable character at bytes[i] (i < size),
/// or 0 when that byte starts none (RFC 3629 table 3-7, control characters left out).
std::size_t printable_sequence(std::string_view bytes, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(bytes[i + k]); };
  const std::size_t left = bytes.size() - i;
  const unsigned char c = at(0);
  if (c >= 0x20 && c < 0x7F) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    if (left < 2 || !continuation(at(1))) return 0;
    return c == 0xC2 && at(1) < 0xA0 ? 0 : 2;  // C2 80..C2 9F: the C1 controls
  }
  if (c >= 0xE0 && c <= 0xEF) {
    if (left < 3 || !continuation(at(1)) || !continuation(at(2))) return 0;
    if (c == 0xE0 && at(1) < 0xA0) return 0;   // overlong
    if (c == 0xED && at(1) >= 0xA0) return 0;  // UTF-16 surrogates
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (left < 4 || !continuation(at(1)) || !continuation(at(2)) || !continuation(at(3))) return 0;
    if (c == 0xF0 && at(1) < 0x90) return 0;   // overlong
    if (c == 0xF4 && at(1) >= 0x90) return 0;  // beyond U+10FFFF
    return 4;
  }
  return 0;
}

}  // namespace

std::string printable_text(std::string_view bytes) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = printable_sequence(bytes, i);
    if (n > 0) {
      out.append(bytes, i, n);
      i += n;
      continue;
    }
    const auto c = static_cast<unsigned char>(bytes[i++]);
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 15];
  }
  return out;
}

std::size_t utf8_prefix_length(std::string_view bytes, std::size_t max) {
  if (bytes.size() <= max) return bytes.size();
  std::size_t n = max;
  // Back up over at most 3 continuation bytes to the start of the sequence they belong to.
  for (int k = 0; k < 3 && n > 0 && continuation(static_cast<unsigned char>(bytes[n])); ++k) --n;
  return continuation(static_cast<unsigned char>(bytes[n])) ? max : n;
}

}  // namespace warpkit
