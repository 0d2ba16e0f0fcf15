#include "core/number_text.h"

#include <fast_float/fast_float.h>
#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <limits>

namespace warpkit {

namespace {

/// The shortest round-trip digits of a finite, nonzero `value` (from {fmt}'s Dragonbox, the core
/// of its `{}`; it takes no zero), laid out as std::to_chars does: fixed, unless scientific is strictly shorter. A
/// whole number in fixed notation is written exactly (2^70 as "1180591620717411303424", not
/// padded shortest digits). The text is built in a local buffer and appended once.
template <class Real>
void append_shortest(std::string& out, Real value) {
  const auto decimal = fmt::detail::dragonbox::to_decimal(value);  // value = ±significand × 10^e
  std::uint64_t significand = decimal.significand;
  int power = decimal.exponent;
  while (significand % 10 == 0) {  // "100" is "1" × 10^2 (its small-divisor path keeps zeros)
    significand /= 10;
    ++power;
  }
  char digits[24];
  const int n =
      static_cast<int>(std::to_chars(digits, digits + sizeof digits, significand).ptr - digits);
  const int point = n + power;  // value = ±0.d1d2…dn × 10^point
  // Fixed: "123.45", "0.00012", "1200"; scientific: "1.2345e+02".
  const int exponent = point - 1;
  const int exponent_digits = std::abs(exponent) >= 100 ? 3 : 2;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + exponent_digits;
  const int fixed_length = point <= 0 ? 2 - point + n : (n <= point ? point : n + 1);
  char text[64];
  char* t = text;
  if (value < 0) *t++ = '-';
  if (fixed_length <= scientific_length && n <= point) {
    // A whole number. Below 2^digits every integer is a double (float), and no other integer
    // lies within half an ulp of it, so its shortest digits padded with zeros are exact; above,
    // the exact value's digits come from {fmt}'s fixed notation.
    constexpr Real kExactBelow =
        static_cast<Real>(std::uint64_t{1} << std::numeric_limits<Real>::digits);  // 2^53, 2^24
    if (std::fabs(value) >= kExactBelow) {
      fmt::format_to(std::back_inserter(out), FMT_COMPILE("{:.0f}"), static_cast<double>(value));
      return;
    }
    t = std::copy(digits, digits + n, t);
    t = std::fill_n(t, point - n, '0');
  } else if (fixed_length <= scientific_length) {
    if (point <= 0) {
      *t++ = '0';
      *t++ = '.';
      t = std::fill_n(t, -point, '0');
      t = std::copy(digits, digits + n, t);
    } else {
      t = std::copy(digits, digits + point, t);
      *t++ = '.';
      t = std::copy(digits + point, digits + n, t);
    }
  } else {
    *t++ = digits[0];
    if (n > 1) {
      *t++ = '.';
      t = std::copy(digits + 1, digits + n, t);
    }
    *t++ = 'e';
    *t++ = exponent < 0 ? '-' : '+';
    const int e = std::abs(exponent);
    if (e >= 100) *t++ = static_cast<char>('0' + e / 100);
    *t++ = static_cast<char>('0' + e / 10 % 10);
    *t++ = static_cast<char>('0' + e % 10);
  }
  out.append(text, static_cast<std::size_t>(t - text));
}

template <class Real>
void append_real(std::string& out, Real v) {
  if (std::isnan(v)) {
    out += std::signbit(v) ? "-nan" : "nan";
  } else if (std::isinf(v)) {
    out += v < 0 ? "-inf" : "inf";
  } else if (v == 0) {
    out += std::signbit(v) ? "-0" : "0";
  } else {
    append_shortest(out, v);
  }
}

}  // namespace

std::string number_text(double v) {
  std::string out;
  append_real(out, v);
  return out;
}

void append_number(std::string& out, double v) { append_real(out, v); }
void append_number(std::string& out, float v) { append_real(out, v); }

bool parse_number(std::string_view text, double& out) {
  const char* b = text.data();
  const char* e = b + text.size();
  const bool plus = b < e && *b == '+';
  if (plus) ++b;
  if (b == e || (plus && *b == '-')) return false;  // "+" alone and "+-1" are not numbers
  double v = 0.0;
  // fast_float gives ±inf beyond the double range and ±0 (or a subnormal) below it, as strtod.
  const auto r = fast_float::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e) return false;
  out = v;
  return true;
}

}  // namespace warpkit
