#pragma once
// Skipping runs of one byte value a block at a time: most of a ROI is
// background (achromatic codes, pixels no object owns), and a pass that
// only has work on the other pixels can step over 16 of them in one test.
#include <cstdint>
#include <cstring>

namespace fv {

/// True when the 16 bytes from `p` on all equal `value`.
inline bool sixteenOf(const std::uint8_t* p, std::uint8_t value) {
  std::uint64_t a, b;
  std::memcpy(&a, p, 8);
  std::memcpy(&b, p + 8, 8);
  const std::uint64_t all = 0x0101010101010101ull * value;
  return ((a ^ all) | (b ^ all)) == 0;
}

}  // namespace fv
