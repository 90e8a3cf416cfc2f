// Stereo calibration on the real opencv-doc chessboard pairs (9x6 inner
// corners), its YAML round trip, rectification, and bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "expect_throw_with.hpp"

namespace {

namespace fs = std::filesystem;

using fv::sampleDir;  // the opencv-doc photos (base/data_paths.hpp)

// The pairs as OpenCV's own stereo sample lists them (left10/right10 are
// not shipped): alternating left, right.
void listedPairs(std::vector<std::string>& left, std::vector<std::string>& right) {
  cv::FileStorage list(sampleDir() + "/stereo_calib.xml", cv::FileStorage::READ);
  ASSERT_TRUE(list.isOpened()) << "no stereo_calib.xml in " << sampleDir();
  std::vector<std::string> names;
  list["imagelist"] >> names;
  for (std::size_t i = 0; i + 1 < names.size(); i += 2) {
    left.push_back(sampleDir() + "/" + names[i]);
    right.push_back(sampleDir() + "/" + names[i + 1]);
  }
}

const fv::ChessboardSpec kBoard{{9, 6}, 0.025};

fs::path scratchFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fv_camera_calib_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

using fv::test::messageOf;

class CameraCalibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    listedPairs(left_, right_);
    result_ = new fv::StereoCalibration(fv::calibrateStereo(left_, right_, kBoard));
  }
  static void TearDownTestSuite() {
    delete result_;
    fs::remove_all(scratchFile("x").parent_path());
  }
  static std::vector<std::string> left_, right_;
  static fv::StereoCalibration* result_;
};
std::vector<std::string> CameraCalibration::left_, CameraCalibration::right_;
fv::StereoCalibration* CameraCalibration::result_ = nullptr;

TEST_F(CameraCalibration, RealPairsCalibrateBelowOnePixel) {
  ASSERT_EQ(left_.size(), 13u);
  const auto& c = *result_;
  EXPECT_LT(c.rms, 1.0);
  EXPECT_GT(c.rms, 0.0);
  // The board is found in both images of every one of the 13 pairs.
  EXPECT_EQ(c.pairsUsed, 13);
  EXPECT_TRUE(c.skipped.empty());
  EXPECT_EQ(c.imageSize, cv::Size(640, 480));
  EXPECT_EQ(c.board, cv::Size(9, 6));
  // Left camera 1: the right camera sits at -x in its frame.
  EXPECT_LT(c.T.at<double>(0), 0.0);
  EXPECT_NEAR(c.baseline, cv::norm(c.T), 1e-12);
  EXPECT_GT(c.baseline, 0.0);
  EXPECT_GT(c.focalPx, 300.0);
  EXPECT_LT(c.focalPx, 1500.0);
  EXPECT_FALSE(c.id.empty());
}

TEST_F(CameraCalibration, RectifiedPairHasRowAlignedCornersAndPositiveDisparity) {
  const fv::RectificationMaps maps = fv::makeRectificationMaps(*result_);
  const fv::StereoPair r = fv::rectifyPair(cv::imread(left_[0], cv::IMREAD_GRAYSCALE),
                                           cv::imread(right_[0], cv::IMREAD_GRAYSCALE), maps);
  std::vector<cv::Point2f> cl, cr;
  ASSERT_TRUE(cv::findChessboardCorners(r.left, kBoard.innerCorners, cl));
  ASSERT_TRUE(cv::findChessboardCorners(r.right, kBoard.innerCorners, cr));
  double dy = 0, minDisparity = 1e9;
  for (std::size_t i = 0; i < cl.size(); ++i) {
    dy += std::abs(cl[i].y - cr[i].y);
    minDisparity = std::min(minDisparity, static_cast<double>(cl[i].x - cr[i].x));
  }
  EXPECT_LT(dy / static_cast<double>(cl.size()), 1.0);
  EXPECT_GT(minDisparity, 0.0);
}

TEST_F(CameraCalibration, YamlRoundTripIsEqual) {
  const std::string path = scratchFile("stereo.yaml").string();
  fv::saveCalibration(*result_, path);
  const fv::StereoCalibration back = fv::loadCalibration(path);
  const auto& c = *result_;
  EXPECT_EQ(back.id, c.id);
  EXPECT_EQ(back.imageSize, c.imageSize);
  EXPECT_EQ(back.board, c.board);
  EXPECT_EQ(back.pairsUsed, c.pairsUsed);
  EXPECT_DOUBLE_EQ(back.squareSize, c.squareSize);
  EXPECT_DOUBLE_EQ(back.rms, c.rms);
  EXPECT_DOUBLE_EQ(back.baseline, c.baseline);
  EXPECT_DOUBLE_EQ(back.focalPx, c.focalPx);
  const std::vector<std::pair<const cv::Mat*, const cv::Mat*>> mats{
      {&back.K1, &c.K1}, {&back.D1, &c.D1}, {&back.K2, &c.K2}, {&back.D2, &c.D2},
      {&back.R, &c.R},   {&back.T, &c.T},   {&back.E, &c.E},   {&back.F, &c.F},
      {&back.R1, &c.R1}, {&back.R2, &c.R2}, {&back.P1, &c.P1}, {&back.P2, &c.P2},
      {&back.Q, &c.Q}};
  for (const auto& [a, b] : mats) {
    ASSERT_EQ(a->size(), b->size());
    EXPECT_LE(cv::norm(*a, *b, cv::NORM_INF), 1e-12 * std::max(1.0, cv::norm(*b, cv::NORM_INF)));
  }
}

TEST_F(CameraCalibration, LoadNamesTheMissingKey) {
  const std::string path = scratchFile("nobaseline.yaml").string();
  fv::saveCalibration(*result_, path);
  std::ifstream in(path);
  std::stringstream kept;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("baseline:", 0) != 0) kept << line << "\n";
  in.close();
  std::ofstream(path) << kept.str();
  const std::string msg = messageOf<fv::InvalidInput>([&] { fv::loadCalibration(path); });
  EXPECT_NE(msg.find("missing key 'baseline'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST_F(CameraCalibration, LoadRejectsAMisshapenMatrix) {
  fv::StereoCalibration bad = *result_;
  bad.Q = cv::Mat::eye(3, 3, CV_64F);
  const std::string path = scratchFile("badq.yaml").string();
  fv::saveCalibration(bad, path);
  const std::string msg = messageOf<fv::InvalidInput>([&] { fv::loadCalibration(path); });
  EXPECT_NE(msg.find("'Q' must be a 4x4 matrix, it says 3x3"), std::string::npos) << msg;
}

TEST_F(CameraCalibration, LoadRejectsASizePastAnIntWithItsRange) {
  // 7.68e9 is past an int: converting it unchecked is undefined (UBSan).
  const std::string path = scratchFile("wide.yaml").string();
  fv::saveCalibration(*result_, path);
  std::ifstream in(path);
  std::stringstream edited;
  for (std::string line; std::getline(in, line);)
    edited << (line.rfind("image_width:", 0) == 0 ? std::string("image_width: 7.68e9") : line) << "\n";
  in.close();
  std::ofstream(path) << edited.str();
  const std::string msg = messageOf<fv::InvalidInput>([&] { fv::loadCalibration(path); });
  EXPECT_NE(msg.find("key 'image_width' must be a whole number of 1 to 32767, got 7680000000"), std::string::npos)
      << msg;
}

TEST_F(CameraCalibration, LoadOfAMissingFileSaysWhichFile) {
  const std::string msg =
      messageOf<fv::InvalidInput>([] { fv::loadCalibration("/nonexistent/stereo.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/stereo.yaml"), std::string::npos) << msg;
}

TEST_F(CameraCalibration, SwappedListsAreRejected) {
  const std::string msg =
      messageOf<fv::InvalidInput>([] { fv::calibrateStereo(right_, left_, kBoard); });
  EXPECT_NE(msg.find("swap"), std::string::npos) << msg;
}

TEST_F(CameraCalibration, RectifyRejectsAPairOfAnotherSize) {
  const fv::RectificationMaps maps = fv::makeRectificationMaps(*result_);
  const std::string msg = messageOf<fv::InvalidInput>(
      [&] { fv::rectifyPair(cv::Mat(100, 200, CV_8UC3), cv::Mat(100, 200, CV_8UC3), maps); });
  EXPECT_NE(msg.find("640x480"), std::string::npos) << msg;
  EXPECT_NE(msg.find("200x100"), std::string::npos) << msg;
}

TEST(CameraCalibrationInput, MissingFileIsNamed) {
  std::vector<std::string> l{sampleDir() + "/left01.jpg", sampleDir() + "/nope.jpg"};
  std::vector<std::string> r{sampleDir() + "/right01.jpg", sampleDir() + "/right02.jpg"};
  const std::string msg = messageOf<fv::InvalidInput>([&] { fv::calibrateStereo(l, r, kBoard); });
  EXPECT_NE(msg.find("nope.jpg"), std::string::npos) << msg;
}

TEST(CameraCalibrationInput, MismatchedCountsAreCounted) {
  std::vector<std::string> l, r;
  listedPairs(l, r);
  r.pop_back();
  const std::string msg = messageOf<fv::InvalidInput>([&] { fv::calibrateStereo(l, r, kBoard); });
  EXPECT_NE(msg.find("13 left and 12 right"), std::string::npos) << msg;
  EXPECT_THROW(fv::calibrateStereo({}, {}, kBoard), fv::InvalidInput);
}

TEST(CameraCalibrationInput, BoardInNoPairIsNotFound) {
  std::vector<std::string> l, r;
  listedPairs(l, r);
  l.resize(3);
  r.resize(3);
  // 10x7 inner corners: the board has 9x6, so no pair shows one.
  const std::string msg = messageOf<fv::NotFound>(
      [&] { fv::calibrateStereo(l, r, fv::ChessboardSpec{{10, 7}, 0.025}); });
  EXPECT_NE(msg.find("no 10x7 chessboard"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 pairs"), std::string::npos) << msg;
}

TEST(CameraCalibrationInput, TooFewPairsIsARuntimeFailure) {
  std::vector<std::string> l, r;
  listedPairs(l, r);
  l.resize(2);
  r.resize(2);
  EXPECT_THROW(fv::calibrateStereo(l, r, kBoard), fv::RuntimeFailure);
}

TEST(CameraCalibrationInput, BadBoardAndSquare) {
  EXPECT_EQ(fv::parseBoardSize("9x6"), cv::Size(9, 6));
  EXPECT_EQ(fv::parseBoardSize("7X5"), cv::Size(7, 5));
  for (const char* bad : {"", "9", "9x", "x6", "1x6", "9x6x2", "-9x6", "nine by six"})
    EXPECT_THROW(fv::parseBoardSize(bad), fv::InvalidInput) << bad;
  std::vector<std::string> l{sampleDir() + "/left01.jpg"}, r{sampleDir() + "/right01.jpg"};
  const std::string msg = messageOf<fv::InvalidInput>(
      [&] { fv::calibrateStereo(l, r, fv::ChessboardSpec{{9, 6}, -1.0}); });
  EXPECT_NE(msg.find("square size"), std::string::npos) << msg;
}

}  // namespace
