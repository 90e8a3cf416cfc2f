#pragma once
// Synthetic FRIEND scenes: what a scene file describes (primitives, the
// objects made of them, the container, the model image, the lamp) and the
// loader that checks it. The JSON format is in camera/README.md, section
// "Synthetic scenes"; the built-in scenes live in camera/simulator/scenes/.
//
// Coordinates are those of the scene frame: the left camera's (OpenCV)
// when it looks straight ahead: metres, x right, y DOWN (the vertical), z
// forward. So "above the shelf" is a smaller y. A view (SceneView) may
// tilt the camera down on its rack; the truth is then transformed into the
// tilted camera's frame, and into the robot base's (sceneToBase).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/camera_mount.hpp"

namespace fv {

/// A surface colour: sRGB 0..255 as a person picks it (converted to linear
/// reflectance for shading), plus a Blinn-Phong highlight.
struct SceneMaterial {
  std::string name;
  cv::Vec3d rgb;          ///< sRGB, 0..255, R G B order
  double specular = 0.0;  ///< highlight strength, 0..1
  double shininess = 20;  ///< Blinn-Phong exponent
};

enum class PrimitiveType {
  Box,       ///< axis-aligned box
  Cylinder,  ///< cylinder along `axis` filling the bounds (round across the other two)
  Plane      ///< axis-aligned rectangle, zero thickness along `axis`
};

/// One primitive, stored as its axis-aligned bounds: a vertical cylinder
/// (bottle, glass) has axis 1 (y), a handle bar axis 0 (x).
struct ScenePrimitive {
  PrimitiveType type = PrimitiveType::Box;
  cv::Vec3d lo, hi;   ///< bounds, metres, lo <= hi
  int axis = 1;       ///< cylinder axis or plane normal: 0 x, 1 y, 2 z
  int material = 0;   ///< index into Scene::materials
};

/// Something the truth reports on: a bottle, a glass, a handle, clutter.
/// Its parts' bounds are in the object's own frame; the object is turned
/// as a whole by `rotation` about `pivot` (a handle at a yaw, a book
/// leaning): scene point = rotation * (part point - pivot) + pivot.
struct SceneObject {
  std::string name;    ///< unique in the scene, used in mask file names
  std::string cls;     ///< "bottle", "glass", "handle", "book", "clutter", ...
  std::string colour;  ///< the colour word a person would use ("green")
  std::vector<ScenePrimitive> parts;
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d pivot{0, 0, 0};
  bool rotated() const { return rotation != cv::Matx33d::eye(); }
  /// An object-frame point in the scene frame.
  cv::Vec3d toScene(const cv::Vec3d& p) const { return rotated() ? rotation * (p - pivot) + pivot : p; }
};

/// Where the camera looks from: "straight" (the default, at the scene
/// frame's origin looking along z) or a named view of the scene file, the
/// camera tilted down by `tiltDegrees` about its x axis and moved so that
/// the point `about` stays where the straight camera sees it (the rack
/// behind the user's head looks down on the fridge by 20-40 degrees).
struct SceneView {
  std::string name = "straight";
  double tiltDegrees = 0;
  cv::Vec3d about{0, 0, 1};
};

/// The container whose image box a ROI stage should find (fridge interior,
/// wheelchair tray, book shelf): an axis-aligned box.
struct SceneContainer {
  std::string name;
  cv::Vec3d lo, hi;
};

/// The textured model image (for SIFT container recognition), a rectangle
/// facing the camera (normal -z) centred at `centre`.
struct SceneModelImage {
  cv::Vec3d centre;
  cv::Size2d size;           ///< metres (width along x, height along y)
  cv::Size pixels{480, 360};  ///< resolution of the generated image
  std::uint64_t seed = 1;     ///< the texture is a function of this
};

/// A point lamp; it gives its nominal intensity at about `reach` metres.
struct SceneLamp {
  cv::Vec3d position;
  double reach = 0.5;
};

struct Scene {
  std::string name;
  std::string description;
  std::string source;  ///< file it came from, for messages
  std::uint64_t seed = 1;     ///< sensor noise
  double noiseSigma = 2.0;    ///< sensor noise, 8-bit levels
  SceneLamp lamp;
  std::vector<SceneMaterial> materials;
  std::vector<ScenePrimitive> surfaces;  ///< walls, shelves: not in the truth
  std::vector<SceneObject> objects;      ///< in the truth, at most 64
  SceneContainer container;
  std::optional<SceneModelImage> modelImage;
  std::vector<SceneView> views;  ///< the file's named views, besides "straight"
  SceneView view;                ///< the one rendered
};

/// The left camera's pose in the scene frame for `view` (scene <- camera).
CameraMount cameraInScene(const SceneView& view);

/// The robot base of every scene (REP 103: x forward, y left, z up, at the
/// scene frame's origin, the straight camera's centre): scene's z is its
/// x, scene's -x its y, scene's -y its z. (base <- scene)
CameraMount sceneToBase();

/// The camera mount of `scene` as rendered (base <- left camera of its view).
CameraMount cameraMountOf(const Scene& scene);

/// `scene` seen from its view `name` ("straight" or one of scene.views);
/// InvalidInput listing the views for another.
Scene withView(Scene scene, const std::string& name);

/// Parses a scene from JSON text; `source` names it in messages.
/// InvalidInput "scene file 'F': ..." naming the key (as a path like
/// objects[2].parts[0].radius) for a missing key, a wrong type, an unknown
/// primitive type or material, a non-positive size, a duplicate name.
Scene parseScene(const std::string& jsonText, const std::string& source);

/// Reads and parses a scene file (InvalidInput if it cannot be read).
Scene loadScene(const std::string& path);

/// The scenes compiled in: "fridge", "tray", "library", "microwave".
std::vector<std::string> builtinSceneNames();

/// The view every built-in scene has besides "straight": "rack", the
/// camera on FRIEND II's rack looking down.
inline constexpr const char* kRackView = "rack";

/// A built-in scene by name, read from fv::sceneDir() (base/data_paths.hpp:
/// share/friend-vision/scenes beside the program, or $FRIEND_VISION_SCENES);
/// "NAME@VIEW" is the scene seen from its view VIEW ("fridge@rack").
/// InvalidInput listing the names (or the views) if unknown.
Scene loadBuiltinScene(const std::string& name);

}  // namespace fv
