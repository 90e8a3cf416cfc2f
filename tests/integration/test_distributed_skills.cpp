// The skills over CORBA with a real omniNames: names listed by omniORB's
// own nameclt, calls answered, bad input refused without harm, and a
// restarted naming service healed by the server's re-registration.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "held_frames.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "served_skills.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[1024];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

class DistributedSkills : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string d = test::sampleDir();
    served = new test::ServedSkills(
        "distributed",
        {"--skills", "ClosedLoopSegment,ExtractFeatures,AcquireStereo", "--source",
         "files:" + d + "/left0[1-3].jpg," + d + "/right0[1-3].jpg", "--rebind-every", "0.5", "--frames", "2"},
        20s);
    served->orb(20000);
  }
  static void TearDownTestSuite() { delete served; }
  template <class T>
  typename T::_ptr_type resolve(const std::string& skill) {
    return served->resolve<T>(skill);
  }

  static test::ServedSkills* served;
};

test::ServedSkills* DistributedSkills::served = nullptr;

TEST_F(DistributedSkills, ServerSaysReadyWithItsNames) {
  EXPECT_EQ(served->readyLine(),
            "READY FRIEND/Vision/ClosedLoopSegment FRIEND/Vision/ExtractFeatures FRIEND/Vision/AcquireStereo");
}

TEST_F(DistributedSkills, NamecltListsEverySkillUnderTheDocumentedNames) {
  const std::string listing =
      run("nameclt -ORBInitRef NameService=" + served->address() + " list FRIEND/Vision 2>&1 | sort");
  EXPECT_EQ(listing, "AcquireStereo\nClosedLoopSegment\nExtractFeatures\n");
}

TEST_F(DistributedSkills, SegmentAnswersWithTheObjectsOfSmarties) {
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");
  const cv::Rect roi(0, 0, image.cols, image.rows);
  V::HeldSegmentation_var result = segment->segment(corba::inlineImage(image), corba::toIdl(roi), {V::ROBUST, 20, false, {0, 0}, true});
  ASSERT_EQ(result->segmented.objects.length(), 5u);
  EXPECT_STREQ(result->segmented.objects[0].colour.in(), "orange");
  EXPECT_EQ(result->segmented.characteristic.length(), 180u);
  EXPECT_EQ(result->segmented.objects[0].mask.width, 413u);
  CORBA::String_var name = segment->name();
  EXPECT_STREQ(name.in(), "ClosedLoopSegment");
  EXPECT_EQ(segment->state(), V::IDLE);
}

TEST_F(DistributedSkills, ACropOfAROIIsAnsweredInFullImageCoordinates) {
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");
  const cv::Rect roi(240, 85, 60, 62);
  V::HeldSegmentation_var result = segment->segment(corba::inlineImage(image(roi).clone()), corba::toIdl(roi), {V::ROBUST, 20, false, {0, 0}, false});
  ASSERT_EQ(result->segmented.objects.length(), 1u);
  EXPECT_NEAR(result->segmented.objects[0].blobs[0].centroid.x, 269, 3);
  EXPECT_NEAR(result->segmented.objects[0].blobs[0].centroid.y, 117, 3);
}

TEST_F(DistributedSkills, BadInputIsRefusedWithTheReasonAndHarmsNothing) {
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  V::Image image = corba::toIdl(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 255)));
  image.data.length(299);  // one byte short
  try {
    segment->segment(corba::inlineImage(image), {0, 0, 10, 10}, {V::ROBUST, 20, false, {0, 0}, false});
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "ROI crop says 10x10 BGR8, that is 300 bytes, but carries 299");
  }
  image.data.length(300);
  try {
    segment->segment(corba::inlineImage(image), {0, 0, 12, 10}, {V::ROBUST, 20, false, {0, 0}, false});
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "ROI crop is 10x10 but the ROI says 12x10");
  }
  try {
    segment->segment(corba::inlineImage(image), {0, 0, 10, 10}, {V::ROBUST, 0, false, {0, 0}, false});
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "interval width must be in [1,60], got 0");
  }
  V::Image huge;
  huge.width = 100000;
  huge.height = 100000;
  huge.format = V::BGR8;
  EXPECT_THROW(segment->segment(corba::inlineImage(huge), {0, 0, 3, 3}, {V::ROBUST, 20, false, {0, 0}, false}), V::InvalidArgument);
  // Still serving, and not marked failed: the input was bad, not the skill.
  EXPECT_EQ(segment->state(), V::IDLE);
  V::HeldSegmentation_var ok = segment->segment(corba::inlineImage(image), {0, 0, 10, 10}, {V::ROBUST, 20, false, {0, 0}, false});
  EXPECT_EQ(ok->segmented.characteristic.length(), 180u);
}

TEST_F(DistributedSkills, AcquireAnswersAHandleAndServesRegionsOfTheHeldPair) {
  V::AcquireStereo_var acquire = resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var frame;
  try {
    frame = acquire->acquire(0);
  } catch (const CORBA::Exception& e) {
    FAIL() << e._name();
  }
  EXPECT_EQ(frame->width, 640u);
  EXPECT_EQ(frame->height, 480u);
  EXPECT_FALSE(CORBA::is_nil(frame->frame.source));
  CORBA::String_var description = acquire->sourceDescription();
  EXPECT_NE(std::string(description.in()).find("left01.jpg"), std::string::npos) << description.in();
  // The pixels stay with AcquireStereo: a region of them, in grey, on request.
  V::Image_var region = acquire->pixels(frame->frame, V::LEFT, {100, 50, 64, 32}, V::GRAY8);
  EXPECT_EQ(region->width, 64u);
  EXPECT_EQ(region->height, 32u);
  EXPECT_EQ(region->format, V::GRAY8);
  EXPECT_EQ(region->data.length(), 64u * 32u);
  cv::Mat expected;  // the file the source read, converted as the ring converts it
  cv::cvtColor(cv::imread(test::sampleDir() + "/left0" + std::to_string(frame->frameNumber % 3 + 1) + ".jpg"), expected,
               cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(corba::toMat(region.in(), "region"), expected(cv::Rect(100, 50, 64, 32)), cv::NORM_INF), 0.0);
  try {
    acquire->pixels(frame->frame, V::RIGHT, {600, 0, 64, 32}, V::BGR8);
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "region 64x32 at 600,0 is not inside the 640x480 right image");
  }
  try {
    acquire->pixels(frame->frame, V::LEFT, {2147483600, 0, 64, 32}, V::BGR8);
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "rectangle 64x32 at 2147483600,0 reaches past the largest pixel position");
  }
}

TEST_F(DistributedSkills, AHandleThatLeftTheRingIsFrameGoneAndSaysWhatIsHeld) {
  V::AcquireStereo_var acquire = resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var first = acquire->acquire(0);
  for (int k = 0; k < 2; ++k) V::FrameInfo_var later = acquire->acquire(0);  // the ring holds 2
  const std::string id = std::to_string(first->frame.id);
  try {
    acquire->pixels(first->frame, V::LEFT, {0, 0, 8, 8}, V::BGR8);
    FAIL() << "expected FrameGone";
  } catch (const V::FrameGone& e) {
    EXPECT_EQ(std::string(e.info.reason.in()), "frame " + id + " is not held: it has left the ring of 2 pairs (held: " +
                                              std::to_string(first->frame.id + 1) + ".." +
                                              std::to_string(first->frame.id + 2) + ")");
  }
  // A skill given the stale handle answers FrameGone too, and stays IDLE.
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  V::ImageInput crop;
  crop.held(V::HeldRegion{first->frame, V::LEFT, {0, 0, 32, 32}, V::BGR8});
  EXPECT_THROW(segment->segment(crop, {0, 0, 32, 32}, {V::ROBUST, 20, false, {0, 0}, false}), V::FrameGone);
  EXPECT_EQ(segment->state(), V::IDLE);
  // A handle of another ring (a restarted AcquireStereo) is refused by name.
  V::FrameRef foreign = first->frame;
  foreign.store = "another-host:1:2";
  try {
    acquire->pixels(foreign, V::LEFT, {0, 0, 8, 8}, V::BGR8);
    FAIL() << "expected FrameGone";
  } catch (const V::FrameGone& e) {
    EXPECT_NE(std::string(e.info.reason.in()).find("belongs to the ring 'another-host:1:2'"), std::string::npos)
        << e.info.reason.in();
  }
}

TEST_F(DistributedSkills, ASourceWithoutRawFramesSaysSoWhenAskedForOne) {
  V::AcquireStereo_var acquire = resolve<V::AcquireStereo>("AcquireStereo");
  V::FrameInfo_var frame = acquire->acquire(0);
  try {
    V::RawStereoFrame_var never = acquire->rawPair(frame->frame);
    FAIL() << "expected NotFound";
  } catch (const V::NotFound& e) {
    EXPECT_NE(std::string(e.info.reason.in()).find("has no raw frame"), std::string::npos) << e.info.reason.in();
  }
}

TEST_F(DistributedSkills, SkillsInTheCameraProcessReadTheHeldPairAsAnInlineCopyWouldBeRead) {
  V::AcquireStereo_var acquire = resolve<V::AcquireStereo>("AcquireStereo");
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  V::FrameInfo_var frame = acquire->acquire(0);
  // A grey chessboard: the characteristic is compared sample by sample, no object.
  EXPECT_EQ(test::segmentsHeldAsInline(acquire.in(), segment.in(), frame->frame, {120, 80, 300, 240}), 0u);
}

TEST_F(DistributedSkills, FeaturesWithoutGeometryAreTwoDimensional) {
  // Features without stereo geometry: 2D only, metric unknown.
  V::ExtractFeatures_var extract = resolve<V::ExtractFeatures>("ExtractFeatures");
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");
  V::HeldSegmentation_var seg = segment->segment(corba::inlineImage(image), {0, 0, image.cols, image.rows}, {V::ROBUST, 20, false, {0, 0}, false});
  V::FeatureList_var features = extract->extract(corba::heldSegmentation(seg->ref), corba::inlineImage(image), corba::inlineImage(image),
                                                  {0, 0, image.cols, image.rows}, {0, 0, 0, 0});
  ASSERT_EQ(features->length(), 5u);
  EXPECT_FALSE(features[0].metric.known);
  EXPECT_EQ(features[0].blobCount, 2);
}

TEST_F(DistributedSkills, ExtractFeaturesMatchesTheLeftCropsTextureAsInProcess) {
  // A real pair: the served skill is given the left ROI crop and
  // places the pot by its surface, as featuresStep does in process; the
  // outline alone would say 102 px, the truth over its mask is 111.
  V::ExtractFeatures_var extract = resolve<V::ExtractFeatures>("ExtractFeatures");
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat left = test::sampleImage("aloeL.jpg"), right = test::sampleImage("aloeR.jpg");
  const V::Rect whole{0, 0, left.cols, left.rows};
  const RectifiedGeometry g{3740.0, (left.cols - 1) / 2.0, (left.rows - 1) / 2.0, 0.16};
  V::HeldSegmentation_var seg = segment->segment(corba::inlineImage(left), whole, {V::ROBUST, 20, false, {0, 0}, true});
  V::FeatureList_var served = extract->extract(corba::heldSegmentation(seg->ref), corba::inlineImage(left), corba::inlineImage(right), whole,
                                               corba::toIdl(g));
  const Segmentation inProcess = corba::toSegmentation(seg->segmented);
  const std::vector<ObjectFeatures> local = featuresStep(inProcess, left, right, cv::Rect({0, 0}, left.size()), g);
  ASSERT_EQ(served->length(), local.size());
  int pots = 0;
  for (CORBA::ULong k = 0; k < served->length(); ++k) {
    ASSERT_EQ(served[k].metric.known, local[k].metric.has_value());
    if (!local[k].metric) continue;
    EXPECT_DOUBLE_EQ(served[k].metric.disparity, local[k].metric->disparity);
    if (local[k].colour != "orange") continue;
    ++pots;
    EXPECT_GT(local[k].metric->surfacePoints, 1000);
    EXPECT_NEAR(served[k].metric.disparity, 111.0, 1.0);
  }
  EXPECT_EQ(pots, 1);
  // The crop must be the segmentation's ROI.
  try {
    extract->extract(corba::heldSegmentation(seg->ref), corba::inlineImage(left(cv::Rect(0, 0, 640, 480))), corba::inlineImage(right), whole,
                     corba::toIdl(g));
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "ROI crop is 640x480 but the ROI says 1282x1110");
  }
}

TEST_F(DistributedSkills, AMaskWhoseRunsDoNotCoverItsROIIsRefusedAndTheServerGoesOn) {
  V::ExtractFeatures_var extract = resolve<V::ExtractFeatures>("ExtractFeatures");
  V::ClosedLoopSegment_var segment = resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");
  const V::Rect whole{0, 0, image.cols, image.rows};
  V::HeldSegmentation_var seg = segment->segment(corba::inlineImage(image), whole, {V::ROBUST, 20, false, {0, 0}, true});
  ASSERT_GT(seg->segmented.objects.length(), 0u);
  V::RunLengths& runs = seg->segmented.objects[0].mask.runs;
  runs[runs.length() - 1] += 7;  // seven pixels past the ROI's end
  try {
    extract->extract(corba::inlineSegmentation(seg->segmented), corba::inlineImage(image), corba::inlineImage(image), whole, {0, 0, 0, 0});
    FAIL() << "expected InvalidArgument";
  } catch (const V::InvalidArgument& e) {
    EXPECT_STREQ(e.info.reason.in(), "object mask: its runs cover more than its 147028 pixels");
  }
  runs[runs.length() - 1] -= 7;
  V::FeatureList_var features = extract->extract(corba::inlineSegmentation(seg->segmented), corba::inlineImage(image), corba::inlineImage(image), whole, {0, 0, 0, 0});
  EXPECT_EQ(features->length(), 5u);
}

TEST_F(DistributedSkills, ARoiOutsideTheFrameIsRefusedBeforeAnythingIsSent) {
  SkillDirectory skills(served->orb(), "FRIEND");
  const cv::Mat left(48, 64, CV_8UC3, cv::Scalar(0, 0, 255));
  try {
    segmentRoi(skills, PairSource::local(left, left), {50, 10, 30, 30}, SegmentationOptions{}, corba::WithMasks::No, {});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "the ROI 30x30 at 50,10 is not inside the 64x48 image");
  }
}

TEST_F(DistributedSkills, ARestartedNamingServiceIsHealedByReRegistration) {
  served->naming().restartEmpty(served->scratch() / "names-after-crash");
  EXPECT_EQ(run("nameclt -ORBInitRef NameService=" + served->address() + " list 2>&1"), "");
  CORBA::Object_var back;
  for (int k = 0; k < 50 && CORBA::is_nil(back); ++k) {
    std::this_thread::sleep_for(100ms);
    try {
      back = corba::resolvePath(served->orb(), corba::skillPath("FRIEND", "ClosedLoopSegment"));
    } catch (const fv::NotFound&) {
    }
  }
  ASSERT_FALSE(CORBA::is_nil(back)) << "not re-bound within 5 s";
  V::ClosedLoopSegment_var segment = V::ClosedLoopSegment::_narrow(back);
  EXPECT_EQ(segment->state(), V::IDLE);
  EXPECT_EQ(run("nameclt -ORBInitRef NameService=" + served->address() + " list FRIEND/Vision 2>&1 | sort"),
            "AcquireStereo\nClosedLoopSegment\nExtractFeatures\n");
}

}  // namespace
}  // namespace fv
