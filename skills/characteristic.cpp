#include "skills/characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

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

cv::Mat rotateHalfTurn(const cv::Mat& codes) {
  // (h + 90) mod 180, achromatic stays achromatic: a neighbourhood that
  // straddles the 179 -> 0 seam is contiguous in the rotated codes.
  cv::Mat table(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v)
    table.at<std::uint8_t>(v) = v < kHueLevels ? (v + kHueLevels / 2) % kHueLevels : v;
  cv::Mat rotated;
  cv::LUT(codes, table, rotated);
  return rotated;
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
  requireCodes(codes);
  spec.validate();
  const int w = spec.width;
  const int increments = spec.increments();
  const cv::Mat kernel = cv::Mat::ones(3, 3, CV_8UC1);
  cv::Mat lowest, highest, lowestRot, highestRot;
  cv::erode(codes, lowest, kernel);
  cv::dilate(codes, highest, kernel);
  if (spec.circular) {
    const cv::Mat rotated = rotateHalfTurn(codes);
    cv::erode(rotated, lowestRot, kernel);
    cv::dilate(rotated, highestRot, kernel);
  }
  // Histogram of hues for n(i); difference array over i for n8(i).
  std::vector<std::int64_t> histogram(256, 0);
  std::vector<std::int64_t> diff(2 * kHueLevels + 2, 0);
  const int turn = kHueLevels;
  for (int y = 1; y < codes.rows - 1; ++y) {
    const std::uint8_t* c = codes.ptr<std::uint8_t>(y);
    const std::uint8_t* lo = lowest.ptr<std::uint8_t>(y);
    const std::uint8_t* hi = highest.ptr<std::uint8_t>(y);
    for (int x = 1; x < codes.cols - 1; ++x) {
      ++histogram[c[x]];
      if (hi[x] == kAchromatic) continue;  // an achromatic pixel in the 3x3
      if (hi[x] - lo[x] <= w) {
        if (spec.circular)
          addRange(diff.data(), hi[x] - w, lo[x], turn);
        else
          addRange(diff.data(), std::max(hi[x] - w, 0), std::min<int>(lo[x], increments - 1), 0);
      } else if (spec.circular) {
        const int rlo = lowestRot.ptr<std::uint8_t>(y)[x];
        const int rhi = highestRot.ptr<std::uint8_t>(y)[x];
        if (rhi - rlo > w) continue;
        // Back from the rotated circle: subtract the half turn.
        int start = rhi - w - kHueLevels / 2;
        int end = rlo - kHueLevels / 2;
        if (end < 0) { start += kHueLevels; end += kHueLevels; }
        addRange(diff.data(), start, end, turn);
      }
    }
  }
  std::vector<std::int64_t> n(increments, 0);
  for (int i = 0; i < increments; ++i)
    for (int k = 0; k <= w; ++k) n[i] += histogram[(i + k) % kHueLevels];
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
