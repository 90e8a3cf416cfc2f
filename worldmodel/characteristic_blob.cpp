#include "worldmodel/characteristic_blob.hpp"

#include <cstdint>

#include "worldmodel/storage_failure.hpp"

namespace fv {
namespace {

constexpr unsigned char kFormat = 1;

// Signed steps as unsigned numbers, small either way: 0, -1, 1, -2 ... -> 0, 1, 2, 3 ...
std::uint64_t zigzag(std::int64_t v) { return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63); }
std::int64_t unzigzag(std::uint64_t u) { return static_cast<std::int64_t>(u >> 1) ^ -static_cast<std::int64_t>(u & 1); }

void putVarint(std::vector<unsigned char>& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<unsigned char>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<unsigned char>(value));
}

/// The varint at `at` (advanced past it); StorageFailure when cut short or
/// longer than 64 bits.
std::uint64_t takeVarint(const std::vector<unsigned char>& in, std::size_t& at, const std::string& what) {
  std::uint64_t value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (at >= in.size()) throw StorageFailure("corrupt " + what + " in the world model: a number is cut short");
    const unsigned char byte = in[at++];
    value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
    if (!(byte & 0x80)) return value;
  }
  throw StorageFailure("corrupt " + what + " in the world model: a number longer than 64 bits");
}

}  // namespace

std::vector<unsigned char> encodeCharacteristic(const std::vector<CharacteristicCount>& samples) {
  std::vector<unsigned char> out{kFormat};
  out.reserve(1 + 2 * samples.size());
  std::int64_t n = 0, missing = 0;
  for (const CharacteristicCount& c : samples) {
    const std::int64_t m = c.segmented - c.surrounded;  // validate(): 0 <= n8 <= n
    putVarint(out, zigzag(c.segmented - n));
    putVarint(out, zigzag(m - missing));
    n = c.segmented;
    missing = m;
  }
  return out;
}

std::vector<CharacteristicCount> decodeCharacteristic(const std::vector<unsigned char>& blob, const std::string& what) {
  if (blob.empty() || blob[0] != kFormat)
    throw StorageFailure("corrupt " + what + " in the world model: expected format byte " + std::to_string(kFormat) +
                         ", got " + (blob.empty() ? std::string("an empty blob") : std::to_string(blob[0])));
  std::vector<CharacteristicCount> samples;
  std::int64_t n = 0, missing = 0;
  for (std::size_t at = 1; at < blob.size();) {
    n += unzigzag(takeVarint(blob, at, what));
    missing += unzigzag(takeVarint(blob, at, what));
    if (n < 0 || missing < 0 || missing > n)
      throw StorageFailure("corrupt " + what + " in the world model: a sample with n8 > n or n < 0");
    samples.push_back({n, n - missing});
  }
  return samples;
}

}  // namespace fv
