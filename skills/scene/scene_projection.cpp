#include "skills/scene/scene_projection.hpp"

#include <algorithm>
#include <cmath>

namespace fv::planning {
namespace {

constexpr double kNearMetres = 0.01;  ///< closer than this the pinhole blows up
constexpr int kCircleSegments = 32;
constexpr int kEdgeSegments = 8;      ///< a straight edge in pieces: the near cut stays close

using Edge3 = std::vector<cv::Vec3d>;  ///< a 3D polyline, base frame

cv::Vec3d column(const cv::Matx33d& m, int k) { return {m(0, k), m(1, k), m(2, k)}; }

Edge3 segment(const cv::Vec3d& a, const cv::Vec3d& b) {
  Edge3 out;
  for (int k = 0; k <= kEdgeSegments; ++k) out.push_back(a + (b - a) * (double(k) / kEdgeSegments));
  return out;
}

std::vector<Edge3> boxEdges(const Primitive& box) {
  const cv::Vec3d half = box.size * 0.5;
  const auto corner = [&](int i) {  // bit k of i: the sign along the box's axis k
    cv::Vec3d local;
    for (int k = 0; k < 3; ++k) local[k] = (i >> k & 1) ? half[k] : -half[k];
    return box.centre + box.rotation * local;
  };
  std::vector<Edge3> edges;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k)
      if (!(i >> k & 1)) edges.push_back(segment(corner(i), corner(i | 1 << k)));
  return edges;
}

std::vector<Edge3> cylinderEdges(const Primitive& cylinder, const cv::Vec3d& eye) {
  const double radius = cylinder.size[0], half = cylinder.size[1] / 2;
  const cv::Vec3d axis = column(cylinder.rotation, 2), u = column(cylinder.rotation, 0),
                  v = column(cylinder.rotation, 1);
  std::vector<Edge3> edges;
  for (const double end : {-half, half}) {
    Edge3 circle;
    for (int k = 0; k <= kCircleSegments; ++k) {
      const double a = 2 * CV_PI * k / kCircleSegments;
      circle.push_back(cylinder.centre + axis * end + (u * std::cos(a) + v * std::sin(a)) * radius);
    }
    edges.push_back(circle);
  }
  // The silhouette: where the surface's tangent plane holds the eye. With
  // `towards` the eye's offset across the axis (length d > r), the points
  // are at angle acos(r / d) either side of it.
  cv::Vec3d towards = eye - cylinder.centre;
  towards -= axis * towards.dot(axis);
  const double d = cv::norm(towards);
  if (d <= radius) return edges;  // the eye inside: no silhouette
  const cv::Vec3d w = towards / d, side = axis.cross(w);
  const double c = radius / d, s = std::sqrt(1 - c * c);
  for (const double sign : {-1.0, 1.0}) {
    const cv::Vec3d offset = (w * c + side * (sign * s)) * radius;
    edges.push_back(segment(cylinder.centre + offset - axis * half, cylinder.centre + offset + axis * half));
  }
  return edges;
}

/// `edge` in the image, split where it passes too near or behind the camera.
void project(const Edge3& edge, const CameraMount& mount, const RectifiedGeometry& g, std::vector<Polyline>& out) {
  Polyline piece;
  for (const cv::Vec3d& base : edge) {
    const cv::Vec3d p = mount.toCamera(base);
    if (p[2] < kNearMetres) {
      if (piece.size() > 1) out.push_back(piece);
      piece.clear();
      continue;
    }
    piece.emplace_back(g.focalPx * p[0] / p[2] + g.cx, g.focalPx * p[1] / p[2] + g.cy);
  }
  if (piece.size() > 1) out.push_back(piece);
}

}  // namespace

std::vector<Polyline> outlineInImage(const Primitive& primitive, const CameraMount& mount,
                                     const RectifiedGeometry& geometry) {
  geometry.validate();
  requireRigid(mount, "the camera mount");
  const std::vector<Edge3> edges =
      primitive.kind == Primitive::Box ? boxEdges(primitive) : cylinderEdges(primitive, mount.cameraCentre());
  std::vector<Polyline> out;
  for (const Edge3& edge : edges) project(edge, mount, geometry, out);
  return out;
}

}  // namespace fv::planning
