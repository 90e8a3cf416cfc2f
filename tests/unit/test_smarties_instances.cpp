// Every candy of smarties.png its own: the robust mode's blobs
// against a hand-checked instance truth (tests/fixtures/smarties_instances.png,
// one label per candy; smarties_instances.md says how it was drawn), under
// five lightings, beside OpenCV's MSER on saturation as a reference
// run on the same truth. Figures in docs/results.md, "Objects that share a
// hue"; this test prints them.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "skills/segmentation/mask_overlap.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "smarties_truth.hpp"

namespace fv {
namespace {

struct Lighting {
  const char* name;
  double gain, gamma, red, blue;  // test::relit's
};

// The lightings: gamma 0.6 and 1.6, brightness x0.6 and x1.3, a warm tint.
const Lighting kAsIs{"as-is", 1.0, 1.0, 1.0, 1.0};
const Lighting kLightings[] = {{"gamma0.6", 1.0, 0.6, 1.0, 1.0}, {"gamma1.6", 1.0, 1.6, 1.0, 1.0},
                               {"x0.6", 0.6, 1.0, 1.0, 1.0},     {"x1.3", 1.3, 1.0, 1.0, 1.0},
                               {"warm", 1.0, 1.0, 1.1, 0.85}};

/// One reported region: a blob of an object (its 8-connected pixels), or an MSER region.
struct Instance {
  cv::Mat mask;  // full image
  int object = -1;
};

/// The blobs of every object, each as its own mask.
std::vector<Instance> blobsOf(const Segmentation& seg, const cv::Size& size) {
  std::vector<Instance> out;
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const cv::Mat full = test::fullMask(seg.objects[k], seg.roi, size);
    cv::Mat labels;
    const int count = cv::connectedComponents(full, labels, 8, CV_32S);
    for (int l = 1; l < count; ++l) out.push_back({labels == l, static_cast<int>(k)});
  }
  return out;
}

/// Each candy's best IoU over the instances, and which instance gave it. At
/// IoU above 0.5 no instance can be the best of two candies: the matching
/// is one to one.
struct Match {
  double iou = 0;
  int instance = -1;
};

std::vector<Match> bestMatches(const std::vector<cv::Mat>& truth, const std::vector<Instance>& instances) {
  std::vector<Match> best(truth.size());
  for (std::size_t c = 0; c < truth.size(); ++c) {
    const cv::Rect box = cv::boundingRect(truth[c]);
    for (std::size_t i = 0; i < instances.size(); ++i) {
      if ((cv::boundingRect(instances[i].mask) & box).empty()) continue;
      const double iou = intersectionOverUnion(truth[c], instances[i].mask);
      if (iou > best[c].iou) best[c] = {iou, static_cast<int>(i)};
    }
  }
  return best;
}

struct Score {
  int matched = 0;       // candies at IoU >= the threshold
  double meanIou = 0;    // over those
  double worstIou = 1;   // of any candy
};

Score scoreOf(const std::vector<Match>& matches, double threshold) {
  Score s;
  double sum = 0;
  for (const Match& m : matches) {
    s.worstIou = std::min(s.worstIou, m.iou);
    if (m.iou < threshold) continue;
    ++s.matched;
    sum += m.iou;
  }
  s.meanIou = s.matched ? sum / s.matched : 0;
  return s;
}

class SmartiesInstances : public test::SmartiesPhoto {
 protected:
  void SetUp() override {
    SmartiesPhoto::SetUp();
    const cv::Mat labels = cv::imread(test::fixture("smarties_instances.png"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(labels.size(), image.size());
    ASSERT_EQ(labels.type(), CV_8UC1);
    for (std::size_t k = 0; k < candies.size(); ++k) {
      truth.push_back(labels == static_cast<int>(k + 1));
      // The label is the candy of the hand-read centre: it holds it.
      ASSERT_EQ(truth.back().at<uchar>(candies[k].centre), 255) << "label " << k + 1;
    }
  }

  /// Segments the re-lit photo; checks the blob count and the colour groups
  /// (every candy matched by a blob of the one object of its colour, named
  /// so, no object holding candies of two colours).
  Score check(const Lighting& lighting, double threshold) {
    SCOPED_TRACE(lighting.name);
    const Segmentation seg = segment(test::relit(image, lighting.gain, lighting.gamma, lighting.red, lighting.blue), cv::Rect({0, 0}, image.size()));
    const std::vector<Instance> blobs = blobsOf(seg, image.size());
    int reported = 0;
    for (const SegmentedObject& o : seg.objects) reported += static_cast<int>(o.blobs.size());
    EXPECT_EQ(reported, static_cast<int>(blobs.size()));  // every blob is one region of its mask
    EXPECT_LE(reported, 20);
    const std::vector<Match> matches = bestMatches(truth, blobs);
    std::map<std::string, int> objectOfColour;  // colour -> the object its candies are in
    std::map<int, std::string> colourOfObject;
    for (std::size_t c = 0; c < candies.size(); ++c) {
      SCOPED_TRACE(candies[c].colour + " candy " + std::to_string(c + 1));
      EXPECT_GE(matches[c].iou, 0.5);
      if (matches[c].iou < 0.5) continue;  // no blob is this candy's
      const int object = blobs[matches[c].instance].object;
      const std::string& colour = candies[c].colour;
      EXPECT_EQ(seg.objects[object].colour, colour);
      EXPECT_EQ(objectOfColour.emplace(colour, object).first->second, object) << "two objects of one colour";
      EXPECT_EQ(colourOfObject.emplace(object, colour).first->second, colour) << "one object of two colours";
    }
    const Score s = scoreOf(matches, threshold);
    std::printf("  %-9s blobs %2d  matched at IoU >= 0.9: %2d, >= 0.8: %2d of 14; mean IoU %.3f (of all 14 %.3f), worst %.3f  (",
                lighting.name, reported, scoreOf(matches, 0.9).matched, scoreOf(matches, 0.8).matched, s.meanIou,
                scoreOf(matches, 0.0).meanIou, s.worstIou);
    for (const Match& m : matches) std::printf(" %.2f", m.iou);
    std::printf(" )\n");
    RecordProperty(std::string(lighting.name) + "_matched", s.matched);
    RecordProperty(std::string(lighting.name) + "_blobs", reported);
    return s;
  }

  std::vector<cv::Mat> truth;
};

TEST_F(SmartiesInstances, EveryCandyIsABlobOfTheObjectOfItsColour) {
  const Score s = check(kAsIs, 0.9);
  // The candy cut by the image's corner (label 6) is the one below 0.9: the
  // segmentation counts no pixel on the ROI's border (no 3x3 inside it).
  EXPECT_GE(s.matched, 13);
  EXPECT_GE(s.meanIou, 0.93);
}

TEST_F(SmartiesInstances, TheSameUnderTheIssuesLightings) {
  // Under gamma 1.6 the orange candies (hues 1-6) lie next to the red ones
  // (hue 0): robust rules 1b and 4's cut beside a population of one hue
  // keep them their own object (docs/algorithm.md).
  for (const Lighting& l : kLightings) {
    const Score s = check(l, 0.8);
    EXPECT_GE(s.matched, 13) << l.name;
  }
}

TEST_F(SmartiesInstances, MserOnSaturationAsTheReference) {
  // The reference: OpenCV's MSER (default parameters) on the
  // saturation channel, every region a candidate, no grouping by colour.
  cv::Mat hsv, channels[3];
  cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
  cv::split(hsv, channels);
  std::vector<std::vector<cv::Point>> regions;
  std::vector<cv::Rect> boxes;
  cv::MSER::create()->detectRegions(channels[1], regions, boxes);
  std::vector<Instance> instances;
  for (const auto& points : regions) {
    cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
    for (const cv::Point& p : points) mask.at<uchar>(p) = 255;
    instances.push_back({mask, -1});
  }
  const Score mser = scoreOf(bestMatches(truth, instances), 0.9);
  const Score ours = scoreOf(bestMatches(truth, blobsOf(segment(image, cv::Rect({0, 0}, image.size())), image.size())), 0.9);
  std::printf("  MSER on saturation: %zu regions, matched at IoU >= 0.9: %d of 14, mean IoU %.3f\n", regions.size(),
              mser.matched, mser.meanIou);
  std::printf("  robust segment:     matched at IoU >= 0.9: %d of 14, mean IoU %.3f\n", ours.matched, ours.meanIou);
  RecordProperty("mser_regions", static_cast<int>(regions.size()));
  RecordProperty("mser_matched", mser.matched);
  // MSER's figure here: 13 of 14 from several hundred overlapping regions.
  EXPECT_GE(mser.matched, 12);
  EXPECT_GT(regions.size(), 100u);
  EXPECT_GE(ours.matched, mser.matched);
}

}  // namespace
}  // namespace fv
