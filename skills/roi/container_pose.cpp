#include "skills/roi/container_pose.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"

namespace fv {
namespace {

// Points closer than this to the camera plane project to absurd pixels;
// the box is cut there instead (a fridge seen from 1 m is never that close).
constexpr double kNearPlane = 0.01;

/// Interior angle at corner b of the path a-b-c, degrees.
double angleAt(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  const cv::Point2d u = a - b, v = c - b;
  const double cosine = u.dot(v) / (std::hypot(u.x, u.y) * std::hypot(v.x, v.y));
  return std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / CV_PI;
}

std::string format(double value, int precision = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << value;
  return s.str();
}

std::array<cv::Point3d, 8> boxVertices(const cv::Point3d& lo, const cv::Point3d& hi) {
  std::array<cv::Point3d, 8> v;
  // Bit k of the index picks the high end of axis k, so that two vertices
  // share an edge exactly when their indices differ in one bit.
  for (int i = 0; i < 8; ++i)
    v[i] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  return v;
}

}  // namespace

std::optional<std::array<cv::Point2d, 4>> projectModelCorners(const cv::Matx33d& H,
                                                              const cv::Size& modelSize) {
  const double w = modelSize.width, h = modelSize.height;
  const std::array<cv::Vec3d, 4> model{{{0, 0, 1}, {w, 0, 1}, {w, h, 1}, {0, h, 1}}};
  std::array<cv::Point2d, 4> corners;
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d p = H * model[i];
    if (!(p[2] > 0.0)) return std::nullopt;
    corners[i] = {p[0] / p[2], p[1] / p[2]};
  }
  return corners;
}

std::optional<std::string> quadProblem(const cv::Matx33d& H, const cv::Size& modelSize,
                                       const FindOptions& options) {
  const auto corners = projectModelCorners(H, modelSize);
  if (!corners) return "the homography sends a model corner beyond the horizon";
  const std::vector<cv::Point2f> quad(corners->begin(), corners->end());
  if (!cv::isContourConvex(quad)) return std::string("the projected model is not convex");
  for (int i = 0; i < 4; ++i) {
    const double a = angleAt((*corners)[(i + 3) % 4], (*corners)[i], (*corners)[(i + 1) % 4]);
    if (a < options.minCornerAngle || a > 180.0 - options.minCornerAngle)
      return "a corner of the projected model has " + format(a) + " deg, outside [" +
             format(options.minCornerAngle) + ", " + format(180.0 - options.minCornerAngle) + "]";
  }
  const double area = cv::contourArea(quad);
  if (area < options.minArea)
    return "the projected model covers " + format(area, 0) + " px^2, need " +
           format(options.minArea, 0);
  return std::nullopt;
}

ModelPose modelPose(const std::array<cv::Point2d, 4>& corners, const cv::Size2d& metricSize,
                    const Intrinsics& intrinsics) {
  const double w = metricSize.width, h = metricSize.height;
  const std::vector<cv::Point3d> object{{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
  const std::vector<cv::Point2d> image(corners.begin(), corners.end());
  ModelPose pose;
  // IPPE is the planar-target solver: exact for four coplanar points and
  // free of the initial guess the iterative solver needs.
  if (!cv::solvePnP(object, image, cv::Mat(intrinsics.K), intrinsics.distortion, pose.rvec,
                    pose.tvec, false, cv::SOLVEPNP_IPPE))
    throw NotFound("the model's pose could not be solved from its corners");
  if (!(pose.tvec[2] > 0.0))
    throw NotFound("the model's pose puts it behind the camera (z = " + format(pose.tvec[2], 3) +
                   " m)");
  return pose;
}

std::vector<cv::Point2d> projectBox(const cv::Point3d& boxMin, const cv::Point3d& boxMax,
                                    const ModelPose& pose, const Intrinsics& intrinsics) {
  cv::Matx33d R;
  cv::Rodrigues(pose.rvec, R);
  std::array<cv::Point3d, 8> v = boxVertices(boxMin, boxMax);
  for (auto& p : v) p = cv::Point3d(R * cv::Vec3d(p) + pose.tvec);
  std::vector<cv::Point3d> front;
  for (int i = 0; i < 8; ++i) {
    if (v[i].z >= kNearPlane) front.push_back(v[i]);
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int j = i | bit;
      if (j == i) continue;
      const double zi = v[i].z - kNearPlane, zj = v[j].z - kNearPlane;
      if ((zi < 0) != (zj < 0)) front.push_back(v[i] + (v[j] - v[i]) * (zi / (zi - zj)));
    }
  }
  if (front.empty()) throw NotFound("the container's box lies behind the camera");
  std::vector<cv::Point2d> image;
  cv::projectPoints(front, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(intrinsics.K),
                    intrinsics.distortion, image);
  return image;
}

cv::Rect clippedBounds(const std::vector<cv::Point2d>& points, const cv::Size& imageSize) {
  double x0 = points.front().x, x1 = x0, y0 = points.front().y, y1 = y0;
  for (const auto& p : points) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Clamp in double first: a box far outside would overflow int.
  const auto clampX = [&](double x) { return std::clamp(x, 0.0, double(imageSize.width)); };
  const auto clampY = [&](double y) { return std::clamp(y, 0.0, double(imageSize.height)); };
  const cv::Point tl(int(std::floor(clampX(x0))), int(std::floor(clampY(y0))));
  const cv::Point br(int(std::ceil(clampX(x1))), int(std::ceil(clampY(y1))));
  const cv::Rect rect(tl, br);
  if (rect.area() == 0)
    throw NotFound("the container's box projects outside the " + std::to_string(imageSize.width) +
                   "x" + std::to_string(imageSize.height) + " image");
  return rect;
}

}  // namespace fv
