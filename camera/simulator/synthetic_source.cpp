#include "camera/simulator/synthetic_source.hpp"

#include "base/errors.hpp"
#include "camera/raw16.hpp"

namespace fv {

SyntheticStereoSource::SyntheticStereoSource(const std::string& sceneName, const std::string& lightingName,
                                             RenderOptions options)
    : SyntheticStereoSource(loadBuiltinScene(sceneName), lightingByName(lightingName), options) {}

SyntheticStereoSource::SyntheticStereoSource(Scene scene, Lighting lighting, RenderOptions options)
    : scene_(std::move(scene)), lighting_(std::move(lighting)), options_(options) {}

const RenderedScene& SyntheticStereoSource::rendered() {
  // Rendering takes a good fraction of a second; a still scene needs it once.
  if (!cache_) cache_ = renderScene(scene_, lighting_, options_);
  return *cache_;
}

void SyntheticStereoSource::open() {
  if (open_) return;
  const RenderedScene& r = rendered();
  left_ = r.left;
  right_ = r.right;
  raw_.reset();
  if (bumblebee_) {
    const Raw16Decoding decoding{BayerTile::BGGR, BayerMethod::HqLinear, /*firstIsLeft=*/false};
    auto raw = std::make_shared<RawStereo>();
    raw->bytes = encodeRaw16Stereo(r.left, r.right, decoding.tile, decoding.firstIsLeft);
    raw->tile = toString(decoding.tile);
    raw->method = toString(decoding.method);
    raw->firstIsLeft = decoding.firstIsLeft;
    const StereoPair decoded = decodeRaw16Stereo(raw->bytes, decoding);
    left_ = decoded.left;
    right_ = decoded.right;
    raw_ = std::move(raw);
  }
  open_ = true;
  sequence_ = 0;
}

StereoFrame SyntheticStereoSource::grab() {
  if (!open_) throw InvalidInput("synthetic source: expected open() before grab(), the source is closed");
  const RenderedScene& r = *cache_;
  StereoFrame frame;
  // Copies: a caller drawing on its frame must not change the next one.
  frame.left = left_.clone();
  frame.right = right_.clone();
  frame.raw = raw_;  // immutable: shared
  frame.stamp = std::chrono::system_clock::now();
  frame.sequence = sequence_++;
  frame.calibration = r.calibration;
  frame.calibrationId = r.calibration->id;
  frame.rectified = true;  // the rig is rectified by construction
  frame.mount = r.truth.mount;
  return frame;
}

std::string SyntheticStereoSource::description() const {
  const std::string view = scene_.view.name == "straight" ? "" : "@" + scene_.view.name;
  return "synthetic scene '" + scene_.name + view + "', lighting '" + lighting_.name + "'";
}

}  // namespace fv
