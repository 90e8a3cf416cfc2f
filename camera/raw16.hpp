#pragma once
// The Bumblebee RAW16 stereo decode path, as pure functions on memory.
//
// A Bumblebee2/XB3 in Format7 mode 3 sends both sensors in one frame of
// W x H 16-bit pixels: each pixel holds one 8-bit Bayer sample of each
// sensor. Decoding is: deinterlace (even bytes -> first W x H image, odd
// bytes -> second; dc1394_deinterlace_stereo), then demosaic each image with
// the camera's Bayer tile (dc1394_bayer_decoding_8bit). Nothing here needs a
// camera, so the whole path is tested on frames built from known images.
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace fv {

/// The colour filter layout of the sensor, named by its top-left 2x2 block.
/// Mono: the camera has no colour filter (MONO16): no demosaicing.
enum class BayerTile { RGGB, GBRG, GRBG, BGGR, Mono };

/// libdc1394's demosaicing methods, in its order. Downsample halves the size.
enum class BayerMethod { Nearest, Simple, Bilinear, HqLinear, Downsample, EdgeSense, Vng, Ahd };

/// The tile a Point Grey camera reports in its BAYER_TILE_MAPPING register
/// (0x1040, four ASCII letters: 0x52474742 "RGGB", 0x59595959 "YYYY" mono).
/// Throws InvalidInput for any other value.
BayerTile bayerTileFromRegister(std::uint32_t value);

/// "RGGB", "GBRG", "GRBG", "BGGR", "mono" (case-insensitive) <-> tile.
BayerTile parseBayerTile(const std::string& name);
std::string toString(BayerTile tile);

/// "nearest", "simple", "bilinear", "hqlinear", "downsample", "edgesense",
/// "vng", "ahd" (case-insensitive) <-> method.
BayerMethod parseBayerMethod(const std::string& name);
std::string toString(BayerMethod method);

/// How to read a RAW16 stereo frame.
struct Raw16Decoding {
  BayerTile tile = BayerTile::BGGR;
  BayerMethod method = BayerMethod::HqLinear;
  /// Which sensor the first (even-byte) image is. Point Grey's own examples,
  /// with the little-endian data format this library sets, treat it as the
  /// RIGHT camera; the ROS drivers call it left. Hence a switch, and
  /// checkStereoOrder() to tell from the images.
  bool firstIsLeft = false;
};

/// A left/right pair of 8-bit BGR images.
struct StereoPair {
  cv::Mat left;
  cv::Mat right;
};

/// Decodes one RAW16 stereo frame: `raw` is H rows of W two-byte pixels
/// (CV_8UC2 or CV_16UC1, bytes in the order the camera sent them). Returns
/// two W x H BGR images (W/2 x H/2 for BayerMethod::Downsample); W and H must
/// be even for a colour tile. The demosaicing blanks 1-3 border pixels.
/// Throws InvalidInput for a wrong type or an odd size.
StereoPair decodeRaw16Stereo(const cv::Mat& raw, const Raw16Decoding& decoding);

/// The same decode for a frame that arrives in bands of rows (over a slow
/// link: server/frame_access.hpp fetches it so), each sensor's image
/// demosaiced as far as the rows have come, while the rest is on its way.
/// The pixels are those of decodeRaw16Stereo: the demosaicing of a row
/// needs the rows around it, so the last kContextRows rows that have come
/// wait for the next band, and each band is demosaiced with kContextRows
/// rows of context on either side (`CameraDecode.BandsGiveTheWholeFramesPixels`
/// checks every method and tile).
///
/// Memory grows with the rows that have come, never ahead of them: a
/// frame's size comes from the wire, and a sender that claims a large one
/// must send its rows for them to cost anything.
///
/// One thread adds; each side may be decoded on a thread of its own, but
/// not while rows are being added.
class Raw16Bands {
 public:
  enum class Side { Left, Right };
  static constexpr int kContextRows = 8;

  /// A `width` x `height` frame (even sizes for a colour tile; InvalidInput else).
  Raw16Bands(int width, int height, const Raw16Decoding& decoding);
  /// The frame's next rows (CV_8UC2 or CV_16UC1, `width` wide, bytes in
  /// the camera's order), after those added before. InvalidInput for
  /// another width or type, or rows past the frame's end.
  void add(const cv::Mat& rows);
  int rowsArrived() const { return raw_.rows; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Raw16Decoding& decoding() const { return decoding_; }
  bool complete() const { return raw_.rows == height_; }
  /// Demosaics the rows of `side` whose context has come; every row once
  /// the frame is complete.
  void decodeArrived(Side side);
  /// The BGR rows of `side` decoded so far: the whole image (W/2 x H/2 for
  /// BayerMethod::Downsample) once complete() and decodeArrived(side) have
  /// been.
  const cv::Mat& image(Side side) const { return image_[index(side)]; }

 private:
  int index(Side side) const { return (side == Side::Left) == decoding_.firstIsLeft ? 0 : 1; }

  int width_, height_;
  Raw16Decoding decoding_;
  cv::Mat raw_;  ///< the rows so far, CV_8UC2
  cv::Mat image_[2];  ///< by sensor (0: the first, even-byte one), the rows decoded so far
  int rowScale_;      ///< frame rows per image row: 2 for Downsample, else 1
};

/// The inverse, for tests and simulators: mosaics each BGR image with `tile`
/// (or takes its grey level for Mono) and interleaves the two into one
/// CV_8UC2 RAW16 frame laid out as `decoding` reads it. Both images must be
/// CV_8UC3 of one even size; throws InvalidInput otherwise.
cv::Mat encodeRaw16Stereo(const cv::Mat& left, const cv::Mat& right, BayerTile tile,
                          bool firstIsLeft);

}  // namespace fv
