#include "skills/segmentation/characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"
#include "skills/colour/colour.hpp"
#include "skills/segmentation/byte_runs.hpp"

namespace fv {
namespace {

void requireCodes(const cv::Mat& codes) {
  requireImage(codes, "hue codes", {CV_8UC1}, EmptyImage::allowed);  // too small: below
  if (codes.rows < 3 || codes.cols < 3)
    throw InvalidInput("the ROI must be at least 3x3 pixels to have an inside, got " +
                       std::to_string(codes.cols) + "x" + std::to_string(codes.rows));
}

Characteristic assemble(const SweepSpec& spec, const std::vector<std::int64_t>& n,
                        const std::vector<std::int64_t>& n8) {
  Characteristic out(spec.increments());
  for (int i = 0; i < spec.increments(); ++i)
    out[i] = {i, spec.intervalAt(i), n[i], n8[i], uncertaintyOf(n[i], n8[i])};
  return out;
}

// Adds 1 to every increment in [start, end] (start may be negative on a
// circular sweep). The array has room for two turns of the circle so a
// wrapping range needs no split; fold() adds the second turn to the first.
inline void addRange(std::int64_t* diff, int start, int end, int turn) {
  const int shift = start < 0 ? turn : 0;
  ++diff[start + shift];
  --diff[end + shift + 1];
}

std::vector<std::int64_t> integrate(const std::vector<std::int64_t>& diff, int increments,
                                    bool circular) {
  std::vector<std::int64_t> counts(increments, 0);
  std::int64_t running = 0;
  for (int k = 0; k < static_cast<int>(diff.size()); ++k) {
    running += diff[k];
    if (k < increments)
      counts[k] += running;
    else if (circular && k < 2 * increments)
      counts[k - increments] += running;
  }
  return counts;
}

/// (h + 90) mod 180, achromatic stays achromatic: a neighbourhood that
/// straddles the 179 -> 0 seam is contiguous in the rotated codes. Codes
/// above 179 other than kAchromatic are not hues and stay as they are.
inline int rotatedHalfTurn(int code) {
  if (code >= kHueLevels) return code;
  return code < kHueLevels / 2 ? code + kHueLevels / 2 : code - kHueLevels / 2;  // no division per code
}

/// The 3x3 minimum and maximum of every inside pixel of one row, as
/// erosion and dilation would give them: a column pass over the three code
/// rows, then a 3-tap pass along the row, both on 16 codes a step with
/// OpenCV's universal intrinsics (vectorised whatever the compiler's cost
/// model says). `Map` is applied to each code first (the half turn).
struct RowRanges {
  std::vector<std::uint8_t> columnLow, columnHigh, low, high;
  explicit RowRanges(int cols) : columnLow(cols), columnHigh(cols), low(cols), high(cols) {}

  template <class Map>
  void measure(const std::uint8_t* const rows[3], int cols, const Map& map) {
    int x = 0;
#if CV_SIMD128
    for (; x + 16 <= cols; x += 16) {
      const cv::v_uint8x16 a = map(cv::v_load(rows[0] + x)), b = map(cv::v_load(rows[1] + x)),
                           c = map(cv::v_load(rows[2] + x));
      cv::v_store(&columnLow[x], cv::v_min(a, cv::v_min(b, c)));
      cv::v_store(&columnHigh[x], cv::v_max(a, cv::v_max(b, c)));
    }
#endif
    for (; x < cols; ++x) {
      const std::uint8_t a = map(rows[0][x]), b = map(rows[1][x]), c = map(rows[2][x]);
      columnLow[x] = std::min(a, std::min(b, c));
      columnHigh[x] = std::max(a, std::max(b, c));
    }
    x = 1;
#if CV_SIMD128
    for (; x + 17 <= cols; x += 16) {
      cv::v_store(&low[x], cv::v_min(cv::v_load(&columnLow[x - 1]),
                                     cv::v_min(cv::v_load(&columnLow[x]), cv::v_load(&columnLow[x + 1]))));
      cv::v_store(&high[x], cv::v_max(cv::v_load(&columnHigh[x - 1]),
                                      cv::v_max(cv::v_load(&columnHigh[x]), cv::v_load(&columnHigh[x + 1]))));
    }
#endif
    for (; x + 1 < cols; ++x) {
      low[x] = std::min(columnLow[x - 1], std::min(columnLow[x], columnLow[x + 1]));
      high[x] = std::max(columnHigh[x - 1], std::max(columnHigh[x], columnHigh[x + 1]));
    }
  }
};

/// The codes as they are.
struct Plain {
  std::uint8_t operator()(std::uint8_t v) const { return v; }
#if CV_SIMD128
  cv::v_uint8x16 operator()(const cv::v_uint8x16& v) const { return v; }
#endif
};

/// The half turn of rotatedHalfTurn, 16 codes at once.
struct HalfTurn {
  std::uint8_t operator()(std::uint8_t v) const { return static_cast<std::uint8_t>(rotatedHalfTurn(v)); }
#if CV_SIMD128
  cv::v_uint8x16 operator()(const cv::v_uint8x16& v) const {
    const cv::v_uint8x16 half = cv::v_setall_u8(kHueLevels / 2), levels = cv::v_setall_u8(kHueLevels);
    return cv::v_select(v < half, v + half, cv::v_select(v < levels, v - half, v));
  }
#endif
};

/// True when some inside pixel of the row has a chromatic 3x3 wider than
/// the interval: only then does a circular sweep need the half-turned
/// ranges (a neighbourhood across the 179 -> 0 seam). Most rows have none.
bool needsHalfTurn(const RowRanges& plain, int cols, int width) {
  int x = 1;
#if CV_SIMD128
  const cv::v_uint8x16 achromatic = cv::v_setall_u8(kAchromatic), w = cv::v_setall_u8(static_cast<std::uint8_t>(width));
  for (; x + 17 <= cols; x += 16) {
    const cv::v_uint8x16 hi = cv::v_load(&plain.high[x]), lo = cv::v_load(&plain.low[x]);
    if (cv::v_check_any((hi != achromatic) & ((hi - lo) > w))) return true;  // hi >= lo: no wrap
  }
#endif
  for (; x + 1 < cols; ++x)
    if (plain.high[x] != kAchromatic && plain.high[x] - plain.low[x] > width) return true;
  return false;
}

/// True when the `count` codes from `p` on are all achromatic.
bool allAchromatic(const std::uint8_t* p, int count) {
  int x = 0;
  for (; x + 16 <= count; x += 16)
    if (!sixteenOf(p + x, kAchromatic)) return false;
  for (; x < count; ++x)
    if (p[x] != kAchromatic) return false;
  return true;
}

/// One pixel of the pass: `lo`, `hi` are its 3x3 minimum and maximum,
/// `rlo`, `rhi` those of the half-turned codes (circular sweeps only).
/// Adds its increments of being surrounded to the difference array `diff`.
inline void addSurrounded(std::int64_t* diff, int lo, int hi, int rlo, int rhi, const SweepSpec& spec) {
  const int w = spec.width;
  const int turn = kHueLevels;
  if (hi == kAchromatic) return;  // an achromatic pixel in the 3x3
  if (hi - lo <= w) {
    if (spec.circular)
      addRange(diff, hi - w, lo, turn);
    else
      addRange(diff, std::max(hi - w, 0), std::min<int>(lo, spec.increments() - 1), 0);
    return;
  }
  if (!spec.circular || rhi - rlo > w) return;
  // Back from the rotated circle: subtract the half turn.
  int start = rhi - w - kHueLevels / 2;
  int end = rlo - kHueLevels / 2;
  if (end < 0) { start += kHueLevels; end += kHueLevels; }
  addRange(diff, start, end, turn);
}

}  // namespace

HueInterval SweepSpec::intervalAt(int increment) const {
  return {increment, (increment + width) % kHueLevels};
}

void SweepSpec::validate() const {
  if (width < kMinWidth || width > kMaxWidth)
    throw InvalidInput("interval width must be in [" + std::to_string(kMinWidth) + "," +
                       std::to_string(kMaxWidth) + "], got " + std::to_string(width));
}

double uncertaintyOf(std::int64_t segmented, std::int64_t surrounded) {
  if (surrounded == 0) return 0.0;
  return -std::log2(static_cast<double>(surrounded) / static_cast<double>(segmented));
}

Characteristic characteristicReferenceSweep(const cv::Mat& codes, const SweepSpec& spec) {
  requireCodes(codes);
  spec.validate();
  std::vector<std::int64_t> n(spec.increments(), 0), n8(spec.increments(), 0);
  for (int i = 0; i < spec.increments(); ++i) {
    const HueInterval interval = spec.intervalAt(i);
    auto segmented = [&](int y, int x) {
      const int c = codes.at<std::uint8_t>(y, x);
      return c != kAchromatic && interval.contains(c);
    };
    for (int y = 1; y < codes.rows - 1; ++y)
      for (int x = 1; x < codes.cols - 1; ++x) {
        if (!segmented(y, x)) continue;
        ++n[i];
        bool all = true;
        for (int dy = -1; dy <= 1 && all; ++dy)
          for (int dx = -1; dx <= 1 && all; ++dx) all = segmented(y + dy, x + dx);
        if (all) ++n8[i];
      }
  }
  return assemble(spec, n, n8);
}

Characteristic characteristicOnePass(const cv::Mat& codes, const SweepSpec& spec) {
  std::vector<std::int64_t> histogram;
  return characteristicOnePass(codes, spec, histogram);
}

Characteristic characteristicOnePass(const cv::Mat& codes, const SweepSpec& spec,
                                     std::vector<std::int64_t>& insideHistogram) {
  requireCodes(codes);
  spec.validate();
  const int w = spec.width;
  const int increments = spec.increments();
  // Row by row: the 3x3 minimum and maximum of the inside (and of the
  // half-turned codes, on a circular sweep) in row buffers instead of
  // eroded and dilated images.
  const int cols = codes.cols;
  RowRanges plain(cols), turned(spec.circular ? cols : 0);
  // One histogram and one difference array: achromatic codes, the long
  // runs of one value that chained each increment on the last, are never
  // counted (interleaved lanes of counts are slower).
  std::vector<std::int64_t> histogram(256, 0), diff(2 * kHueLevels + 2, 0);
  std::int64_t inside = 0;
  for (int y = 1; y < codes.rows - 1; ++y) {
    const std::uint8_t* const rows[3] = {codes.ptr<std::uint8_t>(y - 1), codes.ptr<std::uint8_t>(y),
                                         codes.ptr<std::uint8_t>(y + 1)};
    const std::uint8_t* c = rows[1];
    inside += cols - 2;
    if (allAchromatic(c + 1, cols - 2)) continue;  // a row of background: no ranges to measure
    plain.measure(rows, cols, Plain{});
    if (spec.circular && needsHalfTurn(plain, cols, w)) turned.measure(rows, cols, HalfTurn{});
    const std::uint8_t* lo = plain.low.data();
    const std::uint8_t* hi = plain.high.data();
    const std::uint8_t* rlo = spec.circular ? turned.low.data() : lo;
    const std::uint8_t* rhi = spec.circular ? turned.high.data() : hi;
    // Two copies of the same two lines, not a lambda: GCC 12 reloads the
    // counts' pointers through a lambda's captures on every pixel (measured
    // 1.3-2x slower).
    if (std::memchr(c + 1, kAchromatic, cols - 2) == nullptr) {
      // No achromatic code in the row (the paper's codes): nothing to skip.
      for (int x = 1; x < cols - 1; ++x) {
        ++histogram[c[x]];
        addSurrounded(diff.data(), lo[x], hi[x], rlo[x], rhi[x], spec);
      }
      continue;
    }
    for (int x = 1; x < cols - 1; ++x) {
      if (x + 16 <= cols - 1 && sixteenOf(c + x, kAchromatic)) {  // nothing segmented, nothing surrounded
        x += 15;
        continue;
      }
      if (c[x] == kAchromatic) continue;
      ++histogram[c[x]];
      addSurrounded(diff.data(), lo[x], hi[x], rlo[x], rhi[x], spec);
    }
  }
  // The achromatic pixels were skipped: they are the inside's rest.
  histogram[kAchromatic] = inside - std::accumulate(histogram.begin(), histogram.end(), std::int64_t{0});
  std::vector<std::int64_t> n(increments, 0);
  for (int i = 0; i < increments; ++i)
    for (int k = 0; k <= w; ++k) n[i] += histogram[(i + k) % kHueLevels];
  insideHistogram = std::move(histogram);
  return assemble(spec, n, integrate(diff, increments, spec.circular));
}

std::vector<int> localMinima(const Characteristic& ch, bool circular) {
  // Runs of equal values, missing samples as +infinity; a run is a minimum
  // when the runs on both sides are higher.
  const double kMissing = std::numeric_limits<double>::infinity();
  struct Run { int first, last; double value; };
  std::vector<Run> runs;
  for (int i = 0; i < static_cast<int>(ch.size()); ++i) {
    const double v = ch[i].measured() ? ch[i].uncertainty : kMissing;
    if (!runs.empty() && runs.back().value == v)
      runs.back().last = i;
    else
      runs.push_back({i, i, v});
  }
  if (circular && runs.size() > 1 && runs.front().value == runs.back().value) {
    runs.front().first = runs.back().first - static_cast<int>(ch.size());
    runs.pop_back();
  }
  std::vector<int> minima;
  const int count = static_cast<int>(runs.size());
  for (int r = 0; r < count; ++r) {
    if (runs[r].value == kMissing) continue;
    const bool hasLeft = circular ? count > 1 : r > 0;
    const bool hasRight = circular ? count > 1 : r + 1 < count;
    const double left = hasLeft ? runs[(r + count - 1) % count].value : kMissing;
    const double right = hasRight ? runs[(r + 1) % count].value : kMissing;
    if (left > runs[r].value && right > runs[r].value) {
      const int n = static_cast<int>(ch.size());
      minima.push_back((((runs[r].first + runs[r].last) / 2) % n + n) % n);
    }
  }
  std::sort(minima.begin(), minima.end());
  return minima;
}

}  // namespace fv
