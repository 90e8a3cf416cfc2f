// The renderer's ground truth must be consistent with its pixels: masks,
// disparities, boxes, occlusion, lighting, neutral walls, determinism.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "camera/simulator/synthetic_scene.hpp"

namespace fv {
namespace {

// Rendered once per scene and lighting for the whole test program.
const RenderedScene& rendered(const std::string& scene, const std::string& lighting = "neutral") {
  static std::map<std::string, RenderedScene> cache;
  const std::string key = scene + "/" + lighting;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, renderScene(loadBuiltinScene(scene), lightingByName(lighting))).first;
  return it->second;
}

cv::Point2d centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

bool unoccluded(const ObjectTruth& o) { return o.visiblePixelsLeft == o.projectedPixelsLeft; }

// HSI saturation, as skills/colour/colour.hpp defines it, 0..1.
double saturation(const cv::Vec3b& bgr) {
  const int sum = bgr[0] + bgr[1] + bgr[2];
  return sum == 0 ? 0.0 : 1.0 - 3.0 * std::min({bgr[0], bgr[1], bgr[2]}) / sum;
}

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, EveryObjectIsVisibleInBothImages) {
  const RenderedScene& r = rendered(GetParam());
  EXPECT_EQ(r.left.size(), cv::Size(1024, 768));
  EXPECT_EQ(r.left.type(), CV_8UC3);
  for (const ObjectTruth& o : r.truth.objects) {
    EXPECT_GT(cv::countNonZero(o.maskLeft), 100) << o.name;
    EXPECT_GT(cv::countNonZero(o.maskRight), 100) << o.name;
    EXPECT_EQ(o.bboxLeft, cv::boundingRect(o.maskLeft)) << o.name;
  }
}

TEST_P(EveryScene, MaskCentroidDisparityIsFocalTimesBaselineOverDepth) {
  const RenderedScene& r = rendered(GetParam());
  int round = 0, checked = 0;
  for (const ObjectTruth& o : r.truth.objects) {
    // Round objects only: a box shows its front face, nearer than its
    // centre (a book's disparity is that of its spine); a cylinder's
    // silhouette stays centred on its axis.
    if (o.cls != "glass" && o.cls != "bottle" && o.cls != "handle") continue;
    ++round;
    if (!unoccluded(o)) continue;
    const cv::Point2d l = centroid(o.maskLeft), rr = centroid(o.maskRight);
    // 2 px: a bar's width comes from its end caps, whose rims are nearer
    // than its axis.
    EXPECT_NEAR(l.x - rr.x, 820.0 * 0.12 / o.centre.z, 2.0) << o.name;
    EXPECT_NEAR(l.y, rr.y, 0.5) << o.name << ": rectified rows";
    EXPECT_NEAR(o.disparity, 820.0 * 0.12 / o.centre.z, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked > 0, round > 0) << "some round object must be unoccluded";
}

TEST_P(EveryScene, ProjectedTruthBoxMatchesUnoccludedMask) {
  const RenderedScene& r = rendered(GetParam());
  const cv::Mat P1 = r.calibration->P1;
  int checked = 0;
  for (const ObjectTruth& o : r.truth.objects) {
    // A lying bar's round section is shorter on screen than the corners of
    // its bounds seen from above; standing cylinders and boxes fit them.
    if (o.cls == "handle") continue;
    if (!unoccluded(o) || o.bboxLeft.x == 0 || o.bboxLeft.br().x >= 1024) continue;
    std::vector<cv::Point2d> corners;
    for (int i = 0; i < 8; ++i) {
      const cv::Mat X = (cv::Mat_<double>(4, 1) << o.centre.x + (i & 1 ? 0.5 : -0.5) * o.size[0],
                         o.centre.y + (i & 2 ? 0.5 : -0.5) * o.size[1], o.centre.z + (i & 4 ? 0.5 : -0.5) * o.size[2], 1);
      const cv::Mat x = P1 * X;
      corners.emplace_back(x.at<double>(0) / x.at<double>(2), x.at<double>(1) / x.at<double>(2));
    }
    double top = 1e9, bottom = -1e9;
    for (const cv::Point2d& c : corners) top = std::min(top, c.y), bottom = std::max(bottom, c.y);
    // A cylinder's thin neck sits further back than its bounds' front
    // corners: a few pixels of slack.
    EXPECT_NEAR(bottom - top, o.bboxLeft.height, 4.0) << o.name;
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no unoccluded object to check";
}

TEST_P(EveryScene, LightingsChangeThePixelsButNotTheMasks) {
  const RenderedScene& neutral = rendered(GetParam());
  for (const std::string& name : lightingNames()) {
    if (name == "neutral") continue;
    const RenderedScene& other = rendered(GetParam(), name);
    EXPECT_GT(cv::norm(neutral.left, other.left, cv::NORM_L1) / neutral.left.total(), 5.0) << name;
    for (std::size_t i = 0; i < neutral.truth.objects.size(); ++i) {
      EXPECT_EQ(cv::norm(neutral.truth.objects[i].maskLeft, other.truth.objects[i].maskLeft, cv::NORM_L1), 0) << name;
      EXPECT_EQ(cv::norm(neutral.truth.objects[i].maskRight, other.truth.objects[i].maskRight, cv::NORM_L1), 0) << name;
    }
  }
}

TEST_P(EveryScene, ObjectsAreFindableByHue) {
  const RenderedScene& r = rendered(GetParam());
  cv::Mat hsv;
  cv::cvtColor(r.left, hsv, cv::COLOR_BGR2HSV);
  const std::map<std::string, std::pair<int, int>> bands = {{"red", {170, 188}}, {"green", {35, 85}}, {"blue", {100, 130}}};
  int checked = 0;
  for (const ObjectTruth& o : r.truth.objects) {
    if (!bands.count(o.colour) || o.cls == "clutter") continue;
    // Median hue of the object's pixels, red unwrapped past 180.
    std::vector<int> hues;
    for (int y = 0; y < hsv.rows; ++y)
      for (int x = 0; x < hsv.cols; ++x)
        if (o.maskLeft.at<std::uint8_t>(y, x)) {
          const int h = hsv.at<cv::Vec3b>(y, x)[0];
          hues.push_back(o.colour == "red" && h < 90 ? h + 180 : h);
        }
    std::nth_element(hues.begin(), hues.begin() + hues.size() / 2, hues.end());
    const int median = hues[hues.size() / 2];
    EXPECT_GE(median, bands.at(o.colour).first) << o.name;
    EXPECT_LE(median, bands.at(o.colour).second) << o.name;
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no red, green or blue object to check";
}

INSTANTIATE_TEST_SUITE_P(Builtin, EveryScene, ::testing::Values("fridge", "tray", "library", "microwave"));

TEST(FridgeScene, HasThePapersObjectsWithTheirRealSizes) {
  const SceneTruth& t = rendered("fridge").truth;
  EXPECT_NEAR(t.object("glass").height, 0.126, 1e-9);
  EXPECT_NEAR(t.object("bottle").height, 0.28, 1e-9);
  EXPECT_NEAR(t.object("handle").length, 0.18, 1e-9);
  for (const char* name : {"glass", "bottle", "handle"}) {
    EXPECT_GE(t.object(name).centre.z, 0.6) << name;
    EXPECT_LE(t.object(name).centre.z, 1.2) << name;
  }
  EXPECT_THROW(t.object("teapot"), InvalidInput);
}

TEST(FridgeScene, PartlyHiddenBottleShowsFewerPixelsThanItsProjection) {
  const ObjectTruth& bottle = rendered("fridge").truth.object("bottle");
  EXPECT_LT(bottle.visiblePixelsLeft, 0.95 * bottle.projectedPixelsLeft);
  EXPECT_GT(bottle.visiblePixelsLeft, 0.6 * bottle.projectedPixelsLeft) << "still findable";
  EXPECT_TRUE(bottle.projectedBoxLeft.contains(bottle.bboxLeft.tl()));
}

TEST(FridgeScene, WhiteAndGreyWallsHaveLowSaturation) {
  const RenderedScene& r = rendered("fridge");
  cv::Mat objects = cv::Mat::zeros(r.left.size(), CV_8UC1);
  for (const ObjectTruth& o : r.truth.objects) objects |= o.maskLeft;
  // Walls, ceiling and shelves: the container box minus the objects, the
  // model image and the brown shelf edge (the bottom rows of the box).
  const cv::Rect box = r.truth.containerBoxLeft;
  const cv::Rect model = cv::boundingRect(std::vector<cv::Point2f>(r.truth.modelCornersLeft.begin(), r.truth.modelCornersLeft.end()));
  int neutral = 0, total = 0;
  for (int y = box.y; y < box.y + box.height * 8 / 10; ++y)
    for (int x = box.x; x < box.br().x; ++x) {
      if (objects.at<std::uint8_t>(y, x) || (model + cv::Size(4, 4) - cv::Point(2, 2)).contains({x, y})) continue;
      ++total;
      neutral += saturation(r.left.at<cv::Vec3b>(y, x)) < 0.1;
    }
  EXPECT_GT(double(neutral) / total, 0.95);
}

TEST(FridgeScene, ContainerAndModelImageTruth) {
  const SceneTruth& t = rendered("fridge").truth;
  EXPECT_EQ(t.containerName, "fridge");
  ASSERT_TRUE(t.hasModelImage);
  EXPECT_GT(t.containerBoxLeft.area(), 1024 * 768 / 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(t.containerBoxLeft.contains(t.modelCornersLeft[i])) << i;
    EXPECT_NEAR(t.modelCornersLeft[i].x - t.modelCornersRight[i].x, 820 * 0.12 / t.modelCorners[i].z, 1e-9);
  }
  EXPECT_NEAR(t.modelCorners[1].x - t.modelCorners[0].x, 0.20, 1e-9);
  EXPECT_NEAR(t.modelCorners[3].y - t.modelCorners[0].y, 0.15, 1e-9);
  const RenderedScene& r = rendered("fridge");
  EXPECT_EQ(cv::norm(r.modelImage, modelTexture(2024, {480, 360}), cv::NORM_L1), 0);
  EXPECT_NE(cv::norm(r.modelImage, modelTexture(2025, {480, 360}), cv::NORM_L1), 0);
}

TEST(SyntheticCalibration, TriangulatesTheTruth) {
  const RenderedScene& r = rendered("fridge");
  const StereoCalibration& c = *r.calibration;
  EXPECT_EQ(c.imageSize, cv::Size(1024, 768));
  EXPECT_DOUBLE_EQ(c.focalPx, 820.0);
  EXPECT_DOUBLE_EQ(c.baseline, 0.12);
  const ObjectTruth& glass = r.truth.object("glass");
  const cv::Mat X = (cv::Mat_<double>(4, 1) << glass.centre.x, glass.centre.y, glass.centre.z, 1);
  const cv::Mat xl = c.P1 * X, xr = c.P2 * X;
  const double ul = xl.at<double>(0) / xl.at<double>(2), vl = xl.at<double>(1) / xl.at<double>(2);
  const double ur = xr.at<double>(0) / xr.at<double>(2);
  EXPECT_NEAR(ul - ur, glass.disparity, 1e-9);
  std::vector<cv::Point3d> in{{ul, vl, ul - ur}}, out;
  cv::perspectiveTransform(in, out, c.Q);
  EXPECT_NEAR(out[0].x, glass.centre.x, 1e-9);
  EXPECT_NEAR(out[0].y, glass.centre.y, 1e-9);
  EXPECT_NEAR(out[0].z, glass.centre.z, 1e-9);
  // The epipolar constraint holds for the pair of projections.
  const cv::Mat pl = (cv::Mat_<double>(3, 1) << ul, vl, 1), pr = (cv::Mat_<double>(3, 1) << ur, vl, 1);
  EXPECT_NEAR(cv::Mat(pr.t() * c.F * pl).at<double>(0), 0.0, 1e-9);
}

// How fast a pair renders is a figure, not a pass/fail: a timed assertion
// fails on a loaded machine or in the sanitizer build (9.9 s there). The
// time is recorded as a property of the test instead.
TEST(Rendering, IsDeterministic) {
  const Scene scene = loadBuiltinScene("fridge");
  const auto t0 = std::chrono::steady_clock::now();
  const RenderedScene a = renderScene(scene, lightingByName("warm"));
  RecordProperty("render_ms", static_cast<int>(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()));
  const RenderedScene b = renderScene(scene, lightingByName("warm"));
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_L1), 0);
  Scene reseeded = scene;
  reseeded.seed += 1;
  EXPECT_NE(cv::norm(a.left, renderScene(reseeded, lightingByName("warm")).left, cv::NORM_L1), 0);
}

TEST(Rendering, RejectsARigWithoutFocalLength) {
  RenderOptions options;
  options.rig.focalPx = 0;
  EXPECT_THROW(renderScene(loadBuiltinScene("tray"), lightingByName("neutral"), options), InvalidInput);
}

TEST(Rendering, WritesTheFolder) {
  const RenderedScene& r = rendered("tray");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "fv-test-scene-tray";
  std::filesystem::remove_all(dir);
  writeRenderedScene(r, dir.string());
  EXPECT_EQ(cv::norm(cv::imread((dir / "left.png").string()), r.left, cv::NORM_L1), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "right.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "calibration.yml"));
  EXPECT_FALSE(std::filesystem::exists(dir / "model.png")) << "the tray scene has no model image";
  std::ifstream in(dir / "truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  EXPECT_EQ(truth["scene"], "tray");
  EXPECT_EQ(truth["lighting"], "neutral");
  EXPECT_EQ(truth["container"]["name"], "wheelchair-tray");
  ASSERT_EQ(truth["objects"].size(), r.truth.objects.size());
  const nlohmann::json& handle = truth["objects"][0];
  EXPECT_EQ(handle["name"], "handle");
  EXPECT_NEAR(handle["length"].get<double>(), 0.18, 1e-9);
  const cv::Mat mask = cv::imread((dir / handle["mask_left"].get<std::string>()).string(), cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(cv::norm(mask, r.truth.objects[0].maskLeft, cv::NORM_L1), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fv
