// DefineROI on the rendered FRIEND scenes, against their exact ground truth:
// the fridge (and book shelf) found from the model image on the back wall
// under every lighting, its ROI holding every object inside and little
// else; a click on each target object giving a ROI of that object alone.
// Prints the figures docs/roi.md reports.
#include <cstdio>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "skills/roi/container.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/roi.hpp"

namespace fv {
namespace {

/// Rendering takes ~0.5 s: each scene and lighting once per test binary.
const RenderedScene& rendered(const std::string& scene, const std::string& lighting) {
  static std::map<std::string, RenderedScene> cache;
  const std::string key = scene + "/" + lighting;
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, renderScene(loadBuiltinScene(scene), lightingByName(lighting))).first;
  return it->second;
}

/// What the ROI needs of the rig's calibration (skills/ does not know camera/).
Intrinsics intrinsicsOf(const StereoCalibration& c) {
  Intrinsics in;
  in.K = cv::Matx33d(c.K1);
  in.distortion.assign(c.D1.begin<double>(), c.D1.end<double>());
  return in;
}

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

double worstCornerError(const ContainerRoi& roi, const SceneTruth& truth) {
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(roi.corners[i] - truth.modelCornersLeft[i]));
  return worst;
}

struct ContainerCase {
  std::string scene, container;
  double minIou, maxCornerError;
};

class ContainerOnSyntheticScene : public testing::TestWithParam<ContainerCase> {};

TEST_P(ContainerOnSyntheticScene, EnclosesEveryObjectInsideAndLittleElseUnderEveryLighting) {
  const ContainerCase& c = GetParam();
  // The model image is the scene's own, in memory: the catalogue entry
  // gives its metric size and the container's box (skills/containers/).
  const ContainerModel model(findSpec(loadCatalogue(catalogueDir()), c.container),
                             rendered(c.scene, "neutral").modelImage);
  for (const std::string& lighting : lightingNames()) {
    SCOPED_TRACE(c.scene + " under " + lighting);
    const RenderedScene& r = rendered(c.scene, lighting);
    const SceneTruth& truth = r.truth;
    ASSERT_TRUE(truth.hasModelImage);
    ASSERT_EQ(truth.containerName, c.container);
    const ContainerRoi roi = findContainer(model, r.left, intrinsicsOf(*r.calibration));
    const double overlap = iou(roi.rect, truth.containerBoxLeft);
    const double corners = worstCornerError(roi, truth);
    int enclosed = 0, inside = 0;
    for (const ObjectTruth& object : truth.objects) {
      // An object whose visible part is outside the container's image box
      // is not in the container; none is in the built-in scenes.
      if ((object.bboxLeft & truth.containerBoxLeft) != object.bboxLeft) continue;
      ++inside;
      const bool held = (object.bboxLeft & roi.rect) == object.bboxLeft;
      enclosed += held;
      EXPECT_TRUE(held) << object.name << " " << object.bboxLeft << " outside the ROI " << roi.rect;
    }
    EXPECT_GT(inside, 0) << "no object inside the container: nothing was checked";
    EXPECT_GE(overlap, c.minIou) << roi.rect << " vs truth " << truth.containerBoxLeft;
    EXPECT_LE(corners, c.maxCornerError);
    std::printf("[figures] %s %-8s ROI %4d,%4d %4dx%4d truth %4d,%4d %4dx%4d IoU %.3f corners %.2f px "
                "inliers %d/%d objects %d/%d enclosed\n",
                c.scene.c_str(), lighting.c_str(), roi.rect.x, roi.rect.y, roi.rect.width, roi.rect.height,
                truth.containerBoxLeft.x, truth.containerBoxLeft.y, truth.containerBoxLeft.width,
                truth.containerBoxLeft.height, overlap, corners, roi.inliers, roi.candidates, enclosed, inside);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ContainerOnSyntheticScene,
                         testing::Values(ContainerCase{"fridge", "fridge", 0.95, 1.5},
                                         ContainerCase{"library", "book-shelf", 0.95, 1.5},
                                         ContainerCase{"microwave", "microwave", 0.95, 1.5}),
                         [](const auto& info) { return info.param.scene; });

bool isTarget(const ObjectTruth& o) {
  return o.cls == "bottle" || o.cls == "glass" || o.cls == "handle" || o.cls == "book";
}

cv::Point centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return {cvRound(m.m10 / m.m00), cvRound(m.m01 / m.m00)};
}

class ClickOnSyntheticScene : public testing::TestWithParam<std::string> {};

TEST_P(ClickOnSyntheticScene, EachTargetObjectGetsARoiOfItsOwn) {
  const RenderedScene& r = rendered(GetParam(), "neutral");
  int targets = 0;
  for (const ObjectTruth& object : r.truth.objects) {
    if (!isTarget(object)) continue;
    ++targets;
    SCOPED_TRACE(GetParam() + " " + object.name);
    const cv::Point click = centroid(object.maskLeft);
    const PixelRoi roi = roiFromPixel(r.left, click);
    const cv::Rect held = object.bboxLeft & roi.roi;
    // The bottle's label splits its green: the part below the label is
    // found by the look above and below once the clicked part is enclosed.
    EXPECT_EQ(held, object.bboxLeft) << roi.roi << " vs truth " << object.bboxLeft;
    int others = 0;
    for (const ObjectTruth& other : r.truth.objects)
      if (&other != &object && isTarget(other) && roi.roi.contains(centroid(other.maskLeft))) {
        ++others;
        ADD_FAILURE() << "holds " << other.name << "'s centroid";
      }
    std::printf("[figures] click %-7s %-12s at (%4d,%4d) on-mask %d rows %3d/%3d ROI %4d,%4d %3dx%3d truth %4d,%4d %3dx%3d "
                "%s after %d segmentation(s), %d other target(s) inside\n",
                GetParam().c_str(), object.name.c_str(), click.x, click.y,
                object.maskLeft.at<uchar>(click) != 0, held.height, object.bboxLeft.height, roi.roi.x, roi.roi.y, roi.roi.width, roi.roi.height,
                object.bboxLeft.x, object.bboxLeft.y, object.bboxLeft.width, object.bboxLeft.height,
                toString(roi.stop), roi.iterations, others);
  }
  EXPECT_GT(targets, 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ClickOnSyntheticScene, testing::Values("fridge", "tray", "library", "microwave"));

}  // namespace
}  // namespace fv
