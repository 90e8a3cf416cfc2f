// One monitor cycle of serve-a-drink (acquire a 1024x768 stereo pair, the
// fridge's ROI from its model image, segment, features, store into the
// World Model), over CORBA on loopback against the same cycle in process,
// in one run (issue 5, "Speed"; docs/results-cycle.md has the figures).
//
// The CORBA side: a private omniNames and one `friend-vision serve` with
// every skill and the default synthetic fridge source, started once before
// the benchmarks and stopped by pid after them. This process is the client,
// with its own ORB, and calls the skills as the Sequencer does
// (client/sequencer.cpp): the ROI crop goes to segment, the right band to
// features, and the store is into a World Model file of this process.
// Per-call wall times are kept in counters (acquire_ms, roi_ms, ...), the
// CDR payload of each request and reply in *_sent_B / *_recv_B, and the
// server's CPU time per cycle (from /proc/PID/stat) in server_cpu_ms.
//
// Not registered with ctest: run it by hand,
//   build-cycle/fv_bench_cycle --benchmark_min_time=2
#include <benchmark/benchmark.h>
#include <omniORB4/CORBA.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/synthetic_source.hpp"
#include "client/local_processes.hpp"
#include "client/skill_directory.hpp"
#include "client/vision_cycle.hpp"
#include "idl/friend_vision.hh"
#include "server/idl_conversions.hpp"
#include "server/orb_runtime.hpp"
#include "server/stereo_sources.hpp"
#include "skills/container.hpp"
#include "skills/container_catalogue.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/world_model.hpp"

namespace {

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The timeouts and attempts of serve-a-drink's monitor phase.
constexpr int kAcquireMs = 10000, kRoiMs = 5000, kSegmentMs = 10000, kFeaturesMs = 10000;
constexpr int kAcquireAttempts = 4, kRoiAttempts = 3, kSegmentAttempts = 4, kFeaturesAttempts = 4;
const char* const kContainer = "fridge";

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

/// utime + stime of a process, in milliseconds.
double processCpuMs(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int k = 3; k <= 15 && fields >> f; ++k) {
    if (k == 14) utime = std::stoull(f);
    if (k == 15) stime = std::stoull(f);
  }
  return 1000.0 * static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// CDR size of an IDL value (the request's or reply's payload; the GIOP
/// header, object key and operation name add some 100 bytes per message).
template <class T>
double cdrBytes(const T& value) {
  cdrMemoryStream s;
  value >>= s;
  return static_cast<double>(s.bufSize());
}
double cdrBytes(const char* s) { return 4.0 + std::strlen(s) + 1.0; }

/// Everything the benchmarks share, set up once in main().
struct Fixture {
  fs::path dir;
  std::optional<fv::NamingService> naming;
  std::optional<fv::ChildProcess> server;
  CORBA::ORB_var orb;
  std::optional<fv::SkillDirectory> skills;
  std::optional<fv::WorldModel> corbaWorld, localWorld;
  fv::RowId corbaRun = 0, localRun = 0;

  // In process.
  std::unique_ptr<fv::SyntheticStereoSource> source;
  fv::RectifiedGeometry geometry;
  std::unique_ptr<fv::ContainerModel> model;
  std::optional<cv::Matx33d> lastPose;  ///< as DefineROIServant::lastPose_

  void start() {
    char tmpl[] = "/tmp/fv-bench-cycle-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
    dir = tmpl;
    naming.emplace(dir / "names");
    server.emplace(std::vector<std::string>{FV_CLI, "serve", "--naming", naming->address()},
                   (dir / "serve.log").string());
    if (server->waitForLine("READY", 120s).empty())
      throw std::runtime_error("friend-vision serve did not start; see " + (dir / "serve.log").string());
    fv::corba::OrbConfig config;
    config.naming = naming->address();
    orb = fv::corba::initOrb(config, "fv_bench_cycle");
    skills.emplace(orb, "FRIEND");
    corbaWorld.emplace((dir / "corba.db").string());
    localWorld.emplace((dir / "inprocess.db").string());
    corbaRun = corbaWorld->beginRun("bench-cycle");
    localRun = localWorld->beginRun("bench-cycle");

    fv::ConfiguredSource configured = fv::makeStereoSource("synthetic");
    geometry = configured.geometry;
    source = std::make_unique<fv::SyntheticStereoSource>("fridge", "neutral");
    source->open();
    model = std::make_unique<fv::ContainerModel>(fv::findSpec(fv::loadCatalogue(fv::sourceCatalogueDir()), kContainer),
                                                 configured.modelImages.at(kContainer));
  }

  void stop() {
    skills.reset();
    if (!CORBA::is_nil(orb)) orb->destroy();
    if (server) server->stop();  // by pid: SIGTERM, SIGKILL after 5 s
    if (naming) naming->stop();
    corbaWorld.reset();
    localWorld.reset();
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

Fixture* fixture = nullptr;

// ---- one cycle over CORBA, call by call as the Sequencer makes them ----

struct CorbaCycle {
  V::StereoFrame_var frame;
  fv::RowId frameId = 0, roiId = 0;
  cv::Rect roi;
  V::ROI_var found;
  V::Segmentation_var segmentation;
  V::FeatureList_var features;
  V::Image crop, rightBand;
  cv::Rect band;
  std::size_t stored = 0;
};

void corbaAcquire(Fixture& f, CorbaCycle& c) {
  c.frame = f.skills->call<V::AcquireStereo>("AcquireStereo", kAcquireMs, kAcquireAttempts,
                                              [](V::AcquireStereo_ptr s) { return s->acquire(); });
  fv::FrameRecord frame;
  frame.stamp = fv::toSeconds(fv::corba::toTimePoint(c.frame->stamp));
  frame.source = "AcquireStereo";
  frame.calibrationId = c.frame->calibrationId.in();
  frame.width = static_cast<int>(c.frame->left.width);
  frame.height = static_cast<int>(c.frame->left.height);
  c.frameId = f.corbaWorld->storeFrame(frame);
}

void corbaRoi(Fixture& f, CorbaCycle& c) {
  c.found = f.skills->call<V::DefineROI>("DefineROI", kRoiMs, kRoiAttempts, [&](V::DefineROI_ptr s) {
    return s->fromContainer(c.frame->left, kContainer);
  });
  c.roi = fv::corba::toRect(c.found->box);
  fv::RoiRecord roi;
  roi.frame = c.frameId;
  roi.source = fv::RoiSource::Container;
  roi.container = kContainer;
  roi.inliers = c.found->inliers;
  roi.confidence = c.found->confidence;
  for (CORBA::ULong k = 0; k < c.found->corners.length(); ++k)
    roi.corners.push_back({c.found->corners[k].x, c.found->corners[k].y});
  roi.rect = fv::toPixelRect(c.roi);
  c.roiId = f.corbaWorld->storeRoi(roi);
}

V::SegmentRequest segmentRequest() { return V::SegmentRequest{V::ROBUST, 20, false, {0, 0}}; }

void corbaSegment(Fixture& f, CorbaCycle& c) {
  const cv::Mat left = fv::corba::toMat(c.frame->left, "left image");
  c.crop = fv::corba::toIdl(left(c.roi).clone());
  const V::SegmentRequest request = segmentRequest();
  c.segmentation = f.skills->call<V::ClosedLoopSegment>("ClosedLoopSegment", kSegmentMs, kSegmentAttempts,
      [&](V::ClosedLoopSegment_ptr s) { return s->segment(c.crop, fv::corba::toIdl(c.roi), request); });
}

void corbaFeatures(Fixture& f, CorbaCycle& c) {
  c.band = fv::rightBandFor(c.roi);
  const cv::Mat right = fv::corba::toMat(c.frame->right, "right image");
  c.rightBand = fv::corba::toIdl(right(c.band).clone());
  c.features = f.skills->call<V::ExtractFeatures>("ExtractFeatures", kFeaturesMs, kFeaturesAttempts,
      [&](V::ExtractFeatures_ptr s) {
        return s->extract(c.segmentation.in(), c.rightBand, fv::corba::toIdl(c.band), c.frame->pairGeometry);
      });
}

void corbaStore(Fixture& f, CorbaCycle& c) {
  std::vector<fv::ObjectFeatures> features;
  for (CORBA::ULong k = 0; k < c.features->length(); ++k) features.push_back(fv::corba::toFeatures(c.features[k]));
  const fv::Segmentation seg = fv::corba::toSegmentation(c.segmentation.in());
  std::vector<fv::ObjectRecord> objects;
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    if (seg.objects[k].blobs.empty()) continue;
    const std::optional<fv::MetricFeatures> metric = k < features.size() ? features[k].metric : std::nullopt;
    fv::ObjectRecord record = fv::toRecord(seg.objects[k], "", metric);
    record.container = kContainer;
    objects.push_back(record);
  }
  c.stored = f.corbaWorld->storeSegmentation(fv::toRecord(seg, c.frameId, c.roiId), objects).objects.size();
}

void BM_CycleCorba(benchmark::State& state) {
  Fixture& f = *fixture;
  double acquire = 0, roi = 0, segment = 0, features = 0, store = 0;
  CorbaCycle c;
  const double serverBefore = processCpuMs(f.server->pid());
  for (auto _ : state) {
    auto t = Clock::now();
    corbaAcquire(f, c);
    acquire += msSince(t);
    t = Clock::now();
    corbaRoi(f, c);
    roi += msSince(t);
    t = Clock::now();
    corbaSegment(f, c);
    segment += msSince(t);
    t = Clock::now();
    corbaFeatures(f, c);
    features += msSince(t);
    t = Clock::now();
    corbaStore(f, c);
    store += msSince(t);
  }
  const double serverCpu = processCpuMs(f.server->pid()) - serverBefore;
  const double n = static_cast<double>(state.iterations());
  state.counters["acquire_ms"] = acquire / n;
  state.counters["roi_ms"] = roi / n;
  state.counters["segment_ms"] = segment / n;
  state.counters["features_ms"] = features / n;
  state.counters["store_ms"] = store / n;
  state.counters["server_cpu_ms"] = serverCpu / n;
  state.counters["objects"] = static_cast<double>(c.stored);
  // Payloads of the last cycle (the same every cycle: a still scene).
  state.counters["acquire_recv_B"] = cdrBytes(c.frame.in());
  state.counters["roi_sent_B"] = cdrBytes(c.frame->left) + cdrBytes(kContainer);
  state.counters["roi_recv_B"] = cdrBytes(c.found.in());
  state.counters["segment_sent_B"] = cdrBytes(c.crop) + cdrBytes(fv::corba::toIdl(c.roi)) + cdrBytes(segmentRequest());
  state.counters["segment_recv_B"] = cdrBytes(c.segmentation.in());
  state.counters["features_sent_B"] = cdrBytes(c.segmentation.in()) + cdrBytes(c.rightBand) +
                                      cdrBytes(fv::corba::toIdl(c.band)) + cdrBytes(c.frame->pairGeometry);
  state.counters["features_recv_B"] = cdrBytes(c.features.in());
  state.SetLabel("roi " + std::to_string(c.roi.width) + "x" + std::to_string(c.roi.height));
}

// ---- the same cycle in process ----

void BM_CycleInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  double acquire = 0, roi = 0, cycle = 0, store = 0;
  std::size_t stored = 0;
  cv::Rect rect;
  for (auto _ : state) {
    auto t = Clock::now();
    const fv::StereoFrame frame = f.source->grab();
    fv::FrameRecord record;
    record.stamp = fv::toSeconds(frame.stamp);
    record.source = "synthetic";
    record.calibrationId = frame.calibrationId;
    record.width = frame.left.cols;
    record.height = frame.left.rows;
    const fv::RowId frameId = f.localWorld->storeFrame(record);
    acquire += msSince(t);

    t = Clock::now();
    fv::FindOptions options;
    options.prior = f.lastPose;
    const fv::ContainerRoi found = fv::findContainer(*f.model, frame.left, options);
    f.lastPose = found.homography;
    rect = found.rect;
    fv::RoiRecord roiRecord;
    roiRecord.frame = frameId;
    roiRecord.source = fv::RoiSource::Container;
    roiRecord.container = kContainer;
    roiRecord.inliers = found.inliers;
    roiRecord.confidence = found.confidence;
    for (const auto& p : found.corners) roiRecord.corners.push_back({p.x, p.y});
    roiRecord.rect = fv::toPixelRect(found.rect);
    const fv::RowId roiId = f.localWorld->storeRoi(roiRecord);
    roi += msSince(t);

    t = Clock::now();
    const fv::CycleResult result = fv::runCycle(frame, found.rect, f.geometry);
    cycle += msSince(t);

    t = Clock::now();
    std::vector<fv::ObjectRecord> objects;
    for (std::size_t k = 0; k < result.segmentation.objects.size(); ++k) {
      if (result.segmentation.objects[k].blobs.empty()) continue;
      const std::optional<fv::MetricFeatures> metric =
          k < result.features.size() ? result.features[k].metric : std::nullopt;
      fv::ObjectRecord object = fv::toRecord(result.segmentation.objects[k], "", metric);
      object.container = kContainer;
      objects.push_back(object);
    }
    stored = f.localWorld->storeSegmentation(fv::toRecord(result.segmentation, frameId, roiId), objects).objects.size();
    store += msSince(t);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["acquire_ms"] = acquire / n;
  state.counters["roi_ms"] = roi / n;
  state.counters["segment+features_ms"] = cycle / n;
  state.counters["store_ms"] = store / n;
  state.counters["objects"] = static_cast<double>(stored);
  state.SetLabel("roi " + std::to_string(rect.width) + "x" + std::to_string(rect.height));
}

// Segment and features apart, in process, for the split of runCycle.
void BM_SegmentInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.source->grab();
  fv::FindOptions options;
  options.prior = f.lastPose;
  const cv::Rect roi = fv::findContainer(*f.model, frame.left, options).rect;
  for (auto _ : state) benchmark::DoNotOptimize(fv::segment(frame.left, roi, fv::SegmentationOptions{}));
}

void BM_FeaturesInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.source->grab();
  fv::FindOptions options;
  options.prior = f.lastPose;
  const cv::Rect roi = fv::findContainer(*f.model, frame.left, options).rect;
  const fv::Segmentation seg = fv::segment(frame.left, roi, fv::SegmentationOptions{});
  const cv::Rect band = fv::rightBandFor(roi);
  for (auto _ : state) benchmark::DoNotOptimize(fv::stereoFeatures(seg, frame.right(band), band, f.geometry));
}

// Wall time decides the iteration count and is the figure to read; the CPU
// column is this (client) process's, every thread of it. The server's CPU
// time is the server_cpu_ms counter.
BENCHMARK(BM_CycleInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_CycleCorba)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_SegmentInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_FeaturesInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Fixture f;
  fixture = &f;
  int rc = 0;
  try {
    f.start();
    // Warm up both sides: the first DefineROI runs SIFT and remembers the
    // pose; every later cycle confirms it (FindPath::Confirm).
    {
      CorbaCycle c;
      corbaAcquire(f, c);
      corbaRoi(f, c);
      const fv::StereoFrame frame = f.source->grab();
      f.lastPose = fv::findContainer(*f.model, frame.left).homography;
    }
    std::cerr << "server pid " << f.server->pid() << ", naming " << f.naming->address() << ", World Models in "
              << f.dir.string() << "\n";
    benchmark::RunSpecifiedBenchmarks();
  } catch (const std::exception& e) {
    std::cerr << "fv_bench_cycle: " << e.what() << "\n";
    rc = 1;
  } catch (const CORBA::Exception& e) {
    std::cerr << "fv_bench_cycle: CORBA " << e._name() << "\n";
    rc = 1;
  }
  f.stop();
  benchmark::Shutdown();
  return rc;
}
