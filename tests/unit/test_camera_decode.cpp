// The RAW16 decode path on hand-built frames made from real stereo pairs:
// encode a known pair as a Bumblebee would send it, decode it, compare.
#include <string>

#include <dc1394/conversions.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/raw16.hpp"
#include "camera/stereo_order.hpp"
#include "expect_throw_with.hpp"

namespace {

using fv::sampleDir;  // the opencv-doc photos (base/data_paths.hpp)

cv::Mat readSample(const std::string& name) {
  cv::Mat img = cv::imread(sampleDir() + "/" + name, cv::IMREAD_COLOR);
  if (img.empty()) ADD_FAILURE() << "cannot read sample " << sampleDir() << "/" << name;
  return img;
}

// The Aloe pair cut to a BB2-08S2 frame (1024x768), so tiles are whole.
fv::StereoPair aloePair() {
  const cv::Rect bb2(100, 100, 1024, 768);
  return {readSample("aloeL.jpg")(bb2).clone(), readSample("aloeR.jpg")(bb2).clone()};
}

// PSNR without the 3 px border the demosaicing blanks or guesses.
double psnrInside(const cv::Mat& a, const cv::Mat& b) {
  const int m = 3;
  const cv::Rect inner(m, m, a.cols - 2 * m, a.rows - 2 * m);
  return cv::PSNR(a(inner), b(inner));
}

struct Scores {
  double left;
  double right;
};

Scores roundTrip(const fv::StereoPair& pair, fv::BayerTile tile, fv::BayerMethod method,
                 bool firstIsLeft) {
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, tile, firstIsLeft);
  const fv::StereoPair out = fv::decodeRaw16Stereo(raw, {tile, method, firstIsLeft});
  EXPECT_EQ(out.left.size(), pair.left.size());
  EXPECT_EQ(out.left.type(), CV_8UC3);
  return {psnrInside(out.left, pair.left), psnrInside(out.right, pair.right)};
}

const fv::BayerTile kColourTiles[] = {fv::BayerTile::RGGB, fv::BayerTile::GBRG,
                                      fv::BayerTile::GRBG, fv::BayerTile::BGGR};

TEST(CameraDecode, BilinearAndHqlinearRecoverTheRealPairInEveryTile) {
  const fv::StereoPair pair = aloePair();
  for (auto tile : kColourTiles) {
    for (auto method : {fv::BayerMethod::Bilinear, fv::BayerMethod::HqLinear}) {
      for (bool firstIsLeft : {false, true}) {
        const Scores s = roundTrip(pair, tile, method, firstIsLeft);
        SCOPED_TRACE(fv::toString(tile) + " " + fv::toString(method));
        EXPECT_GT(s.left, 30.0);
        EXPECT_GT(s.right, 30.0);
      }
    }
  }
}

TEST(CameraDecode, EveryMethodGivesAPlausibleImage) {
  const fv::StereoPair pair = aloePair();
  for (int m = 0; m <= static_cast<int>(fv::BayerMethod::Ahd); ++m) {
    const auto method = static_cast<fv::BayerMethod>(m);
    SCOPED_TRACE(fv::toString(method));
    const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::RGGB, false);
    const fv::StereoPair out = fv::decodeRaw16Stereo(raw, {fv::BayerTile::RGGB, method, false});
    if (method == fv::BayerMethod::Downsample) {
      // One output pixel per 2x2 tile: compare with the halved originals.
      ASSERT_EQ(out.left.size(), cv::Size(512, 384));
      cv::Mat halfLeft;
      cv::resize(pair.left, halfLeft, out.left.size(), 0, 0, cv::INTER_AREA);
      EXPECT_GT(psnrInside(out.left, halfLeft), 25.0);
    } else {
      ASSERT_EQ(out.left.size(), pair.left.size());
      EXPECT_GT(psnrInside(out.left, pair.left), 25.0);
      EXPECT_GT(psnrInside(out.right, pair.right), 25.0);
    }
  }
}

TEST(CameraDecode, ASwappedPairIsDetected) {
  const fv::StereoPair pair = aloePair();
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::BGGR, false);
  const auto good = fv::decodeRaw16Stereo(raw, {fv::BayerTile::BGGR, fv::BayerMethod::HqLinear, false});
  const auto swapped = fv::decodeRaw16Stereo(raw, {fv::BayerTile::BGGR, fv::BayerMethod::HqLinear, true});
  const double goodScore = psnrInside(good.left, pair.left);
  const double swappedScore = psnrInside(swapped.left, pair.left);
  EXPECT_LT(swappedScore, 25.0);
  EXPECT_GT(goodScore - swappedScore, 10.0) << "good " << goodScore << " swapped " << swappedScore;
  // The swapped decode is exactly the other camera: nothing else went wrong.
  EXPECT_GT(psnrInside(swapped.left, pair.right), 30.0);
}

TEST(CameraDecode, ASwappedChessboardPairIsDetected) {
  // The grey calibration pair, as a colour camera would see it.
  const fv::StereoPair pair{readSample("left01.jpg"), readSample("right01.jpg")};
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::GRBG, true);
  const auto good = fv::decodeRaw16Stereo(raw, {fv::BayerTile::GRBG, fv::BayerMethod::Bilinear, true});
  const auto swapped = fv::decodeRaw16Stereo(raw, {fv::BayerTile::GRBG, fv::BayerMethod::Bilinear, false});
  EXPECT_GT(psnrInside(good.right, pair.right), 30.0);
  EXPECT_GT(psnrInside(good.right, pair.right) - psnrInside(swapped.right, pair.right), 10.0);
}

TEST(CameraDecode, AWrongTileIsDetected) {
  const fv::StereoPair pair = aloePair();
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::RGGB, false);
  const double goodScore = psnrInside(
      fv::decodeRaw16Stereo(raw, {fv::BayerTile::RGGB, fv::BayerMethod::HqLinear, false}).left,
      pair.left);
  for (auto wrong : {fv::BayerTile::GBRG, fv::BayerTile::GRBG, fv::BayerTile::BGGR}) {
    const double wrongScore = psnrInside(
        fv::decodeRaw16Stereo(raw, {wrong, fv::BayerMethod::HqLinear, false}).left, pair.left);
    SCOPED_TRACE(fv::toString(wrong));
    EXPECT_LT(wrongScore, 25.0);
    EXPECT_GT(goodScore - wrongScore, 10.0) << "good " << goodScore << " wrong " << wrongScore;
  }
}

TEST(CameraDecode, EvenBytesAreTheFirstImage) {
  // Hand-laid bytes, independent of the encoder: pixel (x, y) carries
  // first = 10 + x + 2y and second = 100 + x + 2y.
  cv::Mat raw(2, 2, CV_8UC2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      raw.at<cv::Vec2b>(y, x) = {static_cast<uchar>(10 + x + 2 * y), static_cast<uchar>(100 + x + 2 * y)};
  const auto asLeft = fv::decodeRaw16Stereo(raw, {fv::BayerTile::Mono, fv::BayerMethod::Nearest, true});
  EXPECT_EQ(asLeft.left.at<cv::Vec3b>(1, 0), cv::Vec3b(12, 12, 12));
  EXPECT_EQ(asLeft.right.at<cv::Vec3b>(1, 1), cv::Vec3b(103, 103, 103));
  const auto asRight = fv::decodeRaw16Stereo(raw, {fv::BayerTile::Mono, fv::BayerMethod::Nearest, false});
  EXPECT_EQ(asRight.right.at<cv::Vec3b>(0, 1), cv::Vec3b(11, 11, 11));
}

/// One sensor of a RAW16 frame decoded by libdc1394 directly, the whole
/// frame at once (dc1394_deinterlace_stereo, then the demosaicing into a
/// zeroed buffer): the reference the decode path is checked against,
/// written apart from it.
cv::Mat libdc1394Decode(const cv::Mat& raw, const fv::Raw16Decoding& d, bool left) {
  const int w = raw.cols, h = raw.rows;
  cv::Mat both(2 * h, w, CV_8UC1);
  cv::Mat src = raw.clone();
  dc1394_deinterlace_stereo(src.ptr<uint8_t>(), both.data, w, 2 * h);
  const cv::Mat sensor = both.rowRange(left == d.firstIsLeft ? 0 : h, left == d.firstIsLeft ? h : 2 * h).clone();
  cv::Mat bgr;
  if (d.tile == fv::BayerTile::Mono) {
    cv::cvtColor(sensor, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }
  static const dc1394color_filter_t filters[] = {DC1394_COLOR_FILTER_RGGB, DC1394_COLOR_FILTER_GBRG,
                                                 DC1394_COLOR_FILTER_GRBG, DC1394_COLOR_FILTER_BGGR};
  const bool half = d.method == fv::BayerMethod::Downsample;
  cv::Mat rgb = cv::Mat::zeros(half ? h / 2 : h, half ? w / 2 : w, CV_8UC3);
  EXPECT_EQ(dc1394_bayer_decoding_8bit(sensor.data, rgb.data, w, h, filters[static_cast<int>(d.tile)],
                                       static_cast<dc1394bayer_method_t>(DC1394_BAYER_METHOD_MIN + static_cast<int>(d.method))),
            DC1394_SUCCESS);
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

TEST(CameraDecode, BandsGiveTheWholeFramesPixels) {
  // A host that decodes a frame as its rows arrive (server/frame_access.hpp)
  // must see the pixels of the frame decoded whole by libdc1394: every
  // method, every tile, bands of every kind of height, each side decoded
  // after each band; and the pair decoded at once, too.
  const cv::Rect crop(0, 0, 256, 192);
  const fv::StereoPair pair{aloePair().left(crop).clone(), aloePair().right(crop).clone()};
  using Side = fv::Raw16Bands::Side;
  for (const char* tile : {"RGGB", "GBRG", "GRBG", "BGGR", "mono"}) {
    for (const char* method : {"nearest", "simple", "bilinear", "hqlinear", "downsample", "edgesense", "vng", "ahd"}) {
      const fv::Raw16Decoding d{fv::parseBayerTile(tile), fv::parseBayerMethod(method), true};
      const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, d.tile, d.firstIsLeft);
      const cv::Mat left = libdc1394Decode(raw, d, true), right = libdc1394Decode(raw, d, false);
      SCOPED_TRACE(std::string(tile) + " " + method);
      const fv::StereoPair whole = fv::decodeRaw16Stereo(raw, d);
      EXPECT_EQ(cv::norm(whole.left, left, cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(whole.right, right, cv::NORM_INF), 0.0);
      for (const int bandRows : {2, 7, 48, 100}) {
        SCOPED_TRACE("bands of " + std::to_string(bandRows) + " rows");
        fv::Raw16Bands bands(raw.cols, raw.rows, d);
        for (int y = 0; y < raw.rows; y += bandRows) {
          bands.add(raw.rowRange(y, std::min(raw.rows, y + bandRows)));
          bands.decodeArrived(Side::Left);
          bands.decodeArrived(Side::Right);
        }
        ASSERT_TRUE(bands.complete());
        EXPECT_EQ(cv::norm(bands.image(Side::Left), left, cv::NORM_INF), 0.0);
        EXPECT_EQ(cv::norm(bands.image(Side::Right), right, cv::NORM_INF), 0.0);
      }
    }
  }
}

TEST(CameraDecode, ABumblebeeFrameInTheFollowersBandsIsTheWholeFrame) {
  // What RemoteFrames does: 1024x768, HQ-linear BGGR, four bands of 192 rows.
  const fv::StereoPair pair = aloePair();
  const fv::Raw16Decoding d;  // BGGR, HQ-linear, the first sensor the right
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, d.tile, d.firstIsLeft);
  fv::Raw16Bands bands(raw.cols, raw.rows, d);
  for (int y = 0; y < raw.rows; y += 192) {
    bands.add(raw.rowRange(y, y + 192));
    bands.decodeArrived(fv::Raw16Bands::Side::Left);
    bands.decodeArrived(fv::Raw16Bands::Side::Right);
  }
  EXPECT_EQ(cv::norm(bands.image(fv::Raw16Bands::Side::Left), libdc1394Decode(raw, d, true), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(bands.image(fv::Raw16Bands::Side::Right), libdc1394Decode(raw, d, false), cv::NORM_INF), 0.0);
  EXPECT_GT(psnrInside(bands.image(fv::Raw16Bands::Side::Left), pair.left), 30);  // and it is the left camera's
}

TEST(CameraDecode, EveryMethodGivesTheSamePixelsEachTime) {
  // libdc1394's EdgeSense reads output pixels it has not written: decoded
  // into memory that held something else, its row H-4 takes that along.
  const cv::Rect crop(0, 0, 256, 192);
  const cv::Mat left = aloePair().left(crop).clone();
  for (const char* method : {"nearest", "simple", "bilinear", "hqlinear", "downsample", "edgesense", "vng", "ahd"}) {
    SCOPED_TRACE(method);
    const fv::Raw16Decoding d{fv::BayerTile::BGGR, fv::parseBayerMethod(method), true};
    const cv::Mat raw = fv::encodeRaw16Stereo(left, left, d.tile, d.firstIsLeft);
    const fv::StereoPair first = fv::decodeRaw16Stereo(raw, d);
    for (int k = 0; k < 8; ++k) cv::Mat(left.size(), CV_8UC3, cv::Scalar(31 * k, 255 - 17 * k, 99));  // freed: the heap holds them
    const fv::StereoPair again = fv::decodeRaw16Stereo(raw, d);
    EXPECT_EQ(cv::norm(first.left, again.left, cv::NORM_INF), 0.0);
  }
}

TEST(CameraDecode, BandsThatDoNotFitTheFrameAreRefused) {
  const fv::Raw16Decoding d{fv::BayerTile::BGGR, fv::BayerMethod::HqLinear, false};
  EXPECT_THROW_WITH(fv::Raw16Bands(5, 4, d), fv::InvalidInput,
                    "RAW16 frame: expected a non-empty even size (whole Bayer tiles), got 5x4");
  fv::Raw16Bands bands(8, 4, d);
  EXPECT_THROW_WITH(bands.add(cv::Mat(2, 6, CV_8UC2)), fv::InvalidInput, "RAW16 rows: expected 8 pixels a row, got 6");
  bands.add(cv::Mat(3, 8, CV_8UC2, cv::Scalar(10, 20)));
  EXPECT_THROW_WITH(bands.add(cv::Mat(2, 8, CV_8UC2)), fv::InvalidInput,
                    "RAW16 rows: 2 more rows after 3 of a 4-row frame");
  EXPECT_FALSE(bands.complete());
  EXPECT_THROW(bands.add(cv::Mat(1, 8, CV_8UC3)), fv::InvalidInput);
}

TEST(CameraDecode, MonoRoundTripIsExact) {
  const fv::StereoPair pair{readSample("left01.jpg"), readSample("right01.jpg")};
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::Mono, false);
  const auto out = fv::decodeRaw16Stereo(raw, {fv::BayerTile::Mono, fv::BayerMethod::HqLinear, false});
  EXPECT_EQ(cv::norm(out.left, pair.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(out.right, pair.right, cv::NORM_INF), 0.0);
}

TEST(CameraDecode, A16BitMatIsReadAsTheSameBytes) {
  const fv::StereoPair pair = aloePair();
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::RGGB, false);
  const cv::Mat as16(raw.rows, raw.cols, CV_16UC1, raw.data);
  const fv::Raw16Decoding d{fv::BayerTile::RGGB, fv::BayerMethod::Bilinear, false};
  EXPECT_EQ(cv::norm(fv::decodeRaw16Stereo(raw, d).left, fv::decodeRaw16Stereo(as16, d).left,
                     cv::NORM_INF), 0.0);
}

TEST(CameraDecode, BadFramesAreRejectedWithWhatCame) {
  const fv::Raw16Decoding d;
  EXPECT_THROW(fv::decodeRaw16Stereo(cv::Mat(), d), fv::InvalidInput);
  try {
    fv::decodeRaw16Stereo(cv::Mat(4, 4, CV_8UC3), d);
    FAIL() << "a 3-channel image was accepted";
  } catch (const fv::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("CV_8UC3"), std::string::npos) << e.what();
  }
  try {
    fv::decodeRaw16Stereo(cv::Mat(5, 4, CV_8UC2), d);
    FAIL() << "an odd height was accepted";
  } catch (const fv::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("4x5"), std::string::npos) << e.what();
  }
  try {
    fv::encodeRaw16Stereo(cv::Mat(4, 4, CV_8UC3), cv::Mat(6, 4, CV_8UC3), fv::BayerTile::RGGB, false);
    FAIL() << "a pair of different sizes was accepted";
  } catch (const fv::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("left 4x4, right 4x6"), std::string::npos) << e.what();
  }
}

TEST(CameraDecode, StereoOrderIsCheckedFromTheImages) {
  // The decoded real pair tells left from right by its disparity sign, so
  // a camera opened with the wrong swap setting is caught on the first grab.
  const fv::StereoPair pair = aloePair();
  const cv::Mat raw = fv::encodeRaw16Stereo(pair.left, pair.right, fv::BayerTile::BGGR, false);
  const fv::StereoPair good =
      fv::decodeRaw16Stereo(raw, {fv::BayerTile::BGGR, fv::BayerMethod::Bilinear, false});
  const fv::StereoOrderCheck ok = fv::checkStereoOrder(good.left, good.right);
  EXPECT_TRUE(ok.decided) << ok.matches << " matches";
  EXPECT_TRUE(ok.leftIsLeft) << "median disparity " << ok.medianDisparity;
  const fv::StereoOrderCheck swapped = fv::checkStereoOrder(good.right, good.left);
  EXPECT_TRUE(swapped.decided);
  EXPECT_FALSE(swapped.leftIsLeft) << "median disparity " << swapped.medianDisparity;
  EXPECT_LT(swapped.medianDisparity, 0.0);
  // A featureless pair says nothing rather than guessing.
  const cv::Mat flat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_FALSE(fv::checkStereoOrder(flat, flat).decided);
  EXPECT_THROW(fv::checkStereoOrder(flat, cv::Mat(10, 10, CV_8UC3)), fv::InvalidInput);
}

TEST(CameraDecode, TileRegisterAndNamesMap) {
  EXPECT_EQ(fv::bayerTileFromRegister(0x52474742u), fv::BayerTile::RGGB);
  EXPECT_EQ(fv::bayerTileFromRegister(0x47425247u), fv::BayerTile::GBRG);
  EXPECT_EQ(fv::bayerTileFromRegister(0x47524247u), fv::BayerTile::GRBG);
  EXPECT_EQ(fv::bayerTileFromRegister(0x42474752u), fv::BayerTile::BGGR);
  EXPECT_EQ(fv::bayerTileFromRegister(0x59595959u), fv::BayerTile::Mono);
  EXPECT_THROW(fv::bayerTileFromRegister(0x12345678u), fv::InvalidInput);
  EXPECT_EQ(fv::parseBayerTile("bggr"), fv::BayerTile::BGGR);
  EXPECT_EQ(fv::parseBayerMethod("HQLinear"), fv::BayerMethod::HqLinear);
  EXPECT_EQ(fv::toString(fv::BayerMethod::EdgeSense), "edgesense");
  EXPECT_THROW(fv::parseBayerMethod("bicubic"), fv::InvalidInput);
}

}  // namespace
