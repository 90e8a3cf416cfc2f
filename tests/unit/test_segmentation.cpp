// Closed-loop segmentation on the real photo smarties.png (hand-labelled
// candies), on synthetic scenes, and its refusals of bad input.
#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "skills/segmentation/mask_overlap.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "smarties_truth.hpp"

namespace fv {
namespace {

using test::Candy;

class Smarties : public test::SmartiesPhoto {
 protected:
  Segmentation run(SegmentationMode mode) {
    SegmentationOptions options;
    options.mode = mode;
    return segment(image, cv::Rect({0, 0}, image.size()), options);
  }
  const SegmentedObject* objectOfColour(const Segmentation& seg, const std::string& colour) {
    for (const auto& o : seg.objects)
      if (o.colour == colour) return &o;
    return nullptr;
  }
};

TEST_F(Smarties, RobustModeFindsOneObjectPerCandyColour) {
  const Segmentation seg = run(SegmentationMode::Robust);
  std::multiset<std::string> colours;
  for (const auto& o : seg.objects) colours.insert(o.colour);
  // Brown from rule 7: the darker population of the red interval.
  EXPECT_EQ(colours, (std::multiset<std::string>{"blue", "brown", "green", "orange", "red"}));
}

TEST_F(Smarties, RobustMasksCoverEveryCandyOfTheirColourAndNoOther) {
  const Segmentation seg = run(SegmentationMode::Robust);
  for (const Candy& candy : candies) {
    SCOPED_TRACE(candy.colour + " candy at " + std::to_string(candy.centre.x) + "," +
                 std::to_string(candy.centre.y));
    const cv::Mat core = candy.core(image.size());
    int ofItsColour = 0;  // else no object covers it and the loop checks nothing
    for (const auto& o : seg.objects) {
      const double covered = test::coverage(core, test::fullMask(o, seg.roi, image.size()));
      if (o.colour == candy.colour) {
        ++ofItsColour;
        EXPECT_GE(covered, 0.9) << o.colour << " " << toString(o.interval);
      } else {
        EXPECT_LE(covered, 0.05) << o.colour << " " << toString(o.interval);
      }
    }
    EXPECT_EQ(ofItsColour, 1);
  }
}

TEST_F(Smarties, EachCandyIsOneBlobOfItsObjectCentredOnIt) {
  const Segmentation seg = run(SegmentationMode::Robust);
  std::map<std::string, int> expected;
  for (const Candy& candy : candies) {
    const SegmentedObject* o = objectOfColour(seg, candy.colour);
    ASSERT_NE(o, nullptr) << candy.colour;
    const auto near = std::find_if(o->blobs.begin(), o->blobs.end(), [&](const Blob& b) {
      return cv::norm(b.centroid - cv::Point2d(candy.centre)) < 0.35 * candy.radius;
    });
    EXPECT_NE(near, o->blobs.end()) << candy.colour << " candy at " << candy.centre;
  }
}

TEST_F(Smarties, PaperModeFailsOnTheWhiteBackgroundAndSaysWhy) {
  // The paper gives grey pixels hue 0, so [0,20] segments the white
  // background: its best minimum is the background, not a candy.
  const Segmentation seg = run(SegmentationMode::Paper);
  ASSERT_FALSE(seg.objects.empty());
  const auto best = std::min_element(seg.objects.begin(), seg.objects.end(), [](auto& a, auto& b) {
    return a.uncertainty < b.uncertainty;
  });
  EXPECT_EQ(best->interval, (HueInterval{0, 20}));
  EXPECT_GT(best->area(), image.total() / 2);
  // And its many minima include empty and fragmentary ones.
  EXPECT_GT(seg.objects.size(), 8u);
}

TEST_F(Smarties, OpenLoopMeanThresholdMissesTheCandies) {
  const Segmentation seg = run(SegmentationMode::OpenLoop);
  ASSERT_EQ(seg.objects.size(), 1u);
  for (const Candy& candy : candies) {
    const double covered =
        test::coverage(candy.core(image.size()), test::fullMask(seg.objects[0], seg.roi, image.size()));
    EXPECT_LT(covered, 0.2) << candy.colour << " at " << candy.centre;
  }
}

TEST_F(Smarties, RoiAroundOneCandyGivesThatCandyInImageCoordinates) {
  const cv::Rect roi(240, 85, 60, 62);  // the upper green candy
  const Segmentation seg = segment(image, roi);
  ASSERT_EQ(seg.objects.size(), 1u);
  EXPECT_EQ(seg.objects[0].colour, "green");
  ASSERT_FALSE(seg.objects[0].blobs.empty());
  const Blob& dominant = seg.objects[0].blobs[0];
  EXPECT_NEAR(dominant.centroid.x, 269, 3);
  EXPECT_NEAR(dominant.centroid.y, 117, 3);
  EXPECT_EQ(seg.objects[0].mask.size(), roi.size());
  EXPECT_EQ(seg.characteristic.size(), 180u);
}

Segmentation segmentScene(const cv::Mat& bgr) { return segment(bgr, cv::Rect({0, 0}, bgr.size())); }

TEST_F(Smarties, ASeedFromAnEarlierSightingKeepsTheSearchOnThatObject) {
  SegmentationOptions options;
  options.seed = HueInterval{60, 80};  // green, as a World Model would remember it
  const Segmentation seg = segment(image, cv::Rect({0, 0}, image.size()), options);
  ASSERT_EQ(seg.objects.size(), 1u);
  EXPECT_EQ(seg.objects[0].colour, "green");
  const auto outside = std::count_if(seg.rejected.begin(), seg.rejected.end(), [](const RejectedMinimum& r) {
    return r.reason == "outside the search around the seed [60,80]";
  });
  EXPECT_GE(outside, 3);  // red, orange and blue at least
  options.seed = HueInterval{60, 200};
  EXPECT_THROW(segment(image, cv::Rect({0, 0}, image.size()), options), InvalidInput);
}

cv::Mat shelfScene() {
  // A grey shelf with a green bottle, a blue glass and a red handle whose
  // hues straddle the 179 -> 0 seam, with sensor noise.
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(200, 205, 210));
  cv::rectangle(bgr, {40, 40}, {80, 200}, test::hsvColour(45), cv::FILLED);
  cv::rectangle(bgr, {130, 120}, {170, 200}, test::hsvColour(107), cv::FILLED);
  cv::rectangle(bgr, {220, 150}, {300, 170}, test::hsvColour(178), cv::FILLED);
  cv::rectangle(bgr, {220, 170}, {300, 180}, test::hsvColour(3), cv::FILLED);
  cv::Mat noise(bgr.size(), CV_8UC3);
  cv::RNG(11).fill(noise, cv::RNG::NORMAL, 0, 6);
  return bgr + noise;
}

TEST(Segmentation, SyntheticShelfGivesThePapersThreeObjects) {
  const Segmentation seg = segmentScene(shelfScene());
  ASSERT_EQ(seg.objects.size(), 3u);
  EXPECT_EQ(seg.objects[0].colour, "green");
  EXPECT_EQ(seg.objects[1].colour, "blue");
  EXPECT_EQ(seg.objects[2].colour, "red");
  const Blob& handle = seg.objects[2].blobs.at(0);
  EXPECT_EQ(seg.objects[2].blobs.size(), 1u);  // both sides of the seam: one blob
  EXPECT_NEAR(handle.bbox.width, 81, 1);
  EXPECT_NEAR(handle.bbox.height, 31, 1);
  EXPECT_NEAR(seg.objects[0].blobs.at(0).bbox.height, 161, 1);
}

cv::Mat withNoise(cv::Mat bgr, int seed) {
  cv::Mat noise(bgr.size(), CV_8UC3);
  cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 3);
  return bgr + noise;
}

TEST(Segmentation, TouchingObjectsOfNeighbouringHuesStayTwo) {
  // A red bar with an orange box standing on it: a sharp hue step.
  cv::Mat bgr(200, 300, CV_8UC3, cv::Scalar(210, 210, 210));
  cv::rectangle(bgr, cv::Rect(50, 60, 80, 80), test::hsvColour(18), cv::FILLED);
  cv::rectangle(bgr, cv::Rect(30, 140, 200, 20), test::hsvColour(178), cv::FILLED);
  const Segmentation seg = segmentScene(withNoise(bgr, 3));
  ASSERT_EQ(seg.objects.size(), 2u);
  EXPECT_EQ(seg.objects[0].blobs.at(0).bbox.height, 80);
  EXPECT_EQ(seg.objects[1].blobs.at(0).bbox.width, 200);
}

TEST(Segmentation, TheFridgesRedHandleIsItsOwnObjectUnderEveryLight) {
  // The meal tray's red handle, an orange carton standing on it in the
  // image and the red-brown shelf edge below it. Dim: the handle's minimum
  // is poor (I = 1.7, the shelf edge's hue tail) and shares 43 % of its
  // hues with the shelf edge's, but its own region is unbroken and its core
  // is not theirs. Warm: a blurred line of the carton's edge joins the
  // handle's part and smooths the mean seam step; the median is not fooled.
  const Scene scene = loadBuiltinScene("fridge");
  for (const std::string& lighting : lightingNames()) {
    SCOPED_TRACE(lighting);
    const RenderedScene r = renderScene(scene, lightingByName(lighting));
    const cv::Rect roi = r.truth.containerBoxLeft & cv::Rect({0, 0}, r.left.size());
    const Segmentation seg = segment(r.left, roi);
    const auto truthOf = [&](const std::string& name) {
      return *std::find_if(r.truth.objects.begin(), r.truth.objects.end(),
                           [&](const ObjectTruth& o) { return o.name == name; });
    };
    const ObjectTruth handle = truthOf("handle"), carton = truthOf("carton");
    const SegmentedObject* best = nullptr;
    double bestOverlap = 0;
    for (const SegmentedObject& o : seg.objects) {
      cv::Mat full = cv::Mat::zeros(r.left.size(), CV_8UC1);
      o.mask.copyTo(full(seg.roi));
      if (const double v = intersectionOverUnion(full, handle.maskLeft); v > bestOverlap) {
        bestOverlap = v;
        best = &o;
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_GT(bestOverlap, 0.8);
    EXPECT_EQ(best->colour, "red");
    cv::Mat full = cv::Mat::zeros(r.left.size(), CV_8UC1);
    best->mask.copyTo(full(seg.roi));
    EXPECT_LT(cv::countNonZero(full & carton.maskLeft), 0.02 * carton.visiblePixelsLeft);
  }
}

TEST(Segmentation, AnObjectShadedAcrossAnIntervalEdgeStaysOne) {
  // A disc whose hue runs smoothly from 0 (shadow) to 16 (lit side).
  cv::Mat bgr(200, 200, CV_8UC3, cv::Scalar(220, 220, 220));
  for (int y = 40; y < 160; ++y)
    for (int x = 40; x < 160; ++x)
      if ((x - 100) * (x - 100) + (y - 100) * (y - 100) < 60 * 60) {
        const cv::Scalar c = test::hsvColour(16 - (y - 40) * 16 / 120);
        bgr.at<cv::Vec3b>(y, x) = {uchar(c[0]), uchar(c[1]), uchar(c[2])};
      }
  const Segmentation seg = segmentScene(withNoise(bgr, 4));
  ASSERT_EQ(seg.objects.size(), 1u);
  EXPECT_GT(seg.objects[0].area(), 0.95 * M_PI * 60 * 60);
}

/// Two red candies as a camera clips them, (R, 0, 0): hue 0, one hue
/// whatever the light; and two orange ones, shaded so that their hues run
/// 1..7 (G 10..60 beside R 240, B 0), as smarties.png's under gamma 1.6.
/// Sensor noise on the channels the sensor did not clip.
cv::Mat redBesideOrangeScene() {
  cv::Mat bgr(220, 420, CV_8UC3, cv::Scalar(205, 210, 210));
  cv::RNG rng(13);
  const auto disc = [&](cv::Point centre, bool orange) {
    for (int y = centre.y - 40; y <= centre.y + 40; ++y)
      for (int x = centre.x - 40; x <= centre.x + 40; ++x) {
        if ((x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y) > 40 * 40) continue;
        const int green = orange ? 10 + (y - centre.y + 40) * 50 / 80 + rng.uniform(-2, 3) : 0;
        const int red = 235 + rng.uniform(-5, 6);
        bgr.at<cv::Vec3b>(y, x) = {0, cv::saturate_cast<uchar>(green), cv::saturate_cast<uchar>(red)};
      }
  };
  disc({60, 60}, false);
  disc({360, 160}, false);
  disc({160, 150}, true);
  disc({260, 60}, true);
  return bgr;
}

TEST(Segmentation, AnObjectBesideARedOfOneHueIsItsOwn) {
  // Rules 1b and 4: the orange discs' basin has no wall on red's side (I
  // falls on into red's), and Otsu's cut would give red their lower hues.
  const Segmentation seg = segmentScene(redBesideOrangeScene());
  ASSERT_EQ(seg.objects.size(), 2u);
  EXPECT_EQ(seg.objects[0].colour, "orange");
  EXPECT_EQ(seg.objects[1].colour, "red");
  const int disc = static_cast<int>(std::lround(M_PI * 40 * 40));
  for (const SegmentedObject& o : seg.objects) {
    SCOPED_TRACE(o.colour);
    ASSERT_EQ(o.blobs.size(), 2u);
    for (const Blob& b : o.blobs) EXPECT_NEAR(b.area, disc, 0.03 * disc);
  }
  EXPECT_EQ(seg.objects[0].blobs[0].bbox.y + seg.objects[0].blobs[1].bbox.y, 20 + 110);  // the orange discs' tops
}

TEST(Segmentation, ADarkAndALightObjectOfOneHueAreTwo) {
  // Rule 7: a dark and a light green bottle standing side by side, touching.
  cv::Mat bgr(200, 260, CV_8UC3, cv::Scalar(210, 210, 210));
  const cv::Rect light(40, 40, 80, 120), dark(120, 50, 80, 110);
  cv::rectangle(bgr, light, test::hsvColour(60, 220, 220), cv::FILLED);
  cv::rectangle(bgr, dark, test::hsvColour(60, 220, 70), cv::FILLED);
  const Segmentation seg = segmentScene(withNoise(bgr, 5));
  ASSERT_EQ(seg.objects.size(), 2u);
  EXPECT_EQ(seg.objects[0].colour, "green");
  EXPECT_EQ(seg.objects[1].colour, "dark green");
  EXPECT_EQ(seg.objects[0].interval, seg.objects[1].interval);  // one hue interval, two populations
  const auto box = [&](const cv::Rect& r) {
    cv::Mat m = cv::Mat::zeros(bgr.size(), CV_8UC1);
    m(r).setTo(255);
    return m;
  };
  EXPECT_GT(intersectionOverUnion(seg.objects[0].mask, box(light)), 0.95);
  EXPECT_GT(intersectionOverUnion(seg.objects[1].mask, box(dark)), 0.95);
}

TEST(Segmentation, AnObjectShadedFromDarkToLightStaysOne) {
  // The same green, its brightness falling smoothly from 220 to 70 down
  // the object: one population, joined by bands of good I.
  cv::Mat bgr(200, 200, CV_8UC3, cv::Scalar(210, 210, 210));
  for (int y = 30; y < 170; ++y)
    cv::line(bgr, {50, y}, {150, y}, test::hsvColour(60, 220, 220 - (y - 30) * 150 / 140));
  const Segmentation seg = segmentScene(withNoise(bgr, 6));
  ASSERT_EQ(seg.objects.size(), 1u);
  EXPECT_EQ(seg.objects[0].colour, "green");
}

TEST(Segmentation, ColouredWallIsBackgroundNotAnObject) {
  cv::Mat bgr(200, 200, CV_8UC3, test::hsvColour(100, 200, 180));  // a blue wall
  cv::circle(bgr, {100, 100}, 30, test::hsvColour(30), cv::FILLED);
  const Segmentation seg = segmentScene(bgr);
  ASSERT_EQ(seg.objects.size(), 1u);
  EXPECT_EQ(seg.objects[0].colour, "yellow");
  const bool wallRejected = std::any_of(seg.rejected.begin(), seg.rejected.end(), [](auto& r) {
    return r.reason.rfind("background: spans the whole ROI", 0) == 0;
  });
  EXPECT_TRUE(wallRejected);
}

TEST(Segmentation, GreyRoiHasNoObject) {
  cv::Mat bgr(50, 50, CV_8UC3, cv::Scalar(128, 128, 128));
  EXPECT_TRUE(segmentScene(bgr).objects.empty());
}

TEST(Segmentation, RefusesRoisOutsideOrTooSmall) {
  const cv::Mat bgr(100, 120, CV_8UC3, cv::Scalar(0, 0, 255));
  try {
    segment(bgr, cv::Rect(100, 10, 30, 30));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "ROI 30x30 at 100,10 is not inside the 120x100 image");
  }
  EXPECT_THROW(segment(bgr, cv::Rect(-1, 0, 10, 10)), InvalidInput);
  EXPECT_THROW(segment(bgr, cv::Rect(0, 0, 2, 10)), InvalidInput);
  EXPECT_THROW(segment(bgr, cv::Rect(0, 0, 0, 0)), InvalidInput);
}

TEST(Segmentation, RefusesBadOptionsAndImages) {
  const cv::Mat bgr(100, 120, CV_8UC3, cv::Scalar(0, 0, 255));
  SegmentationOptions options;
  options.width = 0;
  EXPECT_THROW(segment(bgr, {0, 0, 10, 10}, options), InvalidInput);
  options.width = 61;
  EXPECT_THROW(segment(bgr, {0, 0, 10, 10}, options), InvalidInput);
  options = {};
  options.mergeOverlap = 0;
  EXPECT_THROW(segment(bgr, {0, 0, 10, 10}, options), InvalidInput);
  EXPECT_THROW(segment(cv::Mat(10, 10, CV_8UC1), {0, 0, 5, 5}), InvalidInput);
}

TEST(Segmentation, HueCodesThresholdLikeTheImageAndRefuseWhatIsNotCodes) {
  const cv::Mat image = test::sampleImage("smarties.png");
  const AchromaticLimits limits;
  const ColourGains gains = neutralGains(image);
  const HueInterval red{170, 10};
  const cv::Mat fromCodes = thresholdHueCodes(hueCodes(image, limits, gains), red);
  EXPECT_EQ(cv::countNonZero(fromCodes != thresholdInterval(image, red, limits, gains)), 0);
  EXPECT_GT(cv::countNonZero(fromCodes), 1000);
  try {
    thresholdHueCodes(image, red);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "hue codes: expected an 8-bit grey image (CV_8UC1), got " +
                                         std::to_string(image.cols) + "x" + std::to_string(image.rows) + " CV_8UC3");
  }
  try {
    thresholdHueCodes(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), {0, 180});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "hue interval [0,180] is outside 0..179");
  }
}

}  // namespace
}  // namespace fv
