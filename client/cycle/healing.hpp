#pragma once
// How a call heals from connection faults (docs/architecture.md, The
// Sequencer): the reference is forgotten (the next try re-resolves the
// name), a growing pause, and another try, for the call's attempts and for
// a time to heal in (`within`), whichever lasts longer; then the call fails
// with RuntimeFailure. Every skill operation is idempotent, so a retry is
// safe. The clock and the pause can be a test's own.
#include <chrono>
#include <functional>
#include <string>

#include "client/cycle/skill_errors.hpp"

namespace fv {

class Healing {
 public:
  using Clock = std::chrono::steady_clock;
  /// Where time comes from and how a pause is made.
  struct Time {
    std::function<Clock::time_point()> now;
    std::function<void(std::chrono::milliseconds)> pause;
  };
  using Notify = std::function<void(const std::string&)>;

  Healing();  ///< the steady clock and a sleep
  explicit Healing(Time time) : time_(std::move(time)) {}

  /// Connection faults are retried for at least `window` after a call's
  /// first one (besides its attempts). Zero (the default): attempts only.
  void within(std::chrono::milliseconds window) { window_ = window; }

  /// Runs `call` until it throws no ConnectionFault. After each fault:
  /// `forget` (the reference goes), then RuntimeFailure when the attempts
  /// and the window are both spent, else `onRetry` is told and a pause of
  /// 200 ms, 400 ms, 800 ms, then 1 s (quick for a blip; a restarted server
  /// is found within a second of its READY).
  template <class Call>
  auto run(const std::string& skill, int attempts, Call&& call, const Notify& onRetry,
           const std::function<void()>& forget) -> decltype(call()) {
    Clock::time_point firstFault;
    for (int attempt = 1;; ++attempt) {
      try {
        return call();
      } catch (const ConnectionFault& fault) {
        if (attempt == 1) firstFault = time_.now();
        if (forget) forget();
        giveUpOrPause(skill, {attempt, attempts, firstFault}, fault.what(), onRetry);
      }
    }
  }

 private:
  struct Attempt {
    int number, of;
    Clock::time_point firstFault;
  };
  void giveUpOrPause(const std::string& skill, Attempt attempt, const std::string& fault, const Notify& onRetry);

  Time time_;
  std::chrono::milliseconds window_{0};
};

}  // namespace fv
