#include "client/cli/roi_command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "client/cli/segment_command.hpp"
#include "skills/roi/container.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/roi.hpp"

namespace fv {
namespace {

nlohmann::json rectJson(const cv::Rect& r) {
  return {{"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}};
}

/// SIFT needs intensity only, and opencv-doc's box.png and box_in_scene.png
/// are grey: a container search takes 8-bit grey or colour.
cv::Mat readAnyImage(const std::string& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw InvalidInput(what + " " + path + " does not exist");
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw InvalidInput(what + " " + path + " cannot be read as an image");
  return image;
}

cv::Point parsePixel(const std::string& text) {
  int x = 0, y = 0;
  char comma = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d %c %d %c", &x, &comma, &y, &rest) != 3 || comma != ',')
    throw InvalidInput("--pixel expects X,Y in image pixels, got '" + text + "'");
  return {x, y};
}

void runClick(const RoiRequest& r, std::ostream& out) {
  const cv::Point pixel = parsePixel(*r.pixel);
  // The click ROI segments by hue: a grey scene is refused here.
  const PixelRoi roi = roiFromPixel(readColourImage(r.scene), pixel);
  if (r.json) {
    out << nlohmann::json{{"rect", rectJson(roi.roi)}, {"object", rectJson(roi.objectBox)},
                          {"colour", roi.colour}, {"iterations", roi.iterations},
                          {"stop", toString(roi.stop)}}
               .dump()
        << "\n";
    return;
  }
  out << roi.colour << " object at (" << pixel.x << ", " << pixel.y << "): ROI " << roi.roi.x << ","
      << roi.roi.y << " " << roi.roi.width << "x" << roi.roi.height << " (" << toString(roi.stop)
      << " after " << roi.iterations << " segmentation(s))\n";
}

void runContainer(const RoiRequest& r, std::ostream& out) {
  const cv::Mat scene = readAnyImage(r.scene, "scene");
  const cv::Mat modelImage = readAnyImage(r.model, "model image");
  // --model is the image; the catalogue entry, when named, adds its metric
  // size and the container's box (its own image path may be a placeholder
  // for a rendered scene's folder, so it is not read).
  ContainerSpec spec = r.container.empty() ? modelOnlySpec(r.model)
                                           : findSpec(loadCatalogue(r.catalogue.empty() ? catalogueDir() : r.catalogue), r.container);
  spec.modelImage = r.model;
  const ContainerRoi roi = findContainer(ContainerModel(spec, modelImage), scene);
  if (r.json) {
    nlohmann::json corners = nlohmann::json::array();
    for (const cv::Point2d& c : roi.corners) corners.push_back({c.x, c.y});
    out << nlohmann::json{{"corners", corners},         {"rect", rectJson(roi.rect)},
                          {"inliers", roi.inliers},     {"candidates", roi.candidates},
                          {"confidence", roi.confidence}, {"path", toString(roi.path)},
                          {"container", r.container}}
               .dump()
        << "\n";
    return;
  }
  out << (r.container.empty() ? "model " + r.model : "container '" + r.container + "'") << ": ROI "
      << roi.rect.x << "," << roi.rect.y << " " << roi.rect.width << "x" << roi.rect.height << ", "
      << roi.inliers << " inliers of " << roi.candidates << " (" << toString(roi.path) << ")\ncorners";
  for (const cv::Point2d& c : roi.corners) out << " (" << c.x << ", " << c.y << ")";
  out << "\n";
}

}  // namespace

void runRoi(const RoiRequest& request, std::ostream& out) {
  if (request.pixel)
    runClick(request, out);
  else
    runContainer(request, out);
}

void addRoiCommand(CLI::App& app) {
  auto request = std::make_shared<RoiRequest>();
  CLI::App* cmd = app.add_subcommand(
      "roi", "DefineROI: the ROI of a container found by its model image, or of the object under a pixel");
  cmd->add_option("--scene", request->scene, "image to find the ROI in")->required();
  auto* model = cmd->add_option("--model", request->model, "the container's model image (grey or colour)");
  auto* pixel = cmd->add_option("--pixel", request->pixel, "X,Y: the click ROI of the object there (colour scene)");
  model->excludes(pixel);
  cmd->add_option("--container", request->container,
                  "catalogue entry giving the model's size and the container's box (default: the model alone)")
      ->needs(model);
  cmd->add_option("--catalogue", request->catalogue,
                  "container catalogue folder (default: the shipped one, share/friend-vision/containers beside the program)");
  cmd->add_flag("--json", request->json, "print the ROI as JSON");
  cmd->callback([request] {
    if (request->model.empty() && !request->pixel)
      throw InvalidInput("roi needs --model MODEL (a container) or --pixel X,Y (a click)");
    runRoi(*request, std::cout);
  });
}

}  // namespace fv
