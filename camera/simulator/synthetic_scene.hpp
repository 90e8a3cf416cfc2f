#pragma once
// Renders a Scene (camera/simulator/scene.hpp) as a rectified stereo pair with
// Bumblebee2-like geometry, plus its ground truth: per object the visible
// masks, 3D centre, metric size and image box; the container's image box;
// the model image's corners. The default input of the demo and the tests
// when no camera is attached.
//
// The renderer ray-casts the primitives (one ray per pixel, one shadow ray
// to the point lamp), shades them with ambient + Lambert + Blinn-Phong in
// linear light, then applies a slight optical blur, sRGB encoding and
// Gaussian sensor noise from the scene's seed: same inputs, same bytes.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/calibration.hpp"
#include "camera/simulator/scene.hpp"

namespace fv {

/// The rig: rectified, left camera at the origin looking along +z, right
/// camera at +baseline along x, so a point at depth Z has disparity
/// x_left - x_right = focalPx * baseline / Z > 0.
struct SyntheticRig {
  cv::Size imageSize{1024, 768};
  double focalPx = 820.0;
  double baseline = 0.12;
  /// Principal point; (-1, -1) means the image centre ((w-1)/2, (h-1)/2).
  cv::Point2d principal{-1, -1};
  cv::Point2d centre() const;
};

/// A StereoCalibration describing the rig exactly (no distortion, R = I,
/// T = (-baseline, 0, 0), P1/P2/Q as stereoRectify would give them), so
/// triangulating with it is right. id "synthetic-bumblebee2-WxH".
StereoCalibration syntheticCalibration(const SyntheticRig& rig = {});

/// One lighting condition (the paper's Figure 8): the lamp's colour and
/// intensity and an ambient term. Colours are linear RGB multipliers.
struct Lighting {
  std::string name;
  cv::Vec3d lampColour{1, 1, 1};
  double lampIntensity = 1.0;
  cv::Vec3d ambientColour{1, 1, 1};
  double ambient = 0.25;
};

/// "neutral", "dim", "warm" (tungsten cast), "cool" (daylight cast), "bright".
std::vector<std::string> lightingNames();
/// A built-in lighting by name; InvalidInput listing the names if unknown.
Lighting lightingByName(const std::string& name);

/// The model image of a scene: a high-contrast texture rich in corners,
/// a function of `seed` and `pixels` only. CV_8UC3 BGR.
cv::Mat modelTexture(std::uint64_t seed, cv::Size pixels);

/// The model image of the built-in scene `scene` (what renderScene puts in
/// RenderedScene::modelImage): what a catalogue entry's "scene:NAME" model
/// image stands for. InvalidInput for an unknown scene or one without a
/// model image.
cv::Mat builtinSceneModelImage(const std::string& scene);

/// Ground truth of one object in one rendered pair. The object's frame is
/// the scene frame's axes as the object had them before it was turned
/// (SceneObject::rotation), at the centre of its parts' bounds.
struct ObjectTruth {
  std::string name, cls, colour;
  cv::Mat maskLeft, maskRight;  ///< CV_8UC1, 255 = visible pixel of this object
  cv::Point3d centre;           ///< centre of its bounds, metres, left camera frame
  cv::Matx33d rotation = cv::Matx33d::eye();  ///< object frame -> left camera frame
  cv::Point3d baseCentre;       ///< the centre in the robot base's frame (sceneToBase)
  cv::Matx33d baseRotation = cv::Matx33d::eye();  ///< object frame -> base frame
  cv::Vec3d size;               ///< extents along the object frame's x, y, z, metres
  double height = 0.0;          ///< along its y, the vertical (bottle, glass), metres
  double width = 0.0;           ///< along its x, metres
  double length = 0.0;          ///< largest extent (a handle's length), metres
  cv::Rect bboxLeft, bboxRight;  ///< of the visible mask; empty if not visible
  cv::Rect projectedBoxLeft;    ///< of the whole silhouette, hidden parts included
  int visiblePixelsLeft = 0;    ///< pixels of maskLeft
  int projectedPixelsLeft = 0;  ///< pixels it would cover with nothing in front
  double disparity = 0.0;       ///< focal * baseline / centre.z, pixels
};

struct SceneTruth {
  std::string scene, lighting;
  std::string view = "straight";  ///< SceneView::name
  CameraMount mount;              ///< base <- left camera (cameraMountOf)
  cv::Size imageSize;
  double focalPx = 0, baseline = 0;
  cv::Point2d principal;
  std::vector<ObjectTruth> objects;
  std::string containerName;
  cv::Rect containerBoxLeft;  ///< the container box projected, clipped to the image
  bool hasModelImage = false;
  cv::Size2d modelSize;                   ///< metres
  std::array<cv::Point3d, 4> modelCorners;  ///< TL TR BR BL, left camera frame
  std::array<cv::Point2d, 4> modelCornersLeft, modelCornersRight;
  /// The object called `name`; InvalidInput if there is none.
  const ObjectTruth& object(const std::string& name) const;
};

struct RenderedScene {
  cv::Mat left, right;  ///< CV_8UC3 BGR
  cv::Mat modelImage;   ///< CV_8UC3 BGR, empty if the scene has none
  std::shared_ptr<const StereoCalibration> calibration;
  SceneTruth truth;
};

struct RenderOptions {
  SyntheticRig rig;
  bool noise = true;       ///< Gaussian sensor noise (scene's seed and sigma)
  double blurSigma = 0.6;  ///< optics, pixels; 0 = none
};

/// Renders the pair and its truth. InvalidInput for a rig of no size or focal.
RenderedScene renderScene(const Scene& scene, const Lighting& lighting, const RenderOptions& options = {});

/// Writes left.png, right.png, truth.json, calibration.yml, model.png (if
/// any) and masks/<object>-left.png, masks/<object>-right.png into `folder`
/// (created). RuntimeFailure if something cannot be written.
void writeRenderedScene(const RenderedScene& rendered, const std::string& folder);

/// The truth as the JSON text written to truth.json (format in camera/README.md).
std::string truthJson(const SceneTruth& truth);

}  // namespace fv
