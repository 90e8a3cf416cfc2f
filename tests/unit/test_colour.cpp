// RGB -> HSI: the hue of docs/algorithm.md (Hue) to the unit, achromatic codes, bad input.
#include <cmath>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "skills/colour/colour.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

// The definition written out independently of the implementation's table.
int literalHue(int r, int g, int b) {
  if (r == g && g == b) return 0;
  const double num = ((r - g) + (r - b)) / 2.0;
  const double den = std::sqrt(double(r - g) * (r - g) + double(r - b) * (g - b));
  const double theta = std::acos(std::max(-1.0, std::min(1.0, num / den))) * 180.0 / M_PI;
  const double h = b <= g ? theta : 360.0 - theta;
  return static_cast<int>(std::floor(h / 2.0 + 0.5)) % 180;
}

TEST(Colour, PrimariesAndSecondariesSitWhereHsiPutsThem) {
  EXPECT_EQ(hsiHue(255, 0, 0), 0);
  EXPECT_EQ(hsiHue(255, 255, 0), 30);
  EXPECT_EQ(hsiHue(0, 255, 0), 60);
  EXPECT_EQ(hsiHue(0, 255, 255), 90);
  EXPECT_EQ(hsiHue(0, 0, 255), 120);
  EXPECT_EQ(hsiHue(255, 0, 255), 150);
}

TEST(Colour, GreyHasHueZero) {
  EXPECT_EQ(hsiHue(0, 0, 0), 0);
  EXPECT_EQ(hsiHue(128, 128, 128), 0);
  EXPECT_EQ(hsiHue(255, 255, 255), 0);
}

TEST(Colour, BlueAboveGreenGoesToTheLowerHalfAndWrapsToZero) {
  // Just below 360 degrees rounds to 180 units, which is 0 mod 180.
  EXPECT_EQ(hsiHue(255, 0, 1), 0);
  EXPECT_GT(hsiHue(255, 0, 40), 160);
}

TEST(Colour, TableAgreesWithTheFormulaOnEveryDifferencePair) {
  // Hue depends only on R-G and R-B: walking all pairs with R = 255 or
  // G, B = 0 covers every table entry.
  int checked = 0;
  for (int rg = -255; rg <= 255; ++rg)
    for (int rb = -255; rb <= 255; ++rb) {
      const int r = std::max({0, rg, rb});
      const int g = r - rg, b = r - rb;
      if (g > 255 || b > 255) continue;
      ASSERT_EQ(hsiHue(r, g, b), literalHue(r, g, b)) << r << "," << g << "," << b;
      ++checked;
    }
  EXPECT_EQ(checked, 511 * 511 - 2 * (255 * 256 / 2));  // pairs reachable in 0..255
}

TEST(Colour, ToHsiPlanesMatchThePixelDefinitions) {
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 255};      // red
  bgr.at<cv::Vec3b>(0, 1) = {90, 60, 30};     // B=90 G=60 R=30
  bgr.at<cv::Vec3b>(0, 2) = {0, 0, 0};        // black
  const HsiImage hsi = toHsi(bgr);
  EXPECT_EQ(hsi.hue.at<uchar>(0, 0), 0);
  EXPECT_EQ(hsi.saturation.at<uchar>(0, 0), 255);
  EXPECT_EQ(hsi.intensity.at<uchar>(0, 0), 85);
  EXPECT_EQ(hsi.hue.at<uchar>(0, 1), literalHue(30, 60, 90));
  EXPECT_EQ(hsi.saturation.at<uchar>(0, 1), 128);  // 255 * (1 - 90/180) = 127.5
  EXPECT_EQ(hsi.intensity.at<uchar>(0, 1), 60);
  EXPECT_EQ(hsi.saturation.at<uchar>(0, 2), 0);
}

TEST(Colour, RandomImageCodesEqualTheFormulaWhenNothingIsAchromatic) {
  cv::Mat bgr(64, 64, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat codes = hueCodes(bgr, AchromaticLimits{false, 0, 0});
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      ASSERT_EQ(codes.at<uchar>(y, x), literalHue(p[2], p[1], p[0]));
    }
}

// hueCodes pixel by pixel as colour.hpp defines it: each channel times its
// gain, saturated; achromatic by the integer form of the limits (3 * 1024 *
// min > round((1 - s) * 1024) * sum, or sum < 3 i); else the literal hue.
cv::Mat referenceCodes(const cv::Mat& bgr, const AchromaticLimits& limits, const ColourGains& gains) {
  const int satLimit = static_cast<int>(std::lround((1.0 - limits.minSaturation) * 1024.0));
  cv::Mat codes(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      const int b = cv::saturate_cast<uchar>(p[0] * gains.blue), g = cv::saturate_cast<uchar>(p[1] * gains.green),
                r = cv::saturate_cast<uchar>(p[2] * gains.red);
      const int sum = b + g + r, lowest = std::min({b, g, r});
      const bool achromatic = limits.enabled && (sum < 3 * limits.minIntensity || 3 * 1024 * lowest > satLimit * sum);
      codes.at<uchar>(y, x) = achromatic ? kAchromatic : literalHue(r, g, b);
    }
  return codes;
}

void expectReferenceCodes(const cv::Mat& bgr, const AchromaticLimits& limits, const ColourGains& gains) {
  const cv::Mat fast = hueCodes(bgr, limits, gains), reference = referenceCodes(bgr, limits, gains);
  ASSERT_EQ(cv::countNonZero(fast != reference), 0)
      << "gains " << gains.blue << "," << gains.green << "," << gains.red << " limits " << limits.enabled << ","
      << limits.minSaturation << "," << limits.minIntensity << " on " << bgr.cols << "x" << bgr.rows;
}

// The 16-pixel path (AVX2, fixed-point gains) and the table path must give
// the same codes as the definition: every gain of a random sweep (most have
// an exact fixed-point factor, some do not and take the table), widths that
// are not a multiple of 16, ROI views, limits on and off.
TEST(Colour, FastPathEqualsThePixelDefinitionOnRandomImages) {
  cv::RNG rng(1010);
  for (int trial = 0; trial < 40; ++trial) {
    cv::Mat image(1 + rng.uniform(0, 40), 1 + rng.uniform(0, 70), CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    if (trial % 2) {  // greyish pixels near the limits
      cv::Mat grey(image.size(), CV_8UC3, cv::Scalar::all(rng.uniform(0, 256))), noise(image.size(), CV_8UC3);
      rng.fill(noise, cv::RNG::NORMAL, 0, 12);
      image = grey + noise;
    }
    const ColourGains gains = trial < 4 ? ColourGains{}
                                        : ColourGains{std::exp(rng.uniform(-0.47, 0.47)), std::exp(rng.uniform(-0.47, 0.47)),
                                                      std::exp(rng.uniform(-0.47, 0.47))};
    AchromaticLimits limits{trial % 5 != 4, rng.uniform(0.0, 0.4), rng.uniform(0, 80)};
    expectReferenceCodes(image, limits, gains);
    if (image.cols > 20 && image.rows > 2)  // a view: rows not contiguous
      expectReferenceCodes(image(cv::Rect(3, 1, image.cols - 5, image.rows - 2)), limits, gains);
  }
}

TEST(Colour, FastPathEqualsThePixelDefinitionOnSyntheticAndRealImages) {
  cv::Mat scene(120, 161, CV_8UC3, cv::Scalar(230, 228, 226));
  cv::ellipse(scene, {50, 60}, {20, 40}, 0, 0, 360, test::hsvColour(60), cv::FILLED);
  cv::circle(scene, {115, 90}, 20, test::hsvColour(178), cv::FILLED);
  cv::Mat noise(scene.size(), CV_8UC3);
  cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0, 8);
  scene += noise;
  std::vector<cv::Mat> images{scene};
  for (const char* name : {"smarties.png", "aloeL.jpg", "baboon.jpg"}) images.push_back(test::sampleImage(name));
  for (const cv::Mat& image : images) {
    ASSERT_FALSE(image.empty());
    // 1.3 has no exact fixed-point factor (5 x 1.3 = 6.5 rounds to even):
    // the table path.
    for (const ColourGains& gains : {ColourGains{}, neutralGains(image), ColourGains{0.75, 1.0, 1.2},
                                     ColourGains{1.6, 1.0 / 1.6, 1.013}, ColourGains{1.3, 1.0, 0.8}})
      expectReferenceCodes(image, AchromaticLimits{}, gains);
    expectReferenceCodes(image, AchromaticLimits{false, 0, 0}, {});
  }
}

TEST(Colour, AchromaticPixelsGetTheirOwnCode) {
  cv::Mat bgr(1, 4, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {240, 240, 240};  // white
  bgr.at<cv::Vec3b>(0, 1) = {10, 10, 20};     // nearly black
  bgr.at<cv::Vec3b>(0, 2) = {120, 130, 140};  // grey with a hint of colour
  bgr.at<cv::Vec3b>(0, 3) = {20, 200, 40};    // green
  const cv::Mat codes = hueCodes(bgr, AchromaticLimits{});
  EXPECT_EQ(codes.at<uchar>(0, 0), kAchromatic);
  EXPECT_EQ(codes.at<uchar>(0, 1), kAchromatic);
  EXPECT_EQ(codes.at<uchar>(0, 2), kAchromatic);
  EXPECT_EQ(codes.at<uchar>(0, 3), hsiHue(40, 200, 20));
}

TEST(Colour, NonColourImagesAreRefusedWithWhatCame) {
  try {
    hueCodes(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), AchromaticLimits{});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "image: expected an 8-bit BGR image (CV_8UC3), got 4x4 CV_8UC1");
  }
  EXPECT_THROW(toHsi(cv::Mat()), InvalidInput);
  EXPECT_THROW(hueCodes(cv::Mat(2, 2, CV_16UC3), AchromaticLimits{}), InvalidInput);
  EXPECT_THROW(hueCodes(cv::Mat(2, 2, CV_8UC3), AchromaticLimits{true, 1.5, 0}), InvalidInput);
}

TEST(Colour, NamesFollowThePapersIntervals) {
  EXPECT_EQ(colourName({0, 8}), "red");          // Table 1, the meal-tray handle
  EXPECT_EQ(colourName({35, 55}), "green");      // Table 1, the bottle
  EXPECT_EQ(colourName({97, 117}), "blue");      // Table 1, the glass
  EXPECT_EQ(colourName({170, 10}), "red");       // wraps around 0
  EXPECT_EQ(colourName({3, 23}), "orange");
  EXPECT_EQ(colourName({20, 40}), "yellow");
}

TEST(Colour, TheDarkerOfTwoPopulationsIsBrownOrDark) {
  EXPECT_EQ(darkColourName({170, 10}), "brown");  // smarties' brown candies, in the red interval
  EXPECT_EQ(darkColourName({3, 23}), "brown");
  EXPECT_EQ(darkColourName({20, 40}), "brown");
  EXPECT_EQ(darkColourName({35, 55}), "dark green");
  EXPECT_EQ(darkColourName({97, 117}), "dark blue");
}

TEST(Colour, BrightnessIsTheLargestChannelAfterTheGains) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));
  bgr.at<cv::Vec3b>(1, 2) = {200, 100, 250};
  const cv::Mat v = brightnessOf(bgr, {2.0, 1.0, 0.5});  // blue x2, red x0.5
  EXPECT_EQ(v.at<uchar>(0, 0), 20);                       // max(20, 20, 15)
  EXPECT_EQ(v.at<uchar>(1, 2), 255);                      // blue 200 x2, clipped
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
  mask.at<uchar>(0, 0) = mask.at<uchar>(0, 2) = mask.at<uchar>(1, 2) = 255;
  const std::array<int, 256> every = sampledBrightness(bgr, mask, {2.0, 1.0, 0.5}, 1);
  EXPECT_EQ(every[20], 2);
  EXPECT_EQ(every[255], 1);
  const std::array<int, 256> sampled = sampledBrightness(bgr, mask, {2.0, 1.0, 0.5}, 2);  // (0,0) and (0,2)
  EXPECT_EQ(sampled[20], 2);
  EXPECT_EQ(sampled[255], 0);
  try {
    sampledBrightness(bgr, cv::Mat::zeros(3, 2, CV_8UC1), {}, 1);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "mask: expected the image's 3x2, got 2x3");
  }
  EXPECT_THROW(sampledBrightness(bgr, mask, {}, 0), InvalidInput);
}

TEST(Colour, CircularDistanceTakesTheShortWay) {
  EXPECT_EQ(circularHueDistance(170, 5), 15);
  EXPECT_EQ(circularHueDistance(5, 170), -15);
  EXPECT_EQ(circularHueDistance(40, 60), 20);
}

}  // namespace
}  // namespace fv
