// The paper's Figure 8: the same scene under other light gives the same
// objects. smarties.png re-lit: darker, brighter, gamma, warm and cool lamp.
#include <cmath>
#include <map>
#include <ostream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "skills/segmentation/mask_overlap.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "smarties_truth.hpp"

namespace fv {
namespace {

struct Lighting {
  const char* name;
  double gain;     // brightness
  double gamma;    // out = in^gamma
  double red, blue;  // colour temperature: channel gains
};

cv::Mat relight(const cv::Mat& bgr, const Lighting& l) { return test::relit(bgr, l.gain, l.gamma, l.red, l.blue); }

void PrintTo(const Lighting& l, std::ostream* os) { *os << l.name; }

const SegmentedObject* byColour(const Segmentation& seg, const std::string& colour) {
  const SegmentedObject* found = nullptr;
  for (const auto& o : seg.objects)
    if (o.colour == colour) {
      EXPECT_EQ(found, nullptr) << "two " << colour << " objects";
      found = &o;
    }
  return found;
}

class Illumination : public testing::TestWithParam<Lighting> {};

TEST_P(Illumination, SameObjectsSameIntervalsOverlappingMasks) {
  const cv::Mat image = test::sampleImage("smarties.png");
  ASSERT_FALSE(image.empty());
  const cv::Rect roi({0, 0}, image.size());
  const Segmentation reference = segment(image, roi);
  const Segmentation relit = segment(relight(image, GetParam()), roi);

  ASSERT_EQ(reference.objects.size(), 5u);  // red, orange, green, blue and brown (rule 7)
  EXPECT_EQ(relit.objects.size(), reference.objects.size());
  for (const SegmentedObject& want : reference.objects) {
    SCOPED_TRACE(want.colour);
    const SegmentedObject* found = byColour(relit, want.colour);
    ASSERT_NE(found, nullptr) << "no " << want.colour << " object under " << GetParam().name;
    const SegmentedObject& got = *found;
    const int shift = std::abs(circularHueDistance(want.interval.lo, got.interval.lo));
    EXPECT_LE(shift, 8) << toString(want.interval) << " became " << toString(got.interval);
    const double iou = intersectionOverUnion(want.mask, got.mask);
    EXPECT_GE(iou, 0.8);
    RecordProperty(want.colour + "_shift", shift);
    RecordProperty(want.colour + "_iou_percent", static_cast<int>(std::lround(iou * 100)));
    std::printf("  %-10s %-7s interval %-9s -> %-9s shift %d, mask IoU %.3f\n", GetParam().name,
                want.colour.c_str(), toString(want.interval).c_str(), toString(got.interval).c_str(),
                shift, iou);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Smarties, Illumination,
    // Measured limits (docs/results.md): below a gain of about 0.45 the
    // shaded sides of the candies fall under the achromatic intensity
    // limit, and past gamma 1.3 the orange candies' hue falls onto red.
    testing::Values(Lighting{"dark", 0.5, 1.0, 1.0, 1.0}, Lighting{"bright", 1.3, 1.0, 1.0, 1.0},
                    Lighting{"gamma060", 1.0, 0.6, 1.0, 1.0}, Lighting{"gamma125", 1.0, 1.25, 1.0, 1.0},
                    Lighting{"warm", 1.0, 1.0, 1.1, 0.85}, Lighting{"cool", 1.0, 1.0, 0.88, 1.1},
                    Lighting{"warmer", 1.0, 1.0, 1.2, 0.75}, Lighting{"cooler", 1.0, 1.0, 0.8, 1.2}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace fv
