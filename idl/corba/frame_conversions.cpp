#include "idl/corba/frame_conversions.hpp"

#include <string>

#include "base/errors.hpp"
#include "idl/corba/reconstruction_conversions.hpp"
#include "idl/corba/wire_checks.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {

// The core and the IDL name the same tiles and methods in the same order
// (camera/raw16.hpp); a value past the last is one the IDL has no name of.
static_assert(int(V::MONO) == int(BayerTile::Mono) && int(V::AHD) == int(BayerMethod::Ahd));
V::BayerTile toIdl(BayerTile tile) { return static_cast<V::BayerTile>(tile); }

BayerTile toTile(V::BayerTile tile) {
  if (tile > V::MONO) throw WireRefusal(V::BAD_VALUE, "tile", "", "unknown Bayer tile " + std::to_string(int(tile)));
  return static_cast<BayerTile>(tile);
}

V::DemosaicMethod toIdl(BayerMethod method) { return static_cast<V::DemosaicMethod>(method); }

BayerMethod toMethod(V::DemosaicMethod method) {
  if (method > V::AHD)
    throw WireRefusal(V::BAD_VALUE, "method", "", "unknown demosaicing method " + std::to_string(int(method)));
  return static_cast<BayerMethod>(method);
}

V::TimeStamp toIdl(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  return {static_cast<CORBA::LongLong>(ns / 1000000000), static_cast<CORBA::ULong>(ns % 1000000000)};
}

std::chrono::system_clock::time_point toTimePoint(const V::TimeStamp& t) {
  // 0 to the year 2255: the clock counts nanoseconds in 64 bits, which end
  // at 9.22e9 s (a stamp of 1e11 s would overflow them).
  if (t.seconds < 0 || t.seconds > 9000000000ll || t.nanoseconds >= 1000000000u)
    throw WireRefusal(V::BAD_VALUE, "time stamp", "0 to 9e9 s", "a time stamp of " + std::to_string(t.seconds) + " s and " + std::to_string(t.nanoseconds) +
                       " ns: expected 0 to 9e9 s and under 1e9 ns");
  return std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::seconds(t.seconds) + std::chrono::nanoseconds(t.nanoseconds)));
}

RectifiedGeometry toGeometry(const V::Geometry& g) {
  RectifiedGeometry out{g.focalPx, g.cx, g.cy, g.baseline};
  if (g.focalPx == 0 && g.cx == 0 && g.cy == 0 && g.baseline == 0) return out;  // a pair without calibration
  // Ranges a real camera has: a focal length of 1e-300 px would make the size
  // uncertainties NaN.
  requireRange(g.focalPx, 1.0, 1e5, "focal length (px)");
  requireRange(g.baseline, 1e-4, 10.0, "baseline (m)");
  // The principal point lies in the image (of at most the largest side):
  // one at (1e5, -1e5) turns every ray and gives heights of -9 m.
  const double side = wireLimits().maxImageSide;
  requireRange(g.cx, 0.0, side, "principal point x");
  requireRange(g.cy, 0.0, side, "principal point y");
  out.validate();
  return out;
}

V::Geometry toIdl(const RectifiedGeometry& g) { return {g.focalPx, g.cx, g.cy, g.baseline}; }

V::FrameInfo toFrameInfo(const StereoFrame& frame, const RectifiedGeometry& geometry, const std::string& store,
                         std::uint64_t handle, V::AcquireStereo_ptr source) {
  V::FrameInfo out;
  out.frame.store = store.c_str();
  out.frame.id = handle;
  out.frame.source = V::AcquireStereo::_duplicate(source);
  out.width = frame.left.cols;
  out.height = frame.left.rows;
  out.stamp = toIdl(frame.stamp);
  out.frameNumber = frame.sequence;
  out.calibrationId = frame.calibrationId.c_str();
  out.rectified = frame.rectified;
  out.pairGeometry = toIdl(geometry);
  out.cameraMount = toIdl(frame.mount);
  return out;
}

StereoFrame toFrameFacts(const V::FrameInfo& info) {
  if (info.width == 0 || info.height == 0 || info.width > wireLimits().maxImageSide ||
      info.height > wireLimits().maxImageSide)
    throw WireRefusal(info.width == 0 || info.height == 0 ? V::BAD_VALUE : V::TOO_LARGE, "frame size",
                      std::to_string(wireLimits().maxImageSide) + " a side", "a frame of " + sizeText(info.width, info.height) + " pixels: expected 1.." +
                       std::to_string(wireLimits().maxImageSide) + " a side");
  StereoFrame out;
  out.stamp = toTimePoint(info.stamp);
  out.sequence = info.frameNumber;
  out.calibrationId = info.calibrationId.in();
  out.rectified = info.rectified;
  out.mount = toMount(info.cameraMount, "the frame's camera mount");
  return out;
}

}  // namespace fv::corba
