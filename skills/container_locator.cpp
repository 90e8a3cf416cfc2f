#include "skills/container_locator.hpp"

#include "skills/container_catalogue.hpp"
#include "skills/errors.hpp"

namespace fv {

Intrinsics intrinsicsOf(const RectifiedGeometry& geometry, const cv::Size& imageSize) {
  if (!geometry.known()) return Intrinsics::defaultFor(imageSize);
  geometry.validate();
  Intrinsics in;
  in.K = cv::Matx33d(geometry.focalPx, 0, geometry.cx, 0, geometry.focalPx, geometry.cy, 0, 0, 1);
  return in;
}

ContainerLocator::ContainerLocator(std::vector<ContainerSpec> catalogue,
                                   const std::map<std::string, cv::Mat>& modelImages)
    : catalogue_(std::move(catalogue)) {
  for (const ContainerSpec& spec : catalogue_) {
    const auto image = modelImages.find(spec.name);
    try {
      models_[spec.name] = image == modelImages.end() ? std::make_unique<const ContainerModel>(spec)
                                                      : std::make_unique<const ContainerModel>(spec, image->second);
    } catch (const InvalidInput& e) {
      throw InvalidInput("the catalogue's container '" + spec.name + "' cannot be served: " + e.what());
    }
  }
}

std::vector<std::string> ContainerLocator::names() const {
  std::vector<std::string> out;
  for (const auto& [name, model] : models_) out.push_back(name);
  return out;
}

ContainerRoi ContainerLocator::find(const std::string& container, const cv::Mat& scene,
                                    const RectifiedGeometry& geometry) {
  const ContainerModel& model = *models_.at(findSpec(catalogue_, container).name);
  const Intrinsics intrinsics = intrinsicsOf(geometry, scene.size());
  FindOptions options;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto pose = lastPose_.find(container); pose != lastPose_.end()) options.prior = pose->second;
  }
  const ContainerRoi found = findContainer(model, scene, intrinsics, options);
  std::lock_guard<std::mutex> lock(mutex_);
  lastPose_[container] = found.homography;
  return found;
}

void ContainerLocator::forgetPose(const std::string& container) {
  if (!container.empty()) findSpec(catalogue_, container);  // the name must be known
  std::lock_guard<std::mutex> lock(mutex_);
  if (container.empty())
    lastPose_.clear();
  else
    lastPose_.erase(container);
}

}  // namespace fv
