#include "camera/raw16.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <future>
#include <mutex>

#include <dc1394/conversions.h>
#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/image_checks.hpp"
#include "base/rect_text.hpp"

namespace fv {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct TileName {
  BayerTile tile;
  const char* name;
  std::uint32_t reg;  // the ASCII letters as the camera's register holds them
};
constexpr std::array<TileName, 5> kTiles{{
    {BayerTile::RGGB, "RGGB", 0x52474742u},
    {BayerTile::GBRG, "GBRG", 0x47425247u},
    {BayerTile::GRBG, "GRBG", 0x47524247u},
    {BayerTile::BGGR, "BGGR", 0x42474752u},
    {BayerTile::Mono, "mono", 0x59595959u},
}};

constexpr std::array<const char*, 8> kMethods{
    {"nearest", "simple", "bilinear", "hqlinear", "downsample", "edgesense", "vng", "ahd"}};

dc1394color_filter_t toDc1394(BayerTile tile) {
  switch (tile) {
    case BayerTile::RGGB: return DC1394_COLOR_FILTER_RGGB;
    case BayerTile::GBRG: return DC1394_COLOR_FILTER_GBRG;
    case BayerTile::GRBG: return DC1394_COLOR_FILTER_GRBG;
    case BayerTile::BGGR: return DC1394_COLOR_FILTER_BGGR;
    case BayerTile::Mono: break;
  }
  throw InvalidInput("a mono frame has no Bayer tile to demosaic with");
}

dc1394bayer_method_t toDc1394(BayerMethod method) {
  // The enum mirrors libdc1394's order, so the offset is the mapping.
  return static_cast<dc1394bayer_method_t>(DC1394_BAYER_METHOD_MIN + static_cast<int>(method));
}

// BGR channel index (0 B, 1 G, 2 R) sampled at (row parity, column parity).
int tileChannel(BayerTile tile, int y, int x) {
  static constexpr int kLayout[4][2][2] = {
      {{2, 1}, {1, 0}},  // RGGB
      {{1, 0}, {2, 1}},  // GBRG
      {{1, 2}, {0, 1}},  // GRBG
      {{0, 1}, {1, 2}},  // BGGR
  };
  return kLayout[static_cast<int>(tile)][y & 1][x & 1];
}

// libdc1394's AHD fills tables of its own on its first call, with no lock
// ("not multi-processor safe", its source says), and the two sensors are
// demosaiced on two threads: the first call is made here, once, alone.
void fillAhdTablesOnce() {
  static std::once_flag filled;
  std::call_once(filled, [] {
    std::uint8_t samples[8 * 8] = {};
    std::uint8_t rgb[8 * 8 * 3];
    dc1394_bayer_decoding_8bit(samples, rgb, 8, 8, DC1394_COLOR_FILTER_RGGB, DC1394_BAYER_METHOD_AHD);
  });
}

// One 8-bit sensor image (W x H, contiguous) to BGR.
cv::Mat demosaic(const std::uint8_t* samples, int width, int height, const Raw16Decoding& d) {
  if (d.tile == BayerTile::Mono) {
    cv::Mat grey(height, width, CV_8UC1, const_cast<std::uint8_t*>(samples));
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }
  if (d.method == BayerMethod::Ahd) fillAhdTablesOnce();
  const bool half = d.method == BayerMethod::Downsample;
  // Zeroed: libdc1394's EdgeSense reads pixels of its output it has not
  // written (row H-4 for RGGB and BGGR), and a fresh buffer's old contents
  // would leak into the image.
  cv::Mat rgb = cv::Mat::zeros(half ? height / 2 : height, half ? width / 2 : width, CV_8UC3);
  const dc1394error_t err = dc1394_bayer_decoding_8bit(
      samples, rgb.data, static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height),
      toDc1394(d.tile), toDc1394(d.method));
  if (err != DC1394_SUCCESS) {
    throw RuntimeFailure("demosaicing (" + toString(d.method) + ", " + toString(d.tile) +
                         ") failed: " + dc1394_error_get_string(err));
  }
  // libdc1394 writes RGB; the rest of friend-vision speaks OpenCV's BGR.
  cv::cvtColor(rgb, rgb, cv::COLOR_RGB2BGR);
  return rgb;
}

void requireEvenSize(int width, int height, const std::string& what) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw InvalidInput(what + ": expected a non-empty even size (whole Bayer tiles), got " +
                       std::to_string(width) + "x" + std::to_string(height));
  }
}

}  // namespace

BayerTile bayerTileFromRegister(std::uint32_t value) {
  for (const auto& t : kTiles) {
    if (t.reg == value) return t.tile;
  }
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%08X", value);
  throw InvalidInput(std::string("Bayer tile register 0x1040: expected RGGB, GBRG, GRBG, BGGR or "
                                 "YYYY (mono) in ASCII, got ") + hex);
}

BayerTile parseBayerTile(const std::string& name) {
  for (const auto& t : kTiles) {
    if (lower(t.name) == lower(name)) return t.tile;
  }
  throw InvalidInput("Bayer tile: expected RGGB, GBRG, GRBG, BGGR or mono, got '" + name + "'");
}

std::string toString(BayerTile tile) { return kTiles[static_cast<std::size_t>(tile)].name; }

BayerMethod parseBayerMethod(const std::string& name) {
  for (std::size_t i = 0; i < kMethods.size(); ++i) {
    if (kMethods[i] == lower(name)) return static_cast<BayerMethod>(i);
  }
  throw InvalidInput(
      "Bayer method: expected nearest, simple, bilinear, hqlinear, downsample, edgesense, vng or "
      "ahd, got '" + name + "'");
}

std::string toString(BayerMethod method) { return kMethods[static_cast<std::size_t>(method)]; }

Raw16Bands::Raw16Bands(int width, int height, const Raw16Decoding& decoding)
    : width_(width),
      height_(height),
      decoding_(decoding),
      rowScale_(decoding.method == BayerMethod::Downsample && decoding.tile != BayerTile::Mono ? 2 : 1) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("RAW16 frame: expected a non-empty size, got " + std::to_string(width) + "x" + std::to_string(height));
  if (decoding.tile != BayerTile::Mono) requireEvenSize(width, height, "RAW16 frame");
}

void Raw16Bands::add(const cv::Mat& rows) {
  requireImage(rows, "RAW16 rows", {CV_8UC2, CV_16UC1});
  if (rows.cols != width_)
    throw InvalidInput("RAW16 rows: expected " + std::to_string(width_) + " pixels a row, got " +
                       std::to_string(rows.cols));
  if (rows.rows > height_ - raw_.rows)
    throw InvalidInput("RAW16 rows: " + std::to_string(rows.rows) + " more rows after " + std::to_string(raw_.rows) +
                       " of a " + std::to_string(height_) + "-row frame");
  // A 16-bit pixel is its two bytes in the camera's order: the same memory.
  const cv::Mat bytes = rows.type() == CV_8UC2 ? rows : cv::Mat(rows.rows, rows.cols, CV_8UC2, rows.data, rows.step);
  raw_.push_back(bytes);
}

void Raw16Bands::decodeArrived(Side side) {
  const int sensor = index(side);
  const int arrived = raw_.rows, from = image_[sensor].rows * rowScale_;
  // Rows up to `to` have all their context here; even, so that each band
  // starts on the tile's first row.
  const int to = complete() ? height_ : std::max(from, (arrived - kContextRows) & ~1);
  if (to <= from) return;
  const int first = std::max(0, from - kContextRows), last = std::min(height_, to + kContextRows);
  // Deinterlace the band: this sensor's byte of each pixel (what
  // dc1394_deinterlace_stereo does for the whole frame).
  cv::Mat samples(last - first, width_, CV_8UC1);
  cv::extractChannel(raw_.rowRange(first, last), samples, sensor);
  const cv::Mat band = demosaic(samples.ptr<std::uint8_t>(), width_, last - first, decoding_);
  const cv::Mat rows = band.rowRange((from - first) / rowScale_, (to - first) / rowScale_);
  if (image_[sensor].empty())
    image_[sensor] = rows;  // no copy: a whole frame decoded at once is this one band
  else
    image_[sensor].push_back(rows);
}

StereoPair decodeRaw16Stereo(const cv::Mat& raw, const Raw16Decoding& decoding) {
  requireImage(raw, "RAW16 frame", {CV_8UC2, CV_16UC1});
  Raw16Bands bands(raw.cols, raw.rows, decoding);
  bands.add(raw);  // the whole frame: one band, no seams
  // Each sensor is demosaiced on its own so the seam between the two does
  // not bleed colour from one camera into the other; the right on a thread
  // of its own (they share nothing), since the cycle waits for both
  // (5.1 ms on two cores against 9.6 ms one after the other).
  auto right = std::async(std::launch::async, [&] { bands.decodeArrived(Raw16Bands::Side::Right); });
  bands.decodeArrived(Raw16Bands::Side::Left);
  right.get();
  return {bands.image(Raw16Bands::Side::Left), bands.image(Raw16Bands::Side::Right)};
}

cv::Mat encodeRaw16Stereo(const cv::Mat& left, const cv::Mat& right, BayerTile tile,
                          bool firstIsLeft) {
  requireImage(left, "RAW16 encoder, left image", {CV_8UC3});
  requireImage(right, "RAW16 encoder, right image", {CV_8UC3});
  if (left.size() != right.size()) {
    throw InvalidInput("RAW16 encoder: the images differ in size: left " + sizeText(left) +
                       ", right " + sizeText(right));
  }
  requireEvenSize(left.cols, left.rows, "RAW16 encoder");
  const cv::Mat& first = firstIsLeft ? left : right;
  const cv::Mat& second = firstIsLeft ? right : left;
  cv::Mat firstGrey, secondGrey;
  if (tile == BayerTile::Mono) {
    cv::cvtColor(first, firstGrey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(second, secondGrey, cv::COLOR_BGR2GRAY);
  }
  cv::Mat raw(left.rows, left.cols, CV_8UC2);
  for (int y = 0; y < raw.rows; ++y) {
    auto* out = raw.ptr<cv::Vec2b>(y);
    for (int x = 0; x < raw.cols; ++x) {
      if (tile == BayerTile::Mono) {
        out[x] = {firstGrey.at<std::uint8_t>(y, x), secondGrey.at<std::uint8_t>(y, x)};
      } else {
        const int c = tileChannel(tile, y, x);
        out[x] = {first.at<cv::Vec3b>(y, x)[c], second.at<cv::Vec3b>(y, x)[c]};
      }
    }
  }
  return raw;
}

}  // namespace fv
