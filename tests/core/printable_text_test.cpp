// Bytes from files quoted in messages (src/core/printable_text.h, docs/errors.md).
#include "core/printable_text.h"

#include <gtest/gtest.h>

namespace warpkit {
namespace {

TEST(PrintableTextTest, printable_utf8_is_unchanged) {
  for (const char* text : {"", "abc 123", "vertex.quality", "a\\b", "caf\xc3\xa9", "\xe2\x82\xac 5",
                           "\xf0\x9f\x99\x82", "\xc2\xa0", "\xef\xbf\xbd"})
    EXPECT_EQ(printable_text(text), text) << text;
}

TEST(PrintableTextTest, escapes_what_is_not_printable_utf8) {
  const struct {
    std::string bytes, escaped;
  } cases[] = {
      {"qu\xf6lity", "qu\\xf6lity"},                  // Latin-1, not UTF-8
      {std::string("a\0b", 3), "a\\x00b"},            // NUL
      {"line\nnext\r\t", "line\\x0anext\\x0d\\x09"},  // control characters
      {"\x7f", "\\x7f"},                              // DEL
      {"\xc2\x85", "\\xc2\\x85"},                     // U+0085, a C1 control
      {"\xc0\xaf", "\\xc0\\xaf"},                     // overlong '/'
      {"\xe0\x80\xaf", "\\xe0\\x80\\xaf"},            // overlong, 3 bytes
      {"\xed\xa0\x80", "\\xed\\xa0\\x80"},            // a UTF-16 surrogate
      {"\xf4\x90\x80\x80", "\\xf4\\x90\\x80\\x80"},   // beyond U+10FFFF
      {"\xe2\x82", "\\xe2\\x82"},                     // truncated sequence
      {"\x80x", "\\x80x"},                            // lone continuation byte
      {"\xff\xfe", "\\xff\\xfe"},
      {"\xc3\xa9\xc3", "\xc3\xa9\\xc3"},  // valid, then a cut sequence
  };
  for (const auto& c : cases) {
    EXPECT_EQ(printable_text(c.bytes), c.escaped) << c.escaped;
    EXPECT_EQ(printable_text(printable_text(c.bytes)), c.escaped)
        << "escaping twice: " << c.escaped;
  }
}

TEST(PrintableTextTest, utf8_prefix_does_not_split_a_character) {
  EXPECT_EQ(utf8_prefix_length("abcdef", 4), 4u);
  EXPECT_EQ(utf8_prefix_length("abc", 4), 3u);
  EXPECT_EQ(utf8_prefix_length("ab\xc3\xa9", 3), 2u);                // would cut é
  EXPECT_EQ(utf8_prefix_length("a\xf0\x9f\x99\x82z", 4), 1u);        // would cut a 4-byte character
  EXPECT_EQ(utf8_prefix_length("a\xf0\x9f\x99\x82z", 5), 5u);        // ends after it
  EXPECT_EQ(utf8_prefix_length("\x80\x80\x80\x80\x80\x80", 5), 5u);  // no character to keep whole
}

}  // namespace
}  // namespace warpkit
