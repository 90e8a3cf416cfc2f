// Speed of DefineROI (docs/roi.md): the container ROI on a 1024x768 scene
// (box_in_scene.png upscaled 2x) by the three paths, with the corner error
// of each against the hand-measured corners as a counter, and the click
// ROI on smarties.png. One thread, as on the robot's shared core:
//   build-roi/fv_bench_roi --benchmark_min_time=1
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "skills/roi/container.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/roi.hpp"

namespace {

constexpr double kUpscale = 2.0;  // 512x384 -> 1024x768

using fv::sampleDir;

struct Setup {
  Setup()
      : model(fv::findSpec(fv::loadCatalogue(fv::catalogueDir(),
                                             {{"FRIEND_VISION_DATA", sampleDir()}}),
                           "box")) {
    cv::setNumThreads(1);
    const cv::Mat small = cv::imread(sampleDir() + "/box_in_scene.png", cv::IMREAD_COLOR);
    cv::resize(small, scene, cv::Size(), kUpscale, kUpscale, cv::INTER_CUBIC);
    smarties = cv::imread(sampleDir() + "/smarties.png", cv::IMREAD_COLOR);
    readCorners();
  }
  /// tests/fixtures/box_in_scene_corners.csv, scaled to the 1024x768 scene.
  void readCorners() {
    std::ifstream in(std::string(FV_FIXTURE_DIR) + "/box_in_scene_corners.csv");
    std::string line;
    for (int k = 0; k < 4 && std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream fields(line);
      std::string name;
      fields >> name >> corners[k].x >> corners[k].y;
      // Pixel centres: x_big = 2 x + 0.5 under a 2x resize.
      corners[k] = corners[k] * kUpscale + cv::Point2d(0.5, 0.5);
      ++k;
    }
  }
  double worstCornerError(const fv::ContainerRoi& roi) const {
    double worst = 0.0;
    for (int i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(roi.corners[i] - corners[i]));
    return worst;
  }
  fv::ContainerModel model;
  cv::Mat scene, smarties;
  std::array<cv::Point2d, 4> corners;
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void report(benchmark::State& state, const fv::ContainerRoi& roi) {
  state.counters["corner_err_px"] = setup().worstCornerError(roi);
  state.counters["inliers"] = roi.inliers;
}

void runContainer(benchmark::State& state, const fv::FindOptions& options) {
  const Setup& s = setup();
  fv::ContainerRoi roi;
  for (auto _ : state) {
    roi = fv::findContainer(s.model, s.scene, options);
    benchmark::DoNotOptimize(roi.rect);
  }
  report(state, roi);
}

void BM_ContainerFullResolution(benchmark::State& state) {
  fv::FindOptions options;
  options.fullResolution = true;
  runContainer(state, options);
}
BENCHMARK(BM_ContainerFullResolution)->Unit(benchmark::kMillisecond);

void BM_ContainerPyramid(benchmark::State& state) { runContainer(state, {}); }
BENCHMARK(BM_ContainerPyramid)->Unit(benchmark::kMillisecond);

void BM_ContainerConfirm(benchmark::State& state) {
  fv::FindOptions options;
  // The World Model's last pose, 3 px off: the robot does not stop exactly
  // where it stood before.
  options.prior = cv::Matx33d(1, 0, 3, 0, 1, -2, 0, 0, 1) *
                  fv::findContainer(setup().model, setup().scene).homography;
  runContainer(state, options);
}
BENCHMARK(BM_ContainerConfirm)->Unit(benchmark::kMillisecond);

void BM_ModelFeatures(benchmark::State& state) {
  // What the cache saves on every call: the model's features.
  const fv::ContainerSpec spec = setup().model.spec();
  for (auto _ : state) benchmark::DoNotOptimize(fv::ContainerModel(spec).imageSize());
}
BENCHMARK(BM_ModelFeatures)->Unit(benchmark::kMillisecond);

void BM_ClickRoi(benchmark::State& state) {
  fv::PixelRoi roi;
  for (auto _ : state) roi = fv::roiFromPixel(setup().smarties, {377, 81});  // a blue candy
  state.counters["iterations"] = roi.iterations;
}
BENCHMARK(BM_ClickRoi)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
