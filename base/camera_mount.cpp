#include "base/camera_mount.hpp"

#include <cmath>

#include "base/data_file.hpp"
#include "base/errors.hpp"

namespace fv {
namespace {

constexpr double kMaxTranslation = 10;  ///< metres: the rack is on the wheelchair
constexpr int kFormatVersion = 1;

bool allFinite(const CameraMount& m) {
  for (int k = 0; k < 9; ++k)
    if (!std::isfinite(m.rotation.val[k])) return false;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(m.translation[k])) return false;
  return true;
}

}  // namespace

CameraMount levelCameraMount() {
  return {cv::Matx33d(0, 0, 1,    //
                      -1, 0, 0,   //
                      0, -1, 0),  //
          cv::Vec3d(0, 0, 0)};
}

CameraMount compose(const CameraMount& outer, const CameraMount& inner) {
  return {outer.rotation * inner.rotation, outer.rotation * inner.translation + outer.translation};
}

CameraMount inverse(const CameraMount& m) {
  const cv::Matx33d back = m.rotation.t();
  return {back, -(back * m.translation)};
}

void requireRigid(const CameraMount& m, const std::string& what, double tolerance) {
  if (!allFinite(m)) throw InvalidInput(what + ": a value is not finite");
  const double orthogonality = cv::norm(m.rotation.t() * m.rotation - cv::Matx33d::eye(), cv::NORM_INF);
  if (orthogonality > tolerance)
    throw InvalidInput(what + ": the rotation is not orthonormal (R^T R differs from I by " + std::to_string(orthogonality) +
                       "): a mount is rigid, without scale or shear");
  const double det = cv::determinant(m.rotation);
  if (std::abs(det - 1) > tolerance)
    throw InvalidInput(what + ": the rotation's determinant is " + std::to_string(det) + ", not +1: a mirror is not a mount");
  if (!(cv::norm(m.translation) <= kMaxTranslation))
    throw InvalidInput(what + ": the camera is " + std::to_string(cv::norm(m.translation)) +
                       " m from the base, more than 10 m");
}

void saveCameraMount(const CameraMount& mount, const std::string& path) {
  requireRigid(mount, "camera mount for '" + path + "'");
  cv::FileStorage out(path, cv::FileStorage::WRITE);
  if (!out.isOpened()) throw RuntimeFailure("cannot write the camera mount '" + path + "'");
  out << "format_version" << kFormatVersion;
  out << "rotation" << cv::Mat(mount.rotation);
  out << "translation" << cv::Mat(mount.translation);
}

CameraMount loadCameraMount(const std::string& path) {
  const DataFile file("camera mount", path);
  return file.read([&] {
    if (file.number(file["format_version"], "format_version") != kFormatVersion)
      file.bad("format_version", "expected " + std::to_string(kFormatVersion));
    cv::Mat rotation, translation;
    file["rotation"] >> rotation;
    file["translation"] >> translation;
    if (rotation.rows != 3 || rotation.cols != 3 || rotation.type() != CV_64F) file.bad("rotation", "expected a 3x3 matrix of doubles");
    if (translation.total() != 3 || translation.type() != CV_64F) file.bad("translation", "expected a 3x1 matrix of doubles, metres");
    CameraMount mount;
    mount.rotation = cv::Matx33d(rotation);
    mount.translation = cv::Vec3d(translation.reshape(1, 3));
    requireRigid(mount, "camera mount '" + path + "'");
    return mount;
  });
}

}  // namespace fv
