// The limits of what a call may send are configurable (serve --max-...),
// checked at start, and what a served skill refuses follows them: the
// same request is refused by a server with tighter limits, naming them.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/wire_limits.hpp"
#include "served_skills.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

TEST(WireLimits, TheDefaultsLetABgrImageAtThePixelLimitThroughTheMessageLimit) {
  const corba::WireLimits defaults;
  EXPECT_EQ(corba::messageBytesFor(defaults), corba::kMaxMessageBytes);
  EXPECT_GE(corba::messageBytesFor(defaults), 3 * defaults.maxImagePixels);
  corba::WireLimits larger;
  larger.maxImagePixels = 16ull * 1024 * 1024;
  EXPECT_EQ(corba::messageBytesFor(larger), 56ul * 1024 * 1024);
}

TEST(WireLimits, ALimitOutOfRangeIsRefusedNamingItAndChangesNothing) {
  corba::WireLimits wrong;
  wrong.maxImageSide = 40000;
  try {
    corba::setWireLimits(wrong);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "the largest image side must be 16 to 32767, got 40000");
  }
  EXPECT_EQ(corba::wireLimits().maxImageSide, 8192u);
  wrong = {};
  wrong.maxObjects = 0;
  EXPECT_THROW(corba::setWireLimits(wrong), InvalidInput);
}

TEST(WireLimits, ServeRefusesALimitOutOfRangeBeforeItStarts) {
  test::ScratchDir scratch("wire-limits-cli");
  const test::CliRun run = test::runCli("serve --naming corbaname::127.0.0.1:9 --max-image-side 40000", scratch.path());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("the largest image side must be 16 to 32767, got 40000"), std::string::npos) << run.err;
}

class TightLimits : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    served = new test::ServedSkills("wire-limits", {"--skills", "DefineROI,ClosedLoopSegment", "--max-image-pixels",
                                                    "65536", "--max-name-bytes", "32", "--max-keypoints", "500"});
  }
  static void TearDownTestSuite() { delete served; }
  void SetUp() override { ASSERT_TRUE(served->ready()) << "serve did not start"; }
  template <class Call>
  static void expectRefused(Call&& call, const std::string& reason) {
    try {
      call();
      ADD_FAILURE() << "expected InvalidArgument: " << reason;
    } catch (const V::InvalidArgument& e) {
      EXPECT_EQ(std::string(e.info.reason.in()), reason);
    }
  }
  static test::ServedSkills* served;
};

test::ServedSkills* TightLimits::served = nullptr;

TEST_F(TightLimits, AnImageTheDefaultsTakeIsPastTheConfiguredPixelLimit) {
  V::ClosedLoopSegment_var segment = served->resolve<V::ClosedLoopSegment>("ClosedLoopSegment");
  const cv::Mat image = test::sampleImage("smarties.png");  // 413x356: 147028 pixels
  expectRefused(
      [&] {
        V::HeldSegmentation_var never = segment->segment(
            corba::inlineImage(image), corba::toIdl(cv::Rect({0, 0}, image.size())), {V::ROBUST, 20, false, {0, 0}, false});
      },
      "ROI crop is 413x356, larger than the limit of 8192 a side and 65536 pixels");
  const cv::Mat small = image(cv::Rect(0, 0, 200, 200)).clone();
  V::HeldSegmentation_var result = segment->segment(corba::inlineImage(small), corba::toIdl(cv::Rect(0, 0, 200, 200)),
                                                {V::ROBUST, 20, false, {0, 0}, false});
  EXPECT_GT(result->segmented.objects.length(), 0u) << "an image within the limit is segmented";
}

TEST_F(TightLimits, ANameTheDefaultsTakeIsPastTheConfiguredLength) {
  V::DefineROI_var roi = served->resolve<V::DefineROI>("DefineROI");
  const std::string name(40, 'f');
  expectRefused([&] { roi->forgetPose(name.c_str()); }, "a container name of 40 bytes: at most 32");
}

}  // namespace
}  // namespace fv
