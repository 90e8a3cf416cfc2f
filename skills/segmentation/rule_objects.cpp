// Rules 5 and 6: noise blobs dropped, background segmentations rejected.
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

}  // namespace

std::vector<Blob> objectBlobs(const Regions& regions, const BlobFilter& roiFilter, const BlobFilter& ownFilter,
                              const cv::Point& offset, cv::Mat& mask) {
  if (regions.largestArea() < roiFilter.keepFrom(0)) return {};
  return describeBlobs(regions, ownFilter, offset, &mask);
}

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
      result.rejected.push_back({s.increment, s.interval, verdict[k], Rejection::Background});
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
    // (19600 px) would drop; skills/features/object_features groups such parts.
    object.blobs = objectBlobs(regions[k], filter, options.blobs, result.roi.tl(), object.mask);
    if (!object.blobs.empty())
      result.objects.push_back(std::move(object));
    else if (regions[k].count() <= 1)
      result.rejected.push_back({s.increment, s.interval,
                                 "merged: its pixels are parts of other objects' regions", Rejection::Merged});
    else
      result.rejected.push_back({s.increment, s.interval,
                                 "noise: no region above the noise size of " +
                                     std::to_string(filter.keepFrom(0)) + " px",
                                 Rejection::Noise});
  }
  return filter;
}

}  // namespace fv::segmentation_rules
