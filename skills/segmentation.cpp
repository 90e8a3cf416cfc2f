#include "skills/segmentation.hpp"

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

#include "skills/byte_runs.hpp"
#include "skills/errors.hpp"
#include "skills/image_checks.hpp"
#include "skills/mask_overlap.hpp"
#include "skills/rect_text.hpp"

namespace fv {
namespace {


void validate(const SegmentationOptions& o) {
  SweepSpec{o.width, false}.validate();
  if (!(o.mergeOverlap > 0.0 && o.mergeOverlap <= 1.0))
    throw InvalidInput("merge overlap must be in (0,1], got " + std::to_string(o.mergeOverlap));
  if (o.seed && (o.seed->lo < 0 || o.seed->lo >= kHueLevels || o.seed->hi < 0 || o.seed->hi >= kHueLevels))
    throw InvalidInput("seed interval " + toString(*o.seed) + " is outside 0..179");
  if (o.seedRadius < 0 || o.seedRadius > kHueLevels / 2)
    throw InvalidInput("seed radius must be in [0,90], got " + std::to_string(o.seedRadius));
  if (!(o.floorTolerance >= 0.0))
    throw InvalidInput("floor tolerance must be 0 or more, got " + std::to_string(o.floorTolerance));
  if (!(o.maxUncertainty > 0.0))
    throw InvalidInput("maximum uncertainty must be above 0, got " + std::to_string(o.maxUncertainty));
  if (!(o.maxRoiShare > 0.0 && o.maxRoiShare <= 1.0))
    throw InvalidInput("maximum ROI share must be in (0,1], got " + std::to_string(o.maxRoiShare));
  if (o.maxBlobsPerObject < 1 || o.maxBlobsPerObject > kMaxBlobsAnObject)
    throw InvalidInput("maximum blobs an object must be 1 to " + std::to_string(kMaxBlobsAnObject) + ", got " +
                       std::to_string(o.maxBlobsPerObject));
}

/// The work bound (SegmentationOptions::maxBlobsPerObject): InvalidInput
/// when the object of `interval` would have more than `limit` blobs.
void requireBlobsWithin(const Regions& regions, const BlobFilter& filter, const HueInterval& interval, int limit) {
  const int blobs = keptRegionCount(regions, filter);
  if (blobs > limit)
    throw InvalidInput("the ROI is too complex to segment: the object of " + toString(interval) + " has " +
                       std::to_string(blobs) + " blobs, more than the limit of " + std::to_string(limit) +
                       " an object");
}

std::int64_t countInside(const std::vector<std::int64_t>& histogram, const HueInterval& a,
                         const HueInterval* b = nullptr) {
  std::int64_t total = 0;
  for (int h = 0; h < kHueLevels; ++h)
    if (a.contains(h) && (!b || b->contains(h))) total += histogram[h];
  return total;
}

/// Intersection over union of the pixel sets two intervals segment.
double overlapOf(const std::vector<std::int64_t>& histogram, const HueInterval& a,
                 const HueInterval& b) {
  const std::int64_t both = countInside(histogram, a, &b);
  const std::int64_t either = countInside(histogram, a) + countInside(histogram, b) - both;
  return either == 0 ? 0.0 : static_cast<double>(both) / static_cast<double>(either);
}

cv::Mat thresholdCodes(const cv::Mat& codes, const HueInterval& interval) {
  cv::Mat table = cv::Mat::zeros(1, 256, CV_8UC1);
  for (int h = 0; h < kHueLevels; ++h)
    if (interval.contains(h)) table.at<std::uint8_t>(h) = 255;
  cv::Mat mask;
  cv::LUT(codes, table, mask);
  return mask;
}

SegmentedObject makeObject(const cv::Mat& codes, const CharacteristicSample& sample,
                           const BlobFilter& filter, const cv::Rect& roi, bool dropNoise, int maxBlobs) {
  SegmentedObject object;
  object.increment = sample.increment;
  object.interval = sample.interval;
  object.uncertainty = sample.uncertainty;
  object.colour = colourName(sample.interval);
  const cv::Mat raw = thresholdCodes(codes, sample.interval);
  // extractBlobs in its two steps, the bound between them.
  const Regions regions = labelRegions(raw);
  requireBlobsWithin(regions, filter, sample.interval, maxBlobs);
  object.blobs = describeBlobs(regions, filter, roi.tl(), dropNoise ? &object.mask : nullptr);
  if (!dropNoise) object.mask = raw;
  return object;
}

std::string percent(double share) {
  return std::to_string(static_cast<int>(std::lround(100.0 * share))) + "%";
}

// ---- Robust mode --------------------------------------------------------
// Each rule answers a failure of the paper-literal mode on real images
// (docs/algorithm.md shows them on smarties.png):
//  1. noise minima: a minimum with fewer surrounded pixels than a noise blob
//     is a flicker of I in an almost empty tail, not an object;
//  1b. the foot of a cliff: where a population of one hue leaves the
//     interval (n at least halves in one step), a sample whose I rises on
//     its other side is a minimum of its own basin, which lost its wall to
//     the cliff (orange beside clipped red under gamma 1.6);
//  2. poor quality: a minimum whose I says most segmented pixels are not
//     surrounded (I > maxUncertainty) is a fringe of colour along the edges
//     of other objects (highlights, anti-aliasing), not an object, unless
//     its own regions are unbroken and hold an object-sized core (the
//     scatter is another object's hue tail);
//  3. duplicates: minima whose segmented pixel sets overlap strongly, by
//     hue and by their unbroken regions in the image, are one object seen
//     through a shifted interval; the lowest I wins;
//  4. one pixel, one object: where the intervals of two objects overlap,
//     the shared hues are split by Otsu's criterion (next to a population
//     of one hue, right beside that hue), and each connected region of such
//     hue neighbours goes whole to the object owning most of it. An object
//     whose hues straddle an interval edge (a shaded blue candy, an orange
//     candy with red shadows) stays one object;
//  5. noise blobs below the noise size are dropped from features and mask;
//  6. background: a segmentation covering most of the ROI, or spanning it
//     wall to wall, is a coloured wall or shelf, not an object;
//  7. two populations of one hue: an object whose pixels hold a dark
//     population and a light one (a brown candy in a red object) is split
//     by a second closed loop over brightness, and the darker part is an
//     object of its own ("brown").

struct Candidate {
  CharacteristicSample sample;
  HueInterval owned;  // the hues this object alone claims (rule 4)
  int group = 0;      // candidates whose intervals overlap share a group
  int cliffHue = -1;  // a foot's (rule 1b): the hue of the population its cliff is
};

/// Rule 1b: a cliff of the characteristic, one step of the sweep (from
/// `from` to `to`) that at least halves or doubles the segmented pixels: a
/// population of one hue leaves the interval or enters it.
constexpr double kCliffDrop = 0.5;

bool isCliff(const Characteristic& ch, int from, int to) {
  const std::int64_t a = ch[from].segmented, b = ch[to].segmented;
  return std::max(a, b) > 0 &&
         static_cast<double>(std::min(a, b)) <= kCliffDrop * static_cast<double>(std::max(a, b));
}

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
      result.rejected.push_back({m, s.interval, "outside the search around the seed " + toString(*options.seed)});
    else if (s.surrounded < options.blobs.minArea)
      result.rejected.push_back({m, s.interval, "noise: " + std::to_string(s.surrounded) +
                                                    " surrounded pixels, need " +
                                                    std::to_string(options.blobs.minArea)});
    else if (s.uncertainty > options.maxUncertainty && !unbrokenElsewhere(codes, s, coreNeeded, options))
      result.rejected.push_back({m, s.interval, "poor quality: I=" + std::to_string(s.uncertainty).substr(0, 5) +
                                                    " above " + std::to_string(options.maxUncertainty).substr(0, 4)});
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
                                                  percent(overlapOf(histogram, same->sample.interval, s.interval)) + ")"});
  }
  std::sort(accepted.begin(), accepted.end(),
            [](const Candidate& a, const Candidate& b) { return a.sample.increment < b.sample.increment; });
  return accepted;
}

/// Rule 4, groups: candidates next to each other on the hue circle (their
/// intervals overlap, or leave a gap of at most half a width) are hue
/// neighbours: one object's hues may straddle both (a shaded candy).
void groupHueNeighbours(std::vector<Candidate>& candidates, int width) {
  const int count = static_cast<int>(candidates.size());
  for (int k = 0; k < count; ++k) candidates[k].group = k;
  for (int k = 0; count > 1 && k < count; ++k) {
    const HueInterval& a = candidates[k].sample.interval;
    const HueInterval& b = candidates[(k + 1) % count].sample.interval;
    const int gap = (b.lo - a.hi - 1 + kHueLevels) % kHueLevels;
    if (!a.contains(b.lo) && gap > width / 2) continue;
    const int from = candidates[(k + 1) % count].group, to = candidates[k].group;
    const int joined = std::min(from, to);
    for (Candidate& c : candidates)
      if (c.group == from || c.group == to) c.group = joined;
  }
}

/// The hue where b's owned interval starts when it overlaps a's: the cut
/// inside the shared hues that best separates the two populations (Otsu's
/// criterion over the hues of both intervals, largest between-class
/// variance). A valley of the histogram is no guide here: where one object
/// is much larger, the shared hues hold only the smaller one's tail.
int otsuCut(const std::vector<std::int64_t>& histogram, const HueInterval& a, const HueInterval& b) {
  // Positions along the circle from a.lo to b.hi; the cut c splits them
  // into [0, c) for a and [c, span) for b.
  const int span = (b.hi - a.lo + kHueLevels) % kHueLevels + 1;
  const int firstCut = (b.lo - a.lo + kHueLevels) % kHueLevels;   // b.lo
  const int lastCut = (a.hi - a.lo + kHueLevels) % kHueLevels + 1;  // a.hi + 1
  auto count = [&](int t) { return static_cast<double>(histogram[(a.lo + t) % kHueLevels]); };
  double total = 0, moment = 0;
  for (int t = 0; t < span; ++t) { total += count(t); moment += t * count(t); }
  double below = 0, belowMoment = 0, best = -1;
  int cut = firstCut;
  for (int t = 0; t < lastCut; ++t) {
    if (t >= firstCut) {
      const double above = total - below;
      const double score = below > 0 && above > 0
          ? below * above * std::pow(belowMoment / below - (moment - belowMoment) / above, 2)
          : 0.0;
      if (score > best) { best = score; cut = t; }
    }
    below += count(t);
    belowMoment += t * count(t);
  }
  return (a.lo + std::max(cut, 1)) % kHueLevels;  // a keeps its first hue
}

/// Rule 4's cut beside a population of one hue between two neighbours: the
/// steepest cliff of n (rule 1b's, one step of the sweep at least halving
/// or doubling it) on the way from a's increment to b's is that hue leaving
/// (a drop at step j -> j + 1: hue j) or entering (a rise: hue j + width +
/// 1). When the hue next to it, toward the other side, holds at most
/// `tailShare` of its pixels (it has no spread of its own there), the other
/// side's hues begin right next to it, as far as the shared hues allow.
/// Returns the hue where b's owned hues begin, or -1 (no such population:
/// otsuCut decides).
///
/// Otsu's criterion weighs both sides alike, and beside one hue it cuts
/// halfway between the means: smarties.png's red candies are (R, 0, 0), hue
/// 0 under any gamma, and its cut at 4 under gamma 1.3 gives red the orange
/// candies' hues up to 3, most of one of them. A population with a spread
/// is left to Otsu: the white wall of smarties.png under a warm lamp, with
/// the colour cast left in, is hue 30 with 15 % of that at 29, and a cut at
/// 29 there makes the candies' fringes one region with the wall.
int singleHueCut(const Characteristic& ch, const std::vector<std::int64_t>& histogram, const Candidate& a,
                 const Candidate& b, int width, double tailShare) {
  const int n = static_cast<int>(ch.size());
  double steepest = 0;
  int spike = -1, beside = -1;  // the population's hue, and its neighbour toward the other side
  bool leaving = false;         // a drop: the population is a's
  for (int j = a.sample.increment; j != b.sample.increment; j = (j + 1) % n) {
    if (!isCliff(ch, j, (j + 1) % n)) continue;
    const std::int64_t here = ch[j].segmented, next = ch[(j + 1) % n].segmented;
    const double ratio = static_cast<double>(std::max(here, next)) /
                         static_cast<double>(std::max<std::int64_t>(std::min(here, next), 1));
    if (ratio <= steepest) continue;
    steepest = ratio;
    leaving = here > next;
    spike = leaving ? j : (j + width + 1) % kHueLevels;
    beside = leaving ? (j + 1) % kHueLevels : (j + width) % kHueLevels;
  }
  if (spike < 0 || static_cast<double>(histogram[beside]) > tailShare * static_cast<double>(histogram[spike]))
    return -1;
  // Along the circle from a's first owned hue: b's may begin from its own
  // first hue (never at a's first) up to the one after a's last.
  const auto along = [&](int hue) { return (hue - a.owned.lo + kHueLevels) % kHueLevels; };
  const int first = std::max(1, along(b.owned.lo)), last = along(a.owned.hi) + 1;
  const int wanted = along(leaving ? beside : spike);
  return (a.owned.lo + std::clamp(wanted, first, last)) % kHueLevels;
}

/// Rule 4, hues: neighbours on the circle whose intervals overlap split the
/// shared hues beside a population of one hue (singleHueCut), else at
/// otsuCut. Returns, per hue, the index of the owning candidate or -1.
std::vector<int> splitSharedHues(const std::vector<std::int64_t>& histogram, const Characteristic& ch, int width,
                                 double tailShare, std::vector<Candidate>& candidates) {
  const int count = static_cast<int>(candidates.size());
  for (int k = 0; count > 1 && k < count; ++k) {
    Candidate& a = candidates[k];
    Candidate& b = candidates[(k + 1) % count];
    if (!a.owned.contains(b.owned.lo) || a.owned == b.owned) continue;  // no shared hues
    int cut = singleHueCut(ch, histogram, a, b, width, tailShare);
    if (cut < 0) cut = otsuCut(histogram, a.owned, b.owned);
    a.owned.hi = (cut + kHueLevels - 1) % kHueLevels;
    b.owned.lo = cut;
  }
  std::vector<int> owner(256, -1);
  for (int k = 0; k < count; ++k)
    for (int h = 0; h < kHueLevels; ++h)
      if (candidates[k].owned.contains(h) && owner[h] < 0) owner[h] = k;
  return owner;
}

/// Per-pixel owner (255 = none) from the hue owners. Achromatic pixels,
/// most of a ROI, have none: a block of 16 of them is written in one store
/// (cv::LUT would look up every pixel, one at a time).
cv::Mat ownerOfPixels(const cv::Mat& codes, const std::vector<int>& hueOwner) {
  std::uint8_t table[256];
  for (int v = 0; v < 256; ++v) table[v] = hueOwner[v] < 0 ? 255 : static_cast<std::uint8_t>(hueOwner[v]);
  table[kAchromatic] = 255;  // never segmented, so never owned
  cv::Mat owner(codes.size(), CV_8UC1);
  for (int y = 0; y < codes.rows; ++y) {
    const std::uint8_t* c = codes.ptr<std::uint8_t>(y);
    std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    int x = 0;
    for (; x + 16 <= codes.cols; x += 16) {
      if (sixteenOf(c + x, kAchromatic)) {
        std::memset(o + x, 255, 16);
        continue;
      }
      for (int i = x; i < x + 16; ++i) o[i] = table[c[i]];
    }
    for (; x < codes.cols; ++x) o[x] = table[c[x]];
  }
  return owner;
}

/// The bounding box of each candidate's pixels in `owner` (index = owner,
/// `count` of them; empty when it owns none), in one pass: what
/// cv::boundingRect(owner == k) gives, without a full-ROI mask and pass per
/// candidate. Unowned pixels (255) are most of a ROI and skipped by blocks.
/// Only the pixels in `area` are looked at; the boxes are in `owner`'s
/// coordinates.
std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, const cv::Rect& area, int count) {
  std::vector<int> left(256, INT_MAX), right(256, -1), top(256, INT_MAX), bottom(256, -1);
  const int x0 = area.x, x1 = area.x + area.width;
  for (int y = area.y; y < area.y + area.height; ++y) {
    const std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    for (int x = x0; x < x1; ++x) {
      if (x + 16 <= x1 && sixteenOf(o + x, 255)) {
        x += 15;
        continue;
      }
      const int k = o[x];
      if (k == 255) continue;
      // A run of one owner updates its box once: per pixel, each update
      // would wait for the previous one's store.
      int last = x;
      while (last + 17 <= x1 && sixteenOf(o + last + 1, static_cast<std::uint8_t>(k))) last += 16;
      while (last + 1 < x1 && o[last + 1] == k) ++last;
      left[k] = std::min(left[k], x);
      right[k] = std::max(right[k], last);
      top[k] = std::min(top[k], y);
      bottom[k] = y;
      x = last;
    }
  }
  std::vector<cv::Rect> boxes(count);
  for (int k = 0; k < count; ++k)
    if (right[k] >= 0) boxes[k] = cv::Rect(left[k], top[k], right[k] - left[k] + 1, bottom[k] - top[k] + 1);
  return boxes;
}

std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, int count) {
  return ownerBoxes(owner, cv::Rect({0, 0}, owner.size()), count);
}

/// Rule 4, regions: each connected region of pixels owned by one group of
/// hue neighbours goes whole to the candidate owning most of it, when the
/// hue changes smoothly where its owners meet (one object shaded across an
/// interval edge): a mean step of at most `maxSeamStep` hue units between
/// neighbouring pixels of different owners over the whole region, and a
/// median step of at most that where each other part meets the majority's
/// body. Two objects of neighbouring hues that touch meet at a hue step and
/// stay apart, and objects of unrelated hues are never merged.
///
/// The second test is what keeps the fridge's red handle apart from the
/// orange carton standing on it: the handle's own hues flicker across the
/// 179/0 cut between two red candidates, thousands of seams of step 1 that
/// make the region's mean smooth (3.3), while the 11 edges where handle and
/// carton touch step by 10.6 (median 11; requireSmoothContact says why the
/// median). Demanding instead that a part be wrapped by
/// the body (a share of its outline) fails blue candies of
/// smarties.png that touch at a corner, which are one object.
struct RegionSeams {
  std::vector<int> votes;       // [region * count + owner] pixels
  std::vector<double> stepSum;  // [region] hue steps across the seams between owners
  std::vector<int> seamPairs;   // [region]
};

/// Calls visit(a, b) once for every pair of 4-neighbours inside an image of
/// `size` (a to the left of or above b). The border needs no test per pixel:
/// the right neighbours of the last column and the lower ones of the last
/// row are simply not visited.
template <typename Visit>
void forEachNeighbourPair(const cv::Size& size, Visit visit) {
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x + 1 < size.width; ++x) visit(cv::Point(x, y), cv::Point(x + 1, y));
    if (y + 1 == size.height) break;
    for (int x = 0; x < size.width; ++x) visit(cv::Point(x, y), cv::Point(x, y + 1));
  }
}

/// Pixels of each label of `labels` (index = label): the one statistic the
/// rules use, without OpenCV's others (which cost ten times the labelling).
std::vector<int> areasOf(const cv::Mat& labels, int count) {
  std::vector<int> area(count, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++area[l[x]];
  }
  return area;
}

RegionSeams measureSeams(const cv::Mat& codes, const cv::Mat& owner, const cv::Mat& labels, int regions, int count) {
  RegionSeams m;
  m.votes.assign(static_cast<std::size_t>(regions) * count, 0);
  m.stepSum.assign(regions, 0.0);
  m.seamPairs.assign(regions, 0);
  for (int y = 0; y < owner.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    for (int x = 0; x < owner.cols;) {
      // One vote per run of the same region and owner: one per pixel would
      // chain each increment on the last one's store.
      int end = x + 1;
      while (end < owner.cols && l[end] == l[x] && o[end] == o[x]) ++end;
      if (l[x] != 0) m.votes[static_cast<std::size_t>(l[x]) * count + o[x]] += end - x;
      x = end;
    }
  }
  // The hue step between the two pixels that meet at a seam (a reach
  // further across the edge's blur makes the shaded candies of
  // smarties.png look like two objects more often than it tells touching
  // objects apart). Each pixel with its right and its lower neighbour, in
  // the order forEachNeighbourPair visits them (the sums are doubles).
  // A seam needs two owners: where 16 pairs in a row have one, they are
  // skipped in one test (most pairs lie inside one owner's pixels).
  auto seam = [&](int l, int lb, std::uint8_t oa, std::uint8_t ob, std::uint8_t ca, std::uint8_t cb) {
    if (oa == ob || l == 0 || lb != l) return;
    m.stepSum[l] += std::abs(circularHueDistance(ca, cb));
    ++m.seamPairs[l];
  };
  const int cols = owner.cols;
  for (int y = 0; y < owner.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    const std::uint8_t* c = codes.ptr<std::uint8_t>(y);
    for (int x = 0; x + 1 < cols; ++x) {
      if (x + 17 <= cols && o[x + 16] == o[x] && sixteenOf(o + x, o[x])) {
        x += 15;
        continue;
      }
      seam(l[x], l[x + 1], o[x], o[x + 1], c[x], c[x + 1]);
    }
    if (y + 1 == owner.rows) break;
    const int* lDown = labels.ptr<int>(y + 1);
    const std::uint8_t* oDown = owner.ptr<std::uint8_t>(y + 1);
    const std::uint8_t* cDown = codes.ptr<std::uint8_t>(y + 1);
    for (int x = 0; x < cols; ++x) {
      if (x + 16 <= cols && std::memcmp(o + x, oDown + x, 16) == 0) {
        x += 15;
        continue;
      }
      seam(l[x], lDown[x], o[x], oDown[x], c[x], cDown[x]);
    }
  }
  return m;
}

/// The majority owner of each region whose seams are smooth, 255 where the
/// region stays split by hue.
std::vector<std::uint8_t> smoothWinners(const RegionSeams& m, int regions, int count, double maxSeamStep) {
  std::vector<std::uint8_t> winner(regions, 255);
  for (int r = 1; r < regions; ++r) {
    if (m.seamPairs[r] == 0 || m.stepSum[r] / m.seamPairs[r] > maxSeamStep) continue;
    const auto first = m.votes.begin() + static_cast<std::ptrdiff_t>(r) * count;
    winner[r] = static_cast<std::uint8_t>(std::max_element(first, first + count) - first);
  }
  return winner;
}

/// The largest 8-connected part of each region's winner's pixels: the
/// object's body, which its shaded parts (and the winner's own scattered
/// pixels among them, a highlight's hue drift) must be wrapped by.
cv::Mat winnerBodies(const cv::Mat& owner, const cv::Mat& labels, const std::vector<std::uint8_t>& winner) {
  cv::Mat mask = cv::Mat::zeros(owner.size(), CV_8UC1);
  for (int y = 0; y < owner.rows; ++y)
    for (int x = 0; x < owner.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l != 0 && winner[l] != 255 && owner.at<std::uint8_t>(y, x) == winner[l]) mask.at<std::uint8_t>(y, x) = 255;
    }
  cv::Mat parts;
  const int count = cv::connectedComponents(mask, parts, 8, CV_32S);
  const std::vector<int> area = areasOf(parts, count);
  std::vector<int> body(winner.size(), 0);  // per region, its largest part
  for (int y = 0; y < owner.rows; ++y)
    for (int x = 0; x < owner.cols; ++x) {
      const int part = parts.at<int>(y, x);
      if (part == 0) continue;
      int& b = body[labels.at<int>(y, x)];
      if (b == 0 || area[part] > area[b]) b = part;
    }
  std::vector<std::uint8_t> isBody(count, 0);
  for (int b : body) if (b != 0) isBody[b] = 255;
  cv::Mat out(owner.size(), CV_8UC1);
  for (int y = 0; y < owner.rows; ++y)
    for (int x = 0; x < owner.cols; ++x) out.at<std::uint8_t>(y, x) = isBody[parts.at<int>(y, x)];
  return out;
}

/// The median of the steps counted in `histogram` (index = step), 0 when
/// empty: a part's contact step, which a few blurred edge pixels of another
/// hue along its seam must not decide.
double medianStep(const std::vector<int>& histogram) {
  const int total = std::accumulate(histogram.begin(), histogram.end(), 0);
  int seen = 0, low = -1;
  for (std::size_t step = 0; step < histogram.size(); ++step) {
    seen += histogram[step];
    if (low < 0 && 2 * seen >= total) low = static_cast<int>(step);  // the lower middle
    if (2 * seen > total) return 0.5 * (low + static_cast<int>(step));
  }
  return 0.0;
}

/// Clears the winner of each region with a part of other owners' pixels
/// (8-connected, at least `minArea` px: smaller ones are fringe noise)
/// that meets the winner's body at a hue step: more than `maxStep` for the
/// median of the edges where the two touch. Parts that touch the body only
/// diagonally give no evidence and do not decide.
///
/// The median, not the mean: under the fridge's warm lamp the red handle's
/// part also holds a thin line of the orange carton's blurred left edge
/// (hue 13, the red shelf edge's by the hue split), diagonally joined to
/// it; its 4 contacts with the carton step by 1-5 and pull the mean of the
/// 15 to 7.8, while the 11 where handle and carton meet step by 8-14.
void requireSmoothContact(const cv::Mat& codes, const cv::Mat& owner, const cv::Mat& labels, double maxStep,
                          int minArea, std::vector<std::uint8_t>& winner) {
  if (std::all_of(winner.begin(), winner.end(), [](std::uint8_t w) { return w == 255; })) return;  // no merge to check
  const cv::Mat body = winnerBodies(owner, labels, winner);
  cv::Mat restMask = cv::Mat::zeros(owner.size(), CV_8UC1);
  for (int y = 0; y < owner.rows; ++y)
    for (int x = 0; x < owner.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l != 0 && winner[l] != 255 && body.at<std::uint8_t>(y, x) == 0) restMask.at<std::uint8_t>(y, x) = 255;
    }
  cv::Mat parts;
  const int count = cv::connectedComponents(restMask, parts, 8, CV_32S);
  const std::vector<int> area = areasOf(parts, count);
  std::vector<int> regionOf(count, 0);
  std::vector<std::vector<int>> steps(count);  // per part of minArea or more, a histogram of its contacts' steps
  forEachNeighbourPair(owner.size(), [&](cv::Point a, cv::Point b) {
    const int pa = parts.at<int>(a), pb = parts.at<int>(b);
    const bool touch = (pa != 0 && body.at<std::uint8_t>(b) != 0) || (pb != 0 && body.at<std::uint8_t>(a) != 0);
    if (!touch) return;
    const int part = pa != 0 ? pa : pb;
    if (area[part] < minArea) return;
    if (steps[part].empty()) steps[part].assign(kHueLevels / 2 + 1, 0);
    ++steps[part][std::abs(circularHueDistance(codes.at<std::uint8_t>(a), codes.at<std::uint8_t>(b)))];
    regionOf[part] = labels.at<int>(a);
  });
  for (int part = 1; part < count; ++part)
    if (!steps[part].empty() && medianStep(steps[part]) > maxStep) winner[regionOf[part]] = 255;
}

/// `boxes`: ownerBoxes() of `fullOwner`, kept up to date: the pixels move
/// between the group's members only, inside the box around them, so their
/// boxes are measured again there alone.
void assignRegions(const cv::Mat& fullCodes, const std::vector<Candidate>& candidates, int group,
                   const SegmentationOptions& options, std::vector<cv::Rect>& boxes, cv::Mat& fullOwner) {
  std::vector<std::uint8_t> inGroup(256, 0);
  int members = 0;
  cv::Rect box;  // around the group's pixels: the union of its members' boxes
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (candidates[k].group == group) {
      inGroup[k] = 255;
      ++members;
      if (!boxes[k].empty()) box = box.empty() ? boxes[k] : (box | boxes[k]);
    }
  if (members < 2 || box.empty()) return;
  const cv::Rect groupBox = box;
  // Work in the box around the group's pixels, one pixel wider so that
  // every neighbour pair the full ROI would see is still seen: the group is
  // small next to a large ROI, whose whole area would make these passes most of a segment.
  box = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) & cv::Rect({0, 0}, fullOwner.size());
  cv::Mat owner = fullOwner(box);  // a view: the winners are written through it
  const cv::Mat codes = fullCodes(box);
  cv::Mat groupMask, labels;
  cv::LUT(owner, cv::Mat(1, 256, CV_8UC1, inGroup.data()), groupMask);
  const int regions = cv::connectedComponents(groupMask, labels, 8, CV_32S);
  const int count = static_cast<int>(candidates.size());
  const RegionSeams seams = measureSeams(codes, owner, labels, regions, count);
  std::vector<std::uint8_t> winner = smoothWinners(seams, regions, count, options.maxSeamStep);
  requireSmoothContact(codes, owner, labels, options.maxSeamStep, options.blobs.minArea, winner);
  for (int y = 0; y < owner.rows; ++y) {
    std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < owner.cols; ++x)
      if (l[x] != 0 && winner[l[x]] != 255) o[x] = winner[l[x]];
  }
  const std::vector<cv::Rect> moved = ownerBoxes(fullOwner, groupBox, count);
  for (int k = 0; k < count; ++k)
    if (inGroup[k]) boxes[k] = moved[k];
}

/// Rule 6: why a candidate is background, or "" when it is not. Judged by
/// its largest region: reaching all four sides of the ROI, or three sides
/// while the candidate covers more than maxShare of the ROI.
std::string backgroundVerdict(const Regions& regions, const cv::Rect& roi, double maxShare,
                              double roiPixels) {
  if (regions.count() <= 1) return "";
  int largest = 1, total = 0;
  for (int k = 1; k < regions.count(); ++k) {
    total += regions.stats.at<int>(k, cv::CC_STAT_AREA);
    if (regions.stats.at<int>(k, cv::CC_STAT_AREA) > regions.stats.at<int>(largest, cv::CC_STAT_AREA)) largest = k;
  }
  cv::Rect box(regions.stats.at<int>(largest, cv::CC_STAT_LEFT), regions.stats.at<int>(largest, cv::CC_STAT_TOP),
                     regions.stats.at<int>(largest, cv::CC_STAT_WIDTH), regions.stats.at<int>(largest, cv::CC_STAT_HEIGHT));
  box += regions.origin;  // labels cover only the non-zero pixels' box
  const cv::Rect local({0, 0}, roi.size());
  const int sides = (box.x == 0) + (box.y == 0) + (box.br().x == local.br().x) + (box.br().y == local.br().y);
  const double share = total / roiPixels;
  if (sides == 4) return "background: spans the whole ROI";
  if (sides == 3 && share > maxShare)
    return "background: covers " + percent(share) + " of the ROI from three of its sides";
  return "";
}

/// Rule 5 in two steps: an object exists when its largest region is above
/// the ROI's noise size (`roiFilter`); its other regions are kept against
/// its own largest (`ownFilter`). `mask` receives the kept regions.
std::vector<Blob> objectBlobs(const Regions& regions, const BlobFilter& roiFilter, const BlobFilter& ownFilter,
                              const cv::Point& offset, cv::Mat& mask) {
  if (regions.largestArea() < roiFilter.keepFrom(0)) return {};
  return describeBlobs(regions, ownFilter, offset, &mask);
}

/// `histogram`: of the codes of the ROI's inside (the pixels the
/// characteristic counts, and from its pass), so that overlaps of two
/// intervals' segmented sets need no pass over the image. Returns rule 5's
/// filter of the ROI (its largest object region), which rule 7 describes
/// the objects it splits with.
BlobFilter robustObjects(const cv::Mat& codes, const std::vector<std::int64_t>& histogram,
                         const SegmentationOptions& options, Segmentation& result) {
  std::vector<Candidate> candidates = acceptMinima(codes, histogram, options, result);
  if (candidates.size() > 254) candidates.resize(254);  // owner codes are 8-bit
  groupHueNeighbours(candidates, options.width);
  cv::Mat owner = ownerOfPixels(
      codes, splitSharedHues(histogram, result.characteristic, options.width, options.blobs.noiseFraction, candidates));
  const int count = static_cast<int>(candidates.size());
  std::vector<cv::Rect> boxes = ownerBoxes(owner, count);
  for (int k = 0; k < count; ++k)
    if (candidates[k].group == k) assignRegions(codes, candidates, k, options, boxes, owner);
  // Background first (rule 6), so that a wall's size does not make every
  // object look like noise next to it (rule 5 compares with the largest).
  const double roiPixels = static_cast<double>(result.roi.area());
  std::vector<Regions> regions(candidates.size());
  std::vector<std::string> verdict(candidates.size());
  BlobFilter filter = options.blobs;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const cv::Rect& box = boxes[k];
    regions[k] = labelRegionsInBox(box.empty() ? cv::Mat() : owner(box) == static_cast<int>(k), box, owner.size());
    verdict[k] = backgroundVerdict(regions[k], result.roi, options.maxRoiShare, roiPixels);
    if (!verdict[k].empty()) continue;
    filter.largestArea = std::max(filter.largestArea, regions[k].largestArea());
    // The work bound, as soon as a candidate is labelled: the regions of
    // every candidate are held until rule 5 has seen them all.
    requireBlobsWithin(regions[k], options.blobs, candidates[k].sample.interval, options.maxBlobsPerObject);
  }
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const CharacteristicSample& s = candidates[k].sample;
    if (!verdict[k].empty()) {
      result.rejected.push_back({s.increment, s.interval, verdict[k]});
      continue;
    }
    SegmentedObject object;
    object.increment = s.increment;
    object.interval = s.interval;
    object.uncertainty = s.uncertainty;
    object.colour = colourName(s.interval);
    // Rule 5 in two steps: an object exists when its largest region is above
    // the ROI's noise size; its other regions are kept against its own
    // largest. A bottle cut in two by its label and a glass in front keeps
    // its lower part (1900 px), which 10 % of the fridge's shelf edge
    // (19600 px) would drop; skills/object_features groups such parts.
    object.blobs = objectBlobs(regions[k], filter, options.blobs, result.roi.tl(), object.mask);
    if (!object.blobs.empty())
      result.objects.push_back(std::move(object));
    else if (regions[k].count() <= 1)
      result.rejected.push_back({s.increment, s.interval,
                                 "merged: its pixels are parts of other objects' regions"});
    else
      result.rejected.push_back({s.increment, s.interval,
                                 "noise: no region above the noise size of " +
                                     std::to_string(filter.keepFrom(0)) + " px"});
  }
  return filter;
}

// ---- Rule 7: two populations of one hue ----------------------------------
// Brown is dark orange-red: by hue alone (the first loop) a brown candy is
// part of the red object, and most of it is too dark for the achromatic
// intensity limit. Where an object holds a dark population, a second loop
// sweeps brightness over the object's interval, the dark pixels the limit
// set aside included, with the same uncertainty I. Two basins of good I,
// each with an object-sized core, are two objects: cut at Otsu's threshold
// between them, the darker one takes in the dark, saturated pixels within
// one interval width of its hues that touch it (a dark surface's hue is
// broad: smarties.png's brown candies spread over hues 140-10, against 20
// for the red ones).

/// How the ROI was coded, and rule 5's filter: what the split needs besides
/// the codes.
struct SplitContext {
  const cv::Mat& crop;             // the ROI, BGR
  const cv::Mat& codes;            // its hue codes
  AchromaticLimits limits;         // the codes' limits (scaled by the white level)
  ColourGains gains;
  BlobFilter roiFilter;            // rule 5's, of the ROI
};

/// The brightness loop's band: 20 of its 180 levels (28 grey levels), the
/// paper's hue width, whatever the hue width (a band of 7 cuts the lit red
/// candies in two: I poor between [154,161] and [164,171]).
constexpr int kBrightnessBand = 20;

/// Brightness 0..255 on the codes' 0..179 scale, so that the characteristic
/// sweeps it as it sweeps hue (linearly: brightness does not wrap).
cv::Mat brightnessScale() {
  cv::Mat table(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) table.at<std::uint8_t>(v) = static_cast<std::uint8_t>((v * (kHueLevels - 1) + 127) / 255);
  return table;
}

/// Rule 7's trigger, on a sample of the object's own pixels (every 4th
/// pixel of every 4th row, as the neutral survey samples): at least
/// `minPixels` of them, so counted, darker than half its median brightness.
/// The red object of smarties.png holds 749 such pixels (parts of the brown
/// candies); a shaded object has its shadow in the same basin, which the
/// loop then finds. A full pass over each object's box costs the benchmark's
/// scene 0.75 ms, a quarter of its segment; every 2nd pixel of every 2nd
/// row 0.14 ms; this sample 0.03-0.07 ms (docs/results.md).
constexpr int kTriggerStep = 4;

bool mayHoldTwoPopulations(const std::array<int, 256>& histogram, int minPixels) {
  const int total = std::accumulate(histogram.begin(), histogram.end(), 0);
  int seen = 0, median = 0;
  while (median < 255 && 2 * (seen + histogram[median]) < total) seen += histogram[median++];
  const int perSample = kTriggerStep * kTriggerStep;
  return std::accumulate(histogram.begin(), histogram.begin() + median / 2, 0) >= (minPixels + perSample - 1) / perSample;
}

struct Population {
  HueInterval band;  // of brightness levels, [lo, lo + kBrightnessBand]
  double uncertainty = 0;
  std::int64_t core = 0;
};

/// The populations of a brightness characteristic: its basins of good I,
/// the runs of increments where I is measured and at most `maxUncertainty`,
/// each with a core of at least `noiseFraction` of the largest (and at
/// least `minCore`), named by its lowest I. Between two populations I is
/// poor or unmeasured: no part of the object has those brightnesses but
/// the rims where the two meet (smarties.png's red object: I 3-5 between the
/// brown's [3..54] and the red's [159]). A shaded object's shadow and
/// lit side are joined by samples of good I, the stripes of its gradient,
/// and stay one population.
std::vector<Population> brightnessPopulations(const Characteristic& ch, double maxUncertainty, double noiseFraction,
                                              int minCore) {
  auto good = [&](const CharacteristicSample& s) { return s.measured() && s.uncertainty <= maxUncertainty; };
  std::int64_t largest = 0;
  for (const CharacteristicSample& s : ch)
    if (good(s)) largest = std::max(largest, s.surrounded);
  std::vector<Population> found;
  for (std::size_t i = 0; i < ch.size();) {
    if (!good(ch[i])) { ++i; continue; }
    Population basin{ch[i].interval, ch[i].uncertainty, 0};
    for (; i < ch.size() && good(ch[i]); ++i) {
      basin.core = std::max(basin.core, ch[i].surrounded);
      if (ch[i].uncertainty < basin.uncertainty) basin = {ch[i].interval, ch[i].uncertainty, basin.core};
    }
    if (basin.core >= minCore && static_cast<double>(basin.core) >= noiseFraction * static_cast<double>(largest))
      found.push_back(basin);
  }
  return found;
}

/// `mask` with the holes its regions enclose filled, but for `others`' pixels.
cv::Mat withHolesFilled(const cv::Mat& mask, const cv::Mat& others) {
  // The outside: what a flood from a border of zeros around the mask reaches.
  cv::Mat framed;
  cv::copyMakeBorder(mask, framed, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(framed, cv::Point(0, 0), 128);
  const cv::Mat holes = framed(cv::Rect(1, 1, mask.cols, mask.rows)) == 0;
  return mask | (holes & ~others);
}

/// `interval` and `by` hues on either side of it, never more than the circle.
HueInterval widened(const HueInterval& interval, int by) {
  by = std::min(by, (kHueLevels - interval.size()) / 2);
  return {(interval.lo + kHueLevels - by) % kHueLevels, (interval.hi + by) % kHueLevels};
}

/// The 8-connected regions of `candidates` that hold a pixel of `seeds`.
cv::Mat regionsHolding(const cv::Mat& candidates, const cv::Mat& seeds) {
  cv::Mat labels;
  const int count = cv::connectedComponents(candidates, labels, 8, CV_32S);
  std::vector<std::uint8_t> held(count, 0);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (seeds.at<std::uint8_t>(y, x)) held[labels.at<int>(y, x)] = 255;
  held[0] = 0;
  cv::Mat out(labels.size(), CV_8UC1);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) out.at<std::uint8_t>(y, x) = held[labels.at<int>(y, x)];
  return out;
}

/// `object` with `mask` as its pixels, described by rule 5; false (and
/// `object` unchanged) when no region of it is above the noise size.
bool describeAs(SegmentedObject& object, const cv::Mat& mask, const SplitContext& c, const SegmentationOptions& options,
                const cv::Point& origin) {
  const Regions regions = labelRegions(mask);
  requireBlobsWithin(regions, options.blobs, object.interval, options.maxBlobsPerObject);
  cv::Mat kept;
  std::vector<Blob> blobs = objectBlobs(regions, c.roiFilter, options.blobs, origin, kept);
  if (blobs.empty()) return false;
  object.blobs = std::move(blobs);
  object.mask = kept;
  return true;
}

/// The box of an object's pixels, in ROI coordinates.
cv::Rect ownBox(const SegmentedObject& object, const cv::Rect& roi) {
  cv::Rect box;
  for (const Blob& b : object.blobs) box |= b.bbox - roi.tl();
  return box;
}

/// Where rule 7 looks for an object's dark population: the box of its
/// pixels grown by half its size on every side, inside the ROI (the brown
/// candies lie among the red ones whose object held parts of them). All of
/// the split's passes are over this box alone.
cv::Rect searchBox(const SegmentedObject& object, const cv::Rect& roi) {
  const cv::Rect own = ownBox(object, roi);
  const cv::Rect box(own.x - own.width / 2, own.y - own.height / 2, 2 * own.width, 2 * own.height);
  return box & cv::Rect({0, 0}, roi.size());
}

/// The second loop over the object's interval in `box`: its pixels (the
/// object's, and those the intensity limit set aside whose hue is in the
/// interval: `darkCodes` has the saturation limit alone), their brightness
/// levels, and the populations the characteristic over them shows.
struct BrightnessLoop {
  cv::Mat pixels;   // the interval's pixels
  cv::Mat scaled;   // every pixel's brightness level
  cv::Mat levels;   // the interval's pixels' levels, kAchromatic elsewhere
  std::vector<std::int64_t> histogram;  // of `levels`
  std::vector<Population> populations;  // darkest first
};

BrightnessLoop brightnessLoop(const SegmentedObject& object, const cv::Rect& box, const cv::Mat& darkCodes,
                              const SplitContext& c, const SegmentationOptions& options) {
  BrightnessLoop loop;
  loop.pixels = object.mask(box) | ((c.codes(box) == kAchromatic) & thresholdCodes(darkCodes, object.interval));
  loop.scaled = brightnessLevels(c.crop(box), c.gains);
  loop.levels = cv::Mat(loop.scaled.size(), CV_8UC1, cv::Scalar(kAchromatic));
  loop.scaled.copyTo(loop.levels, loop.pixels);
  const Characteristic ch = characteristicOnePass(loop.levels, SweepSpec{kBrightnessBand, false}, loop.histogram);
  loop.populations = brightnessPopulations(ch, options.maxUncertainty, options.blobs.noiseFraction, options.blobs.minArea);
  return loop;
}

/// The saturation limit alone: dark pixels keep their hue (rule 7).
AchromaticLimits darkLimitsOf(AchromaticLimits limits) {
  limits.minIntensity = 0;
  return limits;
}

/// Rule 7's darker part: the dark, saturated pixels (`darkCodes`: hue codes
/// with the saturation limit alone) within one interval width of
/// `interval`'s hues and below `cut` (`levels`: brightnessLevels), in the
/// regions that hold a pixel of `seeds`, and the holes they enclose: a
/// dark candy's highlight is white, or too bright for the dark population
/// (a lit candy's keeps its hue). Never `others`' pixels.
cv::Mat darkPartOf(const cv::Mat& darkCodes, const cv::Mat& levels, const cv::Mat& seeds, const HueInterval& interval,
                   int width, int cut, const cv::Mat& others) {
  const cv::Mat darkAndSaturated = thresholdCodes(darkCodes, widened(interval, width)) & (levels < cut) & ~others;
  return withHolesFilled(regionsHolding(darkAndSaturated, seeds), others);
}

/// Rule 7 on one object: the dark population split off as an object of its
/// own, or nothing when the object is one population. `box`: searchBox;
/// `others`: the pixels of every other object in it, which the dark one
/// never takes.
std::optional<SegmentedObject> splitOffDark(SegmentedObject& object, const cv::Rect& box, const cv::Mat& others,
                                            const SplitContext& c, const SegmentationOptions& options,
                                            const cv::Point& origin) {
  const cv::Mat darkCodes = hueCodes(c.crop(box), darkLimitsOf(c.limits), c.gains);
  const BrightnessLoop loop = brightnessLoop(object, box, darkCodes, c, options);
  if (loop.populations.size() < 2) return std::nullopt;
  // The darkest and the brightest: a third between them is the shading of
  // one of them. Dark means at most half as bright, as the trigger asked.
  const Population& dark = loop.populations.front();
  const Population& light = loop.populations.back();
  if (2 * dark.band.centre() > light.band.centre()) return std::nullopt;
  const int cut =
      otsuCut(loop.histogram, {dark.band.lo, light.band.centre() - 1}, {dark.band.centre() + 1, light.band.hi});
  cv::Mat darkMask = cv::Mat::zeros(object.mask.size(), CV_8UC1);
  darkPartOf(darkCodes, loop.scaled, loop.pixels & (loop.levels < cut), object.interval, options.width, cut, others)
      .copyTo(darkMask(box));
  SegmentedObject darker = object;
  darker.uncertainty = dark.uncertainty;
  darker.colour = darkColourName(object.interval);
  SegmentedObject lighter = object;
  if (!describeAs(darker, darkMask, c, options, origin) ||
      !describeAs(lighter, object.mask & ~darkMask, c, options, origin))
    return std::nullopt;
  object = std::move(lighter);
  return darker;
}

/// Rule 7 over the robust objects: each that may hold two populations is
/// split; the dark part follows it in the list.
void splitTwoPopulations(const SplitContext& c, const SegmentationOptions& options, Segmentation& result) {
  for (std::size_t k = 0; k < result.objects.size(); ++k) {
    SegmentedObject& object = result.objects[k];
    const cv::Rect own = ownBox(object, result.roi);
    if (own.empty() ||
        !mayHoldTwoPopulations(sampledBrightness(c.crop(own), object.mask(own), c.gains, kTriggerStep),
                               options.blobs.minArea))
      continue;
    const cv::Rect box = searchBox(object, result.roi);
    if (box.width < 3 || box.height < 3) continue;  // no inside for the loop
    cv::Mat others = cv::Mat::zeros(box.size(), CV_8UC1);
    for (std::size_t j = 0; j < result.objects.size(); ++j)
      if (j != k) others |= result.objects[j].mask(box);
    std::optional<SegmentedObject> darker = splitOffDark(object, box, others, c, options, result.roi.tl());
    if (!darker) continue;
    result.objects.insert(result.objects.begin() + static_cast<std::ptrdiff_t>(k) + 1, std::move(*darker));
    ++k;
  }
}

/// The paper's open-loop baseline ([5], section 5): the threshold is the
/// mean of the ROI's hue distribution; the interval of the chosen width is
/// centred on it.
int openLoopIncrement(const cv::Mat& codes, const SweepSpec& spec) {
  const cv::Mat inside = codes(cv::Rect(1, 1, codes.cols - 2, codes.rows - 2));
  const double mean = cv::mean(inside)[0];
  const int increment = static_cast<int>(std::lround(mean)) - spec.width / 2;
  return std::clamp(increment, 0, spec.increments() - 1);
}

}  // namespace

double whiteLevel(const cv::Mat& bgr) { return surveyNeutrals(bgr).whiteLevel; }

AchromaticLimits relativeToWhite(const AchromaticLimits& limits, double white) {
  if (!(white > 0.0)) return limits;
  AchromaticLimits scaled = limits;
  const double scale = std::clamp(white / kNominalWhite, kMinWhiteScale, 1.0);
  scaled.minIntensity = static_cast<int>(std::lround(limits.minIntensity * scale));
  return scaled;
}

const char* toString(SegmentationMode mode) {
  switch (mode) {
    case SegmentationMode::Robust: return "robust";
    case SegmentationMode::Paper: return "paper";
    case SegmentationMode::OpenLoop: return "open-loop";
  }
  return "?";
}

int SegmentedObject::area() const {
  int total = 0;
  for (const Blob& b : blobs) total += b.area;
  return total;
}

void requireRoiInside(const cv::Rect& roi, const cv::Size& size) {
  if (roi.width < 3 || roi.height < 3)
    throw InvalidInput("ROI must be at least 3x3 pixels, got " + toString(roi));
  if (roi.x < 0 || roi.y < 0 || roi.x + roi.width > size.width || roi.y + roi.height > size.height)
    throw InvalidInput("ROI " + toString(roi) + " is not inside the " +
                       std::to_string(size.width) + "x" + std::to_string(size.height) + " image");
}

cv::Mat thresholdHueCodes(const cv::Mat& codes, const HueInterval& interval) {
  if (interval.lo < 0 || interval.lo >= kHueLevels || interval.hi < 0 || interval.hi >= kHueLevels)
    throw InvalidInput("hue interval " + toString(interval) + " is outside 0..179");
  requireImage(codes, "hue codes", {CV_8UC1}, EmptyImage::allowed);
  return thresholdCodes(codes, interval);
}

cv::Mat thresholdInterval(const cv::Mat& bgr, const HueInterval& interval, const AchromaticLimits& limits,
                          const ColourGains& gains) {
  return thresholdHueCodes(hueCodes(bgr, limits, gains), interval);
}

cv::Mat brightnessLevels(const cv::Mat& bgr, const ColourGains& gains) {
  cv::Mat levels;
  cv::LUT(brightnessOf(bgr, gains), brightnessScale(), levels);
  return levels;
}

int brightnessCut(const cv::Mat& levels, const cv::Mat& darker, const cv::Mat& lighter) {
  requireImage(levels, "brightness levels", {CV_8UC1}, EmptyImage::refused);
  if (darker.size() != levels.size() || lighter.size() != levels.size() || darker.type() != CV_8UC1 ||
      lighter.type() != CV_8UC1)
    throw InvalidInput("the parts' masks must be CV_8UC1 of the levels' size " + std::to_string(levels.cols) + "x" +
                       std::to_string(levels.rows));
  std::vector<std::int64_t> dark(kHueLevels + 1, 0), light(kHueLevels + 1, 0);
  for (int y = 0; y < levels.rows; ++y)
    for (int x = 0; x < levels.cols; ++x) {
      const int v = std::min<int>(levels.at<std::uint8_t>(y, x), kHueLevels - 1);
      if (darker.at<std::uint8_t>(y, x)) ++dark[v];
      else if (lighter.at<std::uint8_t>(y, x)) ++light[v];
    }
  // right[t]: the darker's pixels below t and the lighter's at or above it.
  std::int64_t darkBelow = 0, lightAbove = std::accumulate(light.begin(), light.end(), std::int64_t{0});
  std::int64_t best = -1;
  int first = 1, last = 1;
  for (int t = 1; t < kHueLevels; ++t) {
    darkBelow += dark[t - 1];
    lightAbove -= light[t - 1];
    const std::int64_t right = darkBelow + lightAbove;
    if (right > best) { best = right; first = last = t; }
    else if (right == best && last == t - 1) last = t;
  }
  return (first + last) / 2;
}

SplitMasks thresholdSplit(const cv::Mat& bgr, const cv::Mat& codes, const HueInterval& interval, int width,
                          const AchromaticLimits& limits, const ColourGains& gains, int cut) {
  requireColourImage(bgr, "image");
  if (codes.size() != bgr.size() || codes.type() != CV_8UC1)
    throw InvalidInput("hue codes must be CV_8UC1 of the image's size");
  SweepSpec{width, false}.validate();
  const cv::Mat darkCodes = hueCodes(bgr, darkLimitsOf(limits), gains);
  const cv::Mat levels = brightnessLevels(bgr, gains);
  const cv::Mat none = cv::Mat::zeros(bgr.size(), CV_8UC1);
  SplitMasks out;
  const cv::Mat seeds = thresholdCodes(darkCodes, interval) & (levels < cut);
  out.darker = darkPartOf(darkCodes, levels, seeds, interval, width, cut, none);
  out.lighter = thresholdHueCodes(codes, interval) & ~out.darker;
  return out;
}

Segmentation segment(const cv::Mat& bgr, const cv::Rect& roi, const SegmentationOptions& options) {
  requireColourImage(bgr, "image");
  requireRoiInside(roi, bgr.size());
  validate(options);
  const bool robust = options.mode == SegmentationMode::Robust;
  const SweepSpec spec{options.width, robust};
  AchromaticLimits limits = options.achromatic;
  limits.enabled = robust && limits.enabled;
  Segmentation result;
  result.limits = limits;
  const cv::Mat crop = bgr(roi);
  const bool removeCast = robust && options.removeColourCast;
  const NeutralSurvey neutrals = removeCast || limits.enabled ? surveyNeutrals(crop) : NeutralSurvey{};
  if (removeCast) result.gains = neutrals.gains;
  // Robust: the intensity limit follows the light. A fixed limit of 30 would
  // make every object of the dim fridge (bottle at I~25 under a white of
  // ~100) achromatic, and nothing would be found.
  if (limits.enabled) {
    result.whiteLevel = neutrals.whiteLevel;
    limits = relativeToWhite(limits, result.whiteLevel);
  }
  const cv::Mat codes = hueCodes(crop, limits, result.gains);

  result.roi = roi;
  result.mode = options.mode;
  result.width = options.width;
  std::vector<std::int64_t> histogram;
  result.characteristic = characteristicOnePass(codes, spec, histogram);
  result.minima = localMinima(result.characteristic, spec.circular);

  const BlobFilter literal{options.blobs.minArea, 0.0};
  switch (options.mode) {
    case SegmentationMode::Paper:
      for (int m : result.minima)
        result.objects.push_back(
            makeObject(codes, result.characteristic[m], literal, roi, false, options.maxBlobsPerObject));
      break;
    case SegmentationMode::OpenLoop:
      result.objects.push_back(makeObject(codes, result.characteristic[openLoopIncrement(codes, spec)], literal, roi,
                                          false, options.maxBlobsPerObject));
      break;
    case SegmentationMode::Robust:
      splitTwoPopulations({crop, codes, limits, result.gains, robustObjects(codes, histogram, options, result)}, options,
                          result);
      break;
  }
  return result;
}

}  // namespace fv
