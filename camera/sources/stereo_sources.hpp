#pragma once
// The camera sources the AcquireStereo skill can serve, by a spec string:
//   synthetic[:SCENE[:LIGHTING[:raw]]]  a rendered FRIEND scene (the default);
//                                  raw: served as a Bumblebee would, RAW16 kept
//   files:LEFT_GLOB,RIGHT_GLOB     stereo pairs from files, looping
//   folder:DIR                     the left* / right* files of a folder
//   camera[:GUID]                  a Bumblebee on the IIDC bus
// With a calibration file, pairs that are not rectified yet are rectified.
#include <map>
#include <memory>
#include <string>

#include "camera/calibration.hpp"
#include "camera/stereo_source.hpp"
#include "skills/roi/container_locator.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv {

struct ConfiguredSource {
  std::unique_ptr<StereoSource> source;
  RectifiedGeometry geometry;  ///< all zero when the pairs carry none
};

/// Throws InvalidInput for an unknown or malformed spec.
ConfiguredSource makeStereoSource(const std::string& spec, const std::string& calibrationFile = "");

/// The rectified pair's geometry of a calibration (from P1 and P2).
RectifiedGeometry geometryOf(const StereoCalibration& calibration);

/// Every container of the catalogue in `folder`, its models built: a
/// "scene:NAME" model image is the built-in scene's generated texture, and
/// ${FRIEND_VISION_DATA} the opencv-doc sample folder. DefineROI (`serve`)
/// and `evaluate` load the catalogue through this one function. InvalidInput
/// naming the container when one of them cannot be built.
std::shared_ptr<ContainerLocator> loadContainerLocator(const std::string& folder);

}  // namespace fv
