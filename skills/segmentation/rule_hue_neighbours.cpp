// Rule 4, by hue: groups of neighbouring candidates, and the shared hues split between them.
#include "skills/segmentation/segmentation_rules.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <tuple>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"
#include "base/rect_text.hpp"
#include "skills/segmentation/byte_runs.hpp"
#include "skills/segmentation/mask_overlap.hpp"

namespace fv::segmentation_rules {

void groupHueNeighbours(std::vector<Candidate>& candidates, int width) {
  const int count = static_cast<int>(candidates.size());
  for (int k = 0; k < count; ++k) candidates[k].group = k;
  for (int k = 0; count > 1 && k < count; ++k) {
    const HueInterval& a = candidates[k].sample.interval;
    const HueInterval& b = candidates[(k + 1) % count].sample.interval;
    const int gap = (b.lo - a.hi - 1 + kHueLevels) % kHueLevels;
    if (!a.contains(b.lo) && gap > width / 2) continue;
    const int from = candidates[(k + 1) % count].group, to = candidates[k].group;
    const int joined = std::min(from, to);
    for (Candidate& c : candidates)
      if (c.group == from || c.group == to) c.group = joined;
  }
}

int otsuCut(const std::vector<std::int64_t>& histogram, const HueInterval& a, const HueInterval& b) {
  // Positions along the circle from a.lo to b.hi; the cut c splits them
  // into [0, c) for a and [c, span) for b.
  const int span = (b.hi - a.lo + kHueLevels) % kHueLevels + 1;
  const int firstCut = (b.lo - a.lo + kHueLevels) % kHueLevels;   // b.lo
  const int lastCut = (a.hi - a.lo + kHueLevels) % kHueLevels + 1;  // a.hi + 1
  auto count = [&](int t) { return static_cast<double>(histogram[(a.lo + t) % kHueLevels]); };
  double total = 0, moment = 0;
  for (int t = 0; t < span; ++t) { total += count(t); moment += t * count(t); }
  double below = 0, belowMoment = 0, best = -1;
  int cut = firstCut;
  for (int t = 0; t < lastCut; ++t) {
    if (t >= firstCut) {
      const double above = total - below;
      const double score = below > 0 && above > 0
          ? below * above * std::pow(belowMoment / below - (moment - belowMoment) / above, 2)
          : 0.0;
      if (score > best) { best = score; cut = t; }
    }
    below += count(t);
    belowMoment += t * count(t);
  }
  return (a.lo + std::max(cut, 1)) % kHueLevels;  // a keeps its first hue
}

namespace {

/// Rule 4's cut beside a population of one hue between two neighbours: the
/// steepest cliff of n (rule 1b's, one step of the sweep at least halving
/// or doubling it) on the way from a's increment to b's is that hue leaving
/// (a drop at step j -> j + 1: hue j) or entering (a rise: hue j + width +
/// 1). When the hue next to it, toward the other side, holds at most
/// `tailShare` of its pixels (it has no spread of its own there), the other
/// side's hues begin right next to it, as far as the shared hues allow.
/// Returns the hue where b's owned hues begin, or -1 (no such population:
/// otsuCut decides).
///
/// Otsu's criterion weighs both sides alike, and beside one hue it cuts
/// halfway between the means: smarties.png's red candies are (R, 0, 0), hue
/// 0 under any gamma, and its cut at 4 under gamma 1.3 gives red the orange
/// candies' hues up to 3, most of one of them. A population with a spread
/// is left to Otsu: the white wall of smarties.png under a warm lamp, with
/// the colour cast left in, is hue 30 with 15 % of that at 29, and a cut at
/// 29 there makes the candies' fringes one region with the wall.
int singleHueCut(const Characteristic& ch, const std::vector<std::int64_t>& histogram, const Candidate& a,
                 const Candidate& b, int width, double tailShare) {
  const int n = static_cast<int>(ch.size());
  double steepest = 0;
  int spike = -1, beside = -1;  // the population's hue, and its neighbour toward the other side
  bool leaving = false;         // a drop: the population is a's
  for (int j = a.sample.increment; j != b.sample.increment; j = (j + 1) % n) {
    if (!isCliff(ch, j, (j + 1) % n)) continue;
    const std::int64_t here = ch[j].segmented, next = ch[(j + 1) % n].segmented;
    const double ratio = static_cast<double>(std::max(here, next)) /
                         static_cast<double>(std::max<std::int64_t>(std::min(here, next), 1));
    if (ratio <= steepest) continue;
    steepest = ratio;
    leaving = here > next;
    spike = leaving ? j : (j + width + 1) % kHueLevels;
    beside = leaving ? (j + 1) % kHueLevels : (j + width) % kHueLevels;
  }
  if (spike < 0 || static_cast<double>(histogram[beside]) > tailShare * static_cast<double>(histogram[spike]))
    return -1;
  // Along the circle from a's first owned hue: b's may begin from its own
  // first hue (never at a's first) up to the one after a's last.
  const auto along = [&](int hue) { return (hue - a.owned.lo + kHueLevels) % kHueLevels; };
  const int first = std::max(1, along(b.owned.lo)), last = along(a.owned.hi) + 1;
  const int wanted = along(leaving ? beside : spike);
  return (a.owned.lo + std::clamp(wanted, first, last)) % kHueLevels;
}

}  // namespace

std::vector<int> splitSharedHues(const std::vector<std::int64_t>& histogram, const Characteristic& ch, int width,
                                 double tailShare, std::vector<Candidate>& candidates) {
  const int count = static_cast<int>(candidates.size());
  for (int k = 0; count > 1 && k < count; ++k) {
    Candidate& a = candidates[k];
    Candidate& b = candidates[(k + 1) % count];
    if (!a.owned.contains(b.owned.lo) || a.owned == b.owned) continue;  // no shared hues
    int cut = singleHueCut(ch, histogram, a, b, width, tailShare);
    if (cut < 0) cut = otsuCut(histogram, a.owned, b.owned);
    a.owned.hi = (cut + kHueLevels - 1) % kHueLevels;
    b.owned.lo = cut;
  }
  std::vector<int> owner(256, -1);
  for (int k = 0; k < count; ++k)
    for (int h = 0; h < kHueLevels; ++h)
      if (candidates[k].owned.contains(h) && owner[h] < 0) owner[h] = k;
  return owner;
}

cv::Mat ownerOfPixels(const cv::Mat& codes, const std::vector<int>& hueOwner) {
  std::uint8_t table[256];
  for (int v = 0; v < 256; ++v) table[v] = hueOwner[v] < 0 ? 255 : static_cast<std::uint8_t>(hueOwner[v]);
  table[kAchromatic] = 255;  // never segmented, so never owned
  cv::Mat owner(codes.size(), CV_8UC1);
  for (int y = 0; y < codes.rows; ++y) {
    const std::uint8_t* c = codes.ptr<std::uint8_t>(y);
    std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    int x = 0;
    for (; x + 16 <= codes.cols; x += 16) {
      if (sixteenOf(c + x, kAchromatic)) {
        std::memset(o + x, 255, 16);
        continue;
      }
      for (int i = x; i < x + 16; ++i) o[i] = table[c[i]];
    }
    for (; x < codes.cols; ++x) o[x] = table[c[x]];
  }
  return owner;
}

std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, const cv::Rect& area, int count) {
  std::vector<int> left(256, INT_MAX), right(256, -1), top(256, INT_MAX), bottom(256, -1);
  const int x0 = area.x, x1 = area.x + area.width;
  for (int y = area.y; y < area.y + area.height; ++y) {
    const std::uint8_t* o = owner.ptr<std::uint8_t>(y);
    for (int x = x0; x < x1; ++x) {
      if (x + 16 <= x1 && sixteenOf(o + x, 255)) {
        x += 15;
        continue;
      }
      const int k = o[x];
      if (k == 255) continue;
      // A run of one owner updates its box once: per pixel, each update
      // would wait for the previous one's store.
      int last = x;
      while (last + 17 <= x1 && sixteenOf(o + last + 1, static_cast<std::uint8_t>(k))) last += 16;
      while (last + 1 < x1 && o[last + 1] == k) ++last;
      left[k] = std::min(left[k], x);
      right[k] = std::max(right[k], last);
      top[k] = std::min(top[k], y);
      bottom[k] = y;
      x = last;
    }
  }
  std::vector<cv::Rect> boxes(count);
  for (int k = 0; k < count; ++k)
    if (right[k] >= 0) boxes[k] = cv::Rect(left[k], top[k], right[k] - left[k] + 1, bottom[k] - top[k] + 1);
  return boxes;
}

std::vector<cv::Rect> ownerBoxes(const cv::Mat& owner, int count) {
  return ownerBoxes(owner, cv::Rect({0, 0}, owner.size()), count);
}

}  // namespace fv::segmentation_rules
