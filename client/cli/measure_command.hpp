#pragma once
// `friend-vision measure`: one vision cycle on a rectified stereo pair from
// files — the left image segmented (robust mode), every object's features
// with the metric ones from the right image, computed by the same steps the
// ClosedLoopSegment and ExtractFeatures servants call (skills/cycle/vision_cycle.hpp).
#include <iosfwd>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "skills/cycle/vision_cycle.hpp"
#include "skills/stereo/stereo.hpp"

namespace CLI { class App; }

namespace fv {

struct MeasureRequest {
  std::string left, right;           ///< a rectified pair
  std::string calibration;           ///< YAML of `calibrate`; empty: focal and baseline
  std::optional<double> focalPx;     ///< px
  std::optional<double> baseline;    ///< m
  std::optional<std::string> roi;    ///< "X,Y,W,H"; the whole image if absent
  bool json = false;
  std::string reportFile;            ///< empty: no report
};

/// The pair's geometry: the calibration's rectified projections, or the
/// focal length and baseline given with the principal point at the image
/// centre ((width - 1) / 2, (height - 1) / 2). Throws InvalidInput naming
/// what is wrong: neither or both given, a number not finite and positive,
/// a calibration made for another image size.
RectifiedGeometry measureGeometry(const MeasureRequest& request, const cv::Size& imageSize);

/// The picture of --report: the left image with each object's outline and
/// box labelled with its disparity, the right image with the box it was
/// matched to; scaled to `width` px across.
cv::Mat renderMeasureReport(const cv::Mat& left, const cv::Mat& right, const CycleResult& result, int width = 720);

/// Runs the command. InvalidInput (exit 2) for a missing or unreadable
/// image, images of different sizes, a bad ROI or geometry.
void runMeasure(const MeasureRequest& request, std::ostream& out);

/// Adds `measure` to the CLI.
void addMeasureCommand(CLI::App& app);

}  // namespace fv
