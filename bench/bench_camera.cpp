// Speed of the camera path and of the stereo measurement (docs/results-metric.md,
// "Stereo and metric features"): one 1024x768 RAW16 pair grabbed,
// decoded and rectified, and the metric features of the fridge's objects.
// Single-threaded (cv::setNumThreads(1)) so that figures compare across
// machines and with the other benches. Run by hand:
//   build/fv_bench_camera --benchmark_min_time=1
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "camera/calibration.hpp"
#include "camera/raw16.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "skills/features/object_features.hpp"
#include "skills/segmentation/segmentation.hpp"

namespace {

const fv::RenderedScene& fridge() {
  static const fv::RenderedScene rendered = fv::renderScene(fv::loadBuiltinScene("fridge"), fv::lightingByName("neutral"));
  return rendered;
}

fv::RectifiedGeometry rigGeometry() {
  const fv::SyntheticRig rig;
  return {rig.focalPx, rig.centre().x, rig.centre().y, rig.baseline};
}

/// The camera's part of a cycle: a RAW16 frame as the Bumblebee2 sends it,
/// Bayer-decoded into two BGR images, then rectified with the rig's maps.
void BM_DecodeAndRectifyPair(benchmark::State& state) {
  cv::setNumThreads(1);
  const fv::Raw16Decoding decoding;
  const cv::Mat raw = fv::encodeRaw16Stereo(fridge().left, fridge().right, decoding.tile, decoding.firstIsLeft);
  const fv::RectificationMaps maps = fv::makeRectificationMaps(*fridge().calibration);
  for (auto _ : state) {
    const fv::StereoPair decoded = fv::decodeRaw16Stereo(raw, decoding);
    fv::StereoPair rectified = fv::rectifyPair(decoded.left, decoded.right, maps);
    benchmark::DoNotOptimize(rectified.left.data);
  }
  state.SetLabel("1024x768 RAW16 pair, HQ-linear Bayer, 2 remaps");
}
BENCHMARK(BM_DecodeAndRectifyPair)->Unit(benchmark::kMillisecond);

/// What a host without the camera does to each pair it is sent
/// (server/frame_access.hpp): the RAW16 frame decoded, no remap (the
/// synthetic rig is rectified by construction).
void BM_DecodePair(benchmark::State& state) {
  cv::setNumThreads(1);
  const fv::Raw16Decoding decoding;
  const cv::Mat raw = fv::encodeRaw16Stereo(fridge().left, fridge().right, decoding.tile, decoding.firstIsLeft);
  for (auto _ : state) {
    const fv::StereoPair decoded = fv::decodeRaw16Stereo(raw, decoding);
    benchmark::DoNotOptimize(decoded.left.data);
  }
  state.SetLabel("1024x768 RAW16 pair, HQ-linear Bayer");
}
BENCHMARK(BM_DecodePair)->Unit(benchmark::kMillisecond);

/// The stereo part of ExtractFeatures for the fridge's ROI: every object's
/// right mask, its blobs' disparities, the grouping and the band depths
/// (segmentation done once outside the loop).
void BM_StereoFeaturesFridge(benchmark::State& state) {
  cv::setNumThreads(1);
  const fv::RenderedScene& r = fridge();
  const cv::Rect roi = r.truth.containerBoxLeft;
  const fv::Segmentation seg = fv::segment(r.left, roi);
  const cv::Rect band = fv::rightBandFor(roi);
  const fv::RectifiedGeometry geometry = rigGeometry();
  for (auto _ : state) {
    const auto features = fv::stereoFeatures(seg, r.left(roi), r.right(band), band, geometry);
    benchmark::DoNotOptimize(features.data());
  }
  state.counters["objects"] = static_cast<double>(seg.objects.size());
}
BENCHMARK(BM_StereoFeaturesFridge)->Unit(benchmark::kMillisecond);

/// One object alone: measureBlob of the glass's mask against its right mask.
void BM_MeasureOneObject(benchmark::State& state) {
  cv::setNumThreads(1);
  const fv::RenderedScene& r = fridge();
  const fv::ObjectTruth& glass = r.truth.object("glass");
  const fv::Blob blob = fv::extractBlobs(glass.maskLeft, {30, 0.0}).at(0);
  for (auto _ : state) {
    const auto m = fv::measureBlob(glass.maskLeft, blob, glass.maskRight, rigGeometry());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_MeasureOneObject)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
