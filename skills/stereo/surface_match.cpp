#include "skills/stereo/surface_match.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv {
namespace {

void requireSameSize(const cv::Mat& a, const char* what, const cv::Mat& mask) {
  requireImage(a, what, {CV_8UC1});
  if (a.size() != mask.size())
    throw InvalidInput(std::string(what) + " is " + std::to_string(a.cols) + "x" + std::to_string(a.rows) +
                       " but the mask " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows));
}

/// Window means of `image` and of its square (the NCC's first and second
/// moments), over `block` x `block`.
struct Moments {
  cv::Mat mean, variance;
};

Moments momentsOf(const cv::Mat& image, int block) {
  Moments m;
  cv::Mat square;
  cv::boxFilter(image, m.mean, CV_32F, {block, block});
  cv::boxFilter(image.mul(image), square, CV_32F, {block, block});
  m.variance = square - m.mean.mul(m.mean);
  return m;
}

/// A sampled pixel: its place in the area, its block's mean and deviation.
struct Sample {
  int x, y;
  float mean, deviation;
};

/// The interior's textured pixels on every rowStep-th row: the block of
/// each lies inside the mask and varies by minContrast or more.
std::vector<Sample> samplesOf(const cv::Mat& mask, const Moments& left, const SurfaceMatchOptions& o, int* interior) {
  cv::Mat inside;
  cv::erode(mask, inside, cv::getStructuringElement(cv::MORPH_RECT, {o.block, o.block}), {-1, -1}, 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<Sample> samples;
  *interior = 0;
  const float minVariance = static_cast<float>(o.minContrast * o.minContrast);
  for (int y = 0; y < inside.rows; y += o.rowStep) {
    const std::uint8_t* m = inside.ptr<std::uint8_t>(y);
    for (int x = 0; x < inside.cols; ++x) {
      if (m[x] == 0) continue;
      ++*interior;
      const float v = left.variance.at<float>(y, x);
      if (v >= minVariance) samples.push_back({x, y, left.mean.at<float>(y, x), std::sqrt(v)});
    }
  }
  return samples;
}

/// The sub-pixel disparity of one sample from its NCCs over the range
/// (ncc[i] at minD + i); empty unless its best is clear and inside the range.
std::optional<double> bestOf(const float* ncc, int n, int minD, const SurfaceMatchOptions& o) {
  const int best = static_cast<int>(std::max_element(ncc, ncc + n) - ncc);
  if (best == 0 || best == n - 1 || ncc[best] < o.minCorrelation) return std::nullopt;
  float rival = -1.0f;
  for (int i = 0; i < n; ++i)
    if (std::abs(i - best) > 1) rival = std::max(rival, ncc[i]);
  if (ncc[best] - rival < o.minMargin) return std::nullopt;
  const double a = ncc[best - 1], b = ncc[best], c = ncc[best + 1], curvature = a - 2 * b + c;
  const double offset = curvature < 0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  return minD + best + offset;
}

/// The median over every pixel of `mask`, each taking the disparity of its
/// nearest kept match: the matches weighted by the mask's area they stand
/// for, so that the texture's place (a pot's front is more textured than its
/// sides) does not bias the object's figure.
double filledMedian(const cv::Mat& mask, const std::vector<Sample>& at, const std::vector<double>& d) {
  cv::Mat seeds(mask.size(), CV_8UC1, cv::Scalar(255)), distance, labels;
  for (const Sample& s : at) seeds.at<std::uint8_t>(s.y, s.x) = 0;
  cv::distanceTransform(seeds, distance, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<int> matchOf(at.size() + 1, -1);
  for (std::size_t k = 0; k < at.size(); ++k) matchOf.at(labels.at<int>(at[k].y, at[k].x)) = static_cast<int>(k);
  std::vector<int> weight(at.size(), 0);
  long total = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask.at<std::uint8_t>(y, x)) {
        const int k = matchOf.at(labels.at<int>(y, x));
        if (k >= 0) { ++weight[k]; ++total; }
      }
  std::vector<std::size_t> order(at.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] < d[b]; });
  long below = 0;
  for (std::size_t k : order)
    if ((below += weight[k]) * 2 >= total) return d[k];
  return d[order.back()];
}

double medianOf(std::vector<double> v) {
  const std::size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  if (v.size() % 2) return v[half];
  return 0.5 * (v[half] + *std::max_element(v.begin(), v.begin() + half));
}

}  // namespace

std::optional<SurfaceDisparity> matchSurface(const cv::Mat& leftGrey, const cv::Mat& rightGrey,
                                             const cv::Mat& leftMask, const cv::Rect& box, int minD, int maxD,
                                             const SurfaceMatchOptions& o) {
  requireImage(leftMask, "left stereo mask", {CV_8UC1});
  requireSameSize(leftGrey, "left grey image", leftMask);
  requireSameSize(rightGrey, "right grey image", leftMask);
  if (o.block < 3 || o.block % 2 == 0 || o.rowStep < 1)
    throw InvalidInput("surface matching needs an odd block of 3 px or more and a row step of 1 or more, got " +
                       std::to_string(o.block) + " and " + std::to_string(o.rowStep));
  const int r = o.block / 2;
  // The box and the blocks around its pixels; a partner's block must lie
  // inside the right image: x - d - r >= 0 for every d of the range.
  const cv::Rect area = (box + cv::Size(2 * r, 2 * r) - cv::Point(r, r)) & cv::Rect({0, 0}, leftMask.size());
  minD = std::max(minD, 1);
  maxD = std::min(maxD, area.br().x - 1 - 2 * r);
  if (area.empty() || maxD - minD < 2) return std::nullopt;

  cv::Mat left, right;
  leftGrey(area).convertTo(left, CV_32F);
  const Moments leftMoments = momentsOf(left, o.block);
  SurfaceDisparity out;
  std::vector<Sample> samples = samplesOf(leftMask(area), leftMoments, o, &out.interior);
  // Partners with a column left of the right image's block reach: dropped.
  samples.erase(std::remove_if(samples.begin(), samples.end(),
                               [&](const Sample& s) { return area.x + s.x - maxD - r < 0; }),
                samples.end());
  // Every kept match is a sample: too few samples, nothing to match.
  if (static_cast<int>(samples.size()) < std::max<double>(o.minPoints, o.minShare * out.interior)) return std::nullopt;

  // The right image's rows of the area, from column area.x - maxD on: the
  // partners of every shift of the range.
  // Left of column 0 it is padded (only blocks of non-samples reach there).
  const int pad = std::max(0, maxD - area.x);
  const cv::Rect reach(area.x - maxD + pad, area.y, area.width + maxD - minD - pad, area.height);
  rightGrey(reach).convertTo(right, CV_32F);
  if (pad > 0) cv::copyMakeBorder(right, right, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  const Moments rightMoments = momentsOf(right, o.block);
  const int n = maxD - minD + 1;
  std::vector<float> ncc(samples.size() * n, -1.0f);
  cv::Mat product, cross;
  for (int d = minD; d <= maxD; ++d) {
    const cv::Rect shifted({maxD - d, 0}, area.size());  // the area moved by -d, in `reach`
    cv::multiply(left, right(shifted), product);
    cv::boxFilter(product, cross, CV_32F, {o.block, o.block});
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      const int rx = s.x + maxD - d;
      const float variance = rightMoments.variance.at<float>(s.y, rx);
      if (variance <= 1.0f) continue;  // a flat partner: no correlation
      const float covariance = cross.at<float>(s.y, s.x) - s.mean * rightMoments.mean.at<float>(s.y, rx);
      ncc[k * n + (d - minD)] = covariance / (s.deviation * std::sqrt(variance));
    }
  }
  std::vector<double> kept;
  std::vector<Sample> keptAt;
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (const auto d = bestOf(&ncc[k * n], n, minD, o)) {
      kept.push_back(*d);
      keptAt.push_back(samples[k]);
    }
  out.points = static_cast<int>(kept.size());
  if (out.points == 0 || out.points < o.minPoints || out.points < o.minShare * out.interior) return std::nullopt;
  out.disparity = filledMedian(leftMask(area), keptAt, kept);
  for (double& d : kept) d = std::abs(d - out.disparity);
  out.spread = medianOf(kept);
  return out;
}

}  // namespace fv
