#include "skills/colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "skills/errors.hpp"
#include "skills/image_checks.hpp"

namespace fv {
namespace {

// Hue depends only on the differences d1 = R-G and d2 = R-B (G-B = d2-d1),
// so one table of 511 x 511 entries (255 KiB, computed once with the exact
// formula) replaces acos and sqrt per pixel without changing a single value.
constexpr int kDiffSpan = 511;

int hueFromDifferences(int rg, int rb) {
  const int gb = rb - rg;
  const double denominator = std::sqrt(double(rg) * rg + double(rb) * gb);
  if (denominator == 0.0) return 0;  // R = G = B: grey, hue 0 by definition
  double cosine = 0.5 * (rg + rb) / denominator;
  cosine = std::max(-1.0, std::min(1.0, cosine));  // rounding may step past 1
  double degrees = std::acos(cosine) * 180.0 / M_PI;
  if (gb < 0) degrees = 360.0 - degrees;  // B > G: lower half of the circle
  const int units = static_cast<int>(std::floor(degrees / 2.0 + 0.5));
  return units % kHueLevels;
}

const std::vector<std::uint8_t>& hueTable() {
  static const std::vector<std::uint8_t> table = [] {
    std::vector<std::uint8_t> t(kDiffSpan * kDiffSpan);
    for (int rg = -255; rg <= 255; ++rg)
      for (int rb = -255; rb <= 255; ++rb)
        t[(rg + 255) * kDiffSpan + (rb + 255)] =
            static_cast<std::uint8_t>(hueFromDifferences(rg, rb));
    return t;
  }();
  return table;
}

inline std::uint8_t lookupHue(const std::uint8_t* table, int b, int g, int r) {
  return table[(r - g + 255) * kDiffSpan + (r - b + 255)];
}

}  // namespace

int hsiHue(int r, int g, int b) { return hueFromDifferences(r - g, r - b); }

void requireColourImage(const cv::Mat& image, const std::string& what) { requireImage(image, what, {CV_8UC3}); }

HsiImage toHsi(const cv::Mat& bgr) {
  requireColourImage(bgr, "image");
  const std::uint8_t* table = hueTable().data();
  HsiImage hsi{cv::Mat(bgr.size(), CV_8UC1), cv::Mat(bgr.size(), CV_8UC1),
               cv::Mat(bgr.size(), CV_8UC1)};
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* h = hsi.hue.ptr<std::uint8_t>(y);
    std::uint8_t* s = hsi.saturation.ptr<std::uint8_t>(y);
    std::uint8_t* v = hsi.intensity.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const int b = p[0], g = p[1], r = p[2];
      const int sum = b + g + r;
      const int lowest = std::min(b, std::min(g, r));
      h[x] = lookupHue(table, b, g, r);
      s[x] = sum == 0 ? 0 : cv::saturate_cast<std::uint8_t>(255.0 * (1.0 - 3.0 * lowest / sum));
      v[x] = static_cast<std::uint8_t>((sum + 1) / 3);
    }
  }
  return hsi;
}

namespace {

/// 256-entry table per channel: value -> gain * value, saturated.
struct GainTables {
  std::array<std::uint8_t, 256> blue{}, green{}, red{};
  explicit GainTables(const ColourGains& g) {
    for (int v = 0; v < 256; ++v) {
      blue[v] = cv::saturate_cast<std::uint8_t>(v * g.blue);
      green[v] = cv::saturate_cast<std::uint8_t>(v * g.green);
      red[v] = cv::saturate_cast<std::uint8_t>(v * g.red);
    }
  }
};

void requireLimits(const AchromaticLimits& limits) {
  if (limits.minSaturation < 0.0 || limits.minSaturation > 1.0)
    throw InvalidInput("achromatic saturation limit must be in [0,1], got " +
                       std::to_string(limits.minSaturation));
  if (limits.minIntensity < 0 || limits.minIntensity > 255)
    throw InvalidInput("achromatic intensity limit must be in [0,255], got " +
                       std::to_string(limits.minIntensity));
}

}  // namespace

ColourGains neutralGains(const cv::Mat& bgr, double minShare) {
  requireColourImage(bgr, "image");
  // Neutral: saturation below 0.25 (a cast adds some), intensity above 60
  // (dark pixels' colour is noise). Every 4th pixel of every 4th row is
  // plenty for three means.
  constexpr int kStep = 4;
  double sum[3] = {0, 0, 0};
  std::int64_t neutral = 0, sampled = 0;
  for (int y = 0; y < bgr.rows; y += kStep) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; x += kStep, ++sampled) {
      const std::uint8_t* q = p + 3 * x;
      const int total = q[0] + q[1] + q[2];
      const int lowest = std::min(q[0], std::min(q[1], q[2]));
      if (total < 3 * 60 || 4 * 3 * lowest < 3 * total) continue;  // S = 1 - 3 min / sum < 0.25
      for (int c = 0; c < 3; ++c) sum[c] += q[c];
      ++neutral;
    }
  }
  if (neutral == 0 || neutral < minShare * sampled) return {};
  const double grey = (sum[0] + sum[1] + sum[2]) / 3.0;
  auto gain = [&](double channel) {
    return std::clamp(channel > 0 ? grey / channel : kMaxGain, 1.0 / kMaxGain, kMaxGain);
  };
  return {gain(sum[0]), gain(sum[1]), gain(sum[2])};
}

namespace {

/// The identity correction: the pixel as it is, at no cost.
struct AsIs {
  std::uint8_t blue(std::uint8_t v) const { return v; }
  std::uint8_t green(std::uint8_t v) const { return v; }
  std::uint8_t red(std::uint8_t v) const { return v; }
};

/// A cast's correction, by table, applied inside the hue pass: a corrected
/// copy of the image would be one more ROI-sized write and read.
struct ByTables {
  const GainTables& t;
  std::uint8_t blue(std::uint8_t v) const { return t.blue[v]; }
  std::uint8_t green(std::uint8_t v) const { return t.green[v]; }
  std::uint8_t red(std::uint8_t v) const { return t.red[v]; }
};

template <class Correction>
cv::Mat codesOf(const cv::Mat& bgr, const AchromaticLimits& limits, const Correction& correct) {
  const std::uint8_t* table = hueTable().data();
  cv::Mat codes(bgr.size(), CV_8UC1);
  // saturation < s  <=>  3 min > (1 - s) sum;  intensity < i  <=>  sum < 3 i.
  // Integers scaled by 1024 keep the test exact enough and branch-light.
  const int satScale = static_cast<int>(std::lround((1.0 - limits.minSaturation) * 1024.0));
  const int minSum = limits.enabled ? 3 * limits.minIntensity : 0;
  const int satLimit = limits.enabled ? satScale : 3 * 1024;  // disabled: no pixel is achromatic
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* c = codes.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const int b = correct.blue(p[0]), g = correct.green(p[1]), r = correct.red(p[2]);
      const int sum = b + g + r;
      const int lowest = std::min(b, std::min(g, r));
      // A branch, not a select: most pixels of a ROI are achromatic, in
      // runs the branch predicts, and they then skip the table's load.
      if (sum < minSum || 3 * 1024 * lowest > satLimit * sum) {
        c[x] = kAchromatic;
        continue;
      }
      c[x] = lookupHue(table, b, g, r);
    }
  }
  return codes;
}

}  // namespace

cv::Mat hueCodes(const cv::Mat& bgr, const AchromaticLimits& limits, const ColourGains& gains) {
  requireColourImage(bgr, "image");
  requireLimits(limits);
  if (gains.identity()) return codesOf(bgr, limits, AsIs{});
  const GainTables tables(gains);
  return codesOf(bgr, limits, ByTables{tables});
}

std::string colourName(const HueInterval& interval) {
  // Bands on the 0..179 scale (degrees / 2). Red wraps around 0. The paper's
  // own results fix three of them: [0,8] red, [35,55] green, [97,117] blue.
  struct Band { int upTo; const char* name; };
  static constexpr std::array<Band, 9> kBands{{{8, "red"},
                                              {18, "orange"},
                                              {33, "yellow"},
                                              {78, "green"},
                                              {95, "cyan"},
                                              {130, "blue"},
                                              {150, "purple"},
                                              {170, "magenta"},
                                              {180, "red"}}};
  const int centre = interval.centre();
  for (const Band& band : kBands)
    if (centre < band.upTo) return band.name;
  return "red";
}

int circularHueDistance(int a, int b) {
  int d = ((b - a) % kHueLevels + kHueLevels) % kHueLevels;  // 0..179
  return d > kHueLevels / 2 ? d - kHueLevels : d;
}

std::string toString(const HueInterval& interval) {
  return "[" + std::to_string(interval.lo) + "," + std::to_string(interval.hi) + "]";
}

}  // namespace fv
