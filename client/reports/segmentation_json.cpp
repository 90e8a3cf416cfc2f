#include "client/reports/segmentation_json.hpp"

namespace fv {
namespace {

nlohmann::json rectJson(const cv::Rect& r) {
  return {{"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}};
}

nlohmann::json intervalJson(const HueInterval& i) { return nlohmann::json::array({i.lo, i.hi}); }

nlohmann::json centralMomentsJson(const cv::Moments& m) {
  return {{"mu20", m.mu20}, {"mu11", m.mu11}, {"mu02", m.mu02}, {"mu30", m.mu30},
          {"mu21", m.mu21}, {"mu12", m.mu12}, {"mu03", m.mu03}};
}

}  // namespace

nlohmann::json toJson(const Blob& blob) {
  return {{"area", blob.area},
          {"bbox", {blob.bbox.x, blob.bbox.y, blob.bbox.width, blob.bbox.height}},
          {"width", blob.bbox.width},
          {"height", blob.bbox.height},
          {"centroid", {blob.centroid.x, blob.centroid.y}},
          {"central_moments", centralMomentsJson(blob.moments)},
          {"hu", blob.hu},
          {"dominant", blob.dominant}};
}

nlohmann::json toJson(const CharacteristicSample& s) {
  return {{"increment", s.increment},
          {"interval", intervalJson(s.interval)},
          {"segmented", s.segmented},
          {"surrounded", s.surrounded},
          {"uncertainty", s.uncertainty}};
}

nlohmann::json toJson(const Segmentation& seg, const std::vector<std::string>& maskPaths) {
  nlohmann::json characteristic = nlohmann::json::array();
  for (const auto& s : seg.characteristic) characteristic.push_back(toJson(s));
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    nlohmann::json blobs = nlohmann::json::array();
    for (const Blob& b : o.blobs) blobs.push_back(toJson(b));
    nlohmann::json object = {{"increment", o.increment},
                             {"interval", intervalJson(o.interval)},
                             {"uncertainty", o.uncertainty},
                             {"color", o.colour},
                             {"area", o.area()},
                             {"blobs", blobs}};
    if (k < maskPaths.size()) object["mask"] = maskPaths[k];
    objects.push_back(object);
  }
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : seg.rejected)
    rejected.push_back({{"increment", r.increment}, {"interval", intervalJson(r.interval)},
                        {"reason", r.reason}});
  return {{"roi", rectJson(seg.roi)},
          {"mode", toString(seg.mode)},
          {"width", seg.width},
          {"characteristic", characteristic},
          {"minima", seg.minima},
          {"objects", objects},
          {"rejected", rejected}};
}

}  // namespace fv
