#pragma once
// Internal to fv_camera: the ray caster behind renderScene(). One call casts
// one view; synthetic_scene.cpp turns two views into a pair and its truth.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"

namespace fv::detail {

struct RaycastView {
  cv::Mat radiance;  ///< CV_32FC3, linear RGB (R G B order), before exposure
  cv::Mat labels;    ///< CV_8UC1, object index + 1 of the nearest hit, 0 = none
  /// Per pixel (row-major), bit k set when the ray meets object k at all:
  /// the silhouettes with nothing in front. Empty unless asked for.
  std::vector<std::uint64_t> silhouettes;
};

/// `texture`: the model image as CV_32FC3 linear RGB, sized for its
/// on-screen footprint (empty if the scene has none). `camera`: this
/// view's camera in the scene frame (scene <- camera).
RaycastView raycastView(const Scene& scene, const cv::Mat& texture, const Lighting& lighting,
                        const SyntheticRig& rig, const CameraMount& camera, bool silhouettes);

/// sRGB-ish (gamma 2.2) 0..255 to linear 0..1, and back.
double toLinear(double srgb255);
double toEncoded(double linear);

}  // namespace fv::detail
