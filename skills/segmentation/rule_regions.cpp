// Rule 4, by region: each connected region of shared hues goes whole to one object.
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

}  // namespace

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

}  // namespace fv::segmentation_rules
