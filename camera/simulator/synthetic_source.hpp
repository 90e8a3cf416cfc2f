#pragma once
// A StereoSource that renders a synthetic FRIEND scene: the default input
// when no camera is attached. The pair is rendered once (on open) and every
// grab returns it again with a fresh stamp, like a camera on a still scene.
#include <cstdint>
#include <optional>
#include <string>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "camera/stereo_source.hpp"

namespace fv {

class SyntheticStereoSource : public StereoSource {
 public:
  /// As a Bumblebee: the rendering is mosaicked into a RAW16 frame (BGGR,
  /// the right sensor first) and the pair served is that frame's decode
  /// (HQ linear), with the raw frame kept (StereoFrame::raw), as a camera
  /// gives it. Off: the rendering itself, no raw frame.
  void actAsBumblebee(bool on) { bumblebee_ = on; }

  /// A built-in scene and lighting by name (builtinSceneNames(),
  /// lightingNames()); InvalidInput at construction if either is unknown.
  explicit SyntheticStereoSource(const std::string& sceneName, const std::string& lightingName = "neutral",
                                 RenderOptions options = {});
  SyntheticStereoSource(Scene scene, Lighting lighting, RenderOptions options = {});

  /// Renders the pair (the first time only).
  void open() override;
  bool isOpen() const override { return open_; }
  /// The rendered pair (copies), stamped now, rectified, with the exact
  /// calibration of the rig. InvalidInput before open().
  StereoFrame grab() override;
  void close() noexcept override { open_ = false; }
  /// "synthetic scene 'fridge', lighting 'warm'".
  std::string description() const override;

  /// The rendering with its ground truth; renders if not done yet.
  const RenderedScene& rendered();

 private:
  Scene scene_;
  Lighting lighting_;
  RenderOptions options_;
  std::optional<RenderedScene> cache_;
  std::shared_ptr<const RawStereo> raw_;
  cv::Mat left_, right_;  ///< what grab serves: the rendering, or the decode of raw_
  bool bumblebee_ = false;
  bool open_ = false;
  std::uint64_t sequence_ = 0;
};

}  // namespace fv
