#pragma once
/// \file keys.h
/// Keys: a value given at a few positions t and interpolated between them (issue 10: twist,
/// scale and radius along a curve, t the arc-length fraction; issue 13: the same track shape
/// over time). Constant before the first and after the last key.
/// `smooth` is the C¹ monotone cubic Hermite of Fritsch & Carlson with the Fritsch–Butland
/// slopes (SciPy's PCHIP in the interior, slope 0 at the end keys).
/// \cite fritsch1980monotone, \cite fritsch1984method

#include <cstddef>
#include <vector>

namespace warpkit {

/// How values between two keys are found (rig field `interp`).
enum class KeyInterp {
  linear,  ///< straight line between the keys
  smooth,  ///< monotone C¹ cubic Hermite (Fritsch–Butland slopes)
  step,    ///< the value of the key before (a jump at each key)
};

/// One key: a position and a value.
struct Key {
  double t = 0;      ///< position (an arc-length fraction in [0, 1] along a curve)
  double value = 0;  ///< in the unit of the track (radians for twists, a factor for scales)
};

class KeyTrack {
 public:
  /// A track with one key at 0 of value `value`: constant.
  explicit KeyTrack(double value = 0) : keys_{{0, value}} { slopes(); }
  /// \throw InputError (file "<keys>", path "[i][0]" of the offending key, or "" when there is
  /// no key) unless there is at least one key, every t and value is finite, every t lies in
  /// [lo, hi] and the t strictly increase.
  KeyTrack(std::vector<Key> keys, KeyInterp interp, double lo = 0, double hi = 1);

  const std::vector<Key>& keys() const { return keys_; }
  KeyInterp interp() const { return interp_; }
  /// True when every key has the same value (the track is that constant everywhere).
  bool constant() const;

  /// The value at t: the first key's value for t ≤ t₀, the last key's for t ≥ t_last.
  double value(double t) const;
  /// dvalue/dt: 0 outside the keys and for `step`; at a key, the slope of the interval after
  /// it (linear), the key's Hermite slope (smooth).
  double derivative(double t) const;
  /// Value and derivative together (one interval search).
  void evaluate(double t, double& value, double& derivative) const;

 private:
  void slopes();
  std::vector<Key> keys_;
  KeyInterp interp_ = KeyInterp::linear;
  std::vector<double> slopes_;  ///< m_i of `smooth`, one per key
};

/// "linear", "smooth", "step".
const char* key_interp_name(KeyInterp interp);

}  // namespace warpkit
