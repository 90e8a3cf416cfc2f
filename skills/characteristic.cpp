#include "skills/characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

#include "skills/byte_runs.hpp"
#include "skills/colour.hpp"
#include "skills/errors.hpp"
#include "skills/image_checks.hpp"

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

/// Per x, the minimum and maximum of the three codes above, on and below
/// (rows `up`, `mid`, `down`): the vertical half of a separable 3x3 erosion
/// and dilation. Written with OpenCV's universal intrinsics so that it is
/// vectorised whatever the compiler's cost model says; 16 codes a step.
void columnMinMax(const std::uint8_t* up, const std::uint8_t* mid, const std::uint8_t* down, int cols,
                  std::uint8_t* lowest, std::uint8_t* highest) {
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= cols; x += 16) {
    const cv::v_uint8x16 a = cv::v_load(up + x), b = cv::v_load(mid + x), c = cv::v_load(down + x);
    cv::v_store(lowest + x, cv::v_min(a, cv::v_min(b, c)));
    cv::v_store(highest + x, cv::v_max(a, cv::v_max(b, c)));
  }
#endif
  for (; x < cols; ++x) {
    lowest[x] = std::min(up[x], std::min(mid[x], down[x]));
    highest[x] = std::max(up[x], std::max(mid[x], down[x]));
  }
}

/// Counts kept in a few interleaved lanes, one per x mod kLanes: runs of
/// the same hue (or the same range of increments) would otherwise chain
/// every increment on the previous one's store, which made the histogram
/// of a mostly achromatic ROI cost more than the rest of the pass.
constexpr int kLanes = 4;

struct Tallies {
  std::vector<std::int64_t> histogram;  // [lane * 256 + code]
  std::vector<std::int64_t> diff;       // [lane * diffSize + increment]
  int diffSize;
  explicit Tallies(int size) : histogram(kLanes * 256, 0), diff(kLanes * size, 0), diffSize(size) {}

  std::vector<std::int64_t> mergedHistogram() const { return merged(histogram, 256); }
  std::vector<std::int64_t> mergedDiff() const { return merged(diff, diffSize); }

 private:
  static std::vector<std::int64_t> merged(const std::vector<std::int64_t>& lanes, int size) {
    std::vector<std::int64_t> out(lanes.begin(), lanes.begin() + size);
    for (int lane = 1; lane < kLanes; ++lane)
      for (int k = 0; k < size; ++k) out[k] += lanes[lane * size + k];
    return out;
  }
};

/// The 3x3 minimum and maximum around x of the half-turned codes: needed
/// only where the plain range is wider than the interval, so computed
/// there from the nine codes rather than as two more images.
void rotatedMinMax(const std::uint8_t* const rows[3], int x, int& lowest, int& highest) {
  lowest = 255;
  highest = 0;
  for (int r = 0; r < 3; ++r)
    for (int dx = -1; dx <= 1; ++dx) {
      const int v = rotatedHalfTurn(rows[r][x + dx]);
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
    }
}

/// One pixel of the pass: `lo`, `hi` are its 3x3 minimum and maximum.
/// Adds its increments of being surrounded to the difference array `diff`.
inline void addSurrounded(std::int64_t* diff, const std::uint8_t* const rows[3], int x, int lo, int hi,
                          const SweepSpec& spec) {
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
  if (!spec.circular) return;
  int rlo, rhi;
  rotatedMinMax(rows, x, rlo, rhi);
  if (rhi - rlo > w) return;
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
  // Row by row: the 3x3 minimum and maximum of the inside come from a
  // column pass over three code rows and a 3-tap pass along the row, in
  // two small row buffers instead of an eroded and a dilated image.
  const int cols = codes.cols;
  std::vector<std::uint8_t> columnLow(cols), columnHigh(cols);
  Tallies tallies(2 * kHueLevels + 2);
  std::int64_t inside = 0;
  for (int y = 1; y < codes.rows - 1; ++y) {
    const std::uint8_t* const rows[3] = {codes.ptr<std::uint8_t>(y - 1), codes.ptr<std::uint8_t>(y),
                                         codes.ptr<std::uint8_t>(y + 1)};
    const std::uint8_t* c = rows[1];
    columnMinMax(rows[0], rows[1], rows[2], cols, columnLow.data(), columnHigh.data());
    inside += cols - 2;
    for (int x = 1; x < cols - 1; ++x) {
      if (x + 16 <= cols - 1 && sixteenOf(c + x, kAchromatic)) {  // nothing segmented, nothing surrounded
        x += 15;
        continue;
      }
      if (c[x] == kAchromatic) continue;
      const int lane = x % kLanes;
      ++tallies.histogram[lane * 256 + c[x]];
      const int lo = std::min(columnLow[x - 1], std::min(columnLow[x], columnLow[x + 1]));
      const int hi = std::max(columnHigh[x - 1], std::max(columnHigh[x], columnHigh[x + 1]));
      addSurrounded(tallies.diff.data() + lane * tallies.diffSize, rows, x, lo, hi, spec);
    }
  }
  insideHistogram = tallies.mergedHistogram();
  // The achromatic pixels were skipped: they are the inside's rest.
  insideHistogram[kAchromatic] = inside - std::accumulate(insideHistogram.begin(), insideHistogram.end(), std::int64_t{0});
  std::vector<std::int64_t> n(increments, 0);
  for (int i = 0; i < increments; ++i)
    for (int k = 0; k <= w; ++k) n[i] += insideHistogram[(i + k) % kHueLevels];
  return assemble(spec, n, integrate(tallies.mergedDiff(), increments, spec.circular));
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
