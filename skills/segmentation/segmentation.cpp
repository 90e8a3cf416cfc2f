#include "skills/segmentation/segmentation.hpp"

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
#include "skills/segmentation/segmentation_rules.hpp"

namespace fv {
using namespace segmentation_rules;

namespace {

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
