#include "client/reports/segmentation_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace fv {
namespace {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kRoiColour(0, 200, 255);
const cv::Scalar kPaper(255, 255, 255);
constexpr int kPanelWidth = 600;
constexpr int kPlotHeight = 320;
constexpr int kTitleHeight = 28;

/// A saturated display colour for a hue interval, so each outline shows the
/// colour the object was segmented by.
cv::Scalar displayColour(const HueInterval& interval) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(interval.centre(), 255, 200));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

void label(cv::Mat& canvas, const std::string& text, cv::Point at, const cv::Scalar& colour,
           double scale = 0.5) {
  // Keep the whole text on the canvas: labels of objects at the right or
  // top edge would otherwise be cut off.
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 3, &baseline);
  at.x = std::clamp(at.x, 2, std::max(2, canvas.cols - size.width - 2));
  at.y = std::clamp(at.y, size.height + 2, std::max(size.height + 2, canvas.rows - baseline - 2));
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3,
              cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string objectLabel(std::size_t index, const SegmentedObject& o) {
  return std::to_string(index) + " " + o.colour + " " + toString(o.interval);
}

/// The image, faded outside the objects, with outlines, boxes and labels.
cv::Mat overlayPanel(const cv::Mat& bgr, const Segmentation& seg, const std::string& title) {
  cv::Mat panel;
  cv::addWeighted(bgr, 0.45, cv::Mat(bgr.size(), bgr.type(), kPaper), 0.55, 0.0, panel);
  for (const SegmentedObject& o : seg.objects) {
    cv::Mat full = cv::Mat::zeros(bgr.size(), CV_8UC1);
    o.mask.copyTo(full(seg.roi));
    bgr.copyTo(panel, full);
  }
  const double scale = static_cast<double>(kPanelWidth) / bgr.cols;
  cv::resize(panel, panel, cv::Size(), scale, scale, cv::INTER_AREA);
  auto scaled = [scale](const cv::Rect& r) {
    return cv::Rect(cv::Point(std::lround(r.x * scale), std::lround(r.y * scale)),
                    cv::Point(std::lround(r.br().x * scale), std::lround(r.br().y * scale)));
  };
  cv::rectangle(panel, scaled(seg.roi), kRoiColour, 2);
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    const cv::Scalar colour = displayColour(o.interval);
    std::vector<std::vector<cv::Point>> contours = objectOutlines(o, seg.roi);
    for (auto& contour : contours)
      for (auto& p : contour) p = cv::Point(std::lround(p.x * scale), std::lround(p.y * scale));
    cv::drawContours(panel, contours, -1, colour, 2, cv::LINE_AA);
    for (const Blob& b : o.blobs) cv::rectangle(panel, scaled(b.bbox), colour, b.dominant ? 2 : 1);
    if (!o.blobs.empty()) {
      const cv::Rect box = scaled(o.blobs.front().bbox);
      label(panel, objectLabel(k, o), {box.x, std::max(12, box.y - 4)}, colour);
    }
  }
  cv::Mat titled(panel.rows + kTitleHeight, panel.cols, CV_8UC3, kPaper);
  panel.copyTo(titled(cv::Rect(0, kTitleHeight, panel.cols, panel.rows)));
  label(titled, title, {8, 20}, kInk, 0.6);
  return titled;
}

/// I(i) (dark line, left axis) and n(i) (grey, right axis, scaled to fit)
/// against the increment; objects as filled dots, rejected minima as rings.
cv::Mat characteristicPlot(const Segmentation& seg, int width) {
  cv::Mat plot(kPlotHeight, width, CV_8UC3, kPaper);
  const cv::Rect area(60, 48, width - 120, kPlotHeight - 94);
  const Characteristic& ch = seg.characteristic;
  double maxI = 0.1;
  std::int64_t maxN = 1;
  for (const auto& s : ch) { maxI = std::max(maxI, s.uncertainty); maxN = std::max(maxN, s.segmented); }
  const int count = static_cast<int>(ch.size());
  auto x = [&](int i) { return area.x + (count > 1 ? i * area.width / (count - 1) : 0); };
  auto yI = [&](double v) { return area.br().y - static_cast<int>(v / maxI * area.height); };
  auto yN = [&](std::int64_t n) { return area.br().y - static_cast<int>(double(n) / maxN * area.height); };

  cv::rectangle(plot, area, cv::Scalar(200, 200, 200), 1);
  for (int i = 0; i + 1 < count; ++i) {
    cv::line(plot, {x(i), yN(ch[i].segmented)}, {x(i + 1), yN(ch[i + 1].segmented)},
             cv::Scalar(170, 170, 170), 1, cv::LINE_AA);
    cv::line(plot, {x(i), yI(ch[i].uncertainty)}, {x(i + 1), yI(ch[i + 1].uncertainty)}, kInk, 2,
             cv::LINE_AA);
  }
  for (const RejectedMinimum& r : seg.rejected)
    cv::circle(plot, {x(r.increment), yI(ch[r.increment].uncertainty)}, 5, cv::Scalar(120, 120, 120), 1,
               cv::LINE_AA);
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    const cv::Point at(x(o.increment), yI(o.uncertainty));
    cv::circle(plot, at, 6, displayColour(o.interval), cv::FILLED, cv::LINE_AA);
    label(plot, std::to_string(k), at + cv::Point(-4, -10), kInk, 0.45);
  }
  for (int i = 0; i < count; i += 20) {
    label(plot, std::to_string(i), {x(i) - 8, area.br().y + 18}, kInk, 0.4);
    cv::line(plot, {x(i), area.br().y}, {x(i), area.br().y + 4}, kInk, 1);
  }
  char axis[64];
  std::snprintf(axis, sizeof axis, "I max %.2f", maxI);
  label(plot, axis, {4, area.y - 6}, kInk, 0.4);
  label(plot, "n max " + std::to_string(maxN), {area.br().x - 80, area.y - 6}, cv::Scalar(130, 130, 130), 0.4);
  label(plot, "threshold increment i (interval [i, i+" + std::to_string(seg.width) + "])",
        {area.x, kPlotHeight - 12}, kInk, 0.45);
  label(plot, std::string("characteristic (") + toString(seg.mode) +
                  "): uncertainty I(i) dark, segmented n(i) grey; dots = objects, rings = rejected",
        {8, 20}, kInk, 0.5);
  return plot;
}

}  // namespace

std::vector<std::vector<cv::Point>> objectOutlines(const SegmentedObject& object, const cv::Rect& roi) {
  std::vector<std::vector<cv::Point>> contours;
  if (object.mask.empty()) return contours;
  cv::findContours(object.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, roi.tl());
  return contours;
}

cv::Mat renderReport(const cv::Mat& bgr, const Segmentation& closedLoop, const Segmentation& openLoop) {
  const cv::Mat left = overlayPanel(bgr, closedLoop,
                                    std::string("closed loop (") + toString(closedLoop.mode) + "): " +
                                        std::to_string(closedLoop.objects.size()) + " object(s)");
  const cv::Mat right = overlayPanel(bgr, openLoop, "open loop (mean hue): " +
                                                         (openLoop.objects.empty() ? std::string("-")
                                                                                   : toString(openLoop.objects[0].interval)));
  cv::Mat top;
  cv::hconcat(left, right, top);
  cv::Mat report;
  cv::vconcat(top, characteristicPlot(closedLoop, top.cols), report);
  return report;
}

}  // namespace fv
