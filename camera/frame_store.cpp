#include "camera/frame_store.hpp"

#include <unistd.h>

#include <chrono>

namespace fv {
namespace {

/// host name, pid and start time: two servers, or one restarted, never
/// share an id, so a skill never reads another ring's frame by mistake.
std::string uniqueStoreId() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::string(host) + ":" + std::to_string(::getpid()) + ":" +
         std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
}

}  // namespace

FrameStore::FrameStore(std::size_t capacity) : id_(uniqueStoreId()), capacity_(capacity) {
  if (capacity < 1 || capacity > kMaxCapacity)
    throw InvalidInput("a frame ring holds 1 to " + std::to_string(kMaxCapacity) + " pairs, got " +
                       std::to_string(capacity));
}

std::uint64_t FrameStore::put(StereoFrame frame) {
  auto held = std::make_shared<const StereoFrame>(std::move(frame));
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t handle = next_++;
  ring_.push_back({handle, std::move(held)});
  while (ring_.size() > capacity_) ring_.pop_front();
  added_.notify_all();
  return handle;
}

std::optional<std::uint64_t> FrameStore::newestAfter(std::uint64_t after, std::chrono::milliseconds wait) const {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool came = added_.wait_for(lock, wait, [&] { return !ring_.empty() && ring_.back().handle > after; });
  if (!came) return std::nullopt;
  return ring_.back().handle;
}

std::shared_ptr<const StereoFrame> FrameStore::get(std::uint64_t handle) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Held& h : ring_)
    if (h.handle == handle) return h.frame;
  const std::string held = ring_.empty() ? "none"
                                         : std::to_string(ring_.front().handle) + ".." +
                                               std::to_string(ring_.back().handle);
  throw FrameGone("frame " + std::to_string(handle) + " is not held: it has left the ring of " +
                  std::to_string(capacity_) + " pairs (held: " + held + ")");
}

}  // namespace fv
