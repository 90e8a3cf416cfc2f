#pragma once
// Inside the closed-loop segmentation: the robust rules, one file each (rules_common.cpp,
// rule_minima.cpp, rule_hue_neighbours.cpp, rule_regions.cpp, rule_objects.cpp,
// rule_two_populations.cpp), and what they share with segmentation.cpp. Not a public header:
// skills/segmentation/segmentation.hpp is the interface.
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

#include "skills/segmentation/segmentation.hpp"

namespace fv::segmentation_rules {

void validate(const SegmentationOptions& o);

/// The work bound (SegmentationOptions::maxBlobsPerObject): InvalidInput
/// when the object of `interval` would have more than `limit` blobs.
void requireBlobsWithin(const Regions& regions, const BlobFilter& filter, const HueInterval& interval, int limit);

/// Intersection over union of the pixel sets two intervals segment.
double overlapOf(const std::vector<std::int64_t>& histogram, const HueInterval& a,
                 const HueInterval& b);

cv::Mat thresholdCodes(const cv::Mat& codes, const HueInterval& interval);

SegmentedObject makeObject(const cv::Mat& codes, const CharacteristicSample& sample,
                           const BlobFilter& filter, const cv::Rect& roi, bool dropNoise, int maxBlobs);

std::string percent(double share);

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

bool isCliff(const Characteristic& ch, int from, int to);

std::vector<Candidate> acceptMinima(const cv::Mat& codes, const std::vector<std::int64_t>& histogram,
                                    const SegmentationOptions& options, Segmentation& result);

/// Rule 4, groups: candidates next to each other on the hue circle (their
/// intervals overlap, or leave a gap of at most half a width) are hue
/// neighbours: one object's hues may straddle both (a shaded candy).
void groupHueNeighbours(std::vector<Candidate>& candidates, int width);

/// The hue where b's owned interval starts when it overlaps a's: the cut
/// inside the shared hues that best separates the two populations (Otsu's
/// criterion over the hues of both intervals, largest between-class
/// variance). A valley of the histogram is no guide here: where one object
/// is much larger, the shared hues hold only the smaller one's tail.
int otsuCut(const std::vector<std::int64_t>& histogram, const HueInterval& a, const HueInterval& b);

/// Rule 4, hues: neighbours on the circle whose intervals overlap split the
/// shared hues beside a population of one hue (singleHueCut), else at
/// otsuCut. Returns, per hue, the index of the owning candidate or -1.
std::vector<int> splitSharedHues(const std::vector<std::int64_t>& histogram, const Characteristic& ch, int width,
                                 double tailShare, std::vector<Candidate>& candidates);

/// Per-pixel owner (255 = none) from the hue owners. Achromatic pixels,
/// most of a ROI, have none: a block of 16 of them is written in one store
/// (cv::LUT would look up every pixel, one at a time).
cv::Mat ownerOfPixels(const cv::Mat& codes, const std::vector<int>& hueOwner);

/// The bounding box of each candidate's pixels in `owner` (index = owner,
/// `count` of them; empty when it owns none), in one pass: what
/// cv::boundingRect(owner == k) gives, without a full-ROI mask and pass per
/// candidate. Unowned pixels (255) are most of a ROI and skipped by blocks.
/// Only the pixels in `area` are looked at; the boxes are in `owner`'s
/// coordinates.
std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, const cv::Rect& area, int count);

std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, int count);

/// `boxes`: ownerBoxes() of `fullOwner`, kept up to date: the pixels move
/// between the group's members only, inside the box around them, so their
/// boxes are measured again there alone.
void assignRegions(const cv::Mat& fullCodes, const std::vector<Candidate>& candidates, int group,
                   const SegmentationOptions& options, std::vector<cv::Rect>& boxes, cv::Mat& fullOwner);

/// Rule 5 in two steps: an object exists when its largest region is above
/// the ROI's noise size (`roiFilter`); its other regions are kept against
/// its own largest (`ownFilter`). `mask` receives the kept regions.
std::vector<Blob> objectBlobs(const Regions& regions, const BlobFilter& roiFilter, const BlobFilter& ownFilter,
                              const cv::Point& offset, cv::Mat& mask);

/// `histogram`: of the codes of the ROI's inside (the pixels the
/// characteristic counts, and from its pass), so that overlaps of two
/// intervals' segmented sets need no pass over the image. Returns rule 5's
/// filter of the ROI (its largest object region), which rule 7 describes
/// the objects it splits with.
BlobFilter robustObjects(const cv::Mat& codes, const std::vector<std::int64_t>& histogram,
                         const SegmentationOptions& options, Segmentation& result);

/// Brightness 0..255 on the codes' 0..179 scale, so that the characteristic
/// sweeps it as it sweeps hue (linearly: brightness does not wrap).
cv::Mat brightnessScale();

/// The saturation limit alone: dark pixels keep their hue (rule 7).
AchromaticLimits darkLimitsOf(AchromaticLimits limits);

/// Rule 7's darker part: the dark, saturated pixels (`darkCodes`: hue codes
/// with the saturation limit alone) within one interval width of
/// `interval`'s hues and below `cut` (`levels`: brightnessLevels), in the
/// regions that hold a pixel of `seeds`, and the holes they enclose: a
/// dark candy's highlight is white, or too bright for the dark population
/// (a lit candy's keeps its hue). Never `others`' pixels.
cv::Mat darkPartOf(const cv::Mat& darkCodes, const cv::Mat& levels, const cv::Mat& seeds, const HueInterval& interval,
                   int width, int cut, const cv::Mat& others);

/// How the ROI was coded, and rule 5's filter: what the split needs besides
/// the codes.
struct SplitContext {
  const cv::Mat& crop;             // the ROI, BGR
  const cv::Mat& codes;            // its hue codes
  AchromaticLimits limits;         // the codes' limits (scaled by the white level)
  ColourGains gains;
  BlobFilter roiFilter;            // rule 5's, of the ROI
};

/// Rule 7 over the robust objects: each that may hold two populations is
/// split; the dark part follows it in the list.
void splitTwoPopulations(const SplitContext& c, const SegmentationOptions& options, Segmentation& result);

}  // namespace fv::segmentation_rules
