#pragma once
// RGB -> HSI colour conversion and the "hue codes" the segmentation runs on.
//
// Hue is the arccos form of HSI (docs/algorithm.md, Hue):
//   theta = acos(((R-G)+(R-B))/2 / sqrt((R-G)^2 + (R-B)(G-B)))
//   H = theta if B <= G else 360 - theta
// reported in units of 2 degrees, rounded to nearest with halves up, mod 180,
// so it shares OpenCV's 0..179 scale; grey pixels (R = G = B) get hue 0.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/colour/hue_interval.hpp"

namespace fv {

/// Hue-code value of a pixel that has no usable hue (robust mode only).
constexpr std::uint8_t kAchromatic = 255;

/// HSI hue of one pixel on the 0..179 scale, exactly as defined above.
int hsiHue(int r, int g, int b);

/// The three HSI planes, each CV_8UC1 of the input's size.
/// hue: 0..179; saturation: round(255 * (1 - 3 min(R,G,B) / (R+G+B)));
/// intensity: round((R+G+B) / 3).
struct HsiImage {
  cv::Mat hue;
  cv::Mat saturation;
  cv::Mat intensity;
};

/// Converts an 8-bit BGR image (OpenCV's channel order) to HSI.
/// Throws InvalidInput for anything but a non-empty CV_8UC3 image.
HsiImage toHsi(const cv::Mat& bgr);

/// Which pixels carry no trustworthy hue. White, grey and black surfaces have
/// a hue that is pure sensor noise; the paper segments them anyway (its grey
/// pixels all get hue 0), robust mode does not.
struct AchromaticLimits {
  bool enabled = true;          ///< false: every pixel keeps its hue (paper)
  double minSaturation = 0.15;  ///< HSI saturation below this: achromatic
  int minIntensity = 30;        ///< HSI intensity (0..255) below this: achromatic
};

/// Per-channel gains that undo a lamp's colour cast.
struct ColourGains {
  double blue = 1.0, green = 1.0, red = 1.0;
  bool identity() const { return blue == 1.0 && green == 1.0 && red == 1.0; }
};

/// The gains that make the image's neutral surfaces grey again: the mean
/// colour of its bright, weakly saturated pixels (white walls, shelves,
/// labels) is mapped to grey of the same intensity. A warm or cool lamp
/// shifts every hue, and most at the red-orange end where objects are
/// closest; this takes the shift out before the hue is measured. Identity
/// when fewer than `minShare` of the pixels look neutral (nothing to trust),
/// and never beyond [1/kMaxGain, kMaxGain].
ColourGains neutralGains(const cv::Mat& bgr, double minShare = 0.02);
constexpr double kMaxGain = 1.6;

/// neutralGains() and the scene's white level (whiteLevel() of
/// skills/segmentation/segmentation.hpp) from one pass over the same samples: robust
/// segment() needs both, and each alone would re-read the image.
struct NeutralSurvey {
  ColourGains gains;
  double whiteLevel = 0.0;
};
NeutralSurvey surveyNeutrals(const cv::Mat& bgr, double minShare = 0.02);

/// Hue codes of an 8-bit BGR image: the HSI hue 0..179, or kAchromatic
/// where the limits say the pixel has no hue. CV_8UC1 of the input's size.
/// `gains` are applied to the channels first. One pass through lookup
/// tables: no trigonometry per pixel.
cv::Mat hueCodes(const cv::Mat& bgr, const AchromaticLimits& limits, const ColourGains& gains = {});

/// The brightness of each pixel of an 8-bit BGR image after `gains`: its
/// largest channel (HSV's value), CV_8UC1 of the input's size. What tells
/// a brown candy from a red one of the same hue (segmentation's rule 7):
/// HSI intensity, the channels' mean, puts a saturated red at a third of its
/// brightness, among the brown's highlights.
cv::Mat brightnessOf(const cv::Mat& bgr, const ColourGains& gains = {});
/// The histogram (256 bins) of brightnessOf over the pixels where `mask`
/// (CV_8UC1, the image's size) is set, every `step`th pixel of every
/// `step`th row: a look at an object's brightness that costs a fraction of
/// a pass over its box.
std::array<int, 256> sampledBrightness(const cv::Mat& bgr, const cv::Mat& mask, const ColourGains& gains, int step);

/// Throws InvalidInput unless `image` is a non-empty 8-bit BGR image (CV_8UC3);
/// `what` names it in the message ("image", "left frame", ...). The
/// colour case of requireImage (base/image_checks.hpp).
void requireColourImage(const cv::Mat& image, const std::string& what);

/// A plain colour word for the centre of a hue interval ("red", "green",
/// "blue", ...). The bands are listed in colour.cpp with their reasons.
std::string colourName(const HueInterval& interval);
/// The word for the darker of two populations of one hue interval: "brown"
/// for the red, orange and yellow bands (brown is dark orange-red), else
/// "dark " and the hue's word ("dark green").
std::string darkColourName(const HueInterval& interval);

}  // namespace fv
