// The model image: what a container carries so that SIFT + homography can
// find it. It needs many strong, unique corners at several scales and no
// repeating pattern (a repeat makes matches ambiguous), so it is a grid of
// randomly chosen, randomly placed shapes inside a thick frame.
#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "camera/simulator/synthetic_scene.hpp"

namespace fv {
namespace {

constexpr int kCols = 8, kRows = 6;  // big cells: still several pixels each at 1.2 m

cv::Scalar inkColour(cv::RNG& rng) {
  // Mostly black for contrast; some saturated colours so colour SIFT
  // variants and people can tell the image from its mirror.
  static const cv::Scalar inks[] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {30, 30, 200}, {200, 60, 20}, {20, 170, 230}};
  return inks[rng.uniform(0, int(std::size(inks)))];
}

cv::Point at(const cv::Rect& cell, double fx, double fy) {
  return {cell.x + int(fx * cell.width), cell.y + int(fy * cell.height)};
}

void drawShape(cv::Mat& img, const cv::Rect& cell, cv::RNG& rng) {
  const cv::Scalar ink = inkColour(rng);
  const double a = rng.uniform(0.05, 0.35), b = rng.uniform(0.65, 0.95);
  switch (rng.uniform(0, 6)) {
    case 0: cv::rectangle(img, at(cell, a, rng.uniform(0.05, 0.4)), at(cell, b, rng.uniform(0.6, 0.95)), ink, cv::FILLED); break;
    case 1: {
      const std::vector<cv::Point> tri = {at(cell, a, b), at(cell, b, rng.uniform(0.3, 1.0)), at(cell, rng.uniform(0.2, 0.8), a)};
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{tri}, ink, cv::LINE_AA);
      break;
    }
    case 2: cv::circle(img, at(cell, 0.5, 0.5), int(cell.width * rng.uniform(0.2, 0.45)), ink, cv::FILLED, cv::LINE_AA); break;
    case 3: {  // a small checker: many X-corners
      const int n = rng.uniform(2, 4);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if ((i + j) % 2 == 0)
            cv::rectangle(img, at(cell, double(i) / n, double(j) / n), at(cell, double(i + 1) / n, double(j + 1) / n), ink, cv::FILLED);
      break;
    }
    case 4: {  // an L
      cv::rectangle(img, at(cell, a, a), at(cell, a + 0.25, b), ink, cv::FILLED);
      cv::rectangle(img, at(cell, a, b - 0.25), at(cell, b, b), ink, cv::FILLED);
      break;
    }
    default: cv::line(img, at(cell, a, a), at(cell, b, b), ink, std::max(2, cell.width / 8), cv::LINE_AA);
  }
}

}  // namespace

cv::Mat modelTexture(std::uint64_t seed, cv::Size pixels) {
  if (pixels.width < 64 || pixels.height < 48) {
    throw InvalidInput("model image: expected at least 64x48 pixels, got " + std::to_string(pixels.width) + "x" +
                       std::to_string(pixels.height));
  }
  cv::Mat img(pixels, CV_8UC3, cv::Scalar(245, 245, 245));
  cv::RNG rng(seed);
  const int frame = std::max(4, pixels.width / 40);
  cv::rectangle(img, cv::Rect(0, 0, pixels.width, pixels.height), cv::Scalar(0, 0, 0), frame * 2);
  const cv::Rect inner(frame * 2, frame * 2, pixels.width - frame * 4, pixels.height - frame * 4);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      const cv::Rect cell(inner.x + c * inner.width / kCols, inner.y + r * inner.height / kRows, inner.width / kCols,
                          inner.height / kRows);
      drawShape(img, cell, rng);
      if (rng.uniform(0, 3) == 0) drawShape(img, cell, rng);  // overlaps make T- and X-junctions
    }
  return img;
}

}  // namespace fv
