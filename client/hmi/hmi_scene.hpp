#pragma once
// The scene the arm plans in, as the HMI page shows it: a table of the
// objects (class, size, 1-sigma, grasp frame, age), the containers' parts,
// and each shape's outline on the camera image the page shows, so that a
// person sees at a glance whether what the arm will reach for is what the
// camera sees. The 3D view reads the same scene as glTF (/api/scene.glb).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"
#include "skills/scene/planning_scene.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv {

/// The camera an image on screen was taken with.
struct ImageCamera {
  CameraMount mount;            ///< base <- left camera
  RectifiedGeometry geometry;   ///< of the rectified left image
  cv::Size size;
};

/// `scene` for the page: per container its parts (centre, size), per
/// object its class, shape, centre, axis, named dimensions and their
/// 1-sigma, grasp frame and age; with `camera`, each object's outline in
/// that camera's image (planning::outlineInImage) and the camera itself
/// (position, forward, up in the base frame, vertical field of view) for
/// the 3D view to start from. Without one, "image" gives `whyNone`.
nlohmann::json sceneJson(const planning::Scene& scene, const std::optional<ImageCamera>& camera,
                         const std::string& whyNone = "");

}  // namespace fv
