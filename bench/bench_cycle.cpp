// One monitor cycle of serve-a-drink (acquire a 1024x768 stereo pair, the
// fridge's ROI from its model image, segment, features, store into the
// World Model), over CORBA on loopback against the same cycle in process,
// in one run (docs/results-cycle.md has the figures).
//
// The CORBA side: a private omniNames and one `friend-vision serve` with
// every skill and the default synthetic fridge source, started once before
// the benchmarks and stopped by pid after them. This process is the client,
// with its own ORB, and calls the skills with the Sequencer's own calls
// (client/skill_client/skill_calls.hpp: the grey left image to DefineROI, the ROI crop
// to segment, the right band to features); the store is into a World Model
// file of this process.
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
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "bench/in_process_cycle.hpp"
#include "camera/simulator/synthetic_source.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/processes/local_processes.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/roi/container_catalogue.hpp"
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
  std::optional<fv::CorbaSkills> calls;  ///< the cycle's calls through `skills`
  std::optional<fv::WorldModel> corbaWorld;
  fv::RowId corbaRun = 0;

  // In process: the same cycle, the pose remembered as DefineROI does.
  std::optional<fv::bench::InProcessCycle> local;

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
    calls.emplace(*skills);
    corbaWorld.emplace((dir / "corba.db").string());
    corbaRun = corbaWorld->beginRun("bench-cycle");

    local.emplace("synthetic:fridge:neutral", (dir / "inprocess.db").string());
  }

  void stop() {
    calls.reset();
    skills.reset();
    if (!CORBA::is_nil(orb)) orb->destroy();
    if (server) server->stop();  // by pid: SIGTERM, SIGKILL after 5 s
    if (naming) naming->stop();
    corbaWorld.reset();
    local.reset();
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

Fixture* fixture = nullptr;

// ---- one cycle over CORBA, call by call as the Sequencer makes them ----

struct CorbaCycle {
  fv::CyclePair pair;
  fv::ContainerRoi found;
  fv::CycleSegmentation segmentation;
  std::vector<fv::ObjectFeatures> features;
  std::size_t stored = 0;
};

void corbaAcquire(Fixture& f, CorbaCycle& c) {
  c.pair = f.calls->acquire({kAcquireMs, kAcquireAttempts, {}}, fv::kCycleLease);
}

void corbaRoi(Fixture& f, CorbaCycle& c) {
  c.found = f.calls->fromContainer(c.pair, kContainer, std::nullopt, {kRoiMs, kRoiAttempts, {}});
}

void corbaSegment(Fixture& f, CorbaCycle& c) {
  c.segmentation = f.calls->segment(c.pair, c.found.rect, fv::SegmentationOptions{}, fv::Masks::Held,
                                    {kSegmentMs, kSegmentAttempts, {}});
}

void corbaFeatures(Fixture& f, CorbaCycle& c) {
  c.features = f.calls->extract(c.pair, c.segmentation, {kFeaturesMs, kFeaturesAttempts, {}});
}

/// The look whole, in one transaction, as the Sequencer's store operation
/// writes it (frame, ROI, segmentation, objects).
void corbaStore(Fixture& f, CorbaCycle& c) {
  const fv::LookRecord look = fv::lookRecordOf(fv::frameRecordOf(c.pair.frame, c.pair.size, c.pair.source),
                                               fv::toRecord(c.found, 0), c.segmentation, {c.features, {}, kContainer, {}});
  c.stored = f.corbaWorld->storeLook(look).segmentation.objects.size();
}

/// What the skill calls of one cycle put on the wire between this client
/// and the skills (client/skill_client/skill_calls.cpp sends these): CDR bytes of each
/// request's arguments and reply. The pixels stay in AcquireStereo's ring:
/// the skills of this benchmark's one `serve` read them in memory.
struct Payloads {
  double acquireReceived, roiSent, roiReceived, segmentSent, segmentReceived, featuresSent, featuresReceived;
  double total() const {
    return acquireReceived + roiSent + roiReceived + segmentSent + segmentReceived + featuresSent + featuresReceived;
  }
};

/// The CDR sizes of what the calls sent and got, from the same conversions.
Payloads payloadsOf(const CorbaCycle& c) {
  const fv::PairSource& pair = fv::CorbaSkills::pixelsOf(c.pair);
  const cv::Rect roi = c.found.rect;
  const cv::Rect band = fv::rightBandFor(roi);
  const V::Geometry geometry = fv::corba::toIdl(c.pair.geometry);
  // segment answers the segmentation without its masks and a handle, which
  // ExtractFeatures gets instead of the segmentation (segmentations by
  // reference: the masks stay in the skills' process).
  const V::SegmentationInput held = fv::CorbaSkills::inputOf(c.segmentation);
  V::HeldSegmentation answered;
  answered.ref = held.held();
  answered.segmented = fv::corba::toIdl(c.segmentation, fv::corba::WithMasks::No);
  V::FeatureList features;
  features.length(static_cast<CORBA::ULong>(c.features.size()));
  for (std::size_t k = 0; k < c.features.size(); ++k) features[k] = fv::corba::toIdl(c.features[k]);
  return {cdrBytes(*pair.heldInfo()),
          cdrBytes(pair.input(V::LEFT, cv::Rect({0, 0}, pair.size()), V::GRAY8)) + cdrBytes(geometry) +
              cdrBytes(kContainer) + cdrBytes(fv::corba::toIdl(std::optional<fv::ContainerLocator::Corners>(c.found.corners))),
          cdrBytes(fv::corba::toIdl(c.found)),
          cdrBytes(pair.input(V::LEFT, roi, V::BGR8)) + cdrBytes(fv::corba::toIdl(roi)) +
              cdrBytes(V::SegmentRequest{V::ROBUST, 20, false, {0, 0}, false}),
          cdrBytes(answered),
          cdrBytes(held) + cdrBytes(pair.input(V::RIGHT, band, V::BGR8)) + cdrBytes(fv::corba::toIdl(band)) +
              cdrBytes(geometry),
          cdrBytes(features)};
}

/// Wall ms per step, summed over the cycles run.
struct CorbaTimes {
  double acquire = 0, roi = 0, segment = 0, features = 0, store = 0;
  double total() const { return acquire + roi + segment + features + store; }
};

/// Runs `step`, adding its wall time to `total`.
template <class Step>
void timed(double& total, Step&& step) {
  const auto t = Clock::now();
  step();
  total += msSince(t);
}

/// One CORBA cycle, call by call, each step's wall time added to `times`.
void runCorbaCycle(Fixture& f, CorbaCycle& c, CorbaTimes& times) {
  timed(times.acquire, [&] { corbaAcquire(f, c); });
  timed(times.roi, [&] { corbaRoi(f, c); });
  timed(times.segment, [&] { corbaSegment(f, c); });
  timed(times.features, [&] { corbaFeatures(f, c); });
  timed(times.store, [&] { corbaStore(f, c); });
}

void BM_CycleCorba(benchmark::State& state) {
  Fixture& f = *fixture;
  CorbaTimes times;
  CorbaCycle c;
  const double serverBefore = processCpuMs(f.server->pid());
  for (auto _ : state) runCorbaCycle(f, c, times);
  const double serverCpu = processCpuMs(f.server->pid()) - serverBefore;
  const double n = static_cast<double>(state.iterations());
  state.counters["acquire_ms"] = times.acquire / n;
  state.counters["roi_ms"] = times.roi / n;
  state.counters["segment_ms"] = times.segment / n;
  state.counters["features_ms"] = times.features / n;
  state.counters["store_ms"] = times.store / n;
  state.counters["server_cpu_ms"] = serverCpu / n;
  state.counters["objects"] = static_cast<double>(c.stored);
  // Payloads of the last cycle (the same every cycle: a still scene).
  const Payloads wire = payloadsOf(c);
  state.counters["acquire_recv_B"] = wire.acquireReceived;
  state.counters["roi_sent_B"] = wire.roiSent;
  state.counters["roi_recv_B"] = wire.roiReceived;
  state.counters["segment_sent_B"] = wire.segmentSent;
  state.counters["segment_recv_B"] = wire.segmentReceived;
  state.counters["features_sent_B"] = wire.featuresSent;
  state.counters["features_recv_B"] = wire.featuresReceived;
  state.counters["cycle_wire_B"] = wire.total();
  state.SetLabel("roi " + std::to_string(c.found.rect.width) + "x" + std::to_string(c.found.rect.height));
}

// ---- the same cycle in process ----

using fv::bench::InProcessTimes;

/// One in-process cycle, each step's wall time added to `times`; returns
/// the objects stored and sets `rect` to the ROI.
std::size_t runInProcessCycle(Fixture& f, InProcessTimes& times, cv::Rect& rect) {
  const std::size_t stored = f.local->run(times, kContainer);
  rect = f.local->lastRoi();
  return stored;
}

void BM_CycleInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  InProcessTimes times;
  std::size_t stored = 0;
  cv::Rect rect;
  for (auto _ : state) stored = runInProcessCycle(f, times, rect);
  const double n = static_cast<double>(state.iterations());
  state.counters["acquire_ms"] = times.acquire / n;
  state.counters["roi_ms"] = times.roi / n;
  state.counters["segment+features_ms"] = times.cycle / n;
  state.counters["store_ms"] = times.store / n;
  state.counters["objects"] = static_cast<double>(stored);
  state.SetLabel("roi " + std::to_string(rect.width) + "x" + std::to_string(rect.height));
}

// The two cycles taken turn about, one of each an iteration: this
// machine's speed drifts by a third over minutes (a shared VM), and
// alternating puts both under the same drift, so the ratio is fair.
void BM_CycleInterleaved(benchmark::State& state) {
  Fixture& f = *fixture;
  InProcessTimes local;
  CorbaTimes remote;
  CorbaCycle c;
  cv::Rect rect;
  for (auto _ : state) {
    runInProcessCycle(f, local, rect);
    runCorbaCycle(f, c, remote);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["inprocess_ms"] = local.total() / n;
  state.counters["corba_ms"] = remote.total() / n;
  state.counters["corba_per_inprocess"] = remote.total() / local.total();
}

/// The fridge's ROI in `frame`, found from the remembered pose as a cycle does.
cv::Rect fridgeRoi(Fixture& f, const fv::StereoFrame& frame) {
  return fv::containerRoiStep(f.local->containers(), kContainer, frame.left, f.local->geometry()).rect;
}

// Segment and features apart, in process, for the split of runCycle.
void BM_SegmentInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.local->source().grab();
  const cv::Rect roi = fridgeRoi(f, frame);
  for (auto _ : state) benchmark::DoNotOptimize(fv::segment(frame.left, roi, fv::SegmentationOptions{}));
}

void BM_FeaturesInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.local->source().grab();
  const cv::Rect roi = fridgeRoi(f, frame);
  const fv::Segmentation seg = fv::segment(frame.left, roi, fv::SegmentationOptions{});
  const cv::Rect band = fv::rightBandFor(roi);
  for (auto _ : state) benchmark::DoNotOptimize(fv::stereoFeatures(seg, frame.left(roi), frame.right(band), band, f.local->geometry()));
}

/// The serve-a-drink scenario's classes by colour (its classify step in
/// short): the bench measures the reconstruction, not the classifier.
std::vector<std::string> fridgeClasses(const fv::Segmentation& seg) {
  std::vector<std::string> classes;
  bool handle = false;
  for (const fv::SegmentedObject& o : seg.objects) {
    std::string cls = o.colour == "green" ? "bottle" : o.colour == "blue" ? "glass" : "";
    if (o.colour == "red" && !handle) cls = "handle", handle = true;
    classes.push_back(cls);
  }
  return classes;
}

const std::vector<fv::ClassModel>& classModels() {
  static const std::vector<fv::ClassModel> models = fv::loadClassModels(fv::classDir());
  return models;
}

// Reconstruct in process: the step the servant runs, on the fridge's
// bottle, glass and handle (docs/results.md, "Reconstruction", cost).
void BM_ReconstructInProcess(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.local->source().grab();
  const cv::Rect roi = fridgeRoi(f, frame);
  const fv::Segmentation seg = fv::segment(frame.left, roi, fv::SegmentationOptions{});
  const cv::Rect band = fv::rightBandFor(roi);
  const auto features = fv::stereoFeatures(seg, frame.left(roi), frame.right(band), band, f.local->geometry());
  const std::vector<std::string> classes = fridgeClasses(seg);
  std::size_t shapes = 0;
  for (auto _ : state) {
    const auto out = fv::reconstructStep(seg, features, classes, classModels(), frame.left(roi), frame.right(band), band,
                                         f.local->geometry(), frame.mount);
    shapes = out.size();
    benchmark::DoNotOptimize(out);
  }
  state.counters["objects"] = static_cast<double>(shapes);
}

// Reconstruct over CORBA after one cycle's calls: the request (features,
// classes, models, the mount; the masks and pixels stay held) and the
// servant's work, as the Sequencer's reconstruct operation makes it.
void BM_ReconstructCorba(benchmark::State& state) {
  Fixture& f = *fixture;
  CorbaCycle c;
  CorbaTimes times;
  runCorbaCycle(f, c, times);
  const std::vector<std::string> classes = fridgeClasses(c.segmentation);
  const double serverBefore = processCpuMs(f.server->pid());
  std::size_t shapes = 0;
  for (auto _ : state)
    shapes = f.calls->reconstruct(c.pair, c.segmentation, c.features, classes, classModels(), {kFeaturesMs, 1, {}}).size();
  state.counters["server_cpu_ms"] = (processCpuMs(f.server->pid()) - serverBefore) / static_cast<double>(state.iterations());
  state.counters["objects"] = static_cast<double>(shapes);
}

/// One crossing of a cycle's masks, as the wire took it before segmentations
/// were held: encoded as runs where they were made, decoded where they were
/// used, the segmentation's other fields with them. Before, a cycle made
/// two crossings between the Sequencer and the skills (segment's reply,
/// extract's request) and a third to a remote World Model (storeLook);
/// now it makes none where the consumers share ClosedLoopSegment's
/// process, and one (held, withMasks) per other process that needs them.
void BM_MaskCrossing(benchmark::State& state) {
  Fixture& f = *fixture;
  const fv::StereoFrame frame = f.local->source().grab();
  const fv::Segmentation seg = fv::segment(frame.left, fridgeRoi(f, frame), fv::SegmentationOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(fv::corba::toSegmentation(fv::corba::toIdl(seg)));
  const double withMasks = cdrBytes(fv::corba::toIdl(seg));
  const double without = cdrBytes(fv::corba::toIdl(seg, fv::corba::WithMasks::No));
  state.counters["objects"] = static_cast<double>(seg.objects.size());
  state.counters["segmentation_B"] = withMasks;
  state.counters["masks_B"] = withMasks - without;
}

// Wall time decides the iteration count and is the figure to read; the CPU
// column is this (client) process's, every thread of it. The server's CPU
// time is the server_cpu_ms counter.
BENCHMARK(BM_CycleInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_CycleCorba)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_CycleInterleaved)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_SegmentInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_FeaturesInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructInProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReconstructCorba)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_MaskCrossing)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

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
      fridgeRoi(f, f.local->source().grab());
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
