#include "client/hmi/hmi_scene.hpp"

#include <cmath>

#include "skills/scene/scene_projection.hpp"

namespace fv {
namespace {

nlohmann::json vec(const cv::Vec3d& v) { return {v[0], v[1], v[2]}; }

/// Pixels to a tenth: the page draws them, it needs no more.
nlohmann::json outlineJson(const std::vector<planning::Polyline>& outline) {
  nlohmann::json lines = nlohmann::json::array();
  for (const planning::Polyline& line : outline) {
    nlohmann::json points = nlohmann::json::array();
    for (const cv::Point2d& p : line) points.push_back({std::round(p.x * 10) / 10, std::round(p.y * 10) / 10});
    lines.push_back(points);
  }
  return lines;
}

/// Each dimension in the class's order (dimensionsOf) with its 1-sigma.
nlohmann::json dimensionsJson(const ShapeEstimate& shape) {
  nlohmann::json list = nlohmann::json::array();
  const std::vector<std::string>& names = dimensionsOf(shape.shape);
  for (std::size_t k = 0; k < names.size() && k < shape.dimensions.size(); ++k)
    list.push_back({{"name", names[k]},
                    {"m", shape.dimensions[k]},
                    {"sigma_m", k < shape.dimensionSigmas.size() ? shape.dimensionSigmas[k] : 0.0}});
  return list;
}

/// "standing_cylinder" as the page says it: "standing cylinder".
std::string shapeWords(ShapeKind kind) {
  std::string words = toString(kind);
  for (char& c : words)
    if (c == '_') c = ' ';
  return words;
}

nlohmann::json objectJson(const planning::Object& o, const std::optional<ImageCamera>& camera) {
  const ShapeEstimate& s = o.shape;
  const planning::Primitive p = planning::primitiveOf(s);
  const cv::Vec4d grasp = planning::quaternionOf(o.graspRotation);
  nlohmann::json out{{"id", o.id},
                     {"class", s.cls},
                     {"shape", shapeWords(s.shape)},
                     {"container", o.container},
                     {"centre_m", vec(p.centre)},
                     {"axis", vec(s.mainAxis())},
                     {"dimensions", dimensionsJson(s)},
                     {"origin_sigma_m", vec(s.positionSigma)},
                     {"axis_sigma_deg", s.axisSigmaDegrees},
                     {"grasp", {{"position_m", vec(o.graspPosition)}, {"rotation_xyzw", {grasp[0], grasp[1], grasp[2], grasp[3]}}}},
                     {"age_s", o.ageSeconds}};
  if (camera) out["outline"] = outlineJson(planning::outlineInImage(p, camera->mount, camera->geometry));
  return out;
}

nlohmann::json containerJson(const planning::Container& c) {
  nlohmann::json parts = nlohmann::json::array();
  for (const PlacedBox& part : c.parts)
    parts.push_back({{"name", part.name}, {"centre_m", vec(part.centre)}, {"size_m", vec(part.size)}});
  return {{"name", c.name}, {"age_s", c.ageSeconds}, {"parts", parts}};
}

nlohmann::json cameraJson(const ImageCamera& camera) {
  const double vfov = 2 * std::atan2(camera.size.height / 2.0, camera.geometry.focalPx) * 180 / CV_PI;
  return {{"position_m", vec(camera.mount.cameraCentre())},
          {"forward", vec(camera.mount.directionToBase({0, 0, 1}))},
          {"up", vec(camera.mount.directionToBase({0, -1, 0}))},
          {"vertical_fov_deg", vfov},
          {"width", camera.size.width},
          {"height", camera.size.height}};
}

}  // namespace

nlohmann::json sceneJson(const planning::Scene& scene, const std::optional<ImageCamera>& camera,
                         const std::string& whyNone) {
  nlohmann::json containers = nlohmann::json::array(), objects = nlohmann::json::array();
  for (const planning::Container& c : scene.containers) containers.push_back(containerJson(c));
  for (const planning::Object& o : scene.objects) objects.push_back(objectJson(o, camera));
  nlohmann::json out{{"frame", scene.frame}, {"containers", containers}, {"objects", objects}};
  if (camera)
    out["image"] = {{"drawn", true}, {"camera", cameraJson(*camera)}};
  else
    out["image"] = {{"drawn", false}, {"reason", whyNone}};
  return out;
}

}  // namespace fv
