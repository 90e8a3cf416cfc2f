#include "skills/features.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "skills/errors.hpp"
#include "skills/image_checks.hpp"

namespace fv {
namespace {

Blob describeRegion(const cv::Mat& labels, int label, const cv::Rect& box, int area,
                    cv::Point offset) {
  Blob blob;
  blob.area = area;
  blob.bbox = box + offset;
  // Moments of this region alone, on its bounding box: other regions that
  // reach into the box must not count.
  const cv::Mat region = labels(box) == label;
  blob.moments = cv::moments(region, true);
  blob.centroid = {box.x + offset.x + blob.moments.m10 / blob.moments.m00,
                   box.y + offset.y + blob.moments.m01 / blob.moments.m00};
  cv::HuMoments(blob.moments, blob.hu.data());
  return blob;
}

}  // namespace

int BlobFilter::keepFrom(int largest) const {
  const int reference = std::max(largestArea, largest);
  return std::max(minArea, static_cast<int>(std::ceil(noiseFraction * reference)));
}

int Regions::largestArea() const {
  int largest = 0;
  for (int k = 1; k < count(); ++k) largest = std::max(largest, stats.at<int>(k, cv::CC_STAT_AREA));
  return largest;
}

namespace {

/// cv::connectedComponentsWithStats' stats of `labels` (CV_32S, `count`
/// labels), the same values in the same layout, from runs of equal labels
/// along each row. OpenCV 4.6 takes several times as long for its stats as
/// for the labelling itself; the labels are the same, as both run the same
/// algorithm.
cv::Mat statsOf(const cv::Mat& labels, int count) {
  std::vector<int> left(count, INT_MAX), top(count, INT_MAX), right(count, INT_MIN), bottom(count, INT_MIN),
      area(count, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols;) {
      const int label = l[x];
      int end = x + 1;
      while (end < labels.cols && l[end] == label) ++end;
      area[label] += end - x;
      left[label] = std::min(left[label], x);
      right[label] = std::max(right[label], end - 1);
      top[label] = std::min(top[label], y);
      bottom[label] = std::max(bottom[label], y);
      x = end;
    }
  }
  cv::Mat stats(count, cv::CC_STAT_MAX, CV_32S);
  for (int k = 0; k < count; ++k) {
    int* row = stats.ptr<int>(k);
    row[cv::CC_STAT_AREA] = area[k];
    if (area[k] == 0) {
      // Only the background of a mask that is all object: OpenCV 4.6
      // reports it as (-1, INT_MAX, 0, 0), and so does this
      // (Features.LabelsAndStatsEqualOpenCvsOnRandomMasks).
      row[cv::CC_STAT_LEFT] = -1;
      row[cv::CC_STAT_TOP] = INT_MAX;
      row[cv::CC_STAT_WIDTH] = row[cv::CC_STAT_HEIGHT] = 0;
      continue;
    }
    row[cv::CC_STAT_LEFT] = left[k];
    row[cv::CC_STAT_TOP] = top[k];
    row[cv::CC_STAT_WIDTH] = right[k] - left[k] + 1;
    row[cv::CC_STAT_HEIGHT] = bottom[k] - top[k] + 1;
  }
  return stats;
}

}  // namespace

Regions labelRegions(const cv::Mat& mask) {
  requireImage(mask, "a segmented mask", {CV_8UC1}, EmptyImage::allowed);
  // Label only the box around the non-zero pixels: an object is small in
  // a large ROI, and labelling is the costliest step of a segmentation.
  const cv::Rect box = cv::boundingRect(mask);
  return labelRegionsInBox(box.empty() ? cv::Mat() : mask(box), box, mask.size());
}

Regions labelRegionsInBox(const cv::Mat& inBox, const cv::Rect& box, const cv::Size& maskSize) {
  Regions regions;
  regions.maskSize = maskSize;
  regions.origin = box.tl();
  const int count = cv::connectedComponents(box.empty() ? cv::Mat::zeros(1, 1, CV_8UC1) : inBox, regions.labels,
                                            8, CV_32S);
  regions.stats = statsOf(regions.labels, count);
  return regions;
}

std::vector<Blob> extractBlobs(const cv::Mat& mask, const BlobFilter& filter, cv::Point offset,
                               cv::Mat* keptMask) {
  return describeBlobs(labelRegions(mask), filter, offset, keptMask);
}

std::vector<Blob> describeBlobs(const Regions& regions, const BlobFilter& filter, cv::Point offset,
                                cv::Mat* keptMask) {
  if (filter.minArea < 1 || filter.noiseFraction < 0.0 || filter.noiseFraction > 1.0)
    throw InvalidInput("blob filter needs minArea >= 1 and noiseFraction in [0,1], got " +
                       std::to_string(filter.minArea) + " and " +
                       std::to_string(filter.noiseFraction));
  const cv::Mat& labels = regions.labels;
  const cv::Mat& stats = regions.stats;
  const int count = regions.count();
  const int keepFrom = filter.keepFrom(regions.largestArea());
  std::vector<std::pair<int, int>> kept;  // (area, label)
  for (int k = 1; k < count; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area >= keepFrom) kept.emplace_back(area, k);
  }
  // Largest first; equal areas in label (raster) order so results are stable.
  std::sort(kept.begin(), kept.end(),
            [](auto a, auto b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });

  std::vector<Blob> blobs;
  blobs.reserve(kept.size());
  for (const auto& [area, label] : kept) {
    const cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                       stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    blobs.push_back(describeRegion(labels, label, box, area, offset + regions.origin));
  }
  if (!blobs.empty()) blobs.front().dominant = true;

  if (keptMask) {
    cv::Mat keep = cv::Mat::zeros(1, count, CV_8UC1);
    for (const auto& entry : kept) keep.at<std::uint8_t>(entry.second) = 255;
    *keptMask = cv::Mat::zeros(regions.maskSize, CV_8UC1);
    const std::uint8_t* keepOf = keep.ptr<std::uint8_t>();
    const cv::Rect box(regions.origin, labels.size());
    if (!blobs.empty())
      for (int y = 0; y < labels.rows; ++y) {
        const int* l = labels.ptr<int>(y);
        std::uint8_t* m = keptMask->ptr<std::uint8_t>(y + box.y) + box.x;
        for (int x = 0; x < labels.cols; ++x) m[x] = keepOf[l[x]];
      }
  }
  return blobs;
}

}  // namespace fv
