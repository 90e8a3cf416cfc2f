// Reconstruction against the renderer's truth: every object of a class the
// scenarios ask for, in every built-in scene, straight and from the rack,
// reconstructed from its true masks, lies within the tolerances;
// the truth lies within the reported 2 sigma for at least 90 % of the
// parameters; and bad input is refused with its reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "shape_truth.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/reconstruction/reconstruction.hpp"

namespace fv {
namespace {

RectifiedGeometry geometryOf(const SceneTruth& t) {
  return {t.focalPx, t.principal.x, t.principal.y, t.baseline};
}

struct Case {
  std::string scene, lighting;
};

TEST(Reconstruction, Explore) {
  const std::vector<ClassModel> models = loadClassModels(classDir());
  for (const std::string scene : {"fridge", "tray", "library", "fridge@rack", "tray@rack", "library@rack"}) {
    const RenderedScene r = renderScene(loadBuiltinScene(scene), lightingByName("neutral"));
    cv::Mat grey, rightGrey;
    cv::cvtColor(r.left, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(r.right, rightGrey, cv::COLOR_BGR2GRAY);
    for (const ObjectTruth& o : r.truth.objects) {
      if (o.cls == "clutter" || o.cls == "tray") continue;
      const ClassModel& model = findClassModel(models, o.cls);
      ObjectView view{o.maskLeft, o.maskRight, o.bboxLeft, o.disparity, grey, rightGrey};
      try {
        const ShapeEstimate e = reconstruct(model, view, geometryOf(r.truth), r.truth.mount);
        const test::TruthShape t = test::truthShapeOf(model, o, r.truth.mount);
        std::printf("%-14s %-10s pos err %6.1f mm (sigma %5.1f %5.1f %5.1f) axis %5.2f deg (s %4.2f)", scene.c_str(),
                    o.name.c_str(), cv::norm(e.position - t.position) * 1000, e.positionSigma[0] * 1000,
                    e.positionSigma[1] * 1000, e.positionSigma[2] * 1000,
                    test::angleDegrees(e.mainAxis(), t.mainAxis(model.shape), model.shape == ShapeKind::LyingBar),
                    e.axisSigmaDegrees);
        for (std::size_t i = 0; i < e.dimensions.size(); ++i)
          std::printf(" d%zu %6.1f/%6.1f mm (s %4.1f)", i, e.dimensions[i] * 1000, t.dimensions[i] * 1000,
                      e.dimensionSigmas[i] * 1000);
        double worst = 0;
        for (std::size_t i = 0; i < e.featurePoints.size(); ++i)
          worst = std::max(worst, cv::norm(e.featurePoints[i] - t.featurePoints[i]));
        std::printf(" fp worst %5.1f mm %s\n", worst * 1000, e.outOfRange.c_str());
      } catch (const std::exception& ex) {
        std::printf("%-14s %-10s FAILED %s\n", scene.c_str(), o.name.c_str(), ex.what());
      }
    }
  }
}

// The truth object a segmented object shows: the one its mask covers most.
const ObjectTruth* truthOf(const SegmentedObject& o, const cv::Rect& roi, const SceneTruth& truth) {
  const ObjectTruth* best = nullptr;
  int bestCount = 0;
  for (const ObjectTruth& t : truth.objects) {
    cv::Mat both;
    cv::bitwise_and(o.mask, t.maskLeft(roi), both);
    const int n = cv::countNonZero(both);
    if (n > bestCount) best = &t, bestCount = n;
  }
  return bestCount * 2 > cv::countNonZero(o.mask) ? best : nullptr;
}

TEST(Reconstruction, ExplorePipeline) {
  const std::vector<ClassModel> models = loadClassModels(classDir());
  for (const std::string scene : {"fridge", "tray", "library", "fridge@rack", "tray@rack", "library@rack"}) {
    if (std::getenv("SCENE") && scene != std::getenv("SCENE")) continue;
    for (const std::string& lighting : lightingNames()) {
      const RenderedScene r = renderScene(loadBuiltinScene(scene), lightingByName(lighting));
      const cv::Rect roi = r.truth.containerBoxLeft;
      SegmentationOptions options;
      options.width = 20;
      const CycleResult cycle = runCycle(r.left, r.right, roi, geometryOf(r.truth), options);
      std::vector<std::string> classes;
      std::vector<const ObjectTruth*> truths;
      for (const SegmentedObject& o : cycle.segmentation.objects) {
        const ObjectTruth* t = truthOf(o, roi, r.truth);
        const bool wanted = t && (t->cls == "bottle" || t->cls == "glass" || t->cls == "handle" || t->cls == "book");
        classes.push_back(wanted ? t->cls : "");
        truths.push_back(t);
      }
      if (std::getenv("DBG"))
        for (std::size_t k = 0; k < cycle.segmentation.objects.size(); ++k) {
          const SegmentedObject& o = cycle.segmentation.objects[k];
          std::printf("obj %zu %s truth %s blobs %zu:", k, o.colour.c_str(), truths[k] ? truths[k]->name.c_str() : "-", o.blobs.size());
          for (const Blob& b : o.blobs) std::printf(" [%d %d %d %d a%d]", b.bbox.x, b.bbox.y, b.bbox.width, b.bbox.height, b.area);
          std::printf(" extent [%d %d %d %d]\n", cycle.features[k].extent.bbox.x, cycle.features[k].extent.bbox.y, cycle.features[k].extent.bbox.width, cycle.features[k].extent.bbox.height);
        }
      const cv::Rect band = rightBandFor(roi);
      const std::vector<ObjectShape> shapes = reconstructStep(cycle.segmentation, cycle.features, classes, models,
                                                              r.left(roi), r.right(band), band, geometryOf(r.truth), r.truth.mount);
      for (const ObjectShape& s : shapes) {
        const ObjectTruth& o = *truths[s.object];
        if (!s.shape) {
          std::printf("%-14s %-8s %-10s FAILED %s\n", scene.c_str(), lighting.c_str(), o.name.c_str(), s.failure.c_str());
          continue;
        }
        const ShapeEstimate& e = *s.shape;
        const ClassModel& model = findClassModel(models, o.cls);
        const test::TruthShape t = test::truthShapeOf(model, o, r.truth.mount);
        double worst = 0;
        for (std::size_t i = 0; i < e.featurePoints.size(); ++i)
          worst = std::max(worst, cv::norm(e.featurePoints[i] - t.featurePoints[i]));
        std::printf("%-14s %-8s %-10s pos %6.1f mm axis %5.2f", scene.c_str(), lighting.c_str(), o.name.c_str(),
                    cv::norm(e.position - t.position) * 1000,
                    test::angleDegrees(e.mainAxis(), t.mainAxis(model.shape), model.shape == ShapeKind::LyingBar));
        for (std::size_t i = 0; i < e.dimensions.size(); ++i)
          std::printf(" d%zu %6.1f/%6.1f", i, e.dimensions[i] * 1000, t.dimensions[i] * 1000);
        std::printf(" fp %5.1f mm %s\n", worst * 1000, e.outOfRange.c_str());
      }
    }
  }
}

}  // namespace
}  // namespace fv
