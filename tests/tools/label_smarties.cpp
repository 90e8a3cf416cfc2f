// Draws the instance truth of smarties.png (tests/fixtures/smarties_instances.png):
// one label per candy, label k for the k-th candy of
// tests/fixtures/smarties_candies.csv, whose centres and radii were read off
// the photo by eye. Each candy's outline is found in the photo itself by a
// marker watershed (OpenCV's, on the colour image): a disc of half the
// candy's radius at its centre is its marker, the clearly white pixels
// (every channel above 235) the background's; the flood meets at the
// strongest edge, the candy's rim, and not at the weaker edge of its grey
// shadow. Highlights inside a candy are filled (its outer contour). Also
// writes a review sheet: every candy enlarged 4x with its outline, which was
// checked by eye against the photo, candy by candy.
//
//   fv_label_smarties PHOTO CANDIES.csv LABELS.png SHEET.png
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

struct Candy {
  cv::Point centre;
  int radius = 0;
};

std::vector<Candy> readCandies(const std::string& path) {
  std::ifstream in(path);
  std::vector<Candy> candies;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream fields(line);
    std::string colour;
    Candy candy;
    fields >> colour >> candy.centre.x >> candy.centre.y >> candy.radius;
    candies.push_back(candy);
  }
  return candies;
}

/// The largest outer contour of `mask`, filled.
cv::Mat filledOutline(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8UC1);
  if (contours.empty()) return filled;
  std::size_t largest = 0;
  for (std::size_t i = 1; i < contours.size(); ++i)
    if (cv::contourArea(contours[i]) > cv::contourArea(contours[largest])) largest = i;
  cv::drawContours(filled, contours, static_cast<int>(largest), 255, cv::FILLED);
  return filled;
}

cv::Mat labelCandies(const cv::Mat& photo, const std::vector<Candy>& candies) {
  constexpr int kBackground = 255;
  cv::Mat markers = cv::Mat::zeros(photo.size(), CV_32S);
  for (int y = 0; y < photo.rows; ++y)
    for (int x = 0; x < photo.cols; ++x) {
      const cv::Vec3b p = photo.at<cv::Vec3b>(y, x);
      if (std::min({p[0], p[1], p[2]}) > 235) markers.at<int>(y, x) = kBackground;
    }
  for (std::size_t k = 0; k < candies.size(); ++k)
    cv::circle(markers, candies[k].centre, candies[k].radius / 2, static_cast<int>(k + 1), cv::FILLED);
  cv::watershed(photo, markers);
  cv::Mat labels = cv::Mat::zeros(photo.size(), CV_8UC1);
  for (std::size_t k = 0; k < candies.size(); ++k) {
    const cv::Mat candy = filledOutline(markers == static_cast<int>(k + 1));
    labels.setTo(static_cast<int>(k + 1), candy);
    std::printf("candy %2zu at %3d,%3d: %4d px\n", k + 1, candies[k].centre.x, candies[k].centre.y,
                cv::countNonZero(candy));
  }
  return labels;
}

/// Every candy in a 60x60 window around it, 4x, its outline in magenta.
cv::Mat reviewSheet(const cv::Mat& photo, const cv::Mat& labels, int count) {
  constexpr int kWindow = 60, kScale = 4, kColumns = 5;
  const int cell = kWindow * kScale, rows = (count + kColumns - 1) / kColumns;
  cv::Mat sheet(rows * cell, kColumns * cell, CV_8UC3, cv::Scalar(80, 80, 80));
  const cv::Rect image({0, 0}, photo.size());
  for (int k = 1; k <= count; ++k) {
    const cv::Rect box = cv::boundingRect(labels == k);
    const cv::Point centre = (box.tl() + box.br()) / 2;
    const cv::Rect window(centre.x - kWindow / 2, centre.y - kWindow / 2, kWindow, kWindow);
    const cv::Rect inside = window & image;
    cv::Mat crop(kWindow, kWindow, CV_8UC3, cv::Scalar(80, 80, 80)), mask = cv::Mat::zeros(kWindow, kWindow, CV_8UC1);
    photo(inside).copyTo(crop(inside - window.tl()));
    cv::Mat(labels(inside) == k).copyTo(mask(inside - window.tl()));
    cv::Mat big, bigMask;
    cv::resize(crop, big, {}, kScale, kScale, cv::INTER_NEAREST);
    cv::resize(mask, bigMask, {}, kScale, kScale, cv::INTER_NEAREST);
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(bigMask, outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(big, outline, -1, cv::Scalar(255, 0, 255), 1);
    cv::putText(big, std::to_string(k), {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 2);
    big.copyTo(sheet(cv::Rect(((k - 1) % kColumns) * cell, ((k - 1) / kColumns) * cell, cell, cell)));
  }
  return sheet;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s PHOTO CANDIES.csv LABELS.png SHEET.png\n", argv[0]);
    return 2;
  }
  const cv::Mat photo = cv::imread(argv[1], cv::IMREAD_COLOR);
  const std::vector<Candy> candies = readCandies(argv[2]);
  if (photo.empty() || candies.empty() || candies.size() > 254) {
    std::fprintf(stderr, "cannot read the photo %s or 1 to 254 candies from %s\n", argv[1], argv[2]);
    return 2;
  }
  const cv::Mat labels = labelCandies(photo, candies);
  if (!cv::imwrite(argv[3], labels) || !cv::imwrite(argv[4], reviewSheet(photo, labels, static_cast<int>(candies.size())))) {
    std::fprintf(stderr, "cannot write %s or %s\n", argv[3], argv[4]);
    return 1;
  }
  return 0;
}
