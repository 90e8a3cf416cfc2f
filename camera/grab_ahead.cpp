#include "camera/grab_ahead.hpp"

#include <string>

#include "camera/thread_priority.hpp"

namespace fv {

GrabAhead::GrabAhead(StereoSource& source, FrameStore& store, std::chrono::milliseconds maxAge)
    : source_(source), store_(store), maxAge_(maxAge) {
  if (maxAge.count() < 0 || maxAge > kMaxAge)
    throw InvalidInput("a look-ahead pair may be 1 to " + std::to_string(kMaxAge.count()) +
                       " ms old (0: no look-ahead), got " + std::to_string(maxAge.count()) + " ms");
  if (maxAge_.count() > 0) loop_ = std::thread([this] {
      runThisThreadAheadOfNeed();  // the caller's cycle comes first
      lookAheadLoop();
    });
}

GrabAhead::~GrabAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (loop_.joinable()) loop_.join();
}

GrabAhead::Acquired GrabAhead::grabNow() {
  if (!source_.isOpen()) source_.open();
  StereoFrame frame = source_.grab();
  Acquired out;
  out.handle = store_.put(std::move(frame));
  out.frame = store_.get(out.handle);
  return out;
}

GrabAhead::Acquired GrabAhead::acquire() {
  if (maxAge_.count() == 0) return grabNow();
  std::unique_lock<std::mutex> lock(mutex_);
  // The source is the loop's while it grabs; wait for that pair.
  changed_.wait(lock, [&] { return !grabbing_; });
  std::unique_ptr<Ahead> ahead = std::move(ahead_);
  Acquired answer;
  if (ahead && Clock::now() - ahead->taken <= maxAge_) {
    answer = ahead->pair;
  } else {
    // None ahead (the first call, a failed or stale look-ahead): now, with
    // the lock held so the loop cannot start a grab meanwhile.
    answer = grabNow();
  }
  wanted_ = true;
  changed_.notify_all();
  return answer;
}

void GrabAhead::lookAheadLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return wanted_ || stopping_; });
    if (stopping_) return;
    wanted_ = false;
    grabbing_ = true;
    lock.unlock();
    std::unique_ptr<Ahead> next;
    try {
      next = std::make_unique<Ahead>(Ahead{grabNow(), Clock::now()});
    } catch (const std::exception&) {
      // Not kept: acquire() grabs now, and the error, if it lasts, is its.
    }
    lock.lock();
    grabbing_ = false;
    ahead_ = std::move(next);
    changed_.notify_all();
  }
}

}  // namespace fv
