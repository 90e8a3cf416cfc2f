#include "client/cli/segment_command.hpp"

#include <filesystem>
#include <iomanip>
#include <ostream>
#include <regex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "client/reports/output_files.hpp"
#include "client/reports/segmentation_json.hpp"
#include "client/reports/segmentation_report.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

bool everyPixelGrey(const cv::Mat& bgr) {
  std::vector<cv::Mat> planes;
  cv::split(bgr, planes);
  return cv::countNonZero(planes[0] != planes[1]) == 0 && cv::countNonZero(planes[1] != planes[2]) == 0;
}

std::string maskPath(const std::string& dir, std::size_t index) {
  return (fs::path(dir) / ("object-" + std::to_string(index) + ".png")).string();
}

cv::Mat fullSizeMask(const SegmentedObject& object, const cv::Rect& roi, const cv::Size& size) {
  cv::Mat full = cv::Mat::zeros(size, CV_8UC1);
  object.mask.copyTo(full(roi));
  return full;
}

void printSummary(const std::string& image, const cv::Size& size, const Segmentation& seg,
                  std::ostream& out) {
  out << image << " (" << size.width << "x" << size.height << "), ROI x=" << seg.roi.x
      << " y=" << seg.roi.y << " " << seg.roi.width << "x" << seg.roi.height << ", "
      << toString(seg.mode) << " mode, interval width " << seg.width << "\n";
  out << seg.objects.size() << (seg.objects.size() == 1 ? " object" : " objects") << " from "
      << seg.minima.size() << " local minima of I\n";
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    out << "  object " << k << ": " << std::left << std::setw(8) << o.colour << std::right
        << toString(o.interval) << "  I=" << std::fixed << std::setprecision(3) << o.uncertainty
        << "  " << o.blobs.size() << (o.blobs.size() == 1 ? " blob" : " blobs") << ", "
        << o.area() << " px";
    if (!o.blobs.empty()) {
      const Blob& d = o.blobs.front();
      out << "; dominant " << d.area << " px at (" << std::setprecision(1) << d.centroid.x << ","
          << d.centroid.y << "), box " << d.bbox.width << "x" << d.bbox.height;
    }
    out << "\n" << std::defaultfloat;
  }
  for (const RejectedMinimum& r : seg.rejected)
    out << "  not an object: " << toString(r.interval) << " " << r.reason << "\n";
}

}  // namespace

cv::Mat readColourImage(const std::string& path) {
  if (!fs::exists(path)) throw InvalidInput("image " + path + " does not exist");
  cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw InvalidInput("image " + path + " cannot be read as an image");
  if (raw.channels() < 3)
    throw InvalidInput("image " + path + " is not a colour image: it has " +
                       std::to_string(raw.channels()) + " channel(s), expected 3 (RGB)");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U)
    throw InvalidInput("image " + path + " has pixel type " + cv::typeToString(raw.type()) +
                       ", expected 8 or 16 bits per channel");
  cv::Mat bgr = raw;
  if (raw.channels() == 4) cv::cvtColor(raw, bgr, cv::COLOR_BGRA2BGR);
  if (bgr.depth() == CV_16U) bgr.convertTo(bgr, CV_8U, 1.0 / 257.0);
  if (everyPixelGrey(bgr))
    throw InvalidInput("image " + path + " is not a colour image: every pixel is grey");
  return bgr;
}

cv::Rect parseRoi(const std::string& text) {
  static const std::regex kRoi(R"(\s*(-?\d+)\s*,\s*(-?\d+)\s*,\s*(-?\d+)\s*,\s*(-?\d+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, kRoi))
    throw InvalidInput("ROI '" + text + "' is not X,Y,W,H (four integers)");
  try {
    return {std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
  } catch (const std::out_of_range&) {
    throw InvalidInput("ROI '" + text + "' has a number out of range");
  }
}

void runSegment(const SegmentRequest& request, std::ostream& out) {
  const cv::Mat image = readColourImage(request.image);
  const cv::Rect roi = request.roi ? parseRoi(*request.roi) : cv::Rect({0, 0}, image.size());
  SegmentationOptions options;
  options.mode = request.mode;
  options.width = request.width;
  const Segmentation seg = segment(image, roi, options);

  OutputFiles files;
  std::vector<std::string> maskPaths;
  if (!request.masksDir.empty()) {
    std::error_code ec;
    fs::create_directories(request.masksDir, ec);
    if (ec) throw RuntimeFailure("cannot create mask folder " + request.masksDir + ": " + ec.message());
    for (std::size_t k = 0; k < seg.objects.size(); ++k) {
      maskPaths.push_back(maskPath(request.masksDir, k));
      files.stage(maskPaths.back(), fullSizeMask(seg.objects[k], roi, image.size()));
    }
  }
  if (!request.reportFile.empty()) {
    SegmentationOptions baseline = options;
    baseline.mode = SegmentationMode::OpenLoop;
    files.stage(request.reportFile, renderReport(image, seg, segment(image, roi, baseline)));
  }
  files.commit();

  if (request.json)
    out << toJson(seg, maskPaths).dump() << "\n";
  else
    printSummary(request.image, image.size(), seg, out);
}

}  // namespace fv
