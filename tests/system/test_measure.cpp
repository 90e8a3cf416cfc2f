// `friend-vision measure` on a real rectified pair: Middlebury's
// aloe from opencv-doc with its true disparity. The disparity the CLI
// prints is what ExtractFeatures computes (the same runCycle); it is held
// against the truth's median over each object's own mask (the surface its
// texture places), its outline disparity against the truth over the mask's
// outline (the silhouette), and OpenCV's dense StereoSGBM is run on the
// same masks as a reference (its figures and the times are printed for
// docs/results.md, not asserted).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera/calibration.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "cli_runner.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;
using test::CliRun;

// Middlebury 2006 aloe at full size: f about 3740 px, B = 160 mm. Only the
// disparity (px) is checked; the metric figures are as good as these two.
constexpr double kFocalPx = 3740.0;
constexpr double kBaselineM = 0.16;

std::string aloe(const std::string& name) { return test::sampleDir() + "/aloe" + name; }

/// Median of the values of `image` (CV_32F) where `mask` is set and the
/// value is above 0 (0: the truth does not know; SGBM: no match); -1 if none.
double medianOver(const cv::Mat& image, const cv::Mat& mask, int* count = nullptr) {
  std::vector<float> v;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      if (mask.at<uchar>(y, x) && image.at<float>(y, x) > 0.0f) v.push_back(image.at<float>(y, x));
  if (count) *count = static_cast<int>(v.size());
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// Median of |a - b| where `mask` is set and both are known.
double medianError(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat bothKnown = mask & (a > 0.0f) & (b > 0.0f), error = cv::abs(a - b) + 1e-6f;
  return medianOver(error, bothKnown);
}

/// The mask's outline as the rows see it: on every row, the pixels within
/// `depth` px of the row's first and of its last mask pixel. What the
/// mask-shape matching of measureBlob places (outlineDisparity) is this
/// outline, the object's silhouette, not its surface.
cv::Mat rowEnds(const cv::Mat& mask, int depth) {
  cv::Mat ends = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    int first = -1, last = -1;
    for (int x = 0; x < mask.cols; ++x)
      if (mask.at<uchar>(y, x)) {
        if (first < 0) first = x;
        last = x;
      }
    if (first < 0) continue;
    for (int x = first; x <= std::min(last, first + depth - 1); ++x) ends.at<uchar>(y, x) = mask.at<uchar>(y, x);
    for (int x = std::max(first, last - depth + 1); x <= last; ++x) ends.at<uchar>(y, x) = mask.at<uchar>(y, x);
  }
  return ends;
}

cv::Mat fullMask(const SegmentedObject& o, const cv::Rect& roi, const cv::Size& size) {
  cv::Mat full = cv::Mat::zeros(size, CV_8UC1);
  o.mask.copyTo(full(roi));
  return full;
}

/// The true disparity in px as CV_32F. Its scale is checked by the test
/// (its median over the pot is 111 px), not assumed.
cv::Mat truthDisparity() {
  const cv::Mat raw = cv::imread(aloe("GT.png"), cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(raw.empty()) << "missing " << aloe("GT.png") << ": run scripts/setup";
  EXPECT_EQ(raw.type(), CV_8UC1);
  cv::Mat d;
  raw.convertTo(d, CV_32F);
  return d;
}

/// OpenCV's semi-global matcher on the whole pair, as the reference a dense
/// method gives; disparities in px (CV_32F, unmatched <= 0).
cv::Mat sgbmDisparity(const cv::Mat& left, const cv::Mat& right, double* ms) {
  const int block = 5;
  auto sgbm = cv::StereoSGBM::create(0, 256, block, 8 * 3 * block * block, 32 * 3 * block * block, 1, 63, 10, 100, 32,
                                     cv::StereoSGBM::MODE_SGBM);
  const auto start = std::chrono::steady_clock::now();
  cv::Mat fixed, d;
  sgbm->compute(left, right, fixed);
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  fixed.convertTo(d, CV_32F, 1.0 / 16.0);  // StereoMatcher's fixed point: 4 fractional bits
  return d;
}

class Measure : public testing::Test {
 protected:
  void SetUp() override {
    scratch = std::make_unique<test::ScratchDir>(
        std::string("measure-") + testing::UnitTest::GetInstance()->current_test_info()->name());
    dir = scratch->path();
  }
  CliRun run(const std::string& args) { return test::runCli("measure " + args, dir); }
  std::string pairArgs() const { return "--left " + aloe("L.jpg") + " --right " + aloe("R.jpg"); }
  std::unique_ptr<test::ScratchDir> scratch;
  fs::path dir;
};

TEST_F(Measure, AloeDisparitiesAreTheTruthsOverEachMaskWithinOnePixelBesideSgbm) {
  // One thread, as the CLI runs (main.cpp): the times printed are per core.
  cv::setNumThreads(1);
  const fs::path report = dir / "report.png";
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = run(pairArgs() + " --focal 3740 --baseline 0.16 --json --report " + report.string());
  const double cliMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const cv::Mat picture = cv::imread(report.string());
  ASSERT_FALSE(picture.empty()) << report;
  EXPECT_EQ(picture.cols, 720);  // the pair side by side, scaled to the report's width

  // The masks: the same cycle in process (the CLI prints features, not masks).
  const cv::Mat left = test::sampleImage("aloeL.jpg"), right = test::sampleImage("aloeR.jpg");
  const RectifiedGeometry g{kFocalPx, (left.cols - 1) / 2.0, (left.rows - 1) / 2.0, kBaselineM};
  const auto cycleStart = std::chrono::steady_clock::now();
  const CycleResult cycle = runCycle(left, right, cv::Rect({0, 0}, left.size()), g);
  const double cycleMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cycleStart).count();
  ASSERT_EQ(j["objects"].size(), cycle.features.size());
  // ExtractFeatures alone, as its servant calls it: the same features.
  const cv::Rect band = rightBandFor(cycle.segmentation.roi);
  const auto featuresStart = std::chrono::steady_clock::now();
  const std::vector<ObjectFeatures> again =
      featuresStep(cycle.segmentation, left(cycle.segmentation.roi), right(band), band, g);
  const double featuresMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - featuresStart).count();
  ASSERT_EQ(again.size(), cycle.features.size());

  const cv::Mat truth = truthDisparity();
  double sgbmMs = 0;
  const cv::Mat sgbm = sgbmDisparity(left, right, &sgbmMs);
  int oranges = 0, greens = 0;
  for (std::size_t k = 0; k < cycle.features.size(); ++k) {
    const ObjectFeatures& f = cycle.features[k];
    const nlohmann::json& o = j["objects"][k];
    EXPECT_EQ(o["color"], f.colour);
    const cv::Mat mask = fullMask(cycle.segmentation.objects[k], cycle.segmentation.roi, left.size());
    int known = 0;
    const double truthMedian = medianOver(truth, mask, &known);
    const double sgbmMedian = medianOver(sgbm, mask);
    const double ours = f.metric ? f.metric->disparity : -1.0;
    const double outlineTruth = medianOver(truth, rowEnds(mask, 5));
    ASSERT_EQ(again[k].metric.has_value(), f.metric.has_value());
    if (f.metric) {
      EXPECT_DOUBLE_EQ(again[k].metric->disparity, f.metric->disparity);
    }
    std::cout << "aloe object " << k << " " << f.colour << " (" << f.groupedBlobs << " of " << f.blobCount
              << " blobs): ours " << ours << " px (outline "
              << (f.metric ? f.metric->outlineDisparity : -1.0) << ", " << (f.metric ? f.metric->surfacePoints : 0)
              << " texture matches, spread " << (f.metric ? f.metric->surfaceSpread : 0.0) << " px), SGBM median "
              << sgbmMedian
              << " px (median error " << medianError(sgbm, truth, mask) << " px, on the outline "
              << medianError(sgbm, truth, rowEnds(mask, 5)) << " px), truth median " << truthMedian << " px (outline " << outlineTruth << ")"
              << " px over " << known << " of " << cv::countNonZero(mask) << " mask px\n";
    if (f.colour == "green") {
      // The plant, one object (its leaves' blobs): its texture places it.
      ++greens;
      ASSERT_TRUE(f.metric) << "the plant got no disparity";
      EXPECT_GT(f.metric->surfacePoints, 0);
      EXPECT_NEAR(f.metric->disparity, truthMedian, 1.0);
      continue;
    }
    if (f.colour != "orange") continue;
    ++oranges;
    // The pot's known median pins the truth's scale: disparity in px, unscaled.
    EXPECT_NEAR(truthMedian, 111.0, 1.0);
    ASSERT_TRUE(f.metric) << "the pot was not found in the right image";
    // The criterion: the surface inside the mask, from its texture.
    EXPECT_GT(f.metric->surfacePoints, 1000);
    EXPECT_NEAR(f.metric->disparity, truthMedian, 1.0);
    // The mask's shape places the silhouette: on the pot, a body of
    // revolution, its widest circle, about 10 px of disparity behind the
    // front the mask's median sees (101 and 111 px, docs/results.md).
    EXPECT_NEAR(f.metric->outlineDisparity, outlineTruth, 1.0);
    EXPECT_DOUBLE_EQ(o["metric"]["disparity_px"].get<double>(), f.metric->disparity);
    // Z = f B / d: the depth follows from the disparity and the given numbers.
    EXPECT_NEAR(o["metric"]["position_m"][2].get<double>(), kFocalPx * kBaselineM / f.metric->disparity, 1e-3);
    EXPECT_GT(o["metric"]["height_m"].get<double>(), 0.0);
    EXPECT_GT(o["metric"]["width_m"].get<double>(), 0.0);
  }
  EXPECT_EQ(oranges, 1) << "the robust mode should segment the clay pot as one orange object";
  EXPECT_EQ(greens, 1) << "the robust mode should segment the plant as one green object";
  std::cout << "measure (CLI, whole run) " << cliMs << " ms; runCycle (segment + features, full frame) " << cycleMs
            << " ms, of which featuresStep " << featuresMs << " ms; SGBM full frame " << sgbmMs << " ms\n";
}

TEST_F(Measure, TextOutputNamesTheGeometryAndEveryObject) {
  const CliRun r = run(pairArgs() + " --focal 3740 --baseline 0.16 --roi 0,0,1282,1110");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("f=3740 px, B=0.16 m, principal point (640.5, 554.5)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("orange"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("disparity"), std::string::npos) << r.out;
}

TEST_F(Measure, CalibrationGivesTheGeometryAndMustBeForTheImageSize) {
  StereoCalibration c = syntheticCalibration();
  const fs::path wrongSize = dir / "wrong-size.yaml";
  saveCalibration(c, wrongSize.string());
  CliRun r = run(pairArgs() + " --calibration " + wrongSize.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is for " + std::to_string(c.imageSize.width) + "x" + std::to_string(c.imageSize.height) +
                       " images, but the pair is 1282x1110"),
            std::string::npos)
      << r.err;

  c.imageSize = cv::Size(1282, 1110);
  c.P1.at<double>(0, 2) = 600.0;  // a principal point the centre rule would not give
  const fs::path fitting = dir / "aloe.yaml";
  saveCalibration(c, fitting.string());
  r = run(pairArgs() + " --json --roi 300,500,700,610 --calibration " + fitting.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json geometry = nlohmann::json::parse(r.out)["geometry"];
  EXPECT_DOUBLE_EQ(geometry["cx"].get<double>(), 600.0);
  EXPECT_DOUBLE_EQ(geometry["focal_px"].get<double>(), c.P1.at<double>(0, 0));
}

TEST_F(Measure, RefusesBadInputWithExitTwoNamingIt) {
  const std::string pair = pairArgs();
  struct Case { std::string args, says; };
  const fs::path small = dir / "small.png";
  cv::Mat half;
  cv::resize(test::sampleImage("aloeR.jpg"), half, cv::Size(641, 555));
  cv::imwrite(small.string(), half);
  const std::vector<Case> cases = {
      {pair, "either --calibration FILE or --focal PX with --baseline M"},
      {pair + " --focal 3740", "--focal requires --baseline"},
      {pair + " --focal nan --baseline 0.16", "--focal PX must be a finite number above 0, got nan"},
      {pair + " --focal 3740 --baseline 0", "--baseline M must be a finite number above 0, got 0"},
      {pair + " --focal inf --baseline 0.16", "--focal PX must be a finite number above 0, got inf"},
      {pair + " --focal 3740 --baseline 0.16 --calibration x.yaml", "excludes"},
      {"--left /nonexistent/l.png --right " + aloe("R.jpg") + " --focal 1 --baseline 1",
       "image /nonexistent/l.png does not exist"},
      {"--left " + aloe("L.jpg") + " --right " + small.string() + " --focal 1 --baseline 1",
       "is 641x555 but the left image " + aloe("L.jpg") + " is 1282x1110"},
      {pair + " --focal 1 --baseline 1 --roi 1200,0,200,100", "ROI"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("friend-vision: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
}  // namespace fv
