#pragma once
// A CycleSkills a test scripts, for the Sequencer's logic without any
// process: it answers as the in-process skills do on a small made-up pair
// (a green square seen 4 px apart), except where a test scripted what the
// next calls of a skill do instead: fail with an error of a type, or take a
// while (longer than the call's timeout: OperationTimeout, as over CORBA).
// Connection faults heal as over CORBA (client/cycle/healing.hpp), in
// virtual time: no test waits out a heal window.
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "client/cycle/healing.hpp"
#include "client/cycle/local_skills.hpp"

namespace fv::test {

class ScriptedSkills : public CycleSkills {
 public:
  /// The skills' names, as the naming service knows them.
  static constexpr const char* kAcquire = "AcquireStereo";
  static constexpr const char* kRoi = "DefineROI";
  static constexpr const char* kSegment = "ClosedLoopSegment";
  static constexpr const char* kExtract = "ExtractFeatures";
  static constexpr const char* kReconstruct = "Reconstruct";

  ScriptedSkills() : local_(nullptr), healing_(Healing::Time{[this] { return now_; }, [this](auto d) { now_ += d; }}) {
    left_ = cv::Mat(96, 128, CV_8UC3, cv::Scalar(200, 200, 200));
    right_ = left_.clone();
    cv::rectangle(left_, cv::Rect(40, 20, 40, 50), cv::Scalar(40, 160, 60), cv::FILLED);
    cv::rectangle(right_, cv::Rect(36, 20, 40, 50), cv::Scalar(40, 160, 60), cv::FILLED);
    fridge_.name = "fridge";
    fridge_.rect = cv::Rect(20, 10, 90, 76);
    fridge_.corners = {cv::Point2d(20, 10), cv::Point2d(110, 10), cv::Point2d(110, 86), cv::Point2d(20, 86)};
    fridge_.inliers = 42;
    fridge_.confidence = 0.9;
  }

  /// The next `times` calls of `skill` throw `error`.
  template <class E>
  void fail(const std::string& skill, const E& error, int times = 1) {
    for (int k = 0; k < times; ++k) script_[skill].push_back([error](const CallBudget&) { throw error; });
  }
  /// The next call of `skill` takes `delay`; one beyond its timeout is
  /// OperationTimeout after the timeout, as omniORB's CORBA::TIMEOUT.
  void delay(const std::string& skill, std::chrono::milliseconds delay) {
    script_[skill].push_back([delay](const CallBudget& budget) {
      const std::chrono::milliseconds timeout(budget.timeoutMs);
      std::this_thread::sleep_for(std::min(delay, timeout));
      if (delay > timeout) throw OperationTimeout("no answer within the timeout");
    });
  }
  /// DefineROI finds no container (NotFound), as in an empty view.
  void noContainer(int times = 1) { fail(kRoi, NotFound("the fridge is not in view"), times); }

  Healing& healing() { return healing_; }
  /// Tries that reached `skill`, each try of a heal counted.
  int calls(const std::string& skill) const { return count(calls_, skill); }
  /// References of `skill` forgotten after a connection fault (re-resolved on the next try).
  int reResolutions(const std::string& skill) const { return count(forgotten_, skill); }
  /// The virtual time healing paused for.
  std::chrono::milliseconds paused() const {
    return std::chrono::duration_cast<std::chrono::milliseconds>(now_ - Healing::Clock::time_point{});
  }
  /// What DefineROI.fromContainer was told of the container's last place.
  const std::optional<ContainerLocator::Corners>& lastSeenGiven() const { return lastSeen_; }

  CyclePair acquire(const CallBudget& budget, std::chrono::milliseconds lease) override {
    leases_.push_back(lease);
    return run(kAcquire, budget, [&] {
      CyclePair pair = local_.adopt(left_, right_, RectifiedGeometry{500.0, 64.0, 48.0, 0.1});
      pair.frame.sequence = acquired_++;
      pair.source = kAcquire;
      return pair;
    });
  }
  /// Each pair released, by its sequence number.
  void release(const CyclePair& pair, const CallBudget&) override { released_.push_back(pair.frame.sequence); }
  const std::vector<std::uint64_t>& released() const { return released_; }
  /// The lease each acquire asked for.
  const std::vector<std::chrono::milliseconds>& leasesAsked() const { return leases_; }
  CyclePair adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) override {
    return local_.adopt(std::move(left), std::move(right), geometry);
  }
  ContainerRoi fromContainer(const CyclePair&, const std::string& container,
                             const std::optional<ContainerLocator::Corners>& lastSeen,
                             const CallBudget& budget) override {
    return run(kRoi, budget, [&] {
      lastSeen_ = lastSeen;
      ContainerRoi found = fridge_;
      found.name = container;
      return found;
    });
  }
  ClickRoi fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget& budget) override {
    return run(kRoi, budget, [&] { return local_.fromPixel(pair, pixel, budget); });
  }
  void forgetPose(const std::string&, const CallBudget& budget) override {
    run(kRoi, budget, [] { return 0; });
  }
  CycleSegmentation segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options, Masks masks,
                       const CallBudget& budget) override {
    return run(kSegment, budget, [&] {
      seeds_.push_back(options.seed);
      return local_.segment(pair, roi, options, masks, budget);
    });
  }
  std::vector<ObjectFeatures> extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                      const CallBudget& budget) override {
    return run(kExtract, budget, [&] { return local_.extract(pair, segmentation, budget); });
  }
  std::vector<ObjectShape> reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                       const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
                                       const std::vector<ClassModel>& models, const CallBudget& budget) override {
    return run(kReconstruct, budget,
               [&] { return local_.reconstruct(pair, segmentation, features, classes, models, budget); });
  }

  /// The seed of each segment call that was answered.
  const std::vector<std::optional<HueInterval>>& seeds() const { return seeds_; }

 private:
  using Scripted = std::function<void(const CallBudget&)>;

  static int count(const std::map<std::string, int>& counts, const std::string& skill) {
    const auto found = counts.find(skill);
    return found == counts.end() ? 0 : found->second;
  }

  /// One call of `skill`: healed as over CORBA; each try plays the next
  /// scripted step, if any, before answering.
  template <class Answer>
  auto run(const std::string& skill, const CallBudget& budget, Answer&& answer) -> decltype(answer()) {
    return healing_.run(
        skill, budget.attempts,
        [&] {
          ++calls_[skill];
          std::deque<Scripted>& next = script_[skill];
          if (!next.empty()) {
            const Scripted step = next.front();
            next.pop_front();
            step(budget);
          }
          return answer();
        },
        budget.onRetry, [&] { ++forgotten_[skill]; });
  }

  LocalSkills local_;
  cv::Mat left_, right_;
  ContainerRoi fridge_;
  std::uint64_t acquired_ = 0;
  std::vector<std::uint64_t> released_;
  std::vector<std::chrono::milliseconds> leases_;
  Healing::Clock::time_point now_{};
  Healing healing_;
  std::map<std::string, std::deque<Scripted>> script_;
  std::map<std::string, int> calls_, forgotten_;
  std::optional<ContainerLocator::Corners> lastSeen_;
  std::vector<std::optional<HueInterval>> seeds_;
};

}  // namespace fv::test
