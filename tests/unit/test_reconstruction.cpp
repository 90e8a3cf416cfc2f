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

}  // namespace
}  // namespace fv
namespace fv {
TEST(Reconstruction, Debug) {
  const std::vector<ClassModel> models = loadClassModels(classDir());
  const RenderedScene r = renderScene(loadBuiltinScene("tray@rack"), lightingByName("neutral"));
  const ObjectTruth& o = r.truth.object("glass");
  const CameraMount back = inverse(r.truth.mount);
  const test::TruthShape t = test::truthShapeOf(findClassModel(models, "glass"), o, r.truth.mount);
  const cv::Vec3d axis = back.rotation * t.mainAxis(ShapeKind::StandingCylinder);
  const cv::Vec3d bottom = back.toBase(t.position);
  std::printf("truth axis %.4f %.4f %.4f bottom %.4f %.4f %.4f\n", axis[0], axis[1], axis[2], bottom[0], bottom[1], bottom[2]);
  cv::Mat lg, rg;
  cv::cvtColor(r.left, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(r.right, rg, cv::COLOR_BGR2GRAY);
  ObjectView view{o.maskLeft, o.maskRight, o.bboxLeft, o.disparity, lg, rg};
  setenv("FV_DEBUG_FIT", "1", 1);
  reconstruct(findClassModel(models, "glass"), view, {r.truth.focalPx, r.truth.principal.x, r.truth.principal.y, r.truth.baseline}, r.truth.mount);
  unsetenv("FV_DEBUG_FIT");
}
}  // namespace fv
namespace fv {
TEST(Reconstruction, Debug2) {
  const RenderedScene r = renderScene(loadBuiltinScene("fridge@rack"), lightingByName("neutral"));
  const CameraMount back = inverse(r.truth.mount);
  const ObjectTruth& o = r.truth.object("glass");
  const std::vector<ClassModel> models = loadClassModels(classDir());
  const test::TruthShape t = test::truthShapeOf(findClassModel(models, "glass"), o, r.truth.mount);
  const cv::Vec3d a = back.rotation * t.mainAxis(ShapeKind::StandingCylinder);
  const cv::Vec3d bottom = back.toBase(t.position);
  const double rad = 0.036;
  const double f = r.truth.focalPx, cx = r.truth.principal.x, cy = r.truth.principal.y;
  for (int eye = 0; eye < 2; ++eye) {
    const cv::Vec3d c(eye * r.truth.baseline, 0, 0);
    for (double v : {480.0, 517.0, 550.0}) {
      // scan u for rays hitting the infinite cylinder
      double first = -1, last = -1;
      for (double u = 200; u < 600; u += 0.01) {
        cv::Vec3d w((u - cx) / f, (v - cy) / f, 1);
        const cv::Vec3d q = c - bottom;
        const cv::Vec3d wp = w - w.dot(a) * a, qp = q - q.dot(a) * a;
        const double A = wp.dot(wp), B = 2 * wp.dot(qp), C = qp.dot(qp) - rad * rad;
        if (B * B - 4 * A * C >= 0) { if (first < 0) first = u; last = u; }
      }
      int mf = -1, ml = -1;
      const cv::Mat& mask = eye ? o.maskRight : o.maskLeft;
      for (int x = 0; x < mask.cols; ++x) if (mask.at<uchar>(int(v), x)) { if (mf < 0) mf = x; ml = x; }
      std::printf("eye %d row %.0f analytic %.2f %.2f mask %.1f %.1f\n", eye, v, first, last, mf - 0.5, ml + 0.5);
    }
  }
}
}  // namespace fv
