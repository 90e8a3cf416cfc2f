// Rules 1-3 of the robust mode: which minima of I are objects (noise, the foot of a cliff, poor quality,
// duplicates).
#include "skills/segmentation/segmentation_rules.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <tuple>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"
#include "base/rect_text.hpp"
#include "skills/segmentation/byte_runs.hpp"
#include "skills/segmentation/mask_overlap.hpp"

namespace fv::segmentation_rules {

namespace {

/// Rule 1b: a cliff of the characteristic, one step of the sweep (from
/// `from` to `to`) that at least halves or doubles the segmented pixels: a
/// population of one hue leaves the interval or enters it.
constexpr double kCliffDrop = 0.5;

}  // namespace

bool isCliff(const Characteristic& ch, int from, int to) {
  const std::int64_t a = ch[from].segmented, b = ch[to].segmented;
  return std::max(a, b) > 0 &&
         static_cast<double>(std::min(a, b)) <= kCliffDrop * static_cast<double>(std::max(a, b));
}

namespace {

/// Rule 3b: the increment at the middle of the minimum's basin floor. A
/// uniformly coloured object narrower than the interval gives a flat floor
/// of I whose exact lowest sample is decided by noise; its middle is not.
/// A foot's floor (rule 1b) ends at its cliff: beyond it is another
/// population, whose I may be as low.
int floorMiddle(const Characteristic& ch, int minimum, double tolerance, bool circular, bool foot = false) {
  const int n = static_cast<int>(ch.size());
  // The floor ends where I rises past the tolerance, or falls below the
  // minimum: that is the slope into another object's basin.
  const double lowest = ch[minimum].uncertainty, ceiling = lowest + tolerance;
  auto onFloor = [&](int i) {
    return ch[i].measured() && ch[i].uncertainty <= ceiling && ch[i].uncertainty >= lowest;
  };
  auto step = [&](int i, int d) { return circular ? (i + d + n) % n : i + d; };
  auto inside = [&](int i) { return circular || (i >= 0 && i < n); };
  auto extends = [&](int from, int d) {
    const int to = step(from, d);
    return inside(to) && onFloor(to) && !(foot && isCliff(ch, from, to));
  };
  int left = 0, right = 0;
  while (left < n / 2 && extends(step(minimum, -left), -1)) ++left;
  while (right < n / 2 && extends(step(minimum, right), 1)) ++right;
  return step(minimum, (right - left) / 2);
}

/// Rule 2's measure on the regions that hold the minimum's unbroken
/// pixels: I over the 8-connected regions of its segmented pixels whose
/// own surrounded pixels reach the noise size, the others (specks of other
/// objects' hue tails) left out. Same pixels as the characteristic: those
/// whose 3x3 neighbourhood lies inside the ROI.
double regionUncertainty(const cv::Mat& codes, const HueInterval& interval, int minCore) {
  const cv::Mat mask = thresholdCodes(codes, interval);
  cv::Mat core, labels;
  cv::erode(mask, core, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<std::int64_t> n(count, 0), n8(count, 0);
  for (int y = 1; y < mask.rows - 1; ++y)
    for (int x = 1; x < mask.cols - 1; ++x)
      if (const int l = labels.at<int>(y, x)) {
        ++n[l];
        n8[l] += core.at<std::uint8_t>(y, x) != 0;
      }
  std::int64_t segmented = 0, surrounded = 0;
  for (int l = 1; l < count; ++l)
    if (n8[l] >= minCore) {
      segmented += n[l];
      surrounded += n8[l];
    }
  return uncertaintyOf(segmented, surrounded);
}

/// The most surrounded pixels of any minimum of good quality: the largest
/// object core, whose noise share (rule 5's) is an object-sized core.
std::int64_t largestGoodCore(const Segmentation& result, const SegmentationOptions& options) {
  std::int64_t largest = 0;
  for (int m : result.minima)
    if (result.characteristic[m].uncertainty <= options.maxUncertainty)
      largest = std::max(largest, result.characteristic[m].surrounded);
  return largest;
}

/// Rule 2's exception: a poor minimum whose own regions are unbroken and
/// hold an object-sized core. Its I is poor because its interval also
/// catches specks of another object's hue tail elsewhere: in the dim fridge
/// the red handle's [163,3] gets I = 1.7 from the red-brown shelf edge's
/// hues below 4, scattered over the shelf edge, while the handle's own
/// region has I = 0.43. Rule 4 gives those specks to their object. A fringe
/// along other objects' edges has a small core (smarties.png: 50-300 px,
/// against 1000-1200 needed); a brown candy, whose hue scatters over its
/// own region, stays poor in its regions too.
bool unbrokenElsewhere(const cv::Mat& codes, const CharacteristicSample& s, double coreNeeded,
                       const SegmentationOptions& options) {
  return coreNeeded > 0 && static_cast<double>(s.surrounded) >= coreNeeded &&
         regionUncertainty(codes, s.interval, options.blobs.minArea) <= options.maxUncertainty;
}

/// The surrounded pixels of `interval` (all 8 neighbours segmented, inside
/// the ROI's border), the core that I counts as unbroken.
cv::Mat coreOf(const cv::Mat& codes, const HueInterval& interval) {
  cv::Mat core;
  cv::erode(thresholdCodes(codes, interval), core, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  return core;
}

/// Rule 1b, the foot of a cliff: increments that are a minimum of I on one
/// side only, because the other side falls off a cliff of n into another
/// population's basin. Where a small population's hues come within one
/// interval width of a large one's, every interval holding the small one's
/// floor also holds the large one's edge, so I falls on toward the large
/// one and the small one's basin has no wall there: under gamma 1.6 the
/// orange candies of smarties.png (hues 1-6, red's at 0) lose their own
/// minimum [3,23] of gamma 1.0, and [1,21], holding them alone, is the
/// lowest I on its side (0.338, then 0.370 at [2,22]) while [0,20] holds
/// the red candies too (n 12154 against 3812). A foot is a candidate only
/// when it would pass rules 1 and 2 as it stands (good I, a core of the
/// noise size): a cliff into a tail of scattered hues is the slope of
/// nothing. Circular sweeps only (robust mode).
struct CliffFoot {
  int increment = 0;
  int cliffHue = 0;  // the hue that left (a drop before the foot) or enters (a rise after it)
};

std::vector<CliffFoot> cliffFeet(const Characteristic& ch, const std::vector<int>& minima,
                                 const SegmentationOptions& options) {
  const int n = static_cast<int>(ch.size());
  auto fellFrom = [&](int from, int to) { return ch[to].segmented < ch[from].segmented && isCliff(ch, from, to); };
  auto above = [&](int i, int than) { return ch[i].measured() && ch[i].uncertainty > ch[than].uncertainty; };
  std::vector<CliffFoot> feet;
  for (int i = 0; i < n; ++i) {
    const CharacteristicSample& s = ch[i];
    if (!s.measured() || s.uncertainty > options.maxUncertainty || s.surrounded < options.blobs.minArea ||
        std::binary_search(minima.begin(), minima.end(), i))
      continue;
    const int before = (i + n - 1) % n, after = (i + 1) % n;
    if (fellFrom(before, i) && above(after, i))
      feet.push_back({i, before});
    else if (fellFrom(after, i) && above(before, i))
      feet.push_back({i, (i + options.width + 1) % kHueLevels});
  }
  return feet;
}

}  // namespace

std::vector<Candidate> acceptMinima(const cv::Mat& codes, const std::vector<std::int64_t>& histogram,
                                    const SegmentationOptions& options, Segmentation& result) {
  const double coreNeeded = options.blobs.noiseFraction * static_cast<double>(largestGoodCore(result, options));
  const std::vector<CliffFoot> feet = cliffFeet(result.characteristic, result.minima, options);
  const auto cliffHueOf = [&](int m) {
    const auto foot = std::find_if(feet.begin(), feet.end(), [&](const CliffFoot& f) { return f.increment == m; });
    return foot == feet.end() ? -1 : foot->cliffHue;
  };
  std::vector<int> order;
  const auto judge = [&](int m) {
    const CharacteristicSample& s = result.characteristic[m];
    if (options.seed && std::abs(circularHueDistance(options.seed->lo, m)) > options.seedRadius)
      result.rejected.push_back({m, s.interval, "outside the search around the seed " + toString(*options.seed),
                                 Rejection::OutsideSeedSearch});
    else if (s.surrounded < options.blobs.minArea)
      result.rejected.push_back({m, s.interval, "noise: " + std::to_string(s.surrounded) +
                                                    " surrounded pixels, need " +
                                                    std::to_string(options.blobs.minArea),
                                 Rejection::Noise});
    else if (s.uncertainty > options.maxUncertainty && !unbrokenElsewhere(codes, s, coreNeeded, options))
      result.rejected.push_back({m, s.interval, "poor quality: I=" + std::to_string(s.uncertainty).substr(0, 5) +
                                                    " above " + std::to_string(options.maxUncertainty).substr(0, 4),
                                 Rejection::PoorQuality});
    else
      order.push_back(m);
  };
  for (int m : result.minima) judge(m);
  for (const CliffFoot& f : feet) judge(f.increment);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return result.characteristic[a].uncertainty < result.characteristic[b].uncertainty;
  });
  std::vector<Candidate> accepted;
  for (int m : order) {
    const CharacteristicSample& s = result.characteristic[m];
    // Rule 3: the same pixels by hue (the histogram, no image pass), and
    // the same unbroken regions in the image. In the dim fridge the red
    // handle's minimum [163,3] shares 43 % of its pixels by hue with the red
    // shelf edge's [174,14], which also holds the handle; but its core is
    // the handle alone, 18 % of theirs: two objects, which rule 4 parts.
    // A foot and the interval that holds its cliff's hue are two
    // populations, whatever they share: the foot is what is left of it
    // without that hue, at most half (rule 1b).
    const int cliffHue = cliffHueOf(m);
    const auto same = std::find_if(accepted.begin(), accepted.end(), [&](const Candidate& c) {
      if ((cliffHue >= 0 && c.sample.interval.contains(cliffHue)) ||
          (c.cliffHue >= 0 && s.interval.contains(c.cliffHue)))
        return false;
      return overlapOf(histogram, c.sample.interval, s.interval) >= options.mergeOverlap &&
             intersectionOverUnion(coreOf(codes, c.sample.interval), coreOf(codes, s.interval)) >= options.mergeOverlap;
    });
    if (same == accepted.end()) {
      const CharacteristicSample& chosen =
          result.characteristic[floorMiddle(result.characteristic, m, options.floorTolerance, true, cliffHue >= 0)];
      accepted.push_back({chosen, chosen.interval, 0, cliffHue});
      continue;
    }
    result.rejected.push_back({m, s.interval, "duplicate of " + toString(same->sample.interval) + " (overlap " +
                                                  percent(overlapOf(histogram, same->sample.interval, s.interval)) + ")",
                               Rejection::Duplicate});
  }
  std::sort(accepted.begin(), accepted.end(),
            [](const Candidate& a, const Candidate& b) { return a.sample.increment < b.sample.increment; });
  return accepted;
}

}  // namespace fv::segmentation_rules
