#pragma once
// The paper's input-output characteristic (section 3.1, Figure 5): for each
// threshold increment i, the ROI is thresholded with the interval
// [i, i + width] and the uncertainty I = -log2(n8 / n) of the result is
// measured, where n counts the segmented pixels and n8 those whose eight
// neighbours are all segmented. Only pixels whose 3x3 neighbourhood lies
// inside the ROI are counted; I = 0 where n8 = 0 (the paper's I(0) = 0).
//
// Two implementations that must agree exactly on every input:
//  - characteristicReferenceSweep: the literal per-increment thresholding,
//    kept as the reference for tests and benchmarks;
//  - characteristicOnePass: one pass over the pixels. A pixel of hue h is
//    segmented for i in [h - width, h], and fully surrounded for
//    i in [max3x3 - width, min3x3]; difference arrays over i then give n(i)
//    and n8(i) for every i at once. No per-increment image is ever made,
//    and no ROI-sized one either: the 3x3 minimum and maximum are taken row
//    by row, and blocks of achromatic codes are skipped whole.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "skills/colour/hue_interval.hpp"

namespace fv {

/// How the increments sweep the hue axis.
struct SweepSpec {
  int width = 20;         ///< interval [i, i + width], both ends included
  bool circular = false;  ///< false: the paper's i in [0, 180 - width);
                          ///< true: i in [0, 180), intervals wrap past 179

  /// Number of increments: 180 - width (paper: 160) or 180 when circular.
  int increments() const { return circular ? kHueLevels : kHueLevels - width; }
  HueInterval intervalAt(int increment) const;
  /// Throws InvalidInput when the width is outside [kMinWidth, kMaxWidth].
  void validate() const;

  static constexpr int kMinWidth = 1;
  static constexpr int kMaxWidth = 60;  ///< also keeps circular arcs < 90
};

struct CharacteristicSample {
  int increment = 0;
  HueInterval interval;
  std::int64_t segmented = 0;   ///< n
  std::int64_t surrounded = 0;  ///< n8
  double uncertainty = 0.0;     ///< I = -log2(n8 / n), 0 where n8 = 0
  /// A sample with n8 = 0 carries no measurement (the paper's I(0) = 0).
  bool measured() const { return surrounded > 0; }
};

using Characteristic = std::vector<CharacteristicSample>;

/// I = -log2(n8 / n), and 0 where n8 = 0.
double uncertaintyOf(std::int64_t segmented, std::int64_t surrounded);

/// `codes`: CV_8UC1 hue codes of the ROI alone (0..179, or kAchromatic which
/// is never segmented), at least 3x3. Throws InvalidInput otherwise.
Characteristic characteristicOnePass(const cv::Mat& codes, const SweepSpec& spec);
/// The same, and the histogram of the codes it counted (index = code,
/// 256 entries; the pixels whose 3x3 neighbourhood lies inside the ROI):
/// what later steps need to compare intervals by their pixels, for free.
Characteristic characteristicOnePass(const cv::Mat& codes, const SweepSpec& spec,
                                     std::vector<std::int64_t>& insideHistogram);
Characteristic characteristicReferenceSweep(const cv::Mat& codes, const SweepSpec& spec);

/// Increments at the local minima of I over the measured samples (samples
/// with n8 = 0 count as missing, never as minima). A plateau of equal values
/// counts once, at its middle. Circular sweeps wrap around.
std::vector<int> localMinima(const Characteristic& characteristic, bool circular);

}  // namespace fv
