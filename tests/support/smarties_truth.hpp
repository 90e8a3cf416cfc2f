#pragma once
// The hand-labelled candies of smarties.png (fixtures/smarties_candies.csv),
// and the photo under another lamp.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "skills/segmentation/segmentation.hpp"
#include "test_support.hpp"

namespace fv::test {

struct Candy {
  std::string colour;
  cv::Point centre;
  int radius = 0;
  /// The candy's core (a disc of 3/4 of its radius, clear of the shaded rim),
  /// as a mask of the given size.
  cv::Mat core(const cv::Size& size) const {
    cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
    cv::circle(m, centre, radius * 3 / 4, 255, cv::FILLED);
    return m;
  }
};

inline std::vector<Candy> smartiesCandies() {
  std::ifstream in(fixture("smarties_candies.csv"));
  if (!in) ADD_FAILURE() << "cannot read " << fixture("smarties_candies.csv");
  std::vector<Candy> candies;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    Candy c;
    fields >> c.colour >> c.centre.x >> c.centre.y >> c.radius;
    candies.push_back(c);
  }
  return candies;
}

/// smarties.png and its 14 candies, for a test fixture.
class SmartiesPhoto : public testing::Test {
 protected:
  void SetUp() override {
    image = sampleImage("smarties.png");
    ASSERT_FALSE(image.empty());
    candies = smartiesCandies();
    ASSERT_EQ(candies.size(), 14u);
  }
  cv::Mat image;
  std::vector<Candy> candies;
};

/// `bgr` under another lamp: out = (in / 255)^gamma * 255 * gain, then the
/// red and blue channels scaled by `red` and `blue` (a colour temperature).
/// Gains past 1 clip highlights, as a real sensor does.
inline cv::Mat relit(const cv::Mat& bgr, double gain, double gamma, double red, double blue) {
  cv::Mat table(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v) {
    const double base = std::pow(v / 255.0, gamma) * 255.0 * gain;
    table.at<cv::Vec3b>(v) = {cv::saturate_cast<uchar>(base * blue), cv::saturate_cast<uchar>(base),
                              cv::saturate_cast<uchar>(base * red)};
  }
  cv::Mat out;
  cv::LUT(bgr, table, out);
  return out;
}

/// An object's mask at full image size.
inline cv::Mat fullMask(const SegmentedObject& o, const cv::Rect& roi, const cv::Size& size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  o.mask.copyTo(m(roi));
  return m;
}

}  // namespace fv::test
