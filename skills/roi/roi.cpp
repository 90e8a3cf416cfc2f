#include "skills/roi/roi.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "skills/colour/colour.hpp"
#include "skills/features/object_features.hpp"

namespace fv {
namespace {

std::string pointText(const cv::Point& p) {
  return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
}

void requirePixelInside(const cv::Point& pixel, const cv::Size& size) {
  if (!cv::Rect({0, 0}, size).contains(pixel))
    throw InvalidInput("pixel " + pointText(pixel) + " is outside the " + sizeText(size) +
                       " image (x in [0, " + std::to_string(size.width) + "), y in [0, " +
                       std::to_string(size.height) + "))");
}

void validate(const cv::Mat& bgr, const cv::Point& pixel, const PixelRoiOptions& o) {
  requireColourImage(bgr, "image to segment by colour");
  requirePixelInside(pixel, bgr.size());
  if (o.initialSide < 3 || o.margin < 1 || o.maxIterations < 1 || o.clickTolerance < 0 ||
      o.neck < 0)
    throw InvalidInput("pixel ROI options: need initial side >= 3, margin >= 1, iterations >= 1, "
                       "click tolerance >= 0, neck >= 0; got " + std::to_string(o.initialSide) +
                       ", " + std::to_string(o.margin) + ", " + std::to_string(o.maxIterations) +
                       ", " + std::to_string(o.clickTolerance) + ", " + std::to_string(o.neck));
}

/// The mask with the holes of its regions filled: a specular highlight or
/// a printed letter inside an object is part of it for the click.
cv::Mat fillHoles(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> outlines;
  cv::findContours(mask.clone(), outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat filled = cv::Mat::zeros(mask.size(), CV_8UC1);
  cv::drawContours(filled, outlines, -1, 255, cv::FILLED);
  return filled;
}

/// The nearest set pixel of `mask` to `p` within `radius` (Chebyshev
/// search box, Euclidean distance), if any.
std::optional<cv::Point> nearestSet(const cv::Mat& mask, const cv::Point& p, int radius) {
  const cv::Rect box = cv::Rect(p.x - radius, p.y - radius, 2 * radius + 1, 2 * radius + 1) &
                       cv::Rect({0, 0}, mask.size());
  std::optional<cv::Point> best;
  double bestDistance = radius + 0.5;
  for (int y = box.y; y < box.br().y; ++y)
    for (int x = box.x; x < box.br().x; ++x) {
      const double d = std::hypot(x - p.x, y - p.y);
      if (mask.at<std::uint8_t>(y, x) && d <= bestDistance) best = cv::Point(x, y), bestDistance = d;
    }
  return best;
}

struct Region {
  cv::Rect box;  ///< full-image pixels
  const SegmentedObject* object = nullptr;
  double distance = 0.0;  ///< from the click to the region
};

/// The bounding box of the 8-connected region of `mask` holding `seed`.
cv::Rect regionBox(const cv::Mat& mask, const cv::Point& seed) {
  cv::Mat labels, stats, centroids;
  cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  const int k = labels.at<int>(seed);
  return {stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
          stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)};
}

/// `box` grown by the other regions of `mask` that are parts of the same
/// physical object: above or below it, overlapping its columns by half the
/// narrower width, at most 1.5 box widths away (GroupingOptions). A bottle's label or an
/// object standing in front of it cuts its colour region into pieces
/// stacked on each other; the clicked piece alone is not the bottle.
cv::Rect withParts(const cv::Mat& mask, cv::Rect box, int minArea) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  for (bool grew = true; grew;) {
    grew = false;
    for (int k = 1; k < count; ++k) {
      const cv::Rect r(stats.at<int>(k, cv::CC_STAT_LEFT), stats.at<int>(k, cv::CC_STAT_TOP),
                       stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT));
      if (stats.at<int>(k, cv::CC_STAT_AREA) < minArea || (r & box) == r) continue;
      const int overlap = std::min(r.br().x, box.br().x) - std::max(r.x, box.x);
      const int gap = std::max(r.y - box.br().y, box.y - r.br().y);
      // The features' grouping's bounds (GroupingOptions): one rule for a
      // bottle cut by its label, whether clicked or segmented.
      const GroupingOptions rule;
      if (overlap < rule.minColumnOverlap * std::min(r.width, box.width) || gap > rule.maxGapPerWidth * box.width) continue;
      box |= r;
      grew = true;
    }
  }
  return box;
}

/// The mask without necks narrower than `neck` px: two objects of one
/// colour that touch (a red and a dark-red candy side by side) are two
/// regions, while an opening by a small disc leaves each compact object's
/// outline, and so its box, as it was.
cv::Mat cutNecks(const cv::Mat& mask, int neck) {
  if (neck < 2) return mask;
  cv::Mat opened;
  cv::morphologyEx(mask, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {neck, neck}));
  return opened;
}

/// The region under the click: of all objects' regions, the one holding
/// the pixel, else the nearest within the tolerance.
std::optional<Region> clickedRegion(const Segmentation& seg, const cv::Point& pixel,
                                    const PixelRoiOptions& o) {
  const cv::Point local = pixel - seg.roi.tl();
  const int tolerance = o.clickTolerance;
  std::optional<Region> best;
  for (const auto& object : seg.objects) {
    const cv::Mat filled = cutNecks(fillHoles(object.mask), o.neck);
    const auto hit = nearestSet(filled, local, tolerance);
    if (!hit) continue;
    const double distance = cv::norm(*hit - local);
    if (best && best->distance <= distance) continue;
    const cv::Rect part = regionBox(filled, *hit);
    best = Region{withParts(filled, part, o.segmentation.blobs.minArea) + seg.roi.tl(), &object, distance};
  }
  return best;
}

/// Distance from the pixel to the nearest segmented pixel, for the message
/// of a click on background; negative when nothing was segmented.
double nearestObjectDistance(const Segmentation& seg, const cv::Point& pixel) {
  double best = -1.0;
  for (const auto& object : seg.objects) {
    std::vector<cv::Point> points;
    cv::findNonZero(object.mask, points);
    for (const auto& p : points) {
      const double d = cv::norm(p + seg.roi.tl() - pixel);
      if (best < 0 || d < best) best = d;
    }
  }
  return best;
}

struct Sides {
  bool left = false, top = false, right = false, bottom = false;
  bool any() const { return left || top || right || bottom; }
};

/// The sides of `window` the region box reaches.
Sides touched(const cv::Rect& box, const cv::Rect& window) {
  return {box.x <= window.x, box.y <= window.y, box.br().x >= window.br().x,
          box.br().y >= window.br().y};
}

/// Sides of `window` that lie on the image's border: they cannot grow.
Sides atImage(const cv::Rect& window, const cv::Size& image) {
  return {window.x == 0, window.y == 0, window.br().x == image.width, window.br().y == image.height};
}

/// The region plus the margin, and half the region more on each side it
/// touches (the object goes on beyond the window there), clipped.
cv::Rect nextWindow(const cv::Rect& box, const Sides& grow, int margin, const cv::Size& image) {
  const int dx = box.width / 2, dy = box.height / 2;
  const int left = margin + (grow.left ? dx : 0), right = margin + (grow.right ? dx : 0);
  const int top = margin + (grow.top ? dy : 0), bottom = margin + (grow.bottom ? dy : 0);
  const cv::Rect next(box.x - left, box.y - top, box.width + left + right,
                      box.height + top + bottom);
  return next & cv::Rect({0, 0}, image);
}

/// The window is tight when no side is more than half a margin off the
/// next one: another segmentation would give the same window.
bool tight(const cv::Rect& window, const cv::Rect& next, int margin) {
  const int slack = std::max(1, margin / 2);
  return std::abs(window.x - next.x) <= slack && std::abs(window.y - next.y) <= slack &&
         std::abs(window.br().x - next.br().x) <= slack &&
         std::abs(window.br().y - next.br().y) <= slack;
}

[[noreturn]] void nothingAt(const cv::Point& pixel, const Segmentation& last, int iterations,
                            int tolerance) {
  const double d = nearestObjectDistance(last, pixel);
  const std::string nearest =
      d < 0 ? "nothing was segmented"
            : "the nearest segmented object is " + std::to_string(int(std::lround(d))) +
                  " px away (tolerance " + std::to_string(tolerance) + " px)";
  throw NotFound("no object at pixel " + pointText(pixel) + ": " + nearest + ", after " +
                 std::to_string(iterations) + " segmentation(s) up to a " +
                 sizeText(last.roi.size()) + " window");
}

}  // namespace

cv::Rect pixelWindow(const cv::Point& pixel, const cv::Size& imageSize, int side) {
  requirePixelInside(pixel, imageSize);
  if (side < 3) throw InvalidInput("window side must be at least 3 px, got " + std::to_string(side));
  const cv::Rect window(pixel.x - side / 2, pixel.y - side / 2, side, side);
  return window & cv::Rect({0, 0}, imageSize);
}

const char* toString(PixelRoiStop stop) {
  switch (stop) {
    case PixelRoiStop::Enclosed: return "enclosed";
    case PixelRoiStop::ImageLimit: return "image-limit";
    case PixelRoiStop::Iterations: return "iterations";
  }
  return "?";
}

PixelRoi roiFromPixel(const cv::Mat& bgr, const cv::Point& pixel, const PixelRoiOptions& options) {
  validate(bgr, pixel, options);
  const cv::Rect image({0, 0}, bgr.size());
  PixelRoi result;
  int side = options.initialSide;
  cv::Rect window = pixelWindow(pixel, bgr.size(), side);
  // Once enclosed, one look two box widths above and below for further
  // parts of the object (withParts); when there are none, the enclosed
  // window stands.
  std::optional<PixelRoi> enclosed;
  for (result.iterations = 1; result.iterations <= options.maxIterations; ++result.iterations) {
    result.windows.push_back(window);
    const Segmentation seg = segment(bgr, window, options.segmentation);
    const auto region = clickedRegion(seg, pixel, options);
    if (enclosed) {
      // Only a part above or below counts: the wider look may also shift the
      // object's outline by a few pixels, which is no new part.
      if (!region || region->box.height <= enclosed->objectBox.height + options.margin) {
        enclosed->iterations = result.iterations;
        enclosed->windows = result.windows;
        return *enclosed;
      }
      enclosed.reset();  // a part was found: go on with the larger object
    }
    if (!region) {
      // An object larger than the window fills it and robust mode rejects
      // it as background: look wider before calling it background.
      if (window == image || result.iterations == options.maxIterations)
        nothingAt(pixel, seg, result.iterations, options.clickTolerance);
      side *= 2;
      window = pixelWindow(pixel, bgr.size(), side);
      continue;
    }
    result.objectBox = region->box;
    result.colour = region->object->colour;
    result.interval = region->object->interval;
    const Sides border = atImage(window, bgr.size());
    const Sides reach = touched(region->box, window);
    const Sides grow{reach.left && !border.left, reach.top && !border.top,
                     reach.right && !border.right, reach.bottom && !border.bottom};
    const cv::Rect next = nextWindow(region->box, grow, options.margin, bgr.size());
    result.roi = next;
    if (!grow.any() && tight(window, next, options.margin)) {
      result.roi = window;
      result.stop = reach.any() ? PixelRoiStop::ImageLimit : PixelRoiStop::Enclosed;
      if (result.stop != PixelRoiStop::Enclosed || result.iterations == options.maxIterations) return result;
      enclosed = result;
      const int look = 2 * region->box.width;
      window = cv::Rect(window.x, window.y - look, window.width, window.height + 2 * look) & image;
      continue;
    }
    window = next;
  }
  result.iterations = options.maxIterations;
  result.stop = PixelRoiStop::Iterations;
  return result;
}

}  // namespace fv
