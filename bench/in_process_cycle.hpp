#pragma once
// The monitor cycle in process, as the benchmarks take it for the reference
// the CORBA cycle is compared with: acquire a pair of the synthetic fridge,
// find the fridge (the pose remembered, as DefineROI does), segment and
// measure (client/cycle/local_skills.hpp: the steps of
// skills/cycle/vision_cycle.hpp), store into a World Model of this
// process. One home for bench_cycle and bench_cross_host.
#include <chrono>
#include <memory>
#include <string>

#include "base/data_paths.hpp"
#include "camera/simulator/synthetic_source.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/cycle/local_skills.hpp"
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
      : world_(db), configured_(makeStereoSource(source)) {
    configured_.source->open();
    skills_ = std::make_unique<LocalSkills>(loadContainerLocator(catalogueDir()), *configured_.source,
                                            configured_.geometry, grabAhead);
  }

  /// One cycle; its steps' wall times added to `times`. The objects stored.
  std::size_t run(InProcessTimes& times, const std::string& container = "fridge") {
    const CallBudget budget;
    auto t = Clock::now();
    const CyclePair pair = skills_->acquire(budget, kCycleLease);
    times.acquire += msSince(t);

    t = Clock::now();
    const ContainerRoi found = skills_->fromContainer(pair, container, std::nullopt, budget);
    lastRoi_ = found.rect;
    times.roi += msSince(t);

    t = Clock::now();
    CycleSegmentation segmentation = skills_->segment(pair, found.rect, SegmentationOptions{}, Masks::Held, budget);
    std::vector<ObjectFeatures> features = skills_->extract(pair, segmentation, budget);
    const CycleResult result{std::move(segmentation), std::move(features)};
    times.cycle += msSince(t);

    t = Clock::now();
    // The look whole, in one transaction, as the Sequencer stores it.
    const LookRecord look = lookRecordOf(frameRecordOf(pair.frame, pair.size, "synthetic"), toRecord(found, 0),
                                         result.segmentation, {result.features, {}, container, {}});
    const std::size_t stored = world_.storeLook(look).segmentation.objects.size();
    times.store += msSince(t);
    return stored;
  }

  const cv::Rect& lastRoi() const { return lastRoi_; }
  StereoSource& source() { return *configured_.source; }
  const RectifiedGeometry& geometry() const { return configured_.geometry; }
  ContainerLocator& containers() { return skills_->containers(); }

 private:
  using Clock = std::chrono::steady_clock;
  static double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  }

  WorldModel world_;
  ConfiguredSource configured_;
  std::unique_ptr<LocalSkills> skills_;  ///< declared after the source it grabs from
  cv::Rect lastRoi_;
};

}  // namespace fv::bench
