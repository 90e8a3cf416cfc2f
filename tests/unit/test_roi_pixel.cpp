// Click ROI on the real photo smarties.png: a click on each hand-labelled
// candy (tests/fixtures/smarties_candies.csv) gives a ROI holding that
// candy and no other; a click on the white table is refused.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "skills/roi/roi.hpp"
#include "smarties_truth.hpp"

namespace fv {
namespace {

class ClickOnSmarties : public testing::Test {
 protected:
  void SetUp() override {
    image = test::sampleImage("smarties.png");
    ASSERT_FALSE(image.empty());
    candies = test::smartiesCandies();
    ASSERT_EQ(candies.size(), 14u);  // else the loops below check nothing
  }
  cv::Mat image;
  std::vector<test::Candy> candies;
};

bool holdsDisc(const cv::Rect& roi, const test::Candy& c, const cv::Size& image) {
  // The disc clipped to the image: a candy cut by the border is whole up to it.
  const cv::Rect disc = cv::Rect(c.centre.x - c.radius, c.centre.y - c.radius, 2 * c.radius + 1,
                                 2 * c.radius + 1) & cv::Rect({0, 0}, image);
  return (roi & disc) == disc;
}

TEST_F(ClickOnSmarties, EachCandyGetsARoiOfItsOwn) {
  for (const auto& candy : candies) {
    if (candy.colour == "brown") continue;  // see the fixture's comment
    SCOPED_TRACE(candy.colour + " candy at (" + std::to_string(candy.centre.x) + ", " +
                 std::to_string(candy.centre.y) + ")");
    const PixelRoi result = roiFromPixel(image, candy.centre);
    EXPECT_TRUE(holdsDisc(result.roi, candy, image.size())) << result.roi;
    for (const auto& other : candies) {
      if (other.centre != candy.centre) {
        EXPECT_FALSE(result.roi.contains(other.centre)) << result.roi;
      }
    }
    EXPECT_NE(result.stop, PixelRoiStop::Iterations) << result.iterations << " iterations";
    EXPECT_EQ(result.iterations, int(result.windows.size()));
    // Known limitation: in its own small window the orange candy at
    // (134, 327) is segmented with [175,15], on the red side of its hues,
    // and named red (the whole photo's segmentation names it orange). A
    // change here, for better or worse, shows.
    const bool knownRed = candy.colour == "orange" && candy.centre == cv::Point(134, 327);
    EXPECT_EQ(result.colour, knownRed ? "red" : candy.colour) << toString(result.interval);
  }
}

TEST_F(ClickOnSmarties, ACandyCutByTheBorderStopsAtTheImage) {
  const PixelRoi result = roiFromPixel(image, {15, 344});  // the small green one, bottom left
  EXPECT_EQ(result.stop, PixelRoiStop::ImageLimit);
  EXPECT_EQ(result.roi.br().y, image.rows);
}

TEST_F(ClickOnSmarties, ATinyFirstWindowGrowsAndABigOneShrinks) {
  const test::Candy& blue = candies.front();
  PixelRoiOptions tiny;
  tiny.initialSide = 9;  // inside the candy: robust mode sees no object, the loop widens
  PixelRoiOptions big;
  big.initialSide = 200;  // many candies: the loop closes in on the clicked one
  for (const auto& options : {tiny, big}) {
    const PixelRoi result = roiFromPixel(image, blue.centre, options);
    EXPECT_TRUE(holdsDisc(result.roi, blue, image.size())) << result.roi;
    EXPECT_GE(result.iterations, 2);
    EXPECT_EQ(result.stop, PixelRoiStop::Enclosed);
  }
}

TEST_F(ClickOnSmarties, AClickOnTheTableIsNotFound) {
  try {
    roiFromPixel(image, {200, 40});
    FAIL() << "found an object on the white table";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("no object at pixel (200, 40)"), std::string::npos) << e.what();
  }
}

TEST_F(ClickOnSmarties, BadInputIsRefusedWithAClearMessage) {
  try {
    roiFromPixel(image, {image.cols, 10});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("outside the 413x356 image"), std::string::npos) << e.what();
  }
  EXPECT_THROW(roiFromPixel(image, {-1, 10}), InvalidInput);
  EXPECT_THROW(roiFromPixel(cv::Mat(), {0, 0}), InvalidInput);
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  try {
    roiFromPixel(grey, {10, 10});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("8-bit BGR"), std::string::npos) << e.what();
  }
  PixelRoiOptions options;
  options.margin = 0;
  EXPECT_THROW(roiFromPixel(image, {10, 10}, options), InvalidInput);
}

TEST(PixelWindow, IsCentredAndClippedToTheImage) {
  EXPECT_EQ(pixelWindow({50, 50}, {100, 100}, 21), cv::Rect(40, 40, 21, 21));
  EXPECT_EQ(pixelWindow({2, 98}, {100, 100}, 21), cv::Rect(0, 88, 13, 12));
  EXPECT_THROW(pixelWindow({100, 5}, {100, 100}, 21), InvalidInput);
  EXPECT_THROW(pixelWindow({5, 5}, {100, 100}, 2), InvalidInput);
}

}  // namespace
}  // namespace fv
