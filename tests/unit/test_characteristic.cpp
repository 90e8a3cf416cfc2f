// The characteristic I(i): hand-computed cases, the one-pass algorithm
// against the literal sweep on random, synthetic and real images, minima.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "skills/colour/colour.hpp"
#include "skills/segmentation/characteristic.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

const SweepSpec kPaper{20, false};
const SweepSpec kCircular{20, true};

void expectSame(const Characteristic& a, const Characteristic& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].segmented, b[i].segmented) << "increment " << i;
    ASSERT_EQ(a[i].surrounded, b[i].surrounded) << "increment " << i;
    ASSERT_EQ(a[i].uncertainty, b[i].uncertainty) << "increment " << i;
    ASSERT_EQ(a[i].interval, b[i].interval) << "increment " << i;
  }
}

void expectAgreement(const cv::Mat& codes) {
  for (const SweepSpec& spec : {kPaper, kCircular, SweepSpec{7, true}, SweepSpec{33, false}}) {
    SCOPED_TRACE(testing::Message() << "width " << spec.width << (spec.circular ? " circular" : " paper"));
    expectSame(characteristicOnePass(codes, spec), characteristicReferenceSweep(codes, spec));
  }
}

TEST(Characteristic, PaperSweepHas160IncrementsOfWidth20) {
  const Characteristic ch = characteristicOnePass(cv::Mat(5, 5, CV_8UC1, cv::Scalar(50)), kPaper);
  ASSERT_EQ(ch.size(), 160u);
  EXPECT_EQ(ch[0].interval, (HueInterval{0, 20}));
  EXPECT_EQ(ch[159].interval, (HueInterval{159, 179}));
  EXPECT_EQ(characteristicOnePass(cv::Mat(5, 5, CV_8UC1, cv::Scalar(50)), kCircular).size(), 180u);
}

TEST(Characteristic, UniformPatchIsFullySurroundedWhereTheIntervalHoldsIt) {
  // 5x5 ROI: its inside (pixels whose 3x3 lies in the ROI) is the 3x3 centre.
  const Characteristic ch = characteristicOnePass(cv::Mat(5, 5, CV_8UC1, cv::Scalar(50)), kPaper);
  for (const auto& s : ch) {
    const bool holds = s.increment >= 30 && s.increment <= 50;
    EXPECT_EQ(s.segmented, holds ? 9 : 0) << s.increment;
    EXPECT_EQ(s.surrounded, holds ? 9 : 0) << s.increment;
    EXPECT_EQ(s.uncertainty, 0.0);
  }
}

TEST(Characteristic, HandComputedUncertainty) {
  // 6x6 ROI of hue 100 with one pixel of hue 10 inside at (2,2): inside is
  // 4x4 = 16 pixels; 15 of them have hue 100; those touching (2,2) are not
  // surrounded: (1..3,1..3) less the pixel itself, 8 pixels, so n8 = 7.
  cv::Mat codes(6, 6, CV_8UC1, cv::Scalar(100));
  codes.at<uchar>(2, 2) = 10;
  const Characteristic ch = characteristicOnePass(codes, kPaper);
  EXPECT_EQ(ch[90].segmented, 15);
  EXPECT_EQ(ch[90].surrounded, 7);
  EXPECT_DOUBLE_EQ(ch[90].uncertainty, -std::log2(7.0 / 15.0));
  EXPECT_EQ(ch[0].segmented, 1);   // [0,20] holds the hue-10 pixel only
  EXPECT_EQ(ch[0].surrounded, 0);
  EXPECT_EQ(ch[0].uncertainty, 0.0);  // the paper's I(0) = 0
}

TEST(Characteristic, AchromaticPixelsAreNeverSegmented) {
  cv::Mat codes(5, 5, CV_8UC1, cv::Scalar(kAchromatic));
  for (const auto& s : characteristicOnePass(codes, kCircular)) EXPECT_EQ(s.segmented, 0);
}

TEST(Characteristic, CircularSweepWrapsRedAroundZero) {
  cv::Mat codes(8, 8, CV_8UC1, cv::Scalar(178));
  codes(cv::Rect(0, 0, 8, 4)).setTo(3);  // red on both sides of the seam
  const Characteristic ch = characteristicOnePass(codes, kCircular);
  // [170,10] holds 178 and 3: the whole 6x6 inside is segmented and surrounded.
  EXPECT_EQ(ch[170].interval, (HueInterval{170, 10}));
  EXPECT_EQ(ch[170].segmented, 36);
  EXPECT_EQ(ch[170].surrounded, 36);
  // The paper's linear sweep cannot hold both ends at once.
  for (const auto& s : characteristicOnePass(codes, kPaper)) EXPECT_LT(s.surrounded, 36);
}

TEST(Characteristic, OnePassEqualsReferenceOnRandomImages) {
  cv::RNG rng(2026);
  for (int trial = 0; trial < 12; ++trial) {
    const int rows = 3 + rng.uniform(0, 40), cols = 3 + rng.uniform(0, 40);
    cv::Mat codes(rows, cols, CV_8UC1);
    if (trial % 3 == 0) {
      rng.fill(codes, cv::RNG::UNIFORM, 0, 180);  // pure noise
    } else {
      // smooth-ish fields with seams and achromatic holes
      cv::Mat small(rows / 3 + 1, cols / 3 + 1, CV_8UC1);
      rng.fill(small, cv::RNG::UNIFORM, 0, 180);
      cv::resize(small, codes, codes.size(), 0, 0, cv::INTER_NEAREST);
      for (int k = 0; k < rows * cols / 10; ++k)
        codes.at<uchar>(rng.uniform(0, rows), rng.uniform(0, cols)) =
            trial % 3 == 1 ? kAchromatic : static_cast<uchar>(rng.uniform(170, 180));
    }
    SCOPED_TRACE(testing::Message() << "trial " << trial << " " << cols << "x" << rows);
    expectAgreement(codes);
  }
}

TEST(Characteristic, OnePassEqualsReferenceOnASyntheticScene) {
  cv::Mat bgr(120, 160, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::ellipse(bgr, {50, 60}, {20, 40}, 0, 0, 360, test::hsvColour(60), cv::FILLED);
  cv::rectangle(bgr, {90, 20}, {140, 50}, test::hsvColour(178), cv::FILLED);
  cv::circle(bgr, {115, 90}, 20, test::hsvColour(2), cv::FILLED);
  cv::Mat noise(bgr.size(), CV_8UC3);
  cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0, 8);
  bgr += noise;
  expectAgreement(hueCodes(bgr, AchromaticLimits{}));
  expectAgreement(hueCodes(bgr, AchromaticLimits{false, 0, 0}));
}

TEST(Characteristic, OnePassEqualsReferenceOnRealPhotos) {
  for (const char* name : {"smarties.png", "aloeL.jpg", "box_in_scene.png", "baboon.jpg"}) {
    SCOPED_TRACE(name);
    cv::Mat bgr = test::sampleImage(name);
    ASSERT_FALSE(bgr.empty());
    if (bgr.cols > 200) cv::resize(bgr, bgr, {200, bgr.rows * 200 / bgr.cols}, 0, 0, cv::INTER_AREA);
    expectAgreement(hueCodes(bgr, AchromaticLimits{}));
    expectAgreement(hueCodes(bgr, AchromaticLimits{false, 0, 0}));
  }
}

TEST(Characteristic, RefusesBadCodesAndWidths) {
  EXPECT_THROW(characteristicOnePass(cv::Mat(2, 9, CV_8UC1), kPaper), InvalidInput);
  EXPECT_THROW(characteristicOnePass(cv::Mat(5, 5, CV_8UC3), kPaper), InvalidInput);
  EXPECT_THROW(characteristicOnePass(cv::Mat(5, 5, CV_8UC1), SweepSpec{0, false}), InvalidInput);
  try {
    characteristicReferenceSweep(cv::Mat(5, 5, CV_8UC1), SweepSpec{61, true});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "interval width must be in [1,60], got 61");
  }
}

Characteristic fromValues(const std::vector<double>& values) {
  Characteristic ch;
  for (std::size_t i = 0; i < values.size(); ++i)
    ch.push_back({int(i), {}, values[i] < 0 ? 0 : 100, values[i] < 0 ? 0 : 50, values[i] < 0 ? 0 : values[i]});
  return ch;
}

TEST(Characteristic, LocalMinimaSkipMissingSamplesAndCountPlateausOnce) {
  // -1 marks a sample with n8 = 0.
  const Characteristic ch = fromValues({-1, 2, 1, 1, 1, 3, -1, -1, 4, 0.5, 2, 0.7});
  EXPECT_EQ(localMinima(ch, false), (std::vector<int>{3, 9, 11}));
  // Circular: the last sample's right neighbour is the first (missing), and
  // 0.7 stays a minimum; a missing sample is never one.
  EXPECT_EQ(localMinima(ch, true), (std::vector<int>{3, 9, 11}));
  EXPECT_TRUE(localMinima(fromValues({-1, -1, -1}), false).empty());
}

TEST(Characteristic, CircularMinimaJoinAPlateauAcrossTheSeam) {
  const Characteristic ch = fromValues({1, 1, 3, 4, 3, 1});
  EXPECT_EQ(localMinima(ch, true), (std::vector<int>{0}));  // run 5,0,1: middle is 0
  EXPECT_EQ(localMinima(ch, false), (std::vector<int>{0, 5}));
}

}  // namespace
}  // namespace fv
