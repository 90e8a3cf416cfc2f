#pragma once
// Rectification of every grabbed pair, for sources that deliver raw pairs.
#include <memory>

#include "camera/calibration.hpp"
#include "camera/stereo_source.hpp"

namespace fv {

/// Wraps a source and rectifies each pair it grabs with one calibration
/// (maps built once). Frames it returns carry the calibration and
/// rectified = true; frames already rectified pass through untouched.
class RectifyingSource : public StereoSource {
 public:
  /// InvalidInput for a null source or calibration.
  RectifyingSource(std::unique_ptr<StereoSource> source,
                   std::shared_ptr<const StereoCalibration> calibration);

  void open() override { source_->open(); }
  bool isOpen() const override { return source_->isOpen(); }
  /// The inner source's errors, plus InvalidInput if a pair is not of the
  /// calibration's image size.
  StereoFrame grab() override;
  void close() noexcept override { source_->close(); }
  std::string description() const override;

 private:
  std::unique_ptr<StereoSource> source_;
  std::shared_ptr<const StereoCalibration> calibration_;
  RectificationMaps maps_;
};

}  // namespace fv
