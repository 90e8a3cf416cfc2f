#include "camera/rectifying_source.hpp"

#include "base/errors.hpp"

namespace fv {

RectifyingSource::RectifyingSource(std::unique_ptr<StereoSource> source,
                                   std::shared_ptr<const StereoCalibration> calibration)
    : source_(std::move(source)), calibration_(std::move(calibration)) {
  if (!source_ || !calibration_) {
    throw InvalidInput(std::string("rectifying source: expected a source and a calibration, got ") +
                       (source_ ? "no calibration" : "no source"));
  }
  maps_ = makeRectificationMaps(*calibration_);
}

StereoFrame RectifyingSource::grab() {
  StereoFrame frame = source_->grab();
  if (frame.rectified) return frame;
  StereoPair r = rectifyPair(frame.left, frame.right, maps_);
  frame.left = std::move(r.left);
  frame.right = std::move(r.right);
  frame.calibration = calibration_;
  frame.calibrationId = calibration_->id;
  frame.rectified = true;
  frame.raw.reset();  // its decode is not these pixels
  return frame;
}

std::string RectifyingSource::description() const {
  return source_->description() + ", rectified with '" + calibration_->id + "'";
}

}  // namespace fv
