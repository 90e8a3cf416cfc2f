// The checks and small pieces every robust rule uses.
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

void requireBlobsWithin(const Regions& regions, const BlobFilter& filter, const HueInterval& interval, int limit) {
  const int blobs = keptRegionCount(regions, filter);
  if (blobs > limit)
    throw InvalidInput("the ROI is too complex to segment: the object of " + toString(interval) + " has " +
                       std::to_string(blobs) + " blobs, more than the limit of " + std::to_string(limit) +
                       " an object");
}

namespace {

std::int64_t countInside(const std::vector<std::int64_t>& histogram, const HueInterval& a,
                         const HueInterval* b = nullptr) {
  std::int64_t total = 0;
  for (int h = 0; h < kHueLevels; ++h)
    if (a.contains(h) && (!b || b->contains(h))) total += histogram[h];
  return total;
}

}  // namespace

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

}  // namespace fv::segmentation_rules
