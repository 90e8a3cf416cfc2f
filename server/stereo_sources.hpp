#pragma once
// The camera sources the AcquireStereo skill can serve, by a spec string:
//   synthetic[:SCENE[:LIGHTING]]   a rendered FRIEND scene (the default)
//   files:LEFT_GLOB,RIGHT_GLOB     stereo pairs from files, looping
//   folder:DIR                     the left* / right* files of a folder
//   camera[:GUID]                  a Bumblebee on the IIDC bus
// With a calibration file, pairs that are not rectified yet are rectified.
#include <map>
#include <memory>
#include <string>

#include "camera/calibration.hpp"
#include "camera/stereo_source.hpp"
#include "skills/stereo.hpp"

namespace fv {

struct ConfiguredSource {
  std::unique_ptr<StereoSource> source;
  RectifiedGeometry geometry;  ///< all zero when the pairs carry none
  /// Model images the source knows of, by container name: a synthetic
  /// scene's model image is generated, not a file of the catalogue.
  std::map<std::string, cv::Mat> modelImages;
};

/// Throws InvalidInput for an unknown or malformed spec.
ConfiguredSource makeStereoSource(const std::string& spec, const std::string& calibrationFile = "");

/// The rectified pair's geometry of a calibration (from P1 and P2).
RectifiedGeometry geometryOf(const StereoCalibration& calibration);

}  // namespace fv
