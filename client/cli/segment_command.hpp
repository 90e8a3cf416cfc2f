#pragma once
// `friend-vision segment`: closed-loop segmentation of one image's ROI.
#include <iosfwd>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "skills/segmentation/segmentation.hpp"

namespace fv {

struct SegmentRequest {
  std::string image;                ///< path of the colour image
  std::optional<std::string> roi;   ///< "X,Y,W,H"; the whole image if absent
  SegmentationMode mode = SegmentationMode::Robust;
  int width = 20;
  bool json = false;
  std::string masksDir;             ///< empty: no masks
  std::string reportFile;           ///< empty: no report
};

/// Reads an image for segmentation: 8- or 16-bit with 3 or 4 channels
/// (alpha dropped, 16 bits scaled to 8). Throws InvalidInput naming the file
/// when it is missing, unreadable, or not a colour image.
cv::Mat readColourImage(const std::string& path);

/// Parses "X,Y,W,H" (integers). Throws InvalidInput otherwise.
cv::Rect parseRoi(const std::string& text);

/// Runs the command: output to `out`, files written all or nothing.
/// Throws InvalidInput / RuntimeFailure; the CLI maps them to exit codes.
void runSegment(const SegmentRequest& request, std::ostream& out);

}  // namespace fv
