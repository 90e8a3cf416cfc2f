// The ground truth on disk: truth.json beside left.png / right.png, one PNG
// mask per object and image, the calibration and the model image.
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/errors.hpp"
#include "camera/simulator/synthetic_scene.hpp"

namespace fv {
namespace {

using nlohmann::json;

// 2: the view, the camera mount and each object's pose (rotation, base frame).
constexpr int kTruthVersion = 2;

json rect(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }
json point(const cv::Point3d& p) { return {p.x, p.y, p.z}; }
json point(const cv::Point2d& p) { return {p.x, p.y}; }
template <typename T>
json points(const T& list) {
  json out = json::array();
  for (const auto& p : list) out.push_back(point(p));
  return out;
}

json matrix(const cv::Matx33d& m) {  // row-major
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

std::string maskFile(const ObjectTruth& o, const char* side) { return "masks/" + o.name + "-" + side + ".png"; }

json objectJson(const ObjectTruth& o) {
  return {{"name", o.name},
          {"class", o.cls},
          {"colour", o.colour},
          {"centre", point(o.centre)},
          {"rotation", matrix(o.rotation)},
          {"base", {{"centre", point(o.baseCentre)}, {"rotation", matrix(o.baseRotation)}}},
          {"size", {o.size[0], o.size[1], o.size[2]}},
          {"height", o.height},
          {"width", o.width},
          {"length", o.length},
          {"bbox_left", rect(o.bboxLeft)},
          {"bbox_right", rect(o.bboxRight)},
          {"projected_bbox_left", rect(o.projectedBoxLeft)},
          {"visible_pixels_left", o.visiblePixelsLeft},
          {"projected_pixels_left", o.projectedPixelsLeft},
          {"disparity", o.disparity},
          {"mask_left", maskFile(o, "left")},
          {"mask_right", maskFile(o, "right")}};
}

void writeImage(const std::filesystem::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw RuntimeFailure("scene: cannot write '" + file.string() + "': " + e.what());
  }
  if (!ok) throw RuntimeFailure("scene: cannot write '" + file.string() + "'");
}

}  // namespace

std::string truthJson(const SceneTruth& t) {
  json j = {{"format_version", kTruthVersion},
            {"scene", t.scene},
            {"lighting", t.lighting},
            {"view", t.view},
            {"mount",
             {{"rotation", matrix(t.mount.rotation)},
              {"translation", {t.mount.translation[0], t.mount.translation[1], t.mount.translation[2]}}}},
            {"image_width", t.imageSize.width},
            {"image_height", t.imageSize.height},
            {"focal_px", t.focalPx},
            {"baseline", t.baseline},
            {"principal", point(t.principal)},
            {"left", "left.png"},
            {"right", "right.png"},
            {"calibration", "calibration.yml"},
            {"container", {{"name", t.containerName}, {"bbox_left", rect(t.containerBoxLeft)}}}};
  if (t.hasModelImage) {
    j["model_image"] = {{"file", "model.png"},
                        {"width", t.modelSize.width},
                        {"height", t.modelSize.height},
                        {"corners_3d", points(t.modelCorners)},
                        {"corners_left", points(t.modelCornersLeft)},
                        {"corners_right", points(t.modelCornersRight)}};
  }
  j["objects"] = json::array();
  for (const ObjectTruth& o : t.objects) j["objects"].push_back(objectJson(o));
  return j.dump(2) + "\n";
}

void writeRenderedScene(const RenderedScene& r, const std::string& folder) {
  namespace fs = std::filesystem;
  const fs::path dir(folder);
  std::error_code ec;
  fs::create_directories(dir / "masks", ec);
  if (ec) throw RuntimeFailure("scene: cannot create folder '" + (dir / "masks").string() + "': " + ec.message());
  writeImage(dir / "left.png", r.left);
  writeImage(dir / "right.png", r.right);
  if (!r.modelImage.empty()) writeImage(dir / "model.png", r.modelImage);
  for (const ObjectTruth& o : r.truth.objects) {
    writeImage(dir / maskFile(o, "left"), o.maskLeft);
    writeImage(dir / maskFile(o, "right"), o.maskRight);
  }
  if (r.calibration) saveCalibration(*r.calibration, (dir / "calibration.yml").string());
  std::ofstream out(dir / "truth.json");
  out << truthJson(r.truth);
  if (!out) throw RuntimeFailure("scene: cannot write '" + (dir / "truth.json").string() + "'");
}

}  // namespace fv
