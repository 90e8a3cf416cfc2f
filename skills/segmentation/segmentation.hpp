#pragma once
// Closed-loop segmentation of an image ROI (the paper's section 3): the
// threshold interval is the actuator, the uncertainty I of the segmented
// ROI the controlled variable, and an extremum search over the
// characteristic I(i) picks one interval per object (one per local minimum).
//
// Three modes:
//  - Paper: the paper to the letter. Linear hue, grey pixels at hue 0,
//    i in [0, 180 - width), one object per local minimum of I.
//  - Robust (default): what the paper leaves open, done well; each rule is
//    documented in segmentation.cpp and docs/algorithm.md with the failure
//    it fixes.
//  - OpenLoop: the paper's section 5 baseline. One interval centred on the
//    mean hue of the ROI, no feedback.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/colour/colour.hpp"
#include "skills/features/features.hpp"
#include "skills/segmentation/characteristic.hpp"

namespace fv {

enum class SegmentationMode { Robust, Paper, OpenLoop };

/// The most blobs a segmented object may have: what a Segmentation carries
/// over the IDL (idl/corba/idl_conversions.hpp), so an answer never holds an
/// object that its caller would have to refuse.
constexpr int kMaxBlobsAnObject = 4096;

/// "robust", "paper" or "open-loop".
const char* toString(SegmentationMode mode);

struct SegmentationOptions {
  SegmentationMode mode = SegmentationMode::Robust;
  int width = 20;                 ///< interval width, SweepSpec limits
  AchromaticLimits achromatic;    ///< robust mode only; paper/open-loop ignore it
  bool removeColourCast = true;   ///< robust mode: neutralGains() before the hue
  BlobFilter blobs{30, 0.1};      ///< noise filter (robust); paper keeps minArea only
  /// Robust: two minima whose segmented pixel sets overlap by at least this
  /// (intersection over union), by hue and by their unbroken cores in the
  /// image, are one object.
  double mergeOverlap = 0.4;
  /// Robust: the chosen increment is the middle of the floor of its basin,
  /// the increments around the minimum where I stays within this of it.
  double floorTolerance = 0.1;
  /// Robust: hue neighbours' pixels in one connected region are one object
  /// when the hue steps across their seams by at most this: on average over
  /// the region, and in the median where each part meets the majority's body.
  double maxSeamStep = 8.0;
  /// Robust: a minimum with I above this (fewer than half its segmented
  /// pixels surrounded) is a fringe along other objects' edges, unless its
  /// own regions are within it and its core is object-sized (blobs'
  /// noiseFraction of the largest good minimum's).
  double maxUncertainty = 1.0;
  /// Robust: start the search from a known interval (the World Model's, of
  /// the same object seen earlier): only minima within `seedRadius`
  /// increments of seed->lo are considered, so a cluttered ROI gives the
  /// object that was asked for.
  std::optional<HueInterval> seed;
  int seedRadius = 15;
  /// Robust: a segmentation reaching three sides of the ROI and holding
  /// more than this share of its pixels is background (one reaching all
  /// four sides always is); an object inside the ROI may fill it.
  double maxRoiShare = 0.5;
  /// The work bound of a legal but expensive crop (every mode): an object
  /// (in robust mode, a candidate not judged background) whose pixels form
  /// more blobs than this is refused with InvalidInput ("too complex",
  /// naming the limit) as soon as its regions are labelled, before any is
  /// described, and nothing after it is computed. A crop of
  /// noise gives thousands an object (a 2800x2800 crop of 8x8 tiles of
  /// random colour: 8400 in paper mode, which would take 14 s and 1.4 GB);
  /// every scene, photo and random image of test_segmentation_exact stays
  /// under it.
  int maxBlobsPerObject = kMaxBlobsAnObject;
};

/// One object: one interval, its mask and its blobs.
struct SegmentedObject {
  int increment = 0;           ///< u_opt, the chosen threshold increment
  HueInterval interval;        ///< [u_opt, u_opt + width]
  double uncertainty = 0.0;    ///< I at u_opt
  std::string colour;          ///< colourName(interval); darkColourName(interval) for
                               ///< the darker of two populations of one interval (rule 7)
  cv::Mat mask;                ///< ROI-sized CV_8UC1, 255 = object pixel
  std::vector<Blob> blobs;     ///< full-image coordinates, dominant first
  int area() const;            ///< pixels of all blobs
};

/// Why robust mode did not keep a minimum.
enum class Rejection { OutsideSeedSearch, Noise, PoorQuality, Duplicate, Background, Merged };

/// A minimum that robust mode looked at and did not keep, with the reason.
struct RejectedMinimum {
  int increment = 0;
  HueInterval interval;
  std::string reason;  ///< in words, with the figures
  Rejection kind = Rejection::Noise;
};

struct Segmentation {
  cv::Rect roi;
  SegmentationMode mode = SegmentationMode::Robust;
  int width = 20;
  ColourGains gains;              ///< colour cast removed first (robust)
  /// The achromatic limits asked for (enabled only in robust mode), before
  /// the white level scaled them: what a later step looking for the same
  /// objects in another image of the pair must use (stereoFeatures).
  AchromaticLimits limits;
  /// Robust: the scene's white level (whiteLevel()), 0 when not measured;
  /// the achromatic intensity limit was scaled by it (relativeToWhite()).
  double whiteLevel = 0.0;
  Characteristic characteristic;  ///< I(i) over the ROI
  std::vector<int> minima;        ///< every local minimum of I
  std::vector<SegmentedObject> objects;
  std::vector<RejectedMinimum> rejected;
};

/// Throws InvalidInput unless `roi` is non-empty, at least 3x3 and inside an
/// image of `size`; the message gives both.
void requireRoiInside(const cv::Rect& roi, const cv::Size& size);

/// The white level of a scene: the mean HSI intensity of the bright half of
/// its weakly saturated pixels (walls, shelves, labels), 0 when it has none.
/// Every 4th pixel of every 4th row is sampled. Throws InvalidInput for
/// anything but an 8-bit colour image.
double whiteLevel(const cv::Mat& bgr);

/// Robust mode: `limits` with the intensity limit scaled by the white level
/// (white / kNominalWhite, within [kMinWhiteScale, 1]), so that in dim light
/// objects darker than the fixed limit but well above the scene's black
/// keep their hue. A white level of 0 (not measured) leaves them as they are.
constexpr double kNominalWhite = 200.0;
constexpr double kMinWhiteScale = 0.25;
AchromaticLimits relativeToWhite(const AchromaticLimits& limits, double whiteLevel);

/// The mask (CV_8UC1, 255 = segmented) of `interval` on a BGR image, with
/// the same achromatic limits and colour gains a robust segmentation used:
/// how an object found in one image is looked for in another (the right
/// image of the pair, a later frame).
cv::Mat thresholdInterval(const cv::Mat& bgr, const HueInterval& interval,
                          const AchromaticLimits& limits, const ColourGains& gains);
/// The same mask from hue codes already made (hueCodes with those limits
/// and gains): several intervals looked for in one image pay for one
/// colour pass.
cv::Mat thresholdHueCodes(const cv::Mat& codes, const HueInterval& interval);

/// Rule 7's brightness levels: brightnessOf after `gains`, on the hue
/// codes' 0..179 scale (CV_8UC1), which its second loop sweeps.
cv::Mat brightnessLevels(const cv::Mat& bgr, const ColourGains& gains);

/// The level (brightnessLevels) that best tells a split object's two parts
/// apart in the image the split was made in (`darker`, `lighter`: their
/// masks, CV_8UC1 of `levels`' size): the most of the darker's pixels below
/// it and of the lighter's at or above it, the middle of the best run.
/// Throws InvalidInput when the sizes or types disagree.
int brightnessCut(const cv::Mat& levels, const cv::Mat& darker, const cv::Mat& lighter);

/// Rule 7's two parts of one interval looked for in another image (the
/// right one of the pair), as the split took them: the darker, the dark,
/// saturated pixels within one interval width of its hues below `cut`, in
/// regions holding a pixel of the interval, with their holes; the lighter,
/// the interval's pixels of `codes` (hueCodes with `limits` and `gains`)
/// outside the darker's. Throws InvalidInput for a bad image or width.
struct SplitMasks {
  cv::Mat darker, lighter;
};
SplitMasks thresholdSplit(const cv::Mat& bgr, const cv::Mat& codes, const HueInterval& interval, int width,
                          const AchromaticLimits& limits, const ColourGains& gains, int cut);

/// Segments the ROI of an 8-bit BGR image. Throws InvalidInput for a bad
/// image, ROI or option; an ROI with no object gives an empty object list.
Segmentation segment(const cv::Mat& bgr, const cv::Rect& roi,
                     const SegmentationOptions& options = {});

}  // namespace fv
