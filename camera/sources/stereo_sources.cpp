#include "camera/sources/stereo_sources.hpp"

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/dc1394_source.hpp"
#include "camera/file_source.hpp"
#include "camera/rectifying_source.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "camera/simulator/synthetic_source.hpp"
#include "skills/roi/container_catalogue.hpp"

namespace fv {
namespace {

std::pair<std::string, std::string> splitOnce(const std::string& text, char separator) {
  const auto at = text.find(separator);
  if (at == std::string::npos) return {text, ""};
  return {text.substr(0, at), text.substr(at + 1)};
}

std::unique_ptr<StereoSource> rawSource(const std::string& spec) {
  const auto [kind, rest] = splitOnce(spec, ':');
  FileSourceOptions looping;
  looping.loop = true;
  if (kind == "files") {
    const auto [left, right] = splitOnce(rest, ',');
    if (left.empty() || right.empty())
      throw InvalidInput("source '" + spec + "' must be files:LEFT_GLOB,RIGHT_GLOB");
    return FileStereoSource::fromGlobs(left, right, looping);
  }
  if (kind == "folder") {
    if (rest.empty()) throw InvalidInput("source '" + spec + "' must be folder:DIR");
    return FileStereoSource::fromFolder(rest, looping);
  }
  if (kind == "synthetic") {
    const auto [scene, more] = splitOnce(rest, ':');
    const auto [lighting, mode] = splitOnce(more, ':');
    if (!mode.empty() && mode != "raw")
      throw InvalidInput("source '" + spec + "': the synthetic source's third field is 'raw' (a Bumblebee's RAW16 "
                         "frames), got '" + mode + "'");
    auto source = std::make_unique<SyntheticStereoSource>(scene.empty() ? "fridge" : scene,
                                                          lighting.empty() ? "neutral" : lighting);
    source->actAsBumblebee(mode == "raw");
    return source;
  }
  if (kind == "camera") {
    Dc1394Options options;
    if (!rest.empty()) options.guid = parseGuid(rest);
    return std::make_unique<Dc1394StereoSource>(options);
  }
  throw InvalidInput("unknown camera source '" + spec + "': use synthetic[:SCENE[:LIGHTING[:raw]]], "
                     "files:LEFT,RIGHT, folder:DIR or camera[:GUID]");
}

}  // namespace

RectifiedGeometry geometryOf(const StereoCalibration& c) {
  if (c.P1.empty() || c.P2.empty()) throw InvalidInput("calibration '" + c.id + "' has no rectified projections");
  const double f = c.P1.at<double>(0, 0);
  return {f, c.P1.at<double>(0, 2), c.P1.at<double>(1, 2), -c.P2.at<double>(0, 3) / c.P2.at<double>(0, 0)};
}

ConfiguredSource makeStereoSource(const std::string& spec, const std::string& calibrationFile) {
  ConfiguredSource out;
  out.source = rawSource(spec);
  // The synthetic rig is rectified and its calibration exact.
  if (spec.rfind("synthetic", 0) == 0) out.geometry = geometryOf(syntheticCalibration());
  if (!calibrationFile.empty()) {
    auto calibration = std::make_shared<const StereoCalibration>(loadCalibration(calibrationFile));
    out.geometry = geometryOf(*calibration);
    out.source = std::make_unique<RectifyingSource>(std::move(out.source), calibration);
  }
  return out;
}

std::shared_ptr<ContainerLocator> loadContainerLocator(const std::string& folder) {
  const std::vector<ContainerSpec> catalogue = loadCatalogue(folder, {{"FRIEND_VISION_DATA", sampleDir()}});
  std::map<std::string, cv::Mat> generated;
  for (const ContainerSpec& spec : catalogue)
    if (const std::string scene = sceneModelName(spec.modelImage); !scene.empty())
      generated[spec.name] = builtinSceneModelImage(scene);
  return std::make_shared<ContainerLocator>(catalogue, generated);
}

}  // namespace fv
