#pragma once
// The camera's own failure type: a RuntimeFailure that came from a device
// (no camera, a bus that refuses bandwidth, a frame that never arrives), so
// callers can tell "the hardware let us down" from other run-time failures.
#include "base/errors.hpp"

namespace fv {

/// A stereo camera or its bus failed. The message says what failed and,
/// where one is known, what usually fixes it.
class CameraFailure : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};

}  // namespace fv
