#pragma once
// The monitor cycle in process, as the benchmarks take it for the reference
// the CORBA cycle is compared with: acquire a pair of the synthetic fridge,
// find the fridge (the pose remembered, as DefineROI does), segment and
// measure (skills/cycle/vision_cycle.hpp), store into a World Model of this
// process. One home for bench_cycle and bench_cross_host.
#include <chrono>
#include <memory>
#include <string>

#include "base/data_paths.hpp"
#include "camera/grab_ahead.hpp"
#include "camera/simulator/synthetic_source.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/sequencer/skill_calls.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/world_model.hpp"

namespace fv::bench {

/// Wall milliseconds per step, added up over the cycles run.
struct InProcessTimes {
  double acquire = 0, roi = 0, cycle = 0, store = 0;
  double total() const { return acquire + roi + cycle + store; }
};

class InProcessCycle {
 public:
  /// `source` as `serve --source` takes it (synthetic ones only: the pair
  /// is rendered once); the World Model is a file at `db`.
  /// `grabAhead` as `serve --grab-ahead`: the same acquisition as the
  /// AcquireStereo servant's (camera/grab_ahead.hpp), so both sides of a
  /// comparison get the look-ahead or neither does.
  InProcessCycle(const std::string& source, const std::string& db, std::chrono::milliseconds grabAhead = {})
      : world_(db) {
    ConfiguredSource configured = makeStereoSource(source);
    geometry_ = configured.geometry;
    source_ = std::move(configured.source);
    source_->open();
    grabber_ = std::make_unique<GrabAhead>(*source_, frames_, grabAhead);
    containers_ = loadContainerLocator(catalogueDir());
  }

  /// One cycle; its steps' wall times added to `times`. The objects stored.
  std::size_t run(InProcessTimes& times, const std::string& container = "fridge") {
    auto t = Clock::now();
    const GrabAhead::Acquired acquired = grabber_->acquire();
    const StereoFrame& frame = *acquired.frame;
    times.acquire += msSince(t);

    t = Clock::now();
    const ContainerRoi found = containerRoiStep(*containers_, container, frame.left, geometry_);
    lastRoi_ = found.rect;
    times.roi += msSince(t);

    t = Clock::now();
    const CycleResult result = runCycle(frame.left, frame.right, found.rect, geometry_);
    times.cycle += msSince(t);

    t = Clock::now();
    // The look whole, in one transaction, as the Sequencer stores it.
    LookRecord look;
    look.frame = frameRecordOf(frame, frame.left.size(), "synthetic");
    look.roi = toRecord(found, 0);
    look.segmentation = toRecord(result.segmentation, 0, std::nullopt);
    look.objects = objectRecords(result.segmentation, {result.features, {}, container});
    const std::size_t stored = world_.storeLook(look).segmentation.objects.size();
    times.store += msSince(t);
    return stored;
  }

  const cv::Rect& lastRoi() const { return lastRoi_; }
  StereoSource& source() { return *source_; }
  const RectifiedGeometry& geometry() const { return geometry_; }
  ContainerLocator& containers() { return *containers_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  }

  WorldModel world_;
  std::unique_ptr<StereoSource> source_;
  FrameStore frames_{4};
  std::unique_ptr<GrabAhead> grabber_;  ///< declared after what it grabs from and into
  RectifiedGeometry geometry_;
  std::shared_ptr<ContainerLocator> containers_;
  cv::Rect lastRoi_;
};

}  // namespace fv::bench
