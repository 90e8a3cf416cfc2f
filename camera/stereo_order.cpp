#include "camera/stereo_order.hpp"

#include <algorithm>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
namespace {

constexpr int kMinMatches = 20;
constexpr double kRatio = 0.75;        // Lowe's ratio test
constexpr double kRowTolerance = 0.02;  // of the height: raw pairs are nearly row-aligned

cv::Mat toGrey(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat grey;
  cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

void requirePair(const cv::Mat& left, const cv::Mat& right) {
  // toGrey below takes grey, BGR and BGRA.
  requireImage(left, "stereo order check, left image", {CV_8UC1, CV_8UC3, CV_8UC4});
  requireImage(right, "stereo order check, right image", {CV_8UC1, CV_8UC3, CV_8UC4});
  if (left.size() != right.size()) {
    throw InvalidInput("stereo order check: expected one size, got left " +
                       std::to_string(left.cols) + "x" + std::to_string(left.rows) + " and right " +
                       std::to_string(right.cols) + "x" + std::to_string(right.rows));
  }
}

}  // namespace

StereoOrderCheck checkStereoOrder(const cv::Mat& left, const cv::Mat& right) {
  requirePair(left, right);
  const cv::Mat gl = toGrey(left), gr = toGrey(right);
  auto orb = cv::ORB::create(2000);
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  orb->detectAndCompute(gl, cv::noArray(), kl, dl);
  orb->detectAndCompute(gr, cv::noArray(), kr, dr);
  StereoOrderCheck result;
  if (dl.empty() || dr.empty()) return result;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(dl, dr, knn, 2);
  const double rowTolerance = kRowTolerance * left.rows;
  std::vector<double> disparities;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > kRatio * m[1].distance) continue;
    const cv::Point2f pl = kl[static_cast<std::size_t>(m[0].queryIdx)].pt;
    const cv::Point2f pr = kr[static_cast<std::size_t>(m[0].trainIdx)].pt;
    if (std::abs(pl.y - pr.y) <= rowTolerance) disparities.push_back(pl.x - pr.x);
  }
  result.matches = static_cast<int>(disparities.size());
  if (disparities.empty()) return result;
  auto mid = disparities.begin() + static_cast<std::ptrdiff_t>(disparities.size() / 2);
  std::nth_element(disparities.begin(), mid, disparities.end());
  result.medianDisparity = *mid;
  result.decided = result.matches >= kMinMatches && result.medianDisparity != 0.0;
  result.leftIsLeft = result.decided && result.medianDisparity > 0.0;
  return result;
}

}  // namespace fv
