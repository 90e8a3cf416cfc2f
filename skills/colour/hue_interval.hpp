#pragma once
// A closed interval of hue values on the 0..179 scale (2 degrees a unit),
// possibly wrapping past 179 to 0 when it is circular (lo > hi).
#include <string>

namespace fv {

constexpr int kHueLevels = 180;

struct HueInterval {
  int lo = 0;  ///< first hue value inside, 0..179
  int hi = 0;  ///< last hue value inside, 0..179; hi < lo means it wraps

  bool wraps() const { return hi < lo; }
  bool contains(int hue) const {
    return wraps() ? (hue >= lo || hue <= hi) : (hue >= lo && hue <= hi);
  }
  /// Hue values inside, counting both ends.
  int size() const { return wraps() ? kHueLevels - lo + hi + 1 : hi - lo + 1; }
  /// Centre on the circle, 0..179 (rounded down).
  int centre() const { return (lo + (size() - 1) / 2) % kHueLevels; }
  bool operator==(const HueInterval& o) const { return lo == o.lo && hi == o.hi; }
};

/// Signed shortest distance a -> b on the hue circle, in -89..90.
int circularHueDistance(int a, int b);

/// "[lo,hi]" as it is printed everywhere.
std::string toString(const HueInterval& interval);

}  // namespace fv
