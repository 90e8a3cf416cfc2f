#pragma once
// Where a servant's pixels come from (the IDL's ImageInput): inline from
// the request; from this process's FrameStore when the handle is its own
// (a view, no copy); else only the region needed, from the AcquireStereo
// that holds the pair, over CORBA. Every remote size and range is checked
// before a byte is touched (idl/corba/idl_conversions.hpp).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "camera/frame_store.hpp"
#include "camera/raw16.hpp"
#include "idl/friend_vision.hh"

namespace fv::corba {

/// How long a skill waits for the holder of its pair to answer (pixels,
/// raw rows) before the pair counts as gone.
constexpr unsigned long kHolderTimeoutMs = 10000;
/// How long a whole raw frame may take from its holder, however it is cut
/// into bands: a holder that answered 1-row bands every 1.5 s made one
/// segment take 60 s (issue 23).
constexpr unsigned long kFrameDeadlineMs = 15000;

/// `region` of one image of the pair `handle` of `store`, in `format`
/// (GRAY8 converted here). InvalidInput for a region outside the image,
/// FrameGone for a handle whose pair has left the ring. The answer may be a
/// view of the held pair (valid while `owner` lives).
struct HeldPixels {
  cv::Mat image;
  std::shared_ptr<const void> owner;
};
HeldPixels heldRegion(const FrameStore& store, std::uint64_t handle, ::FRIEND::Vision::ImageSide side,
                      const cv::Rect& region, ::FRIEND::Vision::PixelFormat format);

/// Rows [firstRow, firstRow + rows) of a raw frame for the wire.
::FRIEND::Vision::RawStereoFrame toIdl(const RawStereo& raw, int firstRow, int rows);
/// A raw frame from the wire, band by band, every size checked before a
/// byte is read (InvalidInput naming what is wrong): the frame's size and
/// decoding from its first band, then each band's rows where they belong.
Raw16Bands rawBandsFor(const ::FRIEND::Vision::RawStereoFrame& first);
void addRawBand(Raw16Bands& bands, const ::FRIEND::Vision::RawStereoFrame& band);

/// Pairs another process holds, fetched whole as their raw frame, once,
/// and decoded here for every skill of this process: the three skills of a
/// cycle on a host without the camera move one raw pair (1.5 MB), not three
/// regions of BGR (3.2 MB). The last `capacity` pairs are kept. A frame is
/// fetched in bands of kBandRows rows (AcquireStereo.rawRows), each
/// demosaiced while the next crosses the wire.
///
/// Once a pair has come from a holder, this follows its ring: each pair
/// that enters it (AcquireStereo.awaitNewer) is fetched and decoded at
/// once, so with the camera's look-ahead (camera/grab_ahead.hpp) the next
/// cycle's pair crosses the wire while this cycle runs. It fetches at most
/// kAhead pairs more than the skills asked for: a holder whose ring fills
/// as fast as it is asked made one request follow it for 5 s, 273
/// awaitNewer and 1096 rawRows calls (issue 23, finding 6). Following ends
/// when no skill has asked for a pair for kIdle, when the holder cannot be
/// reached, or at stop(); the next pair asked for starts it again.
class RemoteFrames {
 public:
  explicit RemoteFrames(std::size_t capacity = 4) : capacity_(capacity) {}
  ~RemoteFrames() { stop(); }
  RemoteFrames(const RemoteFrames&) = delete;
  RemoteFrames& operator=(const RemoteFrames&) = delete;

  static constexpr std::chrono::milliseconds kIdle{5000};
  /// Pairs fetched by the follower since a skill last asked for one: the
  /// next cycle's.
  static constexpr int kAhead = 1;
  static constexpr unsigned long kBandRows = 192;  ///< a quarter of a Bumblebee2 frame
  /// Raw frames fetched at once by this process; more wait their turn (up
  /// to a frame's deadline). The skills and the follower need one at a
  /// time; twelve callers naming 8 Mpx frames took 1.2 GB (issue 23).
  static constexpr int kMaxFetches = 2;

  /// The pair `ref` names, with at least its `side` decoded (the left
  /// image comes first: the right one may still be on its way), or null
  /// when its holder has no raw frame (the caller fetches regions
  /// instead). FrameGone as pixels().
  std::shared_ptr<const StereoFrame> pair(const ::FRIEND::Vision::FrameRef& ref, ::FRIEND::Vision::ImageSide side);
  /// Whether the pair `ref` names is decoded here already, both images.
  bool holds(const ::FRIEND::Vision::FrameRef& ref);
  /// Ends the following; called before the ORB goes.
  void stop();

 private:
  /// A pair held here or on its way: null when its holder has no raw
  /// frame. `left` is ready once the left image is decoded (the frame then
  /// has no right one), `whole` once both are.
  using Pending = std::shared_future<std::shared_ptr<const StereoFrame>>;
  /// Keyed by the holder's reference as well as the ring and the handle:
  /// a caller can name any ring and handle with a holder of its own, and a
  /// pair fetched from that holder must not be answered for the real one's
  /// (a probe filled this cache with its own pixels, issue 23).
  struct Entry {
    std::string key;
    ::FRIEND::Vision::AcquireStereo_var holder;
    Pending left, whole;
    bool names(const std::string& k, const ::FRIEND::Vision::FrameRef& ref) const {
      return key == k && holder->_is_equivalent(ref.source.in());
    }
  };
  using Clock = std::chrono::steady_clock;

  /// The entry of `ref`, fetched now if there is none (errors in it, and
  /// not remembered).
  Entry fetched(const ::FRIEND::Vision::FrameRef& ref);
  /// The pair fetched band by band and decoded, `leftDone` told of the
  /// left image first; null when its holder has no raw frame.
  static std::shared_ptr<const StereoFrame> fetchDecoded(const ::FRIEND::Vision::FrameRef& ref,
                                                         const std::function<void(const cv::Mat&)>& leftDone);
  void forget(const ::FRIEND::Vision::FrameRef& ref);
  /// One of the kMaxFetches fetches, held while it lives; FrameGone when
  /// none came free within a frame's deadline.
  class FetchSlot {
   public:
    FetchSlot(RemoteFrames& frames, const ::FRIEND::Vision::FrameRef& ref);
    ~FetchSlot();
    FetchSlot(const FetchSlot&) = delete;
    FetchSlot& operator=(const FetchSlot&) = delete;

   private:
    RemoteFrames& frames_;
  };
  void follow(const ::FRIEND::Vision::FrameRef& from);
  void followLoop(::FRIEND::Vision::AcquireStereo_var source, std::string store, unsigned long long after);
  /// Whether the follower may fetch another pair: fewer than kAhead are
  /// unasked for, waiting up to `within` for a skill's ask.
  bool mayFetchAhead(std::chrono::milliseconds within);

  std::size_t capacity_;
  std::mutex mutex_;  ///< guards entries_; a second asker of a pair waits for its fetch, not the lock
  std::deque<Entry> entries_;

  std::mutex fetchMutex_;  ///< guards fetching_
  std::condition_variable fetchEnded_;
  int fetching_ = 0;

  std::mutex followMutex_;  ///< guards the follower thread's start and stop
  std::thread follower_;
  std::atomic<bool> following_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<Clock::rep> lastAsked_{0};
  std::mutex askedMutex_;  ///< guards ahead_ with asked_
  std::condition_variable asked_;  ///< a skill asked for a pair, or stop()
  int ahead_ = 0;  ///< pairs the follower fetched since a skill last asked for one
};

class FrameAccess {
 public:
  /// `local`: the FrameStore of this process's AcquireStereo, if it serves
  /// one; `remote`: the raw pairs fetched for this process's skills.
  explicit FrameAccess(std::shared_ptr<const FrameStore> local = nullptr,
                       std::shared_ptr<RemoteFrames> remote = nullptr)
      : local_(std::move(local)), remote_(std::move(remote)) {}

  /// The pixels of `input`; `what` names it in messages. A held region is
  /// read in memory when its store is `local`, else fetched from its
  /// holder (FrameGone when the holder does not have it or cannot be
  /// reached). With `remote`, a pair whose holder has its raw frame is
  /// fetched whole once and decoded here. An inline image is a view of the
  /// request's bytes.
  HeldPixels resolve(const ::FRIEND::Vision::ImageInput& input, const char* what) const;

 private:
  HeldPixels fetchRegion(const ::FRIEND::Vision::HeldRegion& held, const char* what) const;

  std::shared_ptr<const FrameStore> local_;
  std::shared_ptr<RemoteFrames> remote_;
};

}  // namespace fv::corba
