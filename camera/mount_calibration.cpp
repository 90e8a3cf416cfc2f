#include "camera/mount_calibration.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"

namespace fv {
namespace {

constexpr int kMinViews = 3;
constexpr double kPoseTolerance = 1e-4;   ///< R^T R off I: a pose written to 5 digits passes
constexpr double kMinTurnDegrees = 5.0;   ///< a motion turning less places nothing
constexpr double kMinAxisDegrees = 10.0;  ///< two turns about nearly one axis are one

double degrees(double radians) { return radians * 180.0 / CV_PI; }

cv::Vec3d axisAngle(const cv::Matx33d& r) {
  cv::Vec3d v;
  cv::Rodrigues(r, v);
  return v;
}

struct Found {
  std::vector<cv::Point2f> corners;
  cv::Matx33d boardRotation;  // camera <- board
  cv::Vec3d boardTranslation;
  const MountView* view;
};

std::vector<cv::Point3f> boardPoints(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  for (int j = 0; j < board.innerCorners.height; ++j)
    for (int i = 0; i < board.innerCorners.width; ++i)
      points.emplace_back(float(i * board.squareSize), float(j * board.squareSize), 0.f);
  return points;
}

// The turns between the gripper's poses must go about two axes at least.
void requireTwoAxes(const std::vector<Found>& found) {
  std::vector<cv::Vec3d> axes;
  for (std::size_t i = 0; i < found.size(); ++i)
    for (std::size_t j = i + 1; j < found.size(); ++j) {
      const cv::Vec3d turn = axisAngle(found[i].view->gripperRotation.t() * found[j].view->gripperRotation);
      if (degrees(cv::norm(turn)) >= kMinTurnDegrees) axes.push_back(cv::normalize(turn));
    }
  if (axes.empty())
    throw InvalidInput("calibrate-mount: the gripper hardly turns between the views (less than " +
                       std::to_string(int(kMinTurnDegrees)) + " degrees): turn the board about two axes");
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = i + 1; j < axes.size(); ++j)
      if (degrees(std::acos(std::min(1.0, std::abs(axes[i].dot(axes[j]))))) >= kMinAxisDegrees) return;
  throw InvalidInput("calibrate-mount: every turn of the gripper between the views is about one axis, which leaves the "
                     "mount's place along that axis unknown: turn the board about a second axis too");
}

CameraMount inverseOf(const cv::Matx33d& r, const cv::Vec3d& t) { return inverse(CameraMount{r, t}); }

// The mean of rotations: the nearest rotation to their sum.
cv::Matx33d meanRotation(const std::vector<cv::Matx33d>& rs) {
  cv::Matx33d sum = cv::Matx33d::zeros();
  for (const cv::Matx33d& r : rs) sum += r;
  cv::Mat w, u, vt;
  cv::SVD::compute(cv::Mat(sum), w, u, vt);
  cv::Matx33d out(cv::Mat(u * vt));
  if (cv::determinant(out) < 0) {
    cv::Mat flip = cv::Mat::eye(3, 3, CV_64F);
    flip.at<double>(2, 2) = -1;
    out = cv::Matx33d(cv::Mat(u * flip * vt));
  }
  return out;
}

CameraMount fromParameters(const cv::Vec6d& p) {
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(p[0], p[1], p[2]), r);
  return {r, {p[3], p[4], p[5]}};
}

cv::Vec6d parametersOf(const CameraMount& m) {
  const cv::Vec3d v = axisAngle(m.rotation);
  return {v[0], v[1], v[2], m.translation[0], m.translation[1], m.translation[2]};
}

// Every corner of every view as the mount and the grip put it.
std::vector<cv::Point2f> predictedCorners(const std::vector<Found>& found, const std::vector<cv::Point3f>& points,
                                          const cv::Matx33d& k, const CameraMount& mount, const CameraMount& grip) {
  std::vector<cv::Point2f> all;
  for (const Found& f : found) {
    const CameraMount board =
        compose(inverse(mount), compose(CameraMount{f.view->gripperRotation, f.view->gripperTranslation}, grip));
    cv::Vec3d rvec;
    cv::Rodrigues(board.rotation, rvec);
    std::vector<cv::Point2f> projected;
    cv::projectPoints(points, rvec, board.translation, cv::Mat(k), cv::noArray(), projected);
    all.insert(all.end(), projected.begin(), projected.end());
  }
  return all;
}

// The mount and the grip together, by Gauss-Newton on the corners'
// reprojection error: the hand-eye solution is linear in its rotations
// first and leaves a millimetre or two that the images do not.
void refine(CameraMount& mount, CameraMount& grip, const std::vector<Found>& found, const std::vector<cv::Point3f>& points,
            const cv::Matx33d& k) {
  std::vector<cv::Point2f> seen;
  for (const Found& f : found) seen.insert(seen.end(), f.corners.begin(), f.corners.end());
  cv::Mat p(12, 1, CV_64F);
  const cv::Vec6d pm = parametersOf(mount), pg = parametersOf(grip);
  for (int i = 0; i < 6; ++i) p.at<double>(i) = pm[i], p.at<double>(6 + i) = pg[i];
  const auto residuals = [&](const cv::Mat& q) {
    cv::Vec6d a, b;
    for (int i = 0; i < 6; ++i) a[i] = q.at<double>(i), b[i] = q.at<double>(6 + i);
    const std::vector<cv::Point2f> predicted = predictedCorners(found, points, k, fromParameters(a), fromParameters(b));
    cv::Mat r(int(2 * seen.size()), 1, CV_64F);
    for (std::size_t i = 0; i < seen.size(); ++i)
      r.at<double>(int(2 * i)) = predicted[i].x - seen[i].x, r.at<double>(int(2 * i + 1)) = predicted[i].y - seen[i].y;
    return r;
  };
  for (int iteration = 0; iteration < 10; ++iteration) {
    const cv::Mat r = residuals(p);
    cv::Mat jacobian(r.rows, 12, CV_64F);
    for (int j = 0; j < 12; ++j) {
      cv::Mat moved = p.clone();
      const double h = j % 6 < 3 ? 1e-6 : 1e-7;
      moved.at<double>(j) += h;
      cv::Mat column = (residuals(moved) - r) / h;
      column.copyTo(jacobian.col(j));
    }
    cv::Mat step;
    if (!cv::solve(jacobian, -r, step, cv::DECOMP_SVD)) break;
    p += step;
    if (cv::norm(step) < 1e-10) break;
  }
  cv::Vec6d a, b;
  for (int i = 0; i < 6; ++i) a[i] = p.at<double>(i), b[i] = p.at<double>(6 + i);
  mount = fromParameters(a);
  grip = fromParameters(b);
}

// Where each view puts the board on the gripper (gripper <- board), and
// their mean.
std::vector<CameraMount> gripsOf(const std::vector<Found>& found, const CameraMount& mount) {
  std::vector<CameraMount> grips;
  for (const Found& f : found)
    grips.push_back(compose(inverseOf(f.view->gripperRotation, f.view->gripperTranslation),
                            compose(mount, CameraMount{f.boardRotation, f.boardTranslation})));
  return grips;
}

CameraMount meanOf(const std::vector<CameraMount>& grips) {
  CameraMount mean{cv::Matx33d::eye(), {0, 0, 0}};
  std::vector<cv::Matx33d> rotations;
  for (const CameraMount& g : grips) mean.translation += g.translation / double(grips.size()), rotations.push_back(g.rotation);
  mean.rotation = meanRotation(rotations);
  return mean;
}

void addResiduals(MountCalibration& result, const CameraMount& grip, const std::vector<Found>& found,
                  const ChessboardSpec& board, const cv::Matx33d& k) {
  for (const CameraMount& g : gripsOf(found, result.mount)) {
    result.boardSpreadMetres = std::max(result.boardSpreadMetres, cv::norm(g.translation - grip.translation));
    result.boardSpreadDegrees = std::max(result.boardSpreadDegrees, degrees(cv::norm(axisAngle(grip.rotation.t() * g.rotation))));
  }
  const std::vector<cv::Point2f> predicted = predictedCorners(found, boardPoints(board), k, result.mount, grip);
  double squares = 0;
  std::size_t i = 0;
  for (const Found& f : found)
    for (const cv::Point2f& c : f.corners) {
      const cv::Point2f d = predicted[i++] - c;
      squares += d.dot(d);
    }
  result.reprojectionRms = std::sqrt(squares / double(i));
}

}  // namespace

MountCalibration calibrateMount(const std::vector<MountView>& views, const ChessboardSpec& board, double f, double cx,
                                double cy) {
  if (!(f > 0)) throw InvalidInput("calibrate-mount: expected a focal length above 0 px, got " + std::to_string(f));
  const cv::Matx33d k(f, 0, cx, 0, f, cy, 0, 0, 1);
  const std::vector<cv::Point3f> points = boardPoints(board);
  MountCalibration result;
  std::vector<Found> found;
  std::vector<MountView> poses = views;  // orthonormalised: a controller writes 6 digits or so
  for (MountView& v : poses) {
    requireRigid(CameraMount{v.gripperRotation, v.gripperTranslation}, "calibrate-mount: the gripper pose of " + v.name,
                 kPoseTolerance);
    v.gripperRotation = meanRotation({v.gripperRotation});
  }
  for (const MountView& v : poses) {
    if (v.image.empty()) throw InvalidInput("calibrate-mount: the image of " + v.name + " is empty");
    cv::Mat grey = v.image;
    if (grey.channels() == 3) cv::cvtColor(v.image, grey, cv::COLOR_BGR2GRAY);
    Found f{{}, {}, {}, &v};
    if (!cv::findChessboardCorners(grey, board.innerCorners, f.corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      result.skipped.push_back(v.name);
      continue;
    }
    cv::cornerSubPix(grey, f.corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    cv::Vec3d rvec, tvec;
    cv::solvePnP(points, f.corners, cv::Mat(k), cv::noArray(), rvec, tvec);
    cv::Rodrigues(rvec, f.boardRotation);
    f.boardTranslation = tvec;
    found.push_back(std::move(f));
  }
  if (int(found.size()) < kMinViews)
    throw InvalidInput("calibrate-mount: the board was found in " + std::to_string(found.size()) + " of " +
                       std::to_string(views.size()) + " views, fewer than " + std::to_string(kMinViews));
  requireTwoAxes(found);
  // Eye to hand: the camera stands still, so calibrateHandEye gets each
  // gripper pose inverted (base -> gripper) and answers base <- camera.
  std::vector<cv::Mat> rBase, tBase, rBoard, tBoard;
  for (const Found& f : found) {
    const CameraMount toGripper = inverseOf(f.view->gripperRotation, f.view->gripperTranslation);
    rBase.push_back(cv::Mat(toGripper.rotation)), tBase.push_back(cv::Mat(toGripper.translation));
    rBoard.push_back(cv::Mat(f.boardRotation)), tBoard.push_back(cv::Mat(f.boardTranslation));
  }
  cv::Mat r, t;
  cv::calibrateHandEye(rBase, tBase, rBoard, tBoard, r, t, cv::CALIB_HAND_EYE_PARK);
  result.mount = {cv::Matx33d(r), cv::Vec3d(t)};
  CameraMount grip = meanOf(gripsOf(found, result.mount));
  refine(result.mount, grip, found, points, k);
  result.viewsUsed = int(found.size());
  addResiduals(result, grip, found, board, k);
  return result;
}

}  // namespace fv
