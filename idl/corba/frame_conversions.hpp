#pragma once
// IDL <-> camera types: time stamps, a pair's geometry, what acquire
// answers for a held pair.
#include <chrono>
#include <cstdint>
#include <string>

#include "camera/raw16.hpp"
#include "camera/stereo_source.hpp"
#include "idl/friend_vision.hh"
#include "skills/stereo/stereo.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// A raw frame's tile and demosaicing method; InvalidInput for a value
/// the IDL has no name of.
V::BayerTile toIdl(BayerTile tile);
BayerTile toTile(V::BayerTile tile);
V::DemosaicMethod toIdl(BayerMethod method);
BayerMethod toMethod(V::DemosaicMethod method);

V::TimeStamp toIdl(std::chrono::system_clock::time_point t);
std::chrono::system_clock::time_point toTimePoint(const V::TimeStamp& t);

/// All zero is a pair without calibration (RectifiedGeometry::known());
/// anything else must be a valid geometry.
RectifiedGeometry toGeometry(const V::Geometry& g);
V::Geometry toIdl(const RectifiedGeometry& g);

/// What acquire answers for `frame`, held as `handle` in the ring `store`
/// of the AcquireStereo `source`: facts and handle, no pixels.
V::FrameInfo toFrameInfo(const StereoFrame& frame, const RectifiedGeometry& geometry, const std::string& store,
                         std::uint64_t handle, V::AcquireStereo_ptr source);
/// The frame's facts from the wire (no pixels), as the World Model and the
/// Sequencer keep them: InvalidInput for an empty size.
StereoFrame toFrameFacts(const V::FrameInfo& info);

}  // namespace fv::corba
