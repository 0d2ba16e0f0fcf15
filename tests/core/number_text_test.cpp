// The one number formatter and parser (src/core/number_text.h, docs/errors.md "Numbers").
#include "core/number_text.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace warpkit {
namespace {

// Random finite doubles: every exponent and mantissa (the exponent field is never all ones, so no
// NaN, which the test runner's floating-point traps would turn into a crash when compared).
double random_finite_double(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    if (((bits >> 52) & 0x7FF) == 0x7FF) continue;
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
}
float random_finite_float(std::mt19937_64& rng) {
  for (;;) {
    const auto bits = static_cast<std::uint32_t>(rng());
    if (((bits >> 23) & 0xFF) == 0xFF) continue;
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
}
// Decimal numbers as people write them (-1e6 … 1e6 with up to 24 decimals), and whole numbers.
double random_decimal(std::mt19937_64& rng) {
  const auto mantissa = static_cast<double>(static_cast<std::int64_t>(rng() % 2000001) - 1000000);
  return mantissa / std::pow(10.0, static_cast<double>(rng() % 25));
}

std::string text_of(float v) {
  std::string out;
  append_number(out, v);
  return out;
}

TEST(NumberTextTest, shortest_text_examples) {
  EXPECT_EQ(number_text(100), "100");
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(1e-300), "1e-300");
  EXPECT_EQ(number_text(0.5), "0.5");
  EXPECT_EQ(number_text(-1), "-1");
  EXPECT_EQ(number_text(1234.5), "1234.5");
  EXPECT_EQ(number_text(0.001), "0.001");
  // Scientific only where it is strictly shorter (the std::to_chars rule).
  EXPECT_EQ(number_text(10000), "10000");
  EXPECT_EQ(number_text(100000), "1e+05");
  EXPECT_EQ(number_text(0.0001), "1e-04");
  EXPECT_EQ(number_text(1.5e-7), "1.5e-07");
  EXPECT_EQ(number_text(1e16), "1e+16");
  EXPECT_EQ(number_text(0.0), "0");
  EXPECT_EQ(number_text(-0.0), "-0");
  EXPECT_EQ(number_text(5e-324), "5e-324");
  EXPECT_EQ(number_text(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
  // A whole number in fixed notation is written exactly, not as padded shortest digits.
  EXPECT_EQ(number_text(std::ldexp(1.0, 70)), "1180591620717411303424");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(number_text(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::quiet_NaN()), "-nan");
  EXPECT_EQ(text_of(0.1f), "0.1");
  EXPECT_EQ(text_of(16777216.0f), "16777216");
  std::string appended = "x = ";
  append_number(appended, 2.5);
  EXPECT_EQ(appended, "x = 2.5");
}

TEST(NumberTextTest, reads_back_exactly) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const double v = i % 2 ? random_finite_double(rng) : random_decimal(rng);
    const std::string text = number_text(v);
    double back = 0.0;
    ASSERT_TRUE(parse_number(text, back)) << "i = " << i << ": " << text;
    ASSERT_EQ(std::memcmp(&back, &v, sizeof v), 0) << "i = " << i << ": " << text;
  }
}

#if defined(__cpp_lib_to_chars)
// The mesh and surface writers wrote std::to_chars' text before {fmt}: the same bytes, where the
// standard library has floating-point to_chars to compare with (an independent implementation).
TEST(NumberTextTest, same_text_as_std_to_chars) {
  std::mt19937_64 rng(11);
  char buffer[64];
  for (int i = 0; i < 200000; ++i) {
    const double v = i % 3 == 0   ? random_finite_double(rng)
                     : i % 3 == 1 ? random_decimal(rng)
                                  : std::ldexp(static_cast<double>(rng() >> 11),
                                               static_cast<int>(rng() % 200) - 100);
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    ASSERT_EQ(number_text(v), std::string(buffer, r.ptr)) << "i = " << i;
    const float f = random_finite_float(rng);
    const auto rf = std::to_chars(buffer, buffer + sizeof buffer, f);
    ASSERT_EQ(text_of(f), std::string(buffer, rf.ptr)) << "i = " << i;
  }
  // Whole numbers on both sides of 2^53 (2^24 for float), where the formatter switches from its
  // shortest digits padded with zeros to the exact fixed digits.
  for (int k = -3000; k <= 3000; ++k) {
    for (const double base : {0x1p53, 0x1p54, 0x1p60, 1e15, 1e16, 1e17}) {
      const double v = base + k * (base >= 0x1p53 ? base * 0x1p-52 : 1.0);
      const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
      ASSERT_EQ(number_text(v), std::string(buffer, r.ptr)) << "v = " << r.ptr;
      const auto rn = std::to_chars(buffer, buffer + sizeof buffer, -v);
      ASSERT_EQ(number_text(-v), std::string(buffer, rn.ptr));
    }
    for (const float base : {0x1p24f, 0x1p25f, 1e7f, 1e8f}) {
      const float f = base + static_cast<float>(k) * (base >= 0x1p24f ? base * 0x1p-23f : 1.0f);
      const auto rf = std::to_chars(buffer, buffer + sizeof buffer, f);
      ASSERT_EQ(text_of(f), std::string(buffer, rf.ptr)) << "f = " << f;
    }
  }
}
#endif

TEST(NumberTextTest, parse_number_grammar) {
  const struct {
    const char* text;
    double value;
  } accepted[] = {{"1", 1},     {"+1", 1},      {"-2.5", -2.5},  {".5", 0.5},
                  {"5.", 5},    {"1e-3", 1e-3}, {"1E+3", 1e3},   {"0.1", 0.1},
                  {"-0", -0.0}, {"007", 7},     {"1e-400", 0.0}, {"4.9e-324", 5e-324}};
  for (const auto& a : accepted) {
    double v = -7;
    EXPECT_TRUE(parse_number(a.text, v)) << a.text;
    EXPECT_EQ(v, a.value) << a.text;
  }
  double v = 0;
  EXPECT_TRUE(parse_number("-0", v));
  EXPECT_TRUE(std::signbit(v));
  for (const char* text : {"inf", "+inf", "Infinity", "1e999"}) {
    EXPECT_TRUE(parse_number(text, v)) << text;
    EXPECT_EQ(v, std::numeric_limits<double>::infinity()) << text;
  }
  EXPECT_TRUE(parse_number("-INF", v));
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
  for (const char* text : {"nan", "NaN", "-nan", "nan(123)"}) {
    EXPECT_TRUE(parse_number(text, v)) << text;
    EXPECT_TRUE(std::isnan(v)) << text;
  }
  // Not numbers: `out` is left as it was.
  for (const char* text : {"", "+", "-", "+-1", "-+1", "--1", " 1", "1 ", "1e", "1e+", "0x1p3",
                           "abc", "1,5", "1.2.3", "in", "e5", "."}) {
    v = 42;
    EXPECT_FALSE(parse_number(text, v)) << '"' << text << '"';
    EXPECT_EQ(v, 42) << '"' << text << '"';
  }
}

}  // namespace
}  // namespace warpkit
