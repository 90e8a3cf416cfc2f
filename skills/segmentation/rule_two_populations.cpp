// Rule 7: two populations of one hue (a brown candy in a red object) split by a closed loop over
// brightness.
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


/// The brightness loop's band: 20 of its 180 levels (28 grey levels), the
/// paper's hue width, whatever the hue width (a band of 7 cuts the lit red
/// candies in two: I poor between [154,161] and [164,171]).
constexpr int kBrightnessBand = 20;

}  // namespace

cv::Mat brightnessScale() {
  cv::Mat table(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) table.at<std::uint8_t>(v) = static_cast<std::uint8_t>((v * (kHueLevels - 1) + 127) / 255);
  return table;
}

namespace {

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

}  // namespace

AchromaticLimits darkLimitsOf(AchromaticLimits limits) {
  limits.minIntensity = 0;
  return limits;
}

cv::Mat darkPartOf(const cv::Mat& darkCodes, const cv::Mat& levels, const cv::Mat& seeds, const HueInterval& interval,
                   int width, int cut, const cv::Mat& others) {
  const cv::Mat darkAndSaturated = thresholdCodes(darkCodes, widened(interval, width)) & (levels < cut) & ~others;
  return withHolesFilled(regionsHolding(darkAndSaturated, seeds), others);
}

namespace {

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

}  // namespace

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

}  // namespace fv::segmentation_rules
