// What goes on the wire (idl/corba/idl_conversions.hpp): masks travel
// run-length encoded and come back exactly; images leave as views of a ROI
// without a clone; and whatever a peer sends is checked before it is used,
// with a message that says what was expected and what came.
#include <gtest/gtest.h>

#include <limits>

#include <opencv2/core.hpp>

#include "base/errors.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "skills/features/object_features.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

cv::Mat randomMask(cv::Size size, double objectShare, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  return noise < objectShare;  // 0 / 255
}

std::string thrownMessage(const V::RunLengthMask& mask, cv::Size expected) {
  try {
    corba::toMask(mask, expected, "object mask");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(MaskRuns, EveryMaskComesBackExactly) {
  const cv::Size sizes[] = {{1, 1}, {7, 3}, {64, 48}, {413, 356}};
  for (const cv::Size size : sizes)
    for (const double share : {0.0, 0.05, 0.5, 0.97, 1.0}) {
      const cv::Mat mask = randomMask(size, share, static_cast<unsigned>(size.area() + 100 * share));
      const cv::Mat back = corba::toMask(corba::toIdlMask(mask), size, "mask");
      ASSERT_EQ(cv::countNonZero(back != mask), 0) << size << " share " << share;
    }
}

TEST(MaskRuns, RunsStartWithBackgroundAndGoOnAcrossRows) {
  cv::Mat mask(2, 3, CV_8UC1, cv::Scalar(0));
  mask.at<uchar>(0, 0) = 255;  // the object's first pixel: a first run of 0
  mask.at<uchar>(0, 2) = 1;    // any non-zero value is the object
  mask.at<uchar>(1, 0) = 255;  // ... and its run goes on into the next row
  const V::RunLengthMask runs = corba::toIdlMask(mask);
  ASSERT_EQ(runs.runs.length(), 5u);
  const CORBA::ULong want[] = {0, 1, 1, 2, 2};
  for (CORBA::ULong k = 0; k < 5; ++k) EXPECT_EQ(runs.runs[k], want[k]) << k;
  EXPECT_EQ(runs.width, 3u);
  EXPECT_EQ(runs.height, 2u);
}

TEST(MaskRuns, ARealObjectsMaskIsAFewKilobytes) {
  const cv::Mat image = test::sampleImage("smarties.png");
  const Segmentation seg = segment(image, cv::Rect({0, 0}, image.size()));
  ASSERT_EQ(seg.objects.size(), 5u);
  for (const SegmentedObject& o : seg.objects) {
    const V::RunLengthMask runs = corba::toIdlMask(o.mask);
    const double bytes = 4.0 * runs.runs.length();
    EXPECT_LT(bytes, 0.05 * o.mask.total()) << o.colour << ": " << runs.runs.length() << " runs";
    EXPECT_EQ(cv::countNonZero(corba::toMask(runs, o.mask.size(), "mask") != o.mask), 0) << o.colour;
  }
}

TEST(MaskRuns, BadRunsAreRefusedWithWhatIsWrong) {
  V::RunLengthMask mask = corba::toIdlMask(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(thrownMessage(mask, {10, 9}), "object mask is 10x10 but must be the ROI's size 10x9");
  mask.runs[0] = 99;
  EXPECT_EQ(thrownMessage(mask, {10, 10}), "object mask: its runs cover 99 of its 100 pixels");
  mask.runs.length(3);
  mask.runs[0] = 50;
  mask.runs[1] = 50;
  mask.runs[2] = 1;
  EXPECT_EQ(thrownMessage(mask, {10, 10}), "object mask: its runs cover more than its 100 pixels");
  mask.runs.length(1);
  mask.runs[0] = std::numeric_limits<CORBA::ULong>::max();  // no overflow, no write past the end
  EXPECT_EQ(thrownMessage(mask, {10, 10}), "object mask: its runs cover more than its 100 pixels");
  EXPECT_THROW(corba::toIdlMask(cv::Mat(3, 3, CV_8UC3)), InvalidInput);
}

TEST(MaskRuns, AMaskOfNoPixelIsRefused) {
  // An empty expected size is refused, not answered with an empty matrix.
  const V::RunLengthMask mask{0, 0, {}};
  EXPECT_EQ(thrownMessage(mask, {0, 0}), "object mask of 0x0 covers no pixel");
}

TEST(WireTimes, AStampTheClockCannotHoldIsRefusedBeforeItIsConverted) {
  // 2.3e10 s is past what the clock's 64-bit nanoseconds hold (9.22e9 s):
  // converting it would overflow (UBSan).
  EXPECT_THROW(corba::toTimePoint({23240636480ll, 0}), InvalidInput);
  EXPECT_THROW(corba::toTimePoint({9000000001ll, 0}), InvalidInput);
  const auto last = corba::toTimePoint({9000000000ll, 999999999u});
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::seconds>(last.time_since_epoch()).count(), 9000000000ll);
}

TEST(MaskRuns, ASegmentationWithAMaskOfTheWrongSizeIsRefused) {
  const cv::Mat image = test::sampleImage("smarties.png");
  V::Segmentation wire = corba::toIdl(segment(image, cv::Rect({0, 0}, image.size())));
  wire.roi.width -= 1;
  try {
    corba::toSegmentation(wire);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "object mask is 413x356 but must be the ROI's size 412x356");
  }
}

TEST(WireSegmentations, ACharacteristicSampleWhoseUncertaintyIsNotANumberIsRefused) {
  const cv::Mat image = test::sampleImage("smarties.png");
  const V::Segmentation good = corba::toIdl(segment(image, cv::Rect({0, 0}, image.size())));
  for (const double bad : {std::nan(""), -0.5, std::numeric_limits<double>::infinity()}) {
    V::Segmentation wire = good;
    wire.characteristic[7].uncertainty = bad;
    try {
      corba::toSegmentation(wire);
      FAIL() << "expected InvalidInput for I=" << bad;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(std::string(e.what()), "characteristic sample 7 has the uncertainty I=" + std::to_string(bad) +
                                           ": I is finite and not negative");
    }
  }
}

/// The message of the InvalidInput `work` throws.
template <class Work>
std::string refusal(Work&& work) {
  try {
    work();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(WireFeatures, AnExtentGroupingMoreBlobsThanTheObjectHasIsRefused) {
  const cv::Mat image = test::sampleImage("smarties.png");
  const std::vector<ObjectFeatures> features = planarFeatures(segment(image, cv::Rect({0, 0}, image.size())));
  ASSERT_FALSE(features.empty());
  V::ObjectFeatures wire = corba::toIdl(features[0]);
  const ObjectFeatures back = corba::toFeatures(wire);
  EXPECT_EQ(back.extent.bbox, features[0].extent.bbox);
  EXPECT_EQ(back.groupedBlobs, features[0].groupedBlobs);
  wire.groupedBlobs = wire.blobCount + 1;
  EXPECT_EQ(refusal([&] { corba::toFeatures(wire); }),
            "an object of " + std::to_string(wire.blobCount) + " blobs cannot group " +
                std::to_string(wire.blobCount + 1));
  wire.groupedBlobs = 0;
  EXPECT_NE(refusal([&] { corba::toFeatures(wire); }), "(nothing thrown)");
}

TEST(WireRois, OnlyAContainersROIWithFourFiniteCornersIsAContainerRoi) {
  V::ROI roi;
  roi.box = {10, 20, 30, 40};
  roi.source = V::FROM_CONTAINER;
  roi.container = "fridge";
  roi.corners.length(4);
  for (CORBA::ULong k = 0; k < 4; ++k) roi.corners[k] = {1.0 * k, 2.0 * k};
  roi.inliers = 25;
  roi.confidence = 0.5;
  roi.iterations = 0;
  roi.method = V::UNSTATED;
  roi.modelPose = corba::toIdl(std::optional<CameraMount>());
  const ContainerRoi back = corba::toContainerRoi(roi);
  EXPECT_EQ(back.name, "fridge");
  EXPECT_EQ(back.rect, cv::Rect(10, 20, 30, 40));
  EXPECT_EQ(back.corners[3], cv::Point2d(3, 6));
  EXPECT_FALSE(back.modelInCamera);  // all zero: none
  // A model pose travels as it is, and one that is not rigid is refused.
  const CameraMount pose = compose(levelCameraMount(), CameraMount{cv::Matx33d::eye(), {0.1, -0.2, 1.3}});
  ContainerRoi posed = back;
  posed.modelInCamera = pose;
  const ContainerRoi again = corba::toContainerRoi(corba::toIdl(posed));
  ASSERT_TRUE(again.modelInCamera);
  EXPECT_EQ(again.modelInCamera->rotation, pose.rotation);
  EXPECT_EQ(again.modelInCamera->translation, pose.translation);
  V::ROI stretched = corba::toIdl(posed);
  stretched.modelPose.rotation[0] = 2.0;
  EXPECT_NE(refusal([&] { corba::toContainerRoi(stretched); }).find("the container's model pose"), std::string::npos);
  roi.corners[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal([&] { corba::toContainerRoi(roi); }), "ROI corner y is not a finite number");
  roi.corners.length(3);
  EXPECT_EQ(refusal([&] { corba::toContainerRoi(roi); }), "a container's ROI has 4 corners, this one 3");
  roi.source = V::FROM_PIXEL;
  EXPECT_EQ(refusal([&] { corba::toContainerRoi(roi); }), "the ROI is not a container's");
  EXPECT_EQ(corba::toRoiSource(V::FROM_PIXEL), RoiSource::Pixel);
}

TEST(WireImages, AROIViewLeavesAsItsOwnPixels) {
  const cv::Mat image = test::sampleImage("smarties.png");
  const cv::Rect roi(101, 37, 150, 90);
  const V::Image wire = corba::toIdl(image(roi));  // not continuous: rows of a larger image
  EXPECT_EQ(wire.width, 150u);
  EXPECT_EQ(wire.height, 90u);
  EXPECT_EQ(wire.data.length(), 150u * 90u * 3u);
  const cv::Mat back = corba::toMat(wire, "crop");
  EXPECT_EQ(cv::norm(back, image(roi), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace fv
