#include "skills/features.hpp"

#include <algorithm>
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

Regions labelRegions(const cv::Mat& mask) {
  requireImage(mask, "a segmented mask", {CV_8UC1}, EmptyImage::allowed);
  // Label only the box around the non-zero pixels: an object is small in
  // a large ROI, and labelling is the costliest step of a segmentation.
  Regions regions;
  regions.maskSize = mask.size();
  const cv::Rect box = cv::boundingRect(mask);
  regions.origin = box.tl();
  cv::Mat centroids;
  cv::connectedComponentsWithStats(box.empty() ? cv::Mat::zeros(1, 1, CV_8UC1) : mask(box), regions.labels,
                                   regions.stats, centroids, 8, CV_32S);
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
