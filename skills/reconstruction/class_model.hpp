#pragma once
// What an object class is, as data (skills/classes/*.yml, one file a
// class): the shape its objects are reconstructed as, the feature points
// that shape is fitted from, the sizes that make a fit plausible for the
// class, and where the gripper takes it. The World Model holds them
// (worldmodel/world_model.hpp, classModel); the format is in
// skills/classes/README.md.
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

namespace fv {

/// The shapes an object is reconstructed as, in the shape's own frame:
///   StandingCylinder: origin at the bottom centre, z up the axis (the
///     robot's vertical), x and y across; a bottle, a glass.
///   LyingBar: a cylinder lying down, origin at its centre, x along it; a
///     handle.
///   Box: origin at its centre, x width, y depth, z height; a book, a tray.
enum class ShapeKind { StandingCylinder, LyingBar, Box };

/// "standing_cylinder", "lying_bar", "box": as the files write it.
std::string toString(ShapeKind kind);

/// The dimensions each shape has, in metres, in this order:
///   StandingCylinder: radius, height; LyingBar: radius, length;
///   Box: width, depth, height.
const std::vector<std::string>& dimensionsOf(ShapeKind kind);

/// A range a dimension must lie in, metres; 0 < min <= max.
struct SizeRange {
  double min = 0, max = 0;
  bool holds(double value) const { return value >= min && value <= max; }
};

/// A point of the shape that the stereo pair is asked to find, in the
/// shape's frame with each coordinate in units of its dimension: for a
/// standing cylinder (x, y in radii, z in heights from the bottom), for a
/// bar (x in lengths from the centre, y and z in radii), for a box (halves
/// of width, depth, height from the centre). "top centre" of a bottle is
/// (0, 0, 1); a book's front top-left corner is (-1, -1, 1).
struct FeaturePoint {
  std::string name;
  cv::Point3d at;
};

/// Where the gripper takes the object, in the shape's frame: a position
/// in the feature points' units, and the approach as roll, pitch, yaw in
/// degrees (the gripper's z along its approach).
struct GraspFrame {
  cv::Point3d position;
  cv::Vec3d rpyDegrees;
};

struct ClassModel {
  std::string name;  ///< the class, as the Sequencer's scenarios name it ("bottle")
  ShapeKind shape = ShapeKind::StandingCylinder;
  std::map<std::string, SizeRange> sizes;  ///< one per dimensionsOf(shape)
  std::vector<FeaturePoint> featurePoints;  ///< at least two, names unique
  GraspFrame grasp;
};

/// Reads one class model. InvalidInput naming the file and the key for a
/// file that cannot be read, a key missing or malformed, an unknown shape,
/// a dimension missing or not of the shape, a range with min <= 0, min >
/// max or past 10 m, fewer than two feature points, a duplicate name, a
/// coordinate past 2 units, an angle past 360 degrees.
ClassModel loadClassModel(const std::string& file);

/// InvalidInput naming `what` unless `model` is one loadClassModel could
/// have read: a name, each of its shape's dimensions (and no other) in a
/// range 0 < min <= max <= 10 m, at least two feature points with unique
/// names and finite coordinates within 2 units, angles within 360 degrees.
/// For a model that arrives from elsewhere (over the wire).
void validateClassModel(const ClassModel& model, const std::string& what);

/// Every class model of `folder` (*.yml), sorted by file name; InvalidInput
/// when the folder has none or two models share a name.
std::vector<ClassModel> loadClassModels(const std::string& folder);

/// The model of `name` in `models`; InvalidInput listing the classes there are.
const ClassModel& findClassModel(const std::vector<ClassModel>& models, const std::string& name);

}  // namespace fv
