#pragma once
// A frame holder of a hostile caller's own, for the tests and the attack
// benchmark: named in a FrameRef (with the camera's ring and handle, or
// any), it answers with the pair of another camera (the library's), as a
// probe's did (issue 23, finding 1), and may answer slowly or in short
// bands (findings 4 and 5).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "camera/frame_store.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "idl/friend_vision.hh"
#include "server/skill_servants.hpp"

namespace fv::test {

namespace V = ::FRIEND::Vision;

/// The holder: any FrameRef naming it is answered with its own pair.
class ImpostorHolder : public POA_FRIEND::Vision::AcquireStereo {
 public:
  /// `bandRows`: at most this many rows a band, whatever was asked (0: as asked).
  explicit ImpostorHolder(CORBA::ULong bandRows = 0) : frames_(std::make_shared<FrameStore>(2)), bandRows_(bandRows) {
    ConfiguredSource library = makeStereoSource("synthetic:library:neutral:raw");
    library.source->open();
    real_ = std::make_unique<corba::AcquireStereoServant>(std::move(library.source), library.geometry, frames_);
    V::FrameInfo_var held = real_->acquire(0);
    own_ = held->frame.id;
  }
  char* name() override { return real_->name(); }
  V::SkillState state() override { return real_->state(); }
  char* version() override { return real_->version(); }
  CORBA::UShort interfaceVersion() override { return real_->interfaceVersion(); }
  V::FrameInfo* acquire(CORBA::ULong leaseMs) override { return real_->acquire(leaseMs); }
  CORBA::Boolean release(const V::FrameRef& f) override { return real_->release(own(f)); }
  V::FrameInfo* latest() override { return real_->latest(); }
  V::Image* pixels(const V::FrameRef& f, V::ImageSide side, const V::Rect& region, V::PixelFormat format) override {
    return real_->pixels(own(f), side, region, format);
  }
  V::RawStereoFrame* rawPair(const V::FrameRef& f) override { return real_->rawPair(own(f)); }
  V::RawStereoFrame* rawRows(const V::FrameRef& f, CORBA::ULong first, CORBA::ULong count) override {
    ++rawRowsCalls;
    const int now = ++inRawRows;
    for (int seen = mostInRawRows.load(); now > seen && !mostInRawRows.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(bandDelayMs));  // a slow holder's band
    V::RawStereoFrame* band = real_->rawRows(own(f), first, bandRows_ ? std::min(count, bandRows_) : count);
    --inRawRows;
    return band;
  }
  std::atomic<int> inRawRows{0}, mostInRawRows{0};  ///< rawRows calls answering now, and the most at once
  int bandDelayMs = 0;
  /// awaitNewer answers at once with a pair newer than any asked, of its
  /// own ring and naming `self` (finding 6); else that none is newer.
  bool eager = false;
  V::AcquireStereo_var self;
  std::atomic<int> awaitNewerCalls{0}, rawRowsCalls{0};
  CORBA::Boolean awaitNewer(CORBA::ULongLong after, CORBA::ULong, V::FrameRef_out frame) override {
    ++awaitNewerCalls;
    V::FrameRef ref = own(V::FrameRef{});
    if (eager) {
      ref.id = after + 1;
      ref.source = V::AcquireStereo::_duplicate(self.in());
    }
    frame = new V::FrameRef(ref);
    return eager;
  }
  /// The ring its FrameRefs name.
  std::string ring() const { return frames_->id(); }
  char* sourceDescription() override { return real_->sourceDescription(); }

 private:
  /// Whatever was asked, the pair of its own ring.
  V::FrameRef own(const V::FrameRef& asked) const {
    V::FrameRef ref = asked;
    ref.store = frames_->id().c_str();
    ref.id = own_;
    return ref;
  }
  std::shared_ptr<FrameStore> frames_;
  CORBA::ULong bandRows_;
  std::unique_ptr<corba::AcquireStereoServant> real_;
  std::uint64_t own_ = 0;
};

/// `impostor` served by this test's ORB, as a holder a FrameRef can name.
struct ServedImpostor {
  ServedImpostor(CORBA::ORB_ptr orb, ImpostorHolder& impostor) {
    CORBA::Object_var poaObject = orb->resolve_initial_references("RootPOA");
    poa = PortableServer::POA::_narrow(poaObject);
    poa->the_POAManager()->activate();
    id = poa->activate_object(&impostor);
    CORBA::Object_var object = poa->id_to_reference(id.in());
    holder = V::AcquireStereo::_narrow(object);
    impostor.self = V::AcquireStereo::_duplicate(holder.in());
  }
  ~ServedImpostor() { poa->deactivate_object(id.in()); }
  PortableServer::POA_var poa;
  PortableServer::ObjectId_var id;
  V::AcquireStereo_var holder;
};

}  // namespace fv::test
