// The scene's shapes drawn on the camera image (skills/scene/scene_projection.hpp):
// each built-in scene's objects, made primitives from the renderer's truth,
// project onto the box the renderer itself drew them in (a projector this
// code did not write), straight and from the rack.
#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "expect_throw_with.hpp"
#include "skills/scene/scene_projection.hpp"

namespace fv {
namespace {

using planning::Polyline;
using planning::Primitive;

cv::Vec3d column(const cv::Matx33d& m, int k) { return {m(0, k), m(1, k), m(2, k)}; }

/// The truth's bounds as the primitive the exports write: a cylinder along
/// the object's y (standing) or x (a bar), else the box itself.
Primitive primitiveOfTruth(const ObjectTruth& o, bool cylinder) {
  Primitive p{Primitive::Box, cv::Vec3d(o.baseCentre), o.baseRotation, o.size};
  if (!cylinder) return p;
  const bool bar = o.size[0] > o.size[1];
  const int along = bar ? 0 : 1, across = bar ? 1 : 0;
  const cv::Vec3d z = column(o.baseRotation, along), x = column(o.baseRotation, across), y = z.cross(x);
  p.kind = Primitive::Cylinder;
  p.rotation = cv::Matx33d(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
  p.size = {o.size[across] / 2, o.size[along], 0};
  return p;
}

cv::Rect2d boundsOf(const std::vector<Polyline>& outline) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Polyline& line : outline)
    for (const cv::Point2d& p : line) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  return {x0, y0, x1 - x0, y1 - y0};
}

struct Case {
  std::string scene, object;
  bool cylinder;
};

class SceneProjection : public testing::TestWithParam<Case> {};

TEST_P(SceneProjection, DrawsEachShapeWhereTheRendererDrewIt) {
  const Case& c = GetParam();
  for (const std::string& view : {c.scene, c.scene + "@" + std::string(kRackView)}) {
    SCOPED_TRACE(view + ": " + c.object);
    const SceneTruth truth = renderScene(loadBuiltinScene(view), lightingByName("bright")).truth;
    const ObjectTruth& o = truth.object(c.object);
    const RectifiedGeometry g{truth.focalPx, truth.principal.x, truth.principal.y, truth.baseline};
    const std::vector<Polyline> outline = planning::outlineInImage(primitiveOfTruth(o, c.cylinder), truth.mount, g);
    ASSERT_EQ(outline.size(), c.cylinder ? 4u : 12u);  // two circles and two sides, or twelve edges
    const cv::Rect2d drawn = boundsOf(outline);
    const cv::Rect& rendered = o.projectedBoxLeft;
    // The renderer's box is of whole pixels its rays hit: within one pixel.
    EXPECT_NEAR(drawn.x, rendered.x, 1.5);
    EXPECT_NEAR(drawn.y, rendered.y, 1.5);
    EXPECT_NEAR(drawn.x + drawn.width, rendered.x + rendered.width, 1.5);
    EXPECT_NEAR(drawn.y + drawn.height, rendered.y + rendered.height, 1.5);
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, SceneProjection,
                         testing::Values(Case{"fridge", "glass", true}, Case{"fridge", "handle", true},
                                         Case{"fridge", "carton", false}, Case{"tray", "handle", true},
                                         Case{"tray", "juice", false}),
                         [](const auto& info) { return info.param.scene + "_" + info.param.object; });

TEST(SceneProjection, LeavesOutWhatIsBehindTheCamera) {
  const RectifiedGeometry g{500, 320, 240, 0.12};
  const CameraMount camera;  // identity: the camera's frame is the base's
  // A box from 1 m behind the camera to 1 m in front: the edges along z are
  // cut at the near plane, the four behind it are gone.
  const Primitive box{Primitive::Box, {0, 0, 0}, cv::Matx33d::eye(), {0.2, 0.2, 2.0}};
  const std::vector<Polyline> outline = planning::outlineInImage(box, camera, g);
  EXPECT_EQ(outline.size(), 8u);
  for (const Polyline& line : outline)
    for (const cv::Point2d& p : line) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

TEST(SceneProjection, RefusesAnUnknownGeometryAndAMountThatIsNotRigid) {
  const Primitive box{Primitive::Box, {0, 0, 1}, cv::Matx33d::eye(), {0.1, 0.1, 0.1}};
  EXPECT_THROW(planning::outlineInImage(box, CameraMount{}, RectifiedGeometry{}), InvalidInput);
  CameraMount scaled;
  scaled.rotation = cv::Matx33d::eye() * 2;
  EXPECT_THROW_WITH(planning::outlineInImage(box, scaled, {500, 320, 240, 0.12}), InvalidInput,
                    "the camera mount: the rotation is not orthonormal (R^T R differs from I by 3.000000): a mount "
                    "is rigid, without scale or shear");
}

}  // namespace
}  // namespace fv
