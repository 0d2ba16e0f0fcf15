#include "warpkit/core/keys.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<keys>", path, message);
}

}  // namespace

const char* key_interp_name(KeyInterp interp) {
  switch (interp) {
    case KeyInterp::linear:
      return "linear";
    case KeyInterp::smooth:
      return "smooth";
    case KeyInterp::step:
      break;
  }
  return "step";
}

KeyTrack::KeyTrack(std::vector<Key> keys, KeyInterp interp, double lo, double hi)
    : keys_(std::move(keys)), interp_(interp) {
  if (keys_.empty()) fail("", "needs at least one key");
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    const Key& k = keys_[i];
    if (!std::isfinite(k.t)) fail(at + "[0]", "t is not finite");
    if (!std::isfinite(k.value)) fail(at + "[1]", "value is not finite");
    if (k.t < lo || k.t > hi)
      fail(at + "[0]", "t must be in [" + number_text(lo) + ", " + number_text(hi) + "], got " +
                           number_text(k.t));
    if (i > 0 && !(k.t > keys_[i - 1].t))
      fail(at + "[0]", "t must increase from key to key, got " + number_text(k.t) + " after " +
                           number_text(keys_[i - 1].t));
  }
  slopes();
}

void KeyTrack::slopes() {
  const std::size_t n = keys_.size();
  slopes_.assign(n, 0.0);
  if (interp_ != KeyInterp::smooth) return;
  // Fritsch–Butland: m_i = 3(h_{i−1} + h_i) / ((2h_i + h_{i−1})/δ_{i−1} + (h_i + 2h_{i−1})/δ_i)
  // where the secants δ_{i−1}, δ_i have the same strict sign, else 0; m = 0 at the end keys so
  // the curve joins the constant extension C¹ (issue 10, "Keys along a curve").
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = keys_[i].t - keys_[i - 1].t, h1 = keys_[i + 1].t - keys_[i].t;
    const double d0 = (keys_[i].value - keys_[i - 1].value) / h0;
    const double d1 = (keys_[i + 1].value - keys_[i].value) / h1;
    if (d0 == 0 || d1 == 0 || (d0 > 0) != (d1 > 0)) continue;
    slopes_[i] = 3 * (h0 + h1) / ((2 * h1 + h0) / d0 + (h1 + 2 * h0) / d1);
  }
}

bool KeyTrack::constant() const {
  for (const Key& k : keys_)
    if (k.value != keys_[0].value) return false;
  return true;
}

void KeyTrack::evaluate(double t, double& value, double& derivative) const {
  derivative = 0;
  if (!(t > keys_.front().t)) {
    value = keys_.front().value;
    return;
  }
  if (!(t < keys_.back().t)) {
    value = keys_.back().value;
    return;
  }
  // Interval i: keys_[i].t ≤ t < keys_[i + 1].t.
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double x, const Key& k) { return x < k.t; });
  const std::size_t i = static_cast<std::size_t>(next - keys_.begin()) - 1;
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double h = b.t - a.t, x = (t - a.t) / h;
  switch (interp_) {
    case KeyInterp::step:
      value = a.value;
      return;
    case KeyInterp::linear:
      value = a.value + x * (b.value - a.value);
      derivative = (b.value - a.value) / h;
      return;
    case KeyInterp::smooth:
      break;
  }
  // Cubic Hermite on [a.t, b.t] with slopes m_i, m_{i+1} (Fritsch & Carlson eq. 2).
  const double ma = slopes_[i] * h, mb = slopes_[i + 1] * h, dv = b.value - a.value;
  const double x2 = x * x, x3 = x2 * x;
  value = a.value + dv * (3 * x2 - 2 * x3) + ma * (x3 - 2 * x2 + x) + mb * (x3 - x2);
  derivative = (dv * (6 * x - 6 * x2) + ma * (3 * x2 - 4 * x + 1) + mb * (3 * x2 - 2 * x)) / h;
}

double KeyTrack::value(double t) const {
  double v, d;
  evaluate(t, v, d);
  return v;
}

double KeyTrack::derivative(double t) const {
  double v, d;
  evaluate(t, v, d);
  return d;
}

}  // namespace warpkit
