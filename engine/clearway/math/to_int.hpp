// Float-to-integer conversions that are defined for every input.
//
// Converting a floating-point value outside the target's range to an integer is undefined behaviour
// (C++20 [conv.fpint]/1), and counts computed from file data (a road's length over a step, a box over a
// cell) can be anything. These clamp in floating point first, then convert; NaN gives `lo`.
#pragma once

#include <cmath>

namespace cw::math {

// v truncated towards zero into [lo, hi].
constexpr int clamp_to_int(double v, int lo, int hi) {
  if (!(v >= static_cast<double>(lo))) return lo;  // also NaN
  if (v >= static_cast<double>(hi)) return hi;
  return static_cast<int>(v);
}

// ⌈v⌉ clamped into [lo, hi].
inline int ceil_to_int(double v, int lo, int hi) { return clamp_to_int(std::ceil(v), lo, hi); }
// ⌊v⌋ clamped into [lo, hi].
inline int floor_to_int(double v, int lo, int hi) { return clamp_to_int(std::floor(v), lo, hi); }

}  // namespace cw::math
