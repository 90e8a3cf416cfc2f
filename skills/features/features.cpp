#include "skills/features/features.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
namespace {

// cv::moments(mask, true) of OpenCV 4.6 sums each 32x32 tile of the mask
// in integers, with every set pixel counted as 255, scales the tile's sums
// by 1/255 and adds the tiles in raster order in doubles. The functions
// below do the same arithmetic in the same order, but find the integer
// sums from runs of one label instead of from a mask, so that no mask is
// made and no pixel is visited twice. Tests: test_segmentation_exact and
// Features.RunMomentsEqualOpenCvsOnRandomMasks.
constexpr int kTile = 32;

/// Sums of x^0..x^3 over x in [0, n), n in [0, kTile].
struct PowerSums {
  std::int64_t s[4][kTile + 1];
  constexpr PowerSums() : s{} {
    for (int n = 1; n <= kTile; ++n) {
      const std::int64_t x = n - 1;
      s[0][n] = s[0][n - 1] + 1;
      s[1][n] = s[1][n - 1] + x;
      s[2][n] = s[2][n - 1] + x * x;
      s[3][n] = s[3][n - 1] + x * x * x;
    }
  }
};
constexpr PowerSums kPowerSums;

/// One tile's integer moments m00, m10, m01, m20, m11, m02, m30, m21, m12,
/// m03 (OpenCV's order) in tile coordinates, a set pixel counting 1.
using TileSums = std::array<std::int64_t, 10>;

/// Adds the pixels [from, to) of row `y` of a tile (tile coordinates).
void addRun(TileSums& t, int y, int from, int to) {
  std::int64_t p[4];
  for (int k = 0; k < 4; ++k) p[k] = kPowerSums.s[k][to] - kPowerSums.s[k][from];
  const std::int64_t yy = std::int64_t{y} * y;
  t[0] += p[0];
  t[1] += p[1];
  t[2] += p[0] * y;
  t[3] += p[2];
  t[4] += p[1] * y;
  t[5] += p[0] * yy;
  t[6] += p[3];
  t[7] += p[2] * y;
  t[8] += p[1] * yy;
  t[9] += p[0] * yy * y;
}

/// cv::moments' accumulation of one tile at (x, y) of the mask into the
/// raw moments `m` (m00..m03 as in TileSums), with its expressions as they
/// are: a different grouping would change the last bits.
void addTile(const TileSums& t, int x, int y, double* m) {
  double mom[10];
  const double s = 1. / 255;
  for (int k = 0; k < 10; ++k) mom[k] = static_cast<double>(static_cast<int>(t[k] * 255)) * s;
  const double xm = x * mom[0], ym = y * mom[0];
  m[0] += mom[0];
  m[1] += mom[1] + xm;
  m[2] += mom[2] + ym;
  m[3] += mom[3] + x * (mom[1] * 2 + xm);
  m[4] += mom[4] + x * (mom[2] + ym) + y * mom[1];
  m[5] += mom[5] + y * (mom[2] * 2 + ym);
  m[6] += mom[6] + x * (3. * mom[3] + x * (3. * mom[1] + xm));
  m[7] += mom[7] + x * (2 * (mom[4] + y * mom[1]) + x * (mom[2] + ym)) + y * mom[3];
  m[8] += mom[8] + y * (2 * (mom[4] + x * mom[2]) + y * (mom[1] + xm)) + x * mom[5];
  m[9] += mom[9] + y * (3. * mom[5] + y * (3. * mom[2] + ym));
}

/// cv::moments' integer tile sums of one region, over the grid of tiles of
/// its bounding box, filled run by run in any order (integers: exact).
class TileMoments {
 public:
  explicit TileMoments(const cv::Rect& box)
      : box_(box), columns_((box.width + kTile - 1) / kTile),
        tiles_(static_cast<std::size_t>(columns_) * ((box.height + kTile - 1) / kTile)) {}

  /// Adds the pixels [from, to) of row `y`, in the labels' coordinates; a
  /// run is split where tiles meet.
  void add(int y, int from, int to) {
    y -= box_.y;
    TileSums* row = &tiles_[static_cast<std::size_t>(y / kTile) * columns_];
    for (from -= box_.x, to -= box_.x; from < to;) {
      const int tile = from / kTile, end = std::min(to, (tile + 1) * kTile);
      addRun(row[tile], y % kTile, from - tile * kTile, end - tile * kTile);
      from = end;
    }
  }

  /// The tiles added in raster order, as cv::moments adds them; the
  /// constructor finishes the central and normalised moments with
  /// cv::moments' own expressions.
  cv::Moments moments() const {
    double m[10] = {};
    for (std::size_t k = 0; k < tiles_.size(); ++k)
      if (tiles_[k][0] != 0)  // a tile without the region adds only zeros
        addTile(tiles_[k], static_cast<int>(k % columns_) * kTile, static_cast<int>(k / columns_) * kTile, m);
    return cv::Moments(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9]);
  }

 private:
  cv::Rect box_;
  int columns_;
  std::vector<TileSums> tiles_;
};

}  // namespace

cv::Moments momentsOfLabel(const cv::Mat& labels, int label, const cv::Rect& box) {
  TileMoments tiles(box);
  for (int y = box.y; y < box.br().y; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = box.x; x < box.br().x;) {
      int end = x + 1;
      while (end < box.br().x && l[end] == l[x]) ++end;
      if (l[x] == label) tiles.add(y, x, end);
      x = end;
    }
  }
  return tiles.moments();
}

namespace {

Blob describeRegion(const cv::Moments& moments, const cv::Rect& box, int area, cv::Point offset) {
  Blob blob;
  blob.area = area;
  blob.bbox = box + offset;
  blob.moments = moments;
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
cv::Mat statsOf(const cv::Mat& labels, int count, std::vector<LabelRun>& runs) {
  // Most rows of a region's box cross it once or twice: room for that
  // saves the vector's regrowths (a few allocations per labelling).
  runs.reserve(static_cast<std::size_t>(labels.rows) * 2);
  std::vector<int> left(count, INT_MAX), top(count, INT_MAX), right(count, INT_MIN), bottom(count, INT_MIN),
      area(count, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols;) {
      const int label = l[x];
      int end = x + 1;
      while (end < labels.cols && l[end] == label) ++end;
      if (label != 0) runs.push_back({y, x, end, label});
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
  regions.stats = statsOf(regions.labels, count, regions.runs);
  return regions;
}

std::vector<Blob> extractBlobs(const cv::Mat& mask, const BlobFilter& filter, cv::Point offset,
                               cv::Mat* keptMask) {
  return describeBlobs(labelRegions(mask), filter, offset, keptMask);
}

namespace {

cv::Rect boxOf(const cv::Mat& stats, int label) {
  return {stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
          stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT)};
}

/// Sets to 255 the pixels of `inBox` (the labels' box of a zeroed mask)
/// whose region is in `kept` (area, label): from the labelling's runs, so
/// neither the labels nor the dropped regions are read again.
void writeKeptMask(const Regions& regions, const std::vector<std::pair<int, int>>& kept, cv::Mat inBox) {
  std::vector<bool> keep(regions.count(), false);
  for (const auto& entry : kept) keep[entry.second] = true;
  for (const LabelRun& run : regions.runs)
    if (keep[run.label]) {
      std::uint8_t* m = inBox.ptr<std::uint8_t>(run.y);
      std::fill(m + run.from, m + run.to, std::uint8_t{255});
    }
}

}  // namespace

int keptRegionCount(const Regions& regions, const BlobFilter& filter) {
  const int keepFrom = filter.keepFrom(regions.largestArea());
  int kept = 0;
  for (int k = 1; k < regions.count(); ++k) kept += regions.stats.at<int>(k, cv::CC_STAT_AREA) >= keepFrom;
  return kept;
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

  // Moments of each region alone (as cv::moments of its own mask on its
  // box: other regions that reach into the box do not count), from the
  // labelling's runs in one pass.
  std::vector<int> slot(count, -1);
  std::vector<TileMoments> tiles;
  tiles.reserve(kept.size());
  for (const auto& entry : kept) {
    slot[entry.second] = static_cast<int>(tiles.size());
    tiles.emplace_back(boxOf(stats, entry.second));
  }
  for (const LabelRun& run : regions.runs)
    if (slot[run.label] >= 0) tiles[slot[run.label]].add(run.y, run.from, run.to);

  std::vector<Blob> blobs;
  blobs.reserve(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto& [area, label] = kept[k];
    blobs.push_back(describeRegion(tiles[k].moments(), boxOf(stats, label), area, offset + regions.origin));
  }
  if (!blobs.empty()) blobs.front().dominant = true;

  if (keptMask) {
    *keptMask = cv::Mat::zeros(regions.maskSize, CV_8UC1);
    if (!blobs.empty()) writeKeptMask(regions, kept, (*keptMask)(cv::Rect(regions.origin, labels.size())));
  }
  return blobs;
}

}  // namespace fv
