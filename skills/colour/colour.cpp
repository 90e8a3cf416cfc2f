#include "skills/colour/colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define FV_HUE_AVX2 1
#endif

#include "base/errors.hpp"
#include "base/image_checks.hpp"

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

/// The mean intensity of the bright half of `count` weakly saturated
/// samples (`histogram` of their intensity), 0 when there are none: grey
/// shadows and black are neutral too, but say nothing about how bright the
/// light is.
double brightHalfMean(const std::vector<std::int64_t>& histogram, std::int64_t count) {
  std::int64_t seen = 0, taken = 0;
  double sum = 0;
  for (int level = 255; level >= 0 && seen < (count + 1) / 2; --level) {
    seen += histogram[level];
    taken += histogram[level];
    sum += static_cast<double>(level) * histogram[level];
  }
  return taken == 0 ? 0.0 : sum / taken;
}

void requireLimits(const AchromaticLimits& limits) {
  if (limits.minSaturation < 0.0 || limits.minSaturation > 1.0)
    throw InvalidInput("achromatic saturation limit must be in [0,1], got " +
                       std::to_string(limits.minSaturation));
  if (limits.minIntensity < 0 || limits.minIntensity > 255)
    throw InvalidInput("achromatic intensity limit must be in [0,255], got " +
                       std::to_string(limits.minIntensity));
}

}  // namespace

NeutralSurvey surveyNeutrals(const cv::Mat& bgr, double minShare) {
  requireColourImage(bgr, "image");
  // Every 4th pixel of every 4th row is plenty for three means and a
  // histogram. Weakly saturated: S = 1 - 3 min / sum below 0.25 (a lamp's
  // cast adds some saturation to white).
  constexpr int kStep = 4;
  double sum[3] = {0, 0, 0};
  std::int64_t neutral = 0, sampled = 0;  // for the gains
  std::vector<std::int64_t> histogram(256, 0);  // of the intensity, for the white level
  std::int64_t weak = 0;
  for (int y = 0; y < bgr.rows; y += kStep) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; x += kStep, ++sampled) {
      const std::uint8_t* q = p + 3 * x;
      const int total = q[0] + q[1] + q[2];
      const int lowest = std::min(q[0], std::min(q[1], q[2]));
      if (total == 0 || 4 * 3 * lowest < 3 * total) continue;
      ++histogram[(total + 1) / 3];
      ++weak;
      if (total < 3 * 60) continue;  // for the gains, dark pixels' colour is noise
      for (int c = 0; c < 3; ++c) sum[c] += q[c];
      ++neutral;
    }
  }
  NeutralSurvey survey;
  survey.whiteLevel = brightHalfMean(histogram, weak);
  if (neutral == 0 || neutral < minShare * sampled) return survey;
  const double grey = (sum[0] + sum[1] + sum[2]) / 3.0;
  auto gain = [&](double channel) {
    return std::clamp(channel > 0 ? grey / channel : kMaxGain, 1.0 / kMaxGain, kMaxGain);
  };
  survey.gains = {gain(sum[0]), gain(sum[1]), gain(sum[2])};
  return survey;
}

ColourGains neutralGains(const cv::Mat& bgr, double minShare) { return surveyNeutrals(bgr, minShare).gains; }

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

/// The achromatic test in integers: saturation < s  <=>  3 min > (1 - s) sum
/// and intensity < i  <=>  sum < 3 i, with (1 - s) scaled by 1024.
struct Thresholds {
  int minSum;    ///< sum of the corrected channels below this: too dark
  int satLimit;  ///< 3 * 1024 * min > satLimit * sum: too weakly saturated

  explicit Thresholds(const AchromaticLimits& limits)
      : minSum(limits.enabled ? 3 * limits.minIntensity : 0),
        // disabled: 3 * 1024 * min <= 1024 * sum, no pixel is achromatic
        satLimit(limits.enabled ? static_cast<int>(std::lround((1.0 - limits.minSaturation) * 1024.0)) : 3 * 1024) {}
  bool achromatic(int sum, int lowest) const { return sum < minSum || 3 * 1024 * lowest > satLimit * sum; }
};

/// Codes of `count` corrected pixels from `p` on (BGR), one at a time.
template <class Correction>
void codesRow(const std::uint8_t* p, int count, std::uint8_t* c, const Correction& correct, const Thresholds& limits,
              const std::uint8_t* table) {
  for (int x = 0; x < count; ++x, p += 3) {
    const int b = correct.blue(p[0]), g = correct.green(p[1]), r = correct.red(p[2]);
    const int sum = b + g + r;
    const int lowest = std::min(b, std::min(g, r));
    // A branch, not a select: most pixels of a ROI are achromatic, in
    // runs the branch predicts, and they then skip the table's load.
    if (limits.achromatic(sum, lowest)) {
      c[x] = kAchromatic;
      continue;
    }
    c[x] = lookupHue(table, b, g, r);
  }
}

#if FV_HUE_AVX2
/// A gain table as a fixed-point factor G / 2^16 (G < 2^17), when there is
/// one that gives every entry exactly: min(255, (v G + 2^15) >> 16) ==
/// table[v] for all v. Most gains have one; the caller falls back to the
/// table when not. Each v bounds G to an interval; G is the lowest of their
/// intersection, and all 256 entries are checked again.
std::optional<std::uint32_t> fixedPointGain(const std::array<std::uint8_t, 256>& table) {
  constexpr std::int64_t kOne = 1 << 16, kHalf = 1 << 15;
  std::int64_t lowest = 0, highest = 2 * kOne - 1;
  for (std::int64_t v = 1; v < 256; ++v) {
    const std::int64_t t = table[v];
    lowest = std::max(lowest, (t * kOne - kHalf + v - 1) / v);  // v G + half >= t * one
    if (t < 255) highest = std::min(highest, ((t + 1) * kOne - kHalf - 1) / v);  // < (t + 1) * one
  }
  if (table[0] != 0 || lowest > highest) return std::nullopt;
  for (std::int64_t v = 0; v < 256; ++v)
    if (std::min<std::int64_t>(255, (v * lowest + kHalf) >> 16) != table[v]) return std::nullopt;
  return static_cast<std::uint32_t>(lowest);
}

/// 16 pixels at a time with AVX2 (chosen at run time): the correction by
/// fixed-point factors, the achromatic test for all 16 at once, and a block
/// that is all achromatic (most of a ROI) written in one store. Other
/// blocks take the hue table per pixel, on the corrected channels.
struct Avx2Codes {
  std::uint32_t blue, green, red;  ///< fixedPointGain of each channel's table

  __attribute__((target("avx2"))) static __m256i corrected(__m256i v, std::uint32_t gain) {
    // G = 2^16 whole + part: (v G + 2^15) >> 16 = whole v + high + bit 15 of
    // low, where v part = high * 2^16 + low (16-bit multiplies only).
    const __m256i part = _mm256_set1_epi16(static_cast<short>(gain & 0xffff));
    const __m256i high = _mm256_mulhi_epu16(v, part), low = _mm256_mullo_epi16(v, part);
    __m256i out = _mm256_add_epi16(high, _mm256_srli_epi16(low, 15));
    if (gain >> 16) out = _mm256_add_epi16(out, v);
    return _mm256_min_epu16(out, _mm256_set1_epi16(255));
  }

  /// Shuffle masks picking channel c of 16 BGR pixels (bytes c, c + 3, ...
  /// of 48) out of each of the three 16-byte parts; -1 gives 0.
  struct Masks {
    alignas(16) std::int8_t m[3][3][16];  // [channel][part][byte]
    Masks() {
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 16; ++i)
          for (int part = 0; part < 3; ++part)
            m[c][part][i] = (3 * i + c) / 16 == part ? static_cast<std::int8_t>((3 * i + c) % 16) : -1;
    }
  };

  __attribute__((target("avx2"))) static __m256i channel(const __m128i x[3], const std::int8_t (*m)[16]) {
    auto mask = [](const std::int8_t* bytes) { return *reinterpret_cast<const __m128i*>(bytes); };
    const __m128i v = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(x[0], mask(m[0])), _mm_shuffle_epi8(x[1], mask(m[1]))),
                                   _mm_shuffle_epi8(x[2], mask(m[2])));
    return _mm256_cvtepu8_epi16(v);
  }

  /// The three channels of 16 BGR pixels, widened to 16 bits.
  __attribute__((target("avx2"))) static void load(const std::uint8_t* p, __m256i& b, __m256i& g, __m256i& r) {
    static const Masks masks;
    const __m128i x[3] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32))};
    b = channel(x, masks.m[0]);
    g = channel(x, masks.m[1]);
    r = channel(x, masks.m[2]);
  }

  /// lookupHue's index of 16 pixels, (r - g + 255) * 511 + (r - b + 255),
  /// in pixel order.
  __attribute__((target("avx2"))) static void tableIndex(__m256i b, __m256i g, __m256i r, std::int32_t* at) {
    const __m256i offset = _mm256_set1_epi16(255);
    const __m256i rg = _mm256_add_epi16(_mm256_sub_epi16(r, g), offset), rb = _mm256_add_epi16(_mm256_sub_epi16(r, b), offset);
    const __m256i span = _mm256_set1_epi32(kDiffSpan);
    for (int half = 0; half < 2; ++half) {
      const __m128i rg8 = half ? _mm256_extracti128_si256(rg, 1) : _mm256_castsi256_si128(rg);
      const __m128i rb8 = half ? _mm256_extracti128_si256(rb, 1) : _mm256_castsi256_si128(rb);
      const __m256i index = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvtepu16_epi32(rg8), span), _mm256_cvtepu16_epi32(rb8));
      _mm256_store_si256(reinterpret_cast<__m256i*>(at + 8 * half), index);
    }
  }

  __attribute__((target("avx2"))) void row(const std::uint8_t* p, int count, std::uint8_t* c, const GainTables& tables,
                                           const Thresholds& limits, const std::uint8_t* table) const {
    // 3 * 1024 * min - satLimit * sum as one multiply-add of (min, sum) pairs.
    const __m256i weights = _mm256_set1_epi32(static_cast<int>((static_cast<std::uint32_t>(-limits.satLimit) << 16) | (3 * 1024)));
    const __m256i minSum = _mm256_set1_epi16(static_cast<short>(limits.minSum));
    int x = 0;
    for (; x + 16 <= count; x += 16, p += 48) {
      __m256i b, g, r;
      load(p, b, g, r);
      b = corrected(b, blue);
      g = corrected(g, green);
      r = corrected(r, red);
      const __m256i sum = _mm256_add_epi16(b, _mm256_add_epi16(g, r));
      const __m256i lowest = _mm256_min_epu16(b, _mm256_min_epu16(g, r));
      const __m256i dark = _mm256_cmpgt_epi16(minSum, sum);
      const __m256i excess = _mm256_packs_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(lowest, sum), weights),
                                                _mm256_madd_epi16(_mm256_unpackhi_epi16(lowest, sum), weights));
      const __m256i grey = _mm256_cmpgt_epi16(excess, _mm256_setzero_si256());  // packs keeps the sign
      const unsigned achromatic = static_cast<unsigned>(_mm256_movemask_epi8(_mm256_or_si256(dark, grey)));
      if (achromatic == 0xffffffffu) {
        std::memset(c + x, kAchromatic, 16);
        continue;
      }
      alignas(32) std::int32_t at[16];  // each pixel's entry in the hue table
      tableIndex(b, g, r, at);
      for (int i = 0; i < 16; ++i) c[x + i] = (achromatic >> (2 * i)) & 1u ? kAchromatic : table[at[i]];
    }
    codesRow(p, count - x, c + x, ByTables{tables}, limits, table);  // the last few, by table
  }
};

bool hasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

template <class Correction>
cv::Mat codesOf(const cv::Mat& bgr, const AchromaticLimits& limits, const Correction& correct) {
  const std::uint8_t* table = hueTable().data();
  cv::Mat codes(bgr.size(), CV_8UC1);
  const Thresholds thresholds(limits);
  for (int y = 0; y < bgr.rows; ++y) codesRow(bgr.ptr<std::uint8_t>(y), bgr.cols, codes.ptr<std::uint8_t>(y), correct, thresholds, table);
  return codes;
}

}  // namespace

cv::Mat hueCodes(const cv::Mat& bgr, const AchromaticLimits& limits, const ColourGains& gains) {
  requireColourImage(bgr, "image");
  requireLimits(limits);
  const GainTables tables(gains);
#if FV_HUE_AVX2
  // The fast path whenever the CPU has AVX2 and the gains have exact
  // fixed-point factors; the same codes either way (Colour.FastPath*).
  const auto blue = fixedPointGain(tables.blue), green = fixedPointGain(tables.green), red = fixedPointGain(tables.red);
  if (hasAvx2() && blue && green && red) {
    const Avx2Codes fast{*blue, *green, *red};
    const std::uint8_t* table = hueTable().data();
    const Thresholds thresholds(limits);
    cv::Mat codes(bgr.size(), CV_8UC1);
    for (int y = 0; y < bgr.rows; ++y)
      fast.row(bgr.ptr<std::uint8_t>(y), bgr.cols, codes.ptr<std::uint8_t>(y), tables, thresholds, table);
    return codes;
  }
#endif
  if (gains.identity()) return codesOf(bgr, limits, AsIs{});
  return codesOf(bgr, limits, ByTables{tables});
}

cv::Mat brightnessOf(const cv::Mat& bgr, const ColourGains& gains) {
  requireColourImage(bgr, "image");
  const GainTables t(gains);
  cv::Mat brightness(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* v = brightness.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) v[x] = std::max(t.blue[p[0]], std::max(t.green[p[1]], t.red[p[2]]));
  }
  return brightness;
}

std::array<int, 256> sampledBrightness(const cv::Mat& bgr, const cv::Mat& mask, const ColourGains& gains, int step) {
  requireColourImage(bgr, "image");
  requireImage(mask, "mask", {CV_8UC1});
  if (mask.size() != bgr.size())
    throw InvalidInput("mask: expected the image's " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                       ", got " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows));
  if (step < 1) throw InvalidInput("sampling step must be 1 or more, got " + std::to_string(step));
  const GainTables t(gains);
  std::array<int, 256> histogram{};
  for (int y = 0; y < bgr.rows; y += step) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; x += step)
      if (m[x]) ++histogram[std::max(t.blue[p[3 * x]], std::max(t.green[p[3 * x + 1]], t.red[p[3 * x + 2]]))];
  }
  return histogram;
}

std::string darkColourName(const HueInterval& interval) {
  const std::string hue = colourName(interval);
  return hue == "red" || hue == "orange" || hue == "yellow" ? "brown" : "dark " + hue;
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
