#include "client/cycle/healing.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

namespace fv {

namespace {

std::string oneDecimal(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

}  // namespace

Healing::Healing()
    : time_{[] { return Clock::now(); }, [](std::chrono::milliseconds pause) { std::this_thread::sleep_for(pause); }} {}

void Healing::giveUpOrPause(const std::string& skill, Attempt attempt, const std::string& fault,
                            const Notify& onRetry) {
  const auto spent = time_.now() - attempt.firstFault;
  const std::string seconds = oneDecimal(std::chrono::duration<double>(spent).count());
  if (attempt.number >= attempt.of && spent >= window_)
    throw RuntimeFailure(skill + " is unreachable after " + std::to_string(attempt.number) + " attempts in " + seconds +
                         " s: " + fault);
  if (onRetry)
    onRetry(fault + "; re-resolving " + skill + " and retrying (attempt " + std::to_string(attempt.number + 1) + ", " +
            seconds + " s after the first fault)");
  time_.pause(std::chrono::milliseconds(std::min(100 << std::min(attempt.number, 4), 1000)));
}

}  // namespace fv
