// Reconstruction against the renderer's truth, in the robot base's frame:
// every object of a class the scenarios ask for, in every built-in scene,
// straight and from the rack, under every lighting, through the pipeline's
// own segmentation; the truth lies within the reported 2 sigma for at least
// 90 % of all parameters; bad input is refused with its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "expect_throw_with.hpp"
#include "shape_comparison.hpp"
#include "client/cli/shape_truth.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/reconstruction/reconstruction.hpp"

// The statement throws `type` and its message holds `part`.
#define EXPECT_THROW_CONTAINING(statement, type, part)                                     \
  do {                                                                                     \
    const std::string message = fv::test::messageOf<type>([&] { statement; });             \
    EXPECT_NE(message.find(part), std::string::npos) << "message: '" << message << "'";    \
  } while (false)

namespace fv {
namespace {

RectifiedGeometry geometryOf(const SceneTruth& t) { return {t.focalPx, t.principal.x, t.principal.y, t.baseline}; }

const std::vector<ClassModel>& models() {
  static const std::vector<ClassModel> all = loadClassModels(classDir());
  return all;
}

bool reconstructed(const std::string& cls) {
  return cls == "bottle" || cls == "glass" || cls == "handle" || cls == "book";
}

std::vector<std::string> scenesAndViews() {
  std::vector<std::string> out;
  for (const std::string& scene : builtinSceneNames()) out.push_back(scene), out.push_back(scene + "@" + kRackView);
  return out;
}

using test::Comparison;

/// Every scene and view under every lighting through segmentation,
/// features and reconstruction, each object classed as the truth it shows
/// (the Sequencer's classify is tested on its own). Renders 40 pairs: done
/// once for the tests below.
struct PipelineRun {
  std::vector<Comparison> compared;
  std::vector<std::string> failures;
  int expected = 0;  ///< objects of a reconstructed class the segmentation found
};

const PipelineRun& pipelineRun() {
  static const PipelineRun run = [] {
    PipelineRun out;
    for (const std::string& scene : scenesAndViews()) {
      for (const std::string& lighting : lightingNames()) {
        const RenderedScene r = renderScene(loadBuiltinScene(scene), lightingByName(lighting));
        const cv::Rect roi = r.truth.containerBoxLeft, band = rightBandFor(roi);
        SegmentationOptions options;
        options.width = 20;
        const CycleResult cycle = runCycle(r.left, r.right, roi, geometryOf(r.truth), options);
        std::vector<std::string> classes;
        std::vector<const ObjectTruth*> truths;
        for (const SegmentedObject& o : cycle.segmentation.objects) {
          const ObjectTruth* t = truthOf(o, roi, r.truth);
          truths.push_back(t);
          classes.push_back(t && reconstructed(t->cls) ? t->cls : "");
          out.expected += !classes.back().empty();
        }
        for (const ObjectShape& s : reconstructStep(cycle.segmentation, cycle.features, classes, models(), r.left(roi),
                                                    r.right(band), band, geometryOf(r.truth), r.truth.mount)) {
          const ObjectTruth& t = *truths[s.object];
          const std::string what = scene + " " + lighting + " " + t.name;
          if (!s.shape) {
            out.failures.push_back(what + ": " + s.failure);
            continue;
          }
          const ClassModel& model = findClassModel(models(), t.cls);
          out.compared.push_back({what, model.shape, *s.shape, truthShapeOf(model, t, r.truth.mount)});
        }
      }
    }
    return out;
  }();
  return run;
}

TEST(Reconstruction, StandingCylindersLieWithinTheirTolerancesInEverySceneViewAndLighting) {
  int cylinders = 0;
  for (const Comparison& c : pipelineRun().compared) {
    if (c.shape != ShapeKind::StandingCylinder) continue;
    ++cylinders;
    SCOPED_TRACE(c.what);
    EXPECT_LT(c.positionError(), 0.005);  // the bottom centre
    EXPECT_LT(std::abs(c.estimate.dimensions[0] - c.truth.dimensions[0]), 0.003);
    EXPECT_LT(std::abs(c.estimate.dimensions[1] / c.truth.dimensions[1] - 1), 0.02);
    EXPECT_LT(c.axisError(), 2.0);
    EXPECT_TRUE(c.estimate.plausible()) << c.estimate.outOfRange;
  }
  // fridge: bottle and glass, tray: glass; each straight and from the rack,
  // under five lightings.
  EXPECT_EQ(cylinders, 30);
}

TEST(Reconstruction, LyingBarsEndsLieWithinEightMillimetresAndTheirAxisWithinTwoDegrees) {
  // The issue's figures, from the rack too: a bar lies level, so its rows
  // tie its ends' depths (8.2 mm and 3.7 degrees from the rack before).
  int bars = 0;
  for (const Comparison& c : pipelineRun().compared) {
    if (c.shape != ShapeKind::LyingBar) continue;
    ++bars;
    SCOPED_TRACE(c.what);
    EXPECT_LT(c.worstPointError(), 0.008);
    EXPECT_LT(c.axisError(), 2.0);
    EXPECT_LT(std::abs(c.estimate.dimensions[0] - c.truth.dimensions[0]), 0.002);
  }
  EXPECT_GE(bars, 28);  // the fridge's, the tray's and the microwave's handle, both views, five lightings (one may not segment)
}

TEST(Reconstruction, BoxesHaveTheirHeightWithinSevenPercentAndTheUprightBooksCornersWithinEightMillimetres) {
  // The issue's 8 mm on every corner of the red and the blue book,
  // straight and from the rack. The leaning green book is short of it: the
  // side face its left camera sees from the rack is now told by the wider
  // silhouette (38 mm before), but straight its edges' sub-pixel biases,
  // a shading step in one image against a silhouette in the other, still
  // move its face's disparity by half a pixel (docs/results.md).
  int boxes = 0;
  for (const Comparison& c : pipelineRun().compared) {
    if (c.shape != ShapeKind::Box) continue;
    ++boxes;
    SCOPED_TRACE(c.what);
    EXPECT_LT(std::abs(c.estimate.dimensions[2] / c.truth.dimensions[2] - 1), 0.07);  // the green from the rack 6.4 %
    if (c.what.find("book-green") == std::string::npos) {
      EXPECT_LT(c.worstPointError(), 0.008);
      // A side face seen through the gap beside the blue book no longer
      // widens it (49.6 mm for 40 before the inner edges).
      EXPECT_NEAR(c.estimate.dimensions[0], c.truth.dimensions[0], 0.003);
    } else {
      const bool rack = c.what.find("@rack") != std::string::npos;
      EXPECT_LT(c.worstPointError(), rack ? 0.0105 : 0.017);  // issue 21 stays open on it
    }
  }
  EXPECT_GE(boxes, 28);  // three books, both views, five lightings (the red one from the rack may not segment)
}

TEST(Reconstruction, TheTruthLiesWithinTwoSigmaForAtLeastNinetyPercentOfAllParameters) {
  int within = 0, all = 0;
  for (const Comparison& c : pipelineRun().compared)
    for (double z : c.zScores()) within += z <= 2, ++all;
  ASSERT_GT(all, 400);
  EXPECT_GE(double(within) / all, 0.90) << within << " of " << all;
}

TEST(Reconstruction, EveryFoundObjectIsReconstructedOrRefusedWithItsReason) {
  const PipelineRun& run = pipelineRun();
  EXPECT_EQ(int(run.compared.size() + run.failures.size()), run.expected);
  for (const std::string& f : run.failures) EXPECT_NE(f.find(": "), std::string::npos) << f;
  EXPECT_LE(run.failures.size(), 1u);
}

// --- bad input ---------------------------------------------------------

struct Fixture {
  RenderedScene rendered = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral"));
  const ObjectTruth& glass = rendered.truth.object("glass");
  ObjectView view() const { return {glass.maskLeft, glass.maskRight, glass.bboxLeft, glass.disparity, {}, {}, {}}; }
  ShapeEstimate run(const ObjectView& v, const CameraMount& mount) const {
    return reconstruct(findClassModel(models(), "glass"), v, geometryOf(rendered.truth), mount);
  }
  ShapeEstimate run(const ObjectView& v) const { return run(v, rendered.truth.mount); }
};

TEST(Reconstruction, TheTrueMasksOfTheFridgesGlassGiveItsShape) {
  const Fixture f;
  const ShapeEstimate e = f.run(f.view());
  const TruthShape t = truthShapeOf(findClassModel(models(), "glass"), f.glass, f.rendered.truth.mount);
  EXPECT_LT(cv::norm(e.position - t.position), 0.003);
  EXPECT_EQ(e.featurePoints.size(), 4u);
  EXPECT_TRUE(e.plausible());
  // The camera frame is there too: back through the mount's inverse.
  const ShapeEstimate inCamera = transformed(e, inverse(f.rendered.truth.mount));
  EXPECT_NEAR(inCamera.position[2], f.glass.centre.z, 0.05);
}

TEST(Reconstruction, MasksTooSmallAreARunTimeFailureNamingTheRows) {
  const Fixture f;
  ObjectView v = f.view();
  v.leftMask = cv::Mat::zeros(v.leftMask.size(), CV_8UC1);
  v.rightMask = v.leftMask.clone();
  cv::rectangle(v.leftMask, cv::Rect(500, 400, 6, 4), 255, cv::FILLED);
  cv::rectangle(v.rightMask, cv::Rect(400, 400, 6, 4), 255, cv::FILLED);
  v.box = cv::Rect(500, 400, 6, 4);
  v.disparity = 100;
  EXPECT_THROW_CONTAINING(f.run(v), RuntimeFailure, "rows");
}

TEST(Reconstruction, MasksThatDoNotMatchAlongTheRowsHaveNoDisparity) {
  const Fixture f;
  ObjectView v = f.view();
  v.rightMask = cv::Mat::zeros(v.rightMask.size(), CV_8UC1);
  EXPECT_THROW_CONTAINING(f.run(v), RuntimeFailure, "no disparity");
}

TEST(Reconstruction, ASilhouetteThatDoesNotStandIsNotAStandingCylinder) {
  const Fixture f;
  // The glass's masks seen by a camera turned 30 degrees about its axis:
  // the vertical it expects leans 30 degrees from the silhouette's.
  CameraMount turned = f.rendered.truth.mount;
  cv::Matx33d roll;
  cv::Rodrigues(cv::Vec3d(0, 0, 30 * CV_PI / 180), roll);
  turned.rotation = turned.rotation * roll;
  EXPECT_THROW_CONTAINING(f.run(f.view(), turned), RuntimeFailure, "does not stand");
}

TEST(Reconstruction, ANonRigidMountAHugeOrNotANumberDisparityAndMasksOfTwoSizesAreRefused) {
  const Fixture f;
  CameraMount scaled = f.rendered.truth.mount;
  scaled.rotation = scaled.rotation * 1.1;
  EXPECT_THROW_CONTAINING(f.run(f.view(), scaled), InvalidInput, "not orthonormal");
  ObjectView v = f.view();
  v.disparity = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_CONTAINING(f.run(v), InvalidInput, "disparity");
  v = f.view();
  v.disparity = 1e300;
  EXPECT_THROW_CONTAINING(f.run(v), InvalidInput, "disparity");
  v = f.view();
  v.rightMask = cv::Mat::zeros(10, 10, CV_8UC1);
  EXPECT_THROW_CONTAINING(f.run(v), InvalidInput, "one size");
  v = f.view();
  v.box = cv::Rect(2000, 0, 10, 10);
  EXPECT_THROW_CONTAINING(f.run(v), InvalidInput, "leaves");
}

TEST(Reconstruction, AnUnknownClassOrClassesThatDoNotMatchTheObjectsAreRefused) {
  const Fixture f;
  const cv::Rect roi = f.rendered.truth.containerBoxLeft, band = rightBandFor(roi);
  const CycleResult cycle = runCycle(f.rendered.left, f.rendered.right, roi, geometryOf(f.rendered.truth));
  std::vector<std::string> classes(cycle.features.size());
  classes[0] = "teapot";
  EXPECT_THROW_CONTAINING(reconstructStep(cycle.segmentation, cycle.features, classes, models(), f.rendered.left(roi),
                                    f.rendered.right(band), band, geometryOf(f.rendered.truth), f.rendered.truth.mount),
                    InvalidInput, "teapot");
  EXPECT_THROW_CONTAINING(reconstructStep(cycle.segmentation, cycle.features, {}, models(), f.rendered.left(roi),
                                    f.rendered.right(band), band, geometryOf(f.rendered.truth), f.rendered.truth.mount),
                    InvalidInput, "one class");
}

}  // namespace
}  // namespace fv
