#include "client/cli/measure_command.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "camera/calibration.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/cli/segment_command.hpp"
#include "client/reports/output_files.hpp"
#include "client/reports/segmentation_json.hpp"

namespace fv {
namespace {

/// A number of the command line: NaN, infinity and 0 parse as doubles but
/// place nothing, so they are refused here with the option's name.
double positiveFinite(const std::optional<double>& value, const char* option) {
  if (!value) throw InvalidInput(std::string("measure needs ") + option);
  if (!std::isfinite(*value) || !(*value > 0.0)) {
    std::ostringstream s;
    s << option << " must be a finite number above 0, got " << *value;
    throw InvalidInput(s.str());
  }
  return *value;
}

RectifiedGeometry calibratedGeometry(const std::string& file, const cv::Size& imageSize) {
  const StereoCalibration calibration = loadCalibration(file);
  // Its principal point and focal length are in the pixels of the images it
  // was made from; on other images they would place every object wrongly.
  if (calibration.imageSize != imageSize)
    throw InvalidInput("calibration file '" + file + "' is for " + sizeText(calibration.imageSize) +
                       " images, but the pair is " + sizeText(imageSize));
  RectifiedGeometry g = geometryOf(calibration);
  g.validate();
  return g;
}

nlohmann::json vectorJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json metricJson(const MetricFeatures& m) {
  return {{"disparity_px", m.disparity},
          {"outline_disparity_px", m.outlineDisparity},
          {"surface_points", m.surfacePoints},
          {"surface_spread_px", m.surfaceSpread},
          {"position_m", vectorJson(m.position)},
          {"depth_uncertainty_m", m.depthUncertainty},
          {"top_m", vectorJson(m.top)},
          {"bottom_m", vectorJson(m.bottom)},
          {"top_disparity_px", m.topDisparity},
          {"bottom_disparity_px", m.bottomDisparity},
          {"height_m", m.height},
          {"height_uncertainty_m", m.heightUncertainty},
          {"width_m", m.width},
          {"size_uncertainty_m", m.sizeUncertainty},
          {"right_box", {m.rightBox.x, m.rightBox.y, m.rightBox.width, m.rightBox.height}},
          {"overlap", m.overlap}};
}

nlohmann::json featuresJson(const ObjectFeatures& f) {
  return {{"color", f.colour},
          {"interval", nlohmann::json::array({f.interval.lo, f.interval.hi})},
          {"uncertainty", f.uncertainty},
          {"area", f.area},
          {"blob_count", f.blobCount},
          {"dominant", toJson(f.dominant)},
          {"extent", toJson(f.extent)},
          {"grouped_blobs", f.groupedBlobs},
          {"metric", f.metric ? metricJson(*f.metric) : nlohmann::json(nullptr)}};
}

nlohmann::json resultJson(const CycleResult& r, const RectifiedGeometry& g) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectFeatures& f : r.features) objects.push_back(featuresJson(f));
  const cv::Rect& roi = r.segmentation.roi;
  return {{"roi", {{"x", roi.x}, {"y", roi.y}, {"width", roi.width}, {"height", roi.height}}},
          {"geometry", {{"focal_px", g.focalPx}, {"cx", g.cx}, {"cy", g.cy}, {"baseline_m", g.baseline}}},
          {"objects", objects}};
}

void printMetric(const MetricFeatures& m, std::ostream& out) {
  out << std::fixed << std::setprecision(2) << "disparity " << m.disparity << " px, at (" << std::setprecision(3)
      << m.position.x() << ", " << m.position.y() << ", " << m.position.z() << ") m +-" << m.depthUncertainty
      << ", height " << m.height << " m, width " << m.width << " m" << std::defaultfloat;
}

void printSummary(const MeasureRequest& request, const CycleResult& r, const RectifiedGeometry& g, std::ostream& out) {
  const cv::Rect& roi = r.segmentation.roi;
  out << request.left << " | " << request.right << ", ROI x=" << roi.x << " y=" << roi.y << " " << roi.width << "x"
      << roi.height << ", f=" << g.focalPx << " px, B=" << g.baseline << " m, principal point (" << g.cx << ", "
      << g.cy << ")\n"
      << r.features.size() << (r.features.size() == 1 ? " object\n" : " objects\n");
  for (std::size_t k = 0; k < r.features.size(); ++k) {
    const ObjectFeatures& f = r.features[k];
    out << "  object " << k << ": " << std::left << std::setw(8) << f.colour << std::right << f.area << " px, box "
        << f.extent.bbox.x << "," << f.extent.bbox.y << " " << f.extent.bbox.width << "x" << f.extent.bbox.height
        << "; ";
    if (f.metric)
      printMetric(*f.metric, out);
    else
      out << "not found in the right image";
    out << "\n";
  }
}

cv::Scalar labelColour(std::size_t k) {
  static const cv::Scalar kColours[] = {{255, 0, 255}, {255, 255, 0}, {0, 255, 255}, {0, 128, 255}, {255, 0, 0}};
  return kColours[k % (sizeof kColours / sizeof kColours[0])];
}

/// Above `box`, or inside it at the image's top; moved left to end inside the image.
void drawLabel(cv::Mat& canvas, const std::string& text, const cv::Rect& box, const cv::Scalar& colour) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 2.4, 14, &baseline);
  const int y = box.y - 20 >= size.height ? box.y - 20 : box.y + size.height + 20;
  const cv::Point at(std::clamp(box.x, 0, std::max(0, canvas.cols - size.width)), y);
  // Dark outline under the text: readable on the photo's light and dark parts.
  // Drawn at full size and read at about a quarter of it (the report's width).
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 2.4, cv::Scalar(0, 0, 0), 14, cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 2.4, colour, 5, cv::LINE_AA);
}

std::string objectLabel(const ObjectFeatures& f) {
  std::ostringstream s;
  s << f.colour;
  if (f.metric)
    s << " d=" << std::fixed << std::setprecision(1) << f.metric->disparity << " px";
  else
    s << " (no match)";
  return s.str();
}

}  // namespace

RectifiedGeometry measureGeometry(const MeasureRequest& request, const cv::Size& imageSize) {
  const bool byNumbers = request.focalPx || request.baseline;
  if (request.calibration.empty() == !byNumbers)
    throw InvalidInput("measure needs either --calibration FILE or --focal PX with --baseline M");
  if (!request.calibration.empty()) return calibratedGeometry(request.calibration, imageSize);
  RectifiedGeometry g;
  g.focalPx = positiveFinite(request.focalPx, "--focal PX");
  g.baseline = positiveFinite(request.baseline, "--baseline M");
  // Without a calibration the optical axis is taken through the image's
  // centre: exact for a pair cropped symmetrically, otherwise it shifts X and
  // Y (not Z, not the sizes) by (offset / f) * Z.
  g.cx = (imageSize.width - 1) / 2.0;
  g.cy = (imageSize.height - 1) / 2.0;
  return g;
}

cv::Mat renderMeasureReport(const cv::Mat& left, const cv::Mat& right, const CycleResult& result, int width) {
  cv::Mat l = left.clone(), r = right.clone();
  const Segmentation& seg = result.segmentation;
  cv::rectangle(l, seg.roi, cv::Scalar(255, 255, 255), 2);
  for (std::size_t k = 0; k < result.features.size() && k < seg.objects.size(); ++k) {
    const ObjectFeatures& f = result.features[k];
    const cv::Scalar colour = labelColour(k);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(seg.objects[k].mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, seg.roi.tl());
    cv::drawContours(l, contours, -1, colour, 5, cv::LINE_AA);
    cv::rectangle(l, f.extent.bbox, colour, 5);
    drawLabel(l, objectLabel(f), f.extent.bbox, colour);
    if (f.metric) cv::rectangle(r, f.metric->rightBox, colour, 5);
  }
  cv::Mat both;
  cv::hconcat(l, r, both);
  const double scale = double(width) / both.cols;
  cv::resize(both, both, cv::Size(), scale, scale, cv::INTER_AREA);
  // 5 bits a channel: the outlines are what the picture shows, and a photo's
  // low bits would only triple the PNG (a 720 px report: 265 kB, not 466).
  cv::bitwise_and(both, cv::Scalar::all(0xF8), both);
  return both;
}

void runMeasure(const MeasureRequest& request, std::ostream& out) {
  const cv::Mat left = readColourImage(request.left);
  const cv::Mat right = readColourImage(request.right);
  if (right.size() != left.size())
    throw InvalidInput("the right image " + request.right + " is " + sizeText(right.size()) + " but the left image " +
                       request.left + " is " + sizeText(left.size()) + ": a rectified pair has one size");
  const RectifiedGeometry geometry = measureGeometry(request, left.size());
  const cv::Rect roi = request.roi ? parseRoi(*request.roi) : cv::Rect({0, 0}, left.size());
  // runCycle is segmentStep then featuresStep, the two servants' calls.
  const CycleResult result = runCycle(left, right, roi, geometry);
  if (!request.reportFile.empty()) {
    OutputFiles files;
    files.stage(request.reportFile, renderMeasureReport(left, right, result));
    files.commit();
  }
  if (request.json)
    out << resultJson(result, geometry).dump() << "\n";
  else
    printSummary(request, result, geometry, out);
}

void addMeasureCommand(CLI::App& app) {
  auto request = std::make_shared<MeasureRequest>();
  CLI::App* cmd = app.add_subcommand(
      "measure",
      "One vision cycle on a RECTIFIED stereo pair from files: the left image segmented (robust mode), each "
      "object's features with its disparity, 3D position, height and width (as ExtractFeatures computes them)");
  cmd->add_option("--left", request->left, "left image of a rectified pair (rows are epipolar lines)")->required();
  cmd->add_option("--right", request->right, "right image of the same rectified pair, same size")->required();
  auto* calibration = cmd->add_option("--calibration", request->calibration,
                                      "stereo calibration YAML (from `calibrate`) the pair was rectified with: "
                                      "focal length, principal point and baseline");
  auto* focal = cmd->add_option("--focal", request->focalPx, "focal length of the rectified pair, pixels");
  auto* baseline = cmd->add_option("--baseline", request->baseline,
                                   "baseline, metres; the principal point is then the image centre");
  calibration->excludes(focal)->excludes(baseline);
  focal->needs(baseline);
  baseline->needs(focal);
  cmd->add_option("--roi", request->roi, "region of interest X,Y,W,H in left-image pixels (default: whole image)");
  cmd->add_flag("--json", request->json, "print the result as JSON on stdout");
  cmd->add_option("--report", request->reportFile, "write a picture of the pair and the matches (PNG)");
  cmd->callback([request] { runMeasure(*request, std::cout); });
}

}  // namespace fv
