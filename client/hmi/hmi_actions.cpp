#include "client/hmi/hmi_actions.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "base/english.hpp"
#include "base/rect_text.hpp"
#include "client/reports/segmentation_json.hpp"
#include "client/reports/segmentation_report.hpp"
#include "idl/corba/reconstruction_conversions.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

ClickResult clickObject(CycleSkills& skills, const CyclePair& pair, cv::Point pixel,
                        const std::vector<ObjectClass>& classes, const CallBudget& budget) {
  const cv::Size size = pair.size;
  if (!cv::Rect({0, 0}, size).contains(pixel))
    throw InvalidInput("pixel (" + std::to_string(pixel.x) + ", " + std::to_string(pixel.y) + ") is not inside the " +
                       std::to_string(size.width) + "x" + std::to_string(size.height) + " image");
  ClickResult out;
  out.pixel = pixel;
  out.roi = skills.fromPixel(pair, pixel, budget);
  // The masks here: the object under the pixel is found in them.
  out.segmentation = skills.segment(pair, out.roi.box, SegmentationOptions{}, Masks::Answered, budget);
  if (out.segmentation.objects.empty()) throw NotFound("nothing was segmented in the ROI " + toString(out.roi.box));
  out.features = skills.extract(pair, out.segmentation, budget);
  for (const ObjectFeatures& f : out.features) out.classes.push_back(classOf(f, classes));
  return out;
}

int objectUnderClick(const ClickResult& click) {
  const Segmentation& seg = click.segmentation;
  if (seg.objects.empty()) return -1;
  if (seg.roi.contains(click.pixel)) {
    const cv::Point inRoi = click.pixel - seg.roi.tl();
    for (std::size_t k = 0; k < seg.objects.size(); ++k)
      if (seg.objects[k].mask.at<std::uint8_t>(inRoi) != 0) return static_cast<int>(k);
  }
  return 0;
}

namespace {

std::string oneDecimal(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}

nlohmann::json rectJson(const cv::Rect& r) { return {{"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}}; }

/// Outlines simplified to within a pixel: a few dozen points, not thousands.
nlohmann::json outlineJson(const SegmentedObject& object, const cv::Rect& roi) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::vector<cv::Point>& contour : objectOutlines(object, roi)) {
    std::vector<cv::Point> simple;
    cv::approxPolyDP(contour, simple, 1.0, true);
    nlohmann::json points = nlohmann::json::array();
    for (const cv::Point& p : simple) points.push_back({p.x, p.y});
    out.push_back(points);
  }
  return out;
}

/// "green bottle [50,70], 27.6 cm high" (the label drawn beside the box).
std::string objectLabel(const SegmentedObject& o, const ObjectFeatures* f, const std::string& cls) {
  std::string label = o.colour + (cls.empty() ? "" : " " + cls) + " " + toString(o.interval);
  if (f && f->metric) label += ", " + oneDecimal(100 * f->metric->height) + " cm high";
  return label;
}

nlohmann::json objectJson(const ClickResult& click, std::size_t k) {
  const Segmentation& seg = click.segmentation;
  const SegmentedObject& o = seg.objects[k];
  const ObjectFeatures* f = k < click.features.size() ? &click.features[k] : nullptr;
  const std::string cls = k < click.classes.size() ? click.classes[k] : "";
  nlohmann::json j = {{"index", k},
                      {"color", o.colour},
                      {"class", cls},
                      {"interval", {o.interval.lo, o.interval.hi}},
                      {"increment", o.increment},
                      {"uncertainty", o.uncertainty},
                      {"label", objectLabel(o, f, cls)},
                      {"outline", outlineJson(o, seg.roi)},
                      {"box", o.blobs.empty() ? nlohmann::json(nullptr) : rectJson(o.blobs.front().bbox)},
                      {"metric", nullptr}};
  if (f) j["box"] = rectJson(f->extent.bbox);  // the physical object: its grouped parts
  if (f && f->metric) {
    const MetricFeatures& m = *f->metric;
    j["metric"] = {{"height_cm", 100 * m.height},
                   {"width_cm", 100 * m.width},
                   {"position_m", {m.position.x(), m.position.y(), m.position.z()}},
                   {"depth_uncertainty_cm", 100 * m.depthUncertainty}};
  }
  return j;
}

/// The answer in words, for the page's live region and a screen reader.
std::string clickSentence(const ClickResult& click, int chosen) {
  const SegmentedObject& o = click.segmentation.objects[chosen];
  const ObjectFeatures* f = chosen < static_cast<int>(click.features.size()) ? &click.features[chosen] : nullptr;
  const std::string cls = chosen < static_cast<int>(click.classes.size()) ? click.classes[chosen] : "";
  std::string s = withArticle(o.colour + " " + (cls.empty() ? "object" : cls)) + ", hue interval " +
                  toString(o.interval);
  if (f && f->metric)
    s += ", " + oneDecimal(100 * f->metric->height) + " cm high and " + oneDecimal(100 * f->metric->width) +
         " cm wide, " + oneDecimal(f->metric->position.z()) + " m away";
  else
    s += " (not measured in 3D)";
  const std::size_t others = click.segmentation.objects.size() - 1;
  if (others) s += "; " + std::to_string(others) + " other object" + (others > 1 ? "s" : "") + " in the ROI";
  return s;
}

}  // namespace

nlohmann::json toJson(const ClickResult& click) {
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t k = 0; k < click.segmentation.objects.size(); ++k) objects.push_back(objectJson(click, k));
  const int chosen = objectUnderClick(click);
  return {{"pixel", {click.pixel.x, click.pixel.y}},
          {"roi", rectJson(click.roi.box)},
          {"iterations", click.roi.iterations},
          {"chosen", chosen},
          {"answer", chosen < 0 ? "nothing found" : clickSentence(click, chosen)},
          {"objects", objects},
          {"segmentation", toJson(click.segmentation)}};
}

V::StoredObjects storedObjectsOfClass(SkillDirectory& skills, const std::string& objectClass,
                                      const std::string& container, int limit, const CallBudget& budget) {
  V::StoredObjects_var found = skills.call<V::WorldModel>(
      "WorldModel", budget.timeoutMs, budget.attempts,
      [&](V::WorldModel_ptr w) {
        return container.empty() ? w->latestOfClass(objectClass.c_str(), limit)
                                 : w->latestInContainer(container.c_str(), "", 1000);
      },
      budget.onRetry);
  V::StoredObjects matching;
  for (CORBA::ULong k = 0; k < found->length() && static_cast<int>(matching.length()) < limit; ++k)
    if (objectClass == found[k].objectClass.in()) {
      matching.length(matching.length() + 1);
      matching[matching.length() - 1] = found[k];
    }
  return matching;
}

nlohmann::json toJson(const V::StoredObject& o) {
  nlohmann::json j = {{"id", o.id}, {"container", o.container.in()}, {"class", o.objectClass.in()},
                      {"color", o.features.colour.in()}, {"interval", {o.features.interval.lo, o.features.interval.hi}},
                      {"age_s", o.ageSeconds}, {"bbox", {o.features.dominant.bbox.x, o.features.dominant.bbox.y,
                                                         o.features.dominant.bbox.width, o.features.dominant.bbox.height}}};
  if (o.features.metric.known)
    j["position_m"] = {o.features.metric.x, o.features.metric.y, o.features.metric.z},
    j["height_cm"] = 100 * o.features.metric.height, j["width_cm"] = 100 * o.features.metric.width;
  // Its shape in the robot's frame, as Reconstruct fitted it.
  if (o.hasShape) {
    const V::Shape& s = o.fittedShape;
    nlohmann::json dimensions = nlohmann::json::array(), sigmas = nlohmann::json::array(), points = nlohmann::json::array();
    for (CORBA::ULong k = 0; k < s.dimensions.length(); ++k) dimensions.push_back(s.dimensions[k]), sigmas.push_back(s.dimensionSigmas[k]);
    for (CORBA::ULong k = 0; k < s.featurePoints.length(); ++k)
      points.push_back({s.featurePoints[k].x, s.featurePoints[k].y, s.featurePoints[k].z});
    nlohmann::json rotation = nlohmann::json::array();
    for (CORBA::ULong k = 0; k < s.rotation.length(); ++k) rotation.push_back(s.rotation[k]);
    nlohmann::json shape;
    shape["kind"] = toString(corba::toShapeKind(s.kind));
    shape["position_m"] = {s.position.x, s.position.y, s.position.z};
    shape["position_sigma_m"] = {s.positionSigma.x, s.positionSigma.y, s.positionSigma.z};
    shape["rotation"] = rotation;
    shape["dimensions_m"] = dimensions;
    shape["dimension_sigmas_m"] = sigmas;
    shape["axis_sigma_deg"] = s.axisSigmaDegrees;
    shape["feature_points_m"] = points;
    shape["frame"] = "robot base";
    j["shape"] = shape;
  }
  return j;
}

std::string sentence(const V::StoredObject& o, const std::string& where) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2)
    << withArticle(std::string(o.features.colour.in()) + " " + (*o.objectClass.in() ? o.objectClass.in() : "object"))
    << " " << where;
  if (o.hasShape)
    s << " at " << whereInWords(corba::toShape(o.fittedShape));  // the robot's frame, for the arm
  else if (o.features.metric.known)
    s << " at (" << o.features.metric.x << ", " << o.features.metric.y << ", " << o.features.metric.z << ") m, "
      << std::setprecision(1) << 100 * o.features.metric.height << " cm high";
  s << std::setprecision(0) << ", seen " << o.ageSeconds << " s ago";
  return s.str();
}

std::vector<ObjectClass> objectClassesOf(const std::string& scenario) {
  return loadScenario(scenarioPath(scenario)).classes;
}

}  // namespace fv
