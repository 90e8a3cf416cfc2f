#pragma once
// The hand-labelled candies of smarties.png (fixtures/smarties_candies.csv).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "skills/segmentation.hpp"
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

/// An object's mask at full image size.
inline cv::Mat fullMask(const SegmentedObject& o, const cv::Rect& roi, const cv::Size& size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  o.mask.copyTo(m(roi));
  return m;
}

}  // namespace fv::test
