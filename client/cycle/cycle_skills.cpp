#include "client/cycle/cycle_skills.hpp"

#include "skills/colour/colour.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv {

void requireColourPair(const cv::Mat& left, const cv::Mat& right) {
  requireColourImage(left, "left image");
  requireColourImage(right, "right image");
  if (left.size() != right.size())
    throw InvalidInput("the right image is " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                       " but the left one " + std::to_string(left.cols) + "x" + std::to_string(left.rows));
}

FrameRecord frameRecordOf(const StereoFrame& frame, const cv::Size& size, const std::string& source) {
  FrameRecord record;
  record.stamp = toSeconds(frame.stamp);
  record.source = source;
  record.calibrationId = frame.calibrationId;
  record.width = size.width;
  record.height = size.height;
  record.mount = toRecord(frame.mount);
  return record;
}

}  // namespace fv
