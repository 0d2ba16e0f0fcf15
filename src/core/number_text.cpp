#include "core/number_text.h"

#include <fast_float/fast_float.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <iterator>

namespace warpkit {

namespace {

/// Lays out the shortest digits that {fmt} found (its `{}` text: "-1.25e-07", "100", "0.001")
/// as std::to_chars does: fixed, unless scientific is strictly shorter. A whole number in fixed
/// notation is written exactly (2^70 as "1180591620717411303424", not padded shortest digits).
void append_shortest(std::string& out, std::string_view fmt_text, double value) {
  std::size_t i = 0;
  const bool negative = fmt_text[0] == '-';
  if (negative) ++i;
  // The significant digits and the decimal exponent of the first one: value = 0.d1d2… × 10^(point).
  std::string digits;
  int point = 0;
  bool before_dot = true;
  for (; i < fmt_text.size() && fmt_text[i] != 'e'; ++i) {
    const char c = fmt_text[i];
    if (c == '.') {
      before_dot = false;
      continue;
    }
    if (digits.empty() && c == '0') {  // leading zeros: "0.001" has point -2
      if (!before_dot) --point;
      continue;
    }
    digits += c;
    if (before_dot) ++point;
  }
  if (i < fmt_text.size()) {  // "e-07", "e+16"
    const bool negative_exponent = fmt_text[i + 1] == '-';
    int exponent = 0;
    for (i += 2; i < fmt_text.size(); ++i) exponent = 10 * exponent + (fmt_text[i] - '0');
    point += negative_exponent ? -exponent : exponent;
  }
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();  // "100" is "1" × 10^3
  if (digits.empty()) {                                                 // zero
    out += negative ? "-0" : "0";
    return;
  }
  const int n = static_cast<int>(digits.size());
  // Fixed: "123.45", "0.00012", "1200"; scientific: "1.2345e+02".
  const int exponent = point - 1;
  const int exponent_digits = std::abs(exponent) >= 100 ? 3 : 2;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + exponent_digits;
  const int fixed_length = point <= 0 ? 2 - point + n : (n <= point ? point : n + 1);
  if (fixed_length <= scientific_length && n <= point) {
    fmt::format_to(std::back_inserter(out), "{:.0f}", value);  // exact, with its sign
    return;
  }
  if (negative) out += '-';
  if (fixed_length <= scientific_length) {
    if (point <= 0) {
      out += "0.";
      out.append(static_cast<std::size_t>(-point), '0');
      out += digits;
    } else {
      out.append(digits, 0, static_cast<std::size_t>(point));
      out += '.';
      out.append(digits, static_cast<std::size_t>(point), std::string::npos);
    }
    return;
  }
  out += digits[0];
  if (n > 1) {
    out += '.';
    out.append(digits, 1, std::string::npos);
  }
  out += exponent < 0 ? "e-" : "e+";
  const int e = std::abs(exponent);
  if (e < 10) out += '0';
  out += std::to_string(e);
}

template <class Real>
void append_real(std::string& out, Real v) {
  if (std::isnan(v)) {
    out += std::signbit(v) ? "-nan" : "nan";
  } else if (std::isinf(v)) {
    out += v < 0 ? "-inf" : "inf";
  } else {
    // {fmt}'s `{}` gives the shortest round-trip digits (Dragonbox); only the layout is ours.
    char buffer[64];
    const auto end = fmt::format_to_n(buffer, sizeof buffer, "{}", v).out;
    append_shortest(out, std::string_view(buffer, static_cast<std::size_t>(end - buffer)),
                    static_cast<double>(v));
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
