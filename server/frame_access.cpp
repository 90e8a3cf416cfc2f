#include "server/frame_access.hpp"

#include <algorithm>
#include <chrono>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>

#include <opencv2/imgproc.hpp>

#include "camera/raw16.hpp"
#include "camera/thread_priority.hpp"

#include "base/rect_text.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

namespace {

/// 64-bit arithmetic: a remote x of 2^31 - 50 must not wrap into the image.
void requireInside(const cv::Rect& r, const cv::Size& size, const char* image) {
  const long long right = 1ll * r.x + r.width, bottom = 1ll * r.y + r.height;
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || right > size.width || bottom > size.height)
    throw WireRefusal(V::OUTSIDE_IMAGE, "region", "", "region " + toString(r) + " is not inside the " + std::to_string(size.width) + "x" +
                       std::to_string(size.height) + " " + image + " image");
}

const char* sideName(V::ImageSide side) { return side == V::LEFT ? "left" : "right"; }

/// `region` of one image of `frame`, in `format`; a BGR8 answer is a view
/// that `frame` keeps alive.
HeldPixels cutRegion(std::shared_ptr<const StereoFrame> frame, V::ImageSide side, const cv::Rect& region,
                    V::PixelFormat format) {
  if (side != V::LEFT && side != V::RIGHT) throw WireRefusal(V::BAD_VALUE, "side", "", "unknown image side " + std::to_string(int(side)));
  if (format != V::BGR8 && format != V::GRAY8)
    throw WireRefusal(V::BAD_VALUE, "format", "", "unknown pixel format " + std::to_string(int(format)));
  const cv::Mat& image = side == V::LEFT ? frame->left : frame->right;
  requireInside(region, image.size(), sideName(side));
  if (format == V::BGR8) return {image(region), std::move(frame)};
  cv::Mat grey;
  cv::cvtColor(image(region), grey, cv::COLOR_BGR2GRAY);
  return {grey, nullptr};
}

}  // namespace

HeldPixels heldRegion(const FrameStore& store, std::uint64_t handle, V::ImageSide side, const cv::Rect& region,
                      V::PixelFormat format) {
  return cutRegion(store.get(handle), side, region, format);
}

V::RawStereoFrame toIdl(const RawStereo& raw, int firstRow, int rows) {
  V::RawStereoFrame out;
  out.width = raw.bytes.cols;
  out.height = rows;
  out.firstRow = firstRow;
  out.frameHeight = raw.bytes.rows;
  out.tile = toIdl(parseBayerTile(raw.tile));
  out.method = toIdl(parseBayerMethod(raw.method));
  out.firstIsLeft = raw.firstIsLeft;
  const std::size_t rowBytes = raw.bytes.cols * raw.bytes.elemSize();
  out.data.length(static_cast<CORBA::ULong>(rowBytes * rows));
  for (int y = 0; y < rows; ++y)
    std::memcpy(out.data.get_buffer() + y * rowBytes, raw.bytes.ptr(firstRow + y), rowBytes);
  return out;
}

Raw16Bands rawBandsFor(const V::RawStereoFrame& first) {
  const unsigned long w = first.width, h = first.frameHeight;
  if (w == 0 || h == 0 || exceedsImageLimits(w, h))
    throw WireRefusal(V::TOO_LARGE, "raw frame", std::to_string(wireLimits().maxImagePixels) + " pixels", "a raw frame of " + sizeText(w, h) + ": expected 1.." + std::to_string(wireLimits().maxImageSide) +
                       " a side and at most " + std::to_string(wireLimits().maxImagePixels) + " pixels");
  // Nothing is allocated for the size claimed: Raw16Bands grows with the rows that come.
  const Raw16Decoding decoding{toTile(first.tile), toMethod(first.method),
                               static_cast<bool>(first.firstIsLeft)};
  return Raw16Bands(static_cast<int>(w), static_cast<int>(h), decoding);
}

void addRawBand(Raw16Bands& bands, const V::RawStereoFrame& band) {
  const unsigned long w = band.width, h = band.height, frameH = band.frameHeight;
  const std::string what = "a raw band of " + sizeText(w, h) + " from row " + std::to_string(band.firstRow);
  if (w != static_cast<unsigned long>(bands.width()) || frameH != static_cast<unsigned long>(bands.height()))
    throw WireRefusal(V::INCONSISTENT, "raw band", "", what + " of a " + sizeText(w, frameH) + " frame: expected one of the " +
                       sizeText(bands.width(), bands.height()) + " frame begun");
  if (band.firstRow != static_cast<unsigned long>(bands.rowsArrived()) || h == 0 || h > frameH - band.firstRow)
    throw WireRefusal(V::INCONSISTENT, "raw band", "", what + ": expected rows from " + std::to_string(bands.rowsArrived()) + " within the frame's " +
                       std::to_string(frameH));
  if (band.data.length() != 2ull * w * h)
    throw WireRefusal(V::SIZE_MISMATCH, "raw band", "", what + " has " + std::to_string(band.data.length()) + " bytes, expected " +
                       std::to_string(2ull * w * h));
  if (toTile(band.tile) != bands.decoding().tile || toMethod(band.method) != bands.decoding().method ||
      static_cast<bool>(band.firstIsLeft) != bands.decoding().firstIsLeft)
    throw WireRefusal(V::INCONSISTENT, "raw band", "", what + ": its tile, method or sensor order differs from the frame's first band");
  bands.add(cv::Mat(static_cast<int>(h), static_cast<int>(w), CV_8UC2, const_cast<CORBA::Octet*>(band.data.get_buffer())));
}

namespace {
std::string keyOf(const V::FrameRef& ref) { return std::string(ref.store.in()) + "#" + std::to_string(ref.id); }

/// The pair with only `left` decoded yet.
std::shared_ptr<const StereoFrame> leftOnly(const cv::Mat& left) {
  auto frame = std::make_shared<StereoFrame>();
  frame->left = left;
  return frame;
}
}  // namespace

std::shared_ptr<const StereoFrame> RemoteFrames::pair(const V::FrameRef& ref, V::ImageSide side) {
  lastAsked_ = Clock::now().time_since_epoch().count();
  {
    std::lock_guard<std::mutex> lock(askedMutex_);
    ahead_ = 0;
  }
  asked_.notify_all();
  const Entry entry = fetched(ref);
  std::shared_ptr<const StereoFrame> frame = (side == V::LEFT ? entry.left : entry.whole).get();
  if (frame) follow(ref);
  return frame;
}

bool RemoteFrames::holds(const V::FrameRef& ref) {
  const std::string key = keyOf(ref);
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_)
    if (e.names(key, ref)) {
      if (e.whole.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
      try {
        return e.whole.get() != nullptr;
      } catch (...) {
        return false;  // a failed fetch, about to be forgotten
      }
    }
  return false;
}

RemoteFrames::Entry RemoteFrames::fetched(const V::FrameRef& ref) {
  const std::string key = keyOf(ref);
  using Promise = std::promise<std::shared_ptr<const StereoFrame>>;
  Promise left, whole;
  const Entry entry{key, V::AcquireStereo::_duplicate(ref.source.in()), left.get_future().share(),
                    whole.get_future().share()};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_)
      if (e.names(key, ref)) return e;  // held, or on its way: wait for that one only
    entries_.push_back(entry);
    while (entries_.size() > capacity_) entries_.pop_front();
  }
  // Outside the lock: a skill asking for a pair already here is not held up
  // by the fetch of the next one.
  bool leftSet = false;
  try {
    const FetchSlot slot(*this, ref);
    std::shared_ptr<const StereoFrame> frame = fetchDecoded(ref, [&](const cv::Mat& leftImage) {
      left.set_value(leftOnly(leftImage));
      leftSet = true;
    });
    if (!leftSet) left.set_value(nullptr);  // no raw frame: regions, then (remembered for this pair)
    leftSet = true;
    whole.set_value(std::move(frame));
  } catch (...) {
    if (!leftSet) left.set_exception(std::current_exception());
    whole.set_exception(std::current_exception());
    forget(ref);  // not remembered: the next asker tries again
  }
  return entry;
}

RemoteFrames::FetchSlot::FetchSlot(RemoteFrames& frames, const V::FrameRef& ref) : frames_(frames) {
  std::unique_lock<std::mutex> lock(frames_.fetchMutex_);
  if (!frames_.fetchEnded_.wait_for(lock, std::chrono::milliseconds(kFrameDeadlineMs),
                                    [&] { return frames_.fetching_ < kMaxFetches; }))
    throw FrameGone("frame " + std::to_string(ref.id) + " of " + ref.store.in() + ": " + std::to_string(kMaxFetches) +
                    " other raw frames were being fetched for " + std::to_string(kFrameDeadlineMs) + " ms");
  ++frames_.fetching_;
}

RemoteFrames::FetchSlot::~FetchSlot() {
  {
    std::lock_guard<std::mutex> lock(frames_.fetchMutex_);
    --frames_.fetching_;
  }
  frames_.fetchEnded_.notify_one();
}

std::shared_ptr<const StereoFrame> RemoteFrames::fetchDecoded(const V::FrameRef& ref,
                                                              const std::function<void(const cv::Mat&)>& leftDone) {
  // A holder that stops answering must not hold the skills that wait for
  // this pair (and the follower) for ever; the reference is the one the
  // holder's answer carried, with no timeout of its own.
  using Band = std::unique_ptr<V::RawStereoFrame>;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(kFrameDeadlineMs);
  const std::string frameName = "frame " + std::to_string(ref.id) + " of " + ref.store.in();
  // Each band within what is left of the frame's deadline, not a full
  // holder timeout of its own.
  const auto fetchRows = [&ref, until, &frameName](CORBA::ULong first) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0)
      throw FrameGone(frameName + ": its holder did not give the whole raw frame within " +
                      std::to_string(kFrameDeadlineMs) + " ms");
    omniORB::setClientCallTimeout(ref.source.in(),
                                  static_cast<CORBA::ULong>(std::min<long long>(left.count(), kHolderTimeoutMs)));
    return Band(ref.source->rawRows(ref, first, kBandRows));
  };
  // A band of fewer rows than asked before the frame's end makes the
  // fetch the holder's to draw out: refused.
  const auto requireWholeBand = [&frameName](const V::RawStereoFrame& band) {
    const unsigned long asked = std::min<unsigned long>(kBandRows, band.frameHeight - std::min(band.firstRow, band.frameHeight));
    if (band.height < asked)
      throw FrameGone(frameName + ": its holder answered " + std::to_string(band.height) + " rows from row " +
                      std::to_string(band.firstRow) + " of the " + std::to_string(asked) + " asked");
  };
  Band band;
  try {
    band = fetchRows(0);
  } catch (const V::NotFound&) {
    return nullptr;  // no raw frame at its holder
  }
  using Side = Raw16Bands::Side;
  Raw16Bands bands = rawBandsFor(*band);
  for (;;) {
    requireWholeBand(*band);
    addRawBand(bands, *band);
    // The next band crosses the wire while this one is demosaiced; once
    // the frame is whole its left image is handed out before the right one
    // is done (DefineROI and segment need the left one alone).
    std::future<Band> next;
    if (!bands.complete()) next = std::async(std::launch::async, fetchRows, static_cast<CORBA::ULong>(bands.rowsArrived()));
    bands.decodeArrived(Side::Left);
    if (bands.complete()) leftDone(bands.image(Side::Left));
    bands.decodeArrived(Side::Right);
    if (bands.complete()) break;
    try {
      band = next.get();
    } catch (const V::NotFound&) {
      throw FrameGone(frameName + ": its holder gave raw rows up to " + std::to_string(bands.rowsArrived()) + ", then none");
    }
  }
  auto frame = std::make_shared<StereoFrame>();
  frame->left = bands.image(Side::Left);
  frame->right = bands.image(Side::Right);
  return frame;
}

void RemoteFrames::forget(const V::FrameRef& ref) {
  const std::string key = keyOf(ref);
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto e = entries_.begin(); e != entries_.end(); ++e)
    if (e->names(key, ref)) {
      entries_.erase(e);
      return;
    }
}

void RemoteFrames::follow(const V::FrameRef& from) {
  std::lock_guard<std::mutex> lock(followMutex_);
  if (following_ || stopping_) return;
  if (follower_.joinable()) follower_.join();  // one that ended by itself
  following_ = true;
  follower_ = std::thread(&RemoteFrames::followLoop, this, V::AcquireStereo::_duplicate(from.source.in()),
                          std::string(from.store.in()), from.id);
}

void RemoteFrames::followLoop(V::AcquireStereo_var source, std::string store, unsigned long long after) {
  constexpr CORBA::ULong kWaitMs = 200;  // how soon stop() and the idle check are seen
  runThisThreadAheadOfNeed();  // a skill answering now comes before the next pair
  omniORB::setClientCallTimeout(source.in(), kWaitMs + kHolderTimeoutMs);
  try {
    while (!stopping_ && Clock::now().time_since_epoch().count() - lastAsked_.load() <
                             std::chrono::duration_cast<Clock::duration>(kIdle).count()) {
      if (!mayFetchAhead(std::chrono::milliseconds(kWaitMs))) continue;
      V::FrameRef_var next;
      if (!source->awaitNewer(after, kWaitMs, next.out())) continue;
      after = next->id;
      if (store != next->store.in()) break;  // the holder restarted: its pairs are another ring's
      fetched(next.in()).whole.get();
      std::lock_guard<std::mutex> lock(askedMutex_);
      ++ahead_;
    }
  } catch (const CORBA::Exception&) {
    // The holder is gone or restarted: the next pair asked for follows anew.
  } catch (const std::exception&) {
    // A pair that left the ring or would not decode: the skill that asks for
    // it gets the error itself.
  }
  following_ = false;
}

bool RemoteFrames::mayFetchAhead(std::chrono::milliseconds within) {
  std::unique_lock<std::mutex> lock(askedMutex_);
  return asked_.wait_for(lock, within, [&] { return ahead_ < kAhead || stopping_; }) && !stopping_;
}

void RemoteFrames::stop() {
  std::lock_guard<std::mutex> lock(followMutex_);
  {
    std::lock_guard<std::mutex> asking(askedMutex_);
    stopping_ = true;
  }
  asked_.notify_all();
  if (follower_.joinable()) follower_.join();
}

HeldPixels FrameAccess::resolve(const V::ImageInput& input, const char* what) const {
  if (input._d() == V::INLINE_IMAGE) return {toMat(input.pixels(), what), nullptr};
  if (input._d() != V::HELD_REGION) throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + ": unknown image kind " + std::to_string(int(input._d())));
  const V::HeldRegion& held = input.held();
  const cv::Rect region = toRect(held.region);
  // A store's name is an id of a few dozen bytes: a longer one is refused
  // by its length, so that no reason below echoes 30 MB back.
  toName(held.frame.store.in(), "a held frame's store");
  if (local_ && local_->id() == held.frame.store.in())
    return heldRegion(*local_, held.frame.id, held.side, region, held.format);
  return fetchRegion(held, what);
}

HeldPixels FrameAccess::fetchRegion(const V::HeldRegion& held, const char* what) const {
  const cv::Rect region = toRect(held.region);
  const std::string frame = "frame " + std::to_string(held.frame.id) + " of " + held.frame.store.in();
  if (CORBA::is_nil(held.frame.source)) throw FrameGone(std::string(what) + ": " + frame + " names no holder");
  try {
    omniORB::setClientCallTimeout(held.frame.source.in(), kHolderTimeoutMs);
    // The whole pair as its raw frame, once for every skill of this process;
    // else only the region.
    if (remote_)
      if (std::shared_ptr<const StereoFrame> pair = remote_->pair(held.frame, held.side))
        return cutRegion(std::move(pair), held.side, region, held.format);
    std::shared_ptr<V::Image> pixels(held.frame.source->pixels(held.frame, held.side, held.region, held.format));
    const cv::Mat image = toMat(*pixels, what);
    if (image.size() != region.size() || (held.format == V::GRAY8) != (image.channels() == 1))
      throw WireRefusal(V::SIZE_MISMATCH, what, "", std::string(what) + ": the holder of " + frame + " answered a " +
                         std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image for " +
                         toString(region));
    return {image, std::move(pixels)};
  } catch (const V::FrameGone& e) {
    throw FrameGone(std::string(what) + ": " + e.info.reason.in());
  } catch (const V::InvalidArgument& e) {
    throw WireRefusal(e.info.code, what, e.info.limit.in(), std::string(what) + ": " + e.info.reason.in());
  } catch (const CORBA::SystemException& e) {
    throw V::FrameGone(errorInfo(V::HOLDER_UNREACHABLE,
                                 std::string(what) + ": the AcquireStereo holding " + frame + " cannot be reached (" +
                                     e._name() + ")",
                                 what));
  }
}

}  // namespace fv::corba
