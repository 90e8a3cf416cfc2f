#pragma once
// Synthetic FRIEND scenes: what a scene file describes (primitives, the
// objects made of them, the container, the model image, the lamp) and the
// loader that checks it. The JSON format is in camera/README.md, section
// "Synthetic scenes"; the built-in scenes live in camera/simulator/scenes/.
//
// Coordinates are those of the left camera (OpenCV): metres, x right,
// y DOWN, z forward along the optical axis. So "above the shelf" is a
// smaller y, and the truth needs no transform.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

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
struct SceneObject {
  std::string name;    ///< unique in the scene, used in mask file names
  std::string cls;     ///< "bottle", "glass", "handle", "book", "clutter", ...
  std::string colour;  ///< the colour word a person would use ("green")
  std::vector<ScenePrimitive> parts;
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
};

/// Parses a scene from JSON text; `source` names it in messages.
/// InvalidInput "scene file 'F': ..." naming the key (as a path like
/// objects[2].parts[0].radius) for a missing key, a wrong type, an unknown
/// primitive type or material, a non-positive size, a duplicate name.
Scene parseScene(const std::string& jsonText, const std::string& source);

/// Reads and parses a scene file (InvalidInput if it cannot be read).
Scene loadScene(const std::string& path);

/// The scenes compiled in: "fridge", "tray", "library".
std::vector<std::string> builtinSceneNames();

/// A built-in scene by name, read from fv::sceneDir() (base/data_paths.hpp:
/// share/friend-vision/scenes beside the program, or $FRIEND_VISION_SCENES);
/// InvalidInput listing the names if unknown.
Scene loadBuiltinScene(const std::string& name);

}  // namespace fv
