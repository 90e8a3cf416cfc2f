#pragma once
// Blob features of a binary segmented image (the paper's section 4): for
// every region of connected segmented pixels, its area, bounding box, width
// and height, centroid, central moments and the seven Hu moments.
#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace fv {

struct Blob {
  int area = 0;                   ///< pixels in the region
  cv::Rect bbox;                  ///< smallest upright rectangle holding it
  cv::Point2d centroid;           ///< centre of mass
  cv::Moments moments;            ///< raw, central (mu..) and normalised (nu..)
  std::array<double, 7> hu{};     ///< Hu's seven invariants
  bool dominant = false;          ///< the largest blob of its object
};

/// Which regions are noise. A region is kept when its area is at least
/// max(minArea, noiseFraction * reference), where the reference is the
/// largest region of the mask, or `largestArea` when that is larger (the
/// largest region among all objects of a ROI: noise is small next to the
/// objects, not only next to its own object).
struct BlobFilter {
  int minArea = 30;
  double noiseFraction = 0.0;
  int largestArea = 0;
  /// Smallest area kept in a mask whose own largest region has `largest` px.
  int keepFrom(int largest) const;
};

/// Pixels [from, to) of row y with one non-zero label.
struct LabelRun {
  int y, from, to, label;
};

/// The 8-connected regions of a mask, labelled once so that several steps
/// (finding the largest region of a ROI, then describing) share the work.
struct Regions {
  cv::Size maskSize;  ///< of the mask that was labelled
  cv::Point origin;   ///< where `labels` sits in that mask
  cv::Mat labels;     ///< CV_32S over the non-zero pixels' bounding box, 0 = background
  cv::Mat stats;      ///< cv::connectedComponentsWithStats layout, `labels` coordinates
  /// Every run of a non-zero label in `labels`, row by row (the stats'
  /// pass finds them; the moments need nothing else).
  std::vector<LabelRun> runs;
  int count() const { return stats.rows; }  ///< including the background
  int largestArea() const;
};

/// Labels the non-zero pixels of `mask` (CV_8UC1); throws InvalidInput otherwise.
Regions labelRegions(const cv::Mat& mask);

/// labelRegions of a mask of `maskSize` whose non-zero pixels have the
/// bounding box `box` (cv::boundingRect of the mask), given only as
/// `inBox`, its part inside that box: the same Regions, without a pass over
/// (or even a copy of) the rest of the mask. An empty box: no regions.
Regions labelRegionsInBox(const cv::Mat& inBox, const cv::Rect& box, const cv::Size& maskSize);

/// cv::moments(labels(box) == label, true), to the last bit, without the
/// mask: from runs of `label` (CV_32S labels; `box` inside them).
cv::Moments momentsOfLabel(const cv::Mat& labels, int label, const cv::Rect& box);

/// How many of `regions` pass `filter`: the blobs describeBlobs would
/// describe, counted from the labelling's stats alone.
int keptRegionCount(const Regions& regions, const BlobFilter& filter);

/// The regions that pass `filter`, described; see extractBlobs.
std::vector<Blob> describeBlobs(const Regions& regions, const BlobFilter& filter,
                                cv::Point offset = {}, cv::Mat* keptMask = nullptr);

/// Regions of 8-connected non-zero pixels of `mask` (CV_8UC1), largest
/// first, the largest marked dominant. `offset` is added to every coordinate
/// (a mask of a ROI reports in full-image pixels). When `keptMask` is given,
/// it receives the mask with the dropped regions cleared.
std::vector<Blob> extractBlobs(const cv::Mat& mask, const BlobFilter& filter,
                               cv::Point offset = {}, cv::Mat* keptMask = nullptr);

}  // namespace fv
