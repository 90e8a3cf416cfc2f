// The file backend and rectification of every grabbed pair, on the real
// opencv-doc chessboard pairs.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/calibration.hpp"
#include "camera/file_source.hpp"
#include "camera/rectifying_source.hpp"

namespace {

namespace fs = std::filesystem;

using fv::sampleDir;  // the opencv-doc photos (base/data_paths.hpp)

// The numbered pairs only: the folder also holds left.jpg / right.jpg.
std::string leftGlob() { return sampleDir() + "/left[0-9][0-9].jpg"; }
std::string rightGlob() { return sampleDir() + "/right[0-9][0-9].jpg"; }

// A fresh folder for one test, removed with it.
struct ScratchDir {
  explicit ScratchDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("fv_camera_files_" + std::to_string(::getpid()) + "_" + name)) {
    fs::create_directories(path);
  }
  ~ScratchDir() { fs::remove_all(path); }
  fs::path path;
};

TEST(CameraFileSource, GlobsPairTheFilesInOrderAndEndWithNotFound) {
  auto source = fv::FileStereoSource::fromGlobs(leftGlob(), rightGlob());
  ASSERT_EQ(source->size(), 13u);
  EXPECT_EQ(fs::path(source->leftFiles()[9]).filename(), "left11.jpg");
  EXPECT_EQ(fs::path(source->rightFiles()[9]).filename(), "right11.jpg");
  EXPECT_THROW(source->grab(), fv::InvalidInput);  // not open yet
  source->open();
  for (std::uint64_t i = 0; i < 13; ++i) {
    const fv::StereoFrame f = source->grab();
    EXPECT_EQ(f.sequence, i);
    EXPECT_EQ(f.left.type(), CV_8UC3);
    EXPECT_EQ(f.left.size(), cv::Size(640, 480));
    EXPECT_EQ(f.right.size(), f.left.size());
    EXPECT_FALSE(f.rectified);
    EXPECT_TRUE(f.calibrationId.empty());
  }
  EXPECT_THROW(source->grab(), fv::NotFound);
  source->close();
  source->close();
}

TEST(CameraFileSource, LoopingStartsOver) {
  fv::FileSourceOptions options;
  options.loop = true;
  auto source = fv::FileStereoSource::fromGlobs(sampleDir() + "/left01.jpg",
                                                sampleDir() + "/right01.jpg", options);
  source->open();
  const auto a = source->grab();
  const auto b = source->grab();
  EXPECT_EQ(b.sequence, 1u);
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
}

TEST(CameraFileSource, FolderGivesLeftAndRightFiles) {
  const ScratchDir scratch("folder");
  const fs::path& dir = scratch.path;
  for (const char* n : {"01", "02"}) {
    fs::copy_file(sampleDir() + "/left" + n + ".jpg", dir / ("left" + std::string(n) + ".jpg"),
                  fs::copy_options::overwrite_existing);
    fs::copy_file(sampleDir() + "/right" + n + ".jpg", dir / ("right" + std::string(n) + ".jpg"),
                  fs::copy_options::overwrite_existing);
  }
  auto source = fv::FileStereoSource::fromFolder(dir.string());
  EXPECT_EQ(source->size(), 2u);
  EXPECT_EQ(fv::expandImageFiles(dir.string()).size(), 4u);
  EXPECT_THROW(fv::FileStereoSource::fromFolder((dir / "none").string()), fv::InvalidInput);
}

TEST(CameraFileSource, PairsOfDifferentSizesNameFilesAndSizes) {
  const ScratchDir scratch("sizes");
  const fs::path& dir = scratch.path;
  const std::string small = (dir / "right_small.png").string();
  cv::imwrite(small, cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0)));
  fv::FileStereoSource source({sampleDir() + "/left01.jpg"}, {small});
  source.open();
  try {
    source.grab();
    FAIL() << "a 640x480 / 320x240 pair was accepted";
  } catch (const fv::InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("left01.jpg' 640x480"), std::string::npos) << msg;
    EXPECT_NE(msg.find("right_small.png' 320x240"), std::string::npos) << msg;
  }
}

TEST(CameraFileSource, BadListsAreRejected) {
  EXPECT_THROW(fv::FileStereoSource({}, {}), fv::InvalidInput);
  try {
    fv::FileStereoSource({sampleDir() + "/left01.jpg"}, {});
    FAIL();
  } catch (const fv::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("1 left and 0 right"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fv::FileStereoSource({sampleDir() + "/left01.jpg"}, {sampleDir() + "/nope.jpg"}),
               fv::InvalidInput);
  try {
    fv::expandImageFiles(sampleDir() + "/nothing*.jpg");
    FAIL();
  } catch (const fv::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("nothing*.jpg"), std::string::npos) << e.what();
  }
}

TEST(CameraFileSource, RectifyingSourceRectifiesEveryPair) {
  auto files = fv::FileStereoSource::fromGlobs(leftGlob(), rightGlob());
  auto calibration = std::make_shared<const fv::StereoCalibration>(
      fv::calibrateStereo(files->leftFiles(), files->rightFiles(), {{9, 6}, 0.025}));
  fv::RectifyingSource source(std::move(files), calibration);
  source.open();
  const fv::StereoFrame f = source.grab();
  EXPECT_TRUE(f.rectified);
  EXPECT_EQ(f.calibrationId, calibration->id);
  EXPECT_EQ(f.calibration, calibration);
  const fv::StereoPair direct =
      fv::rectifyPair(cv::imread(sampleDir() + "/left01.jpg"), cv::imread(sampleDir() + "/right01.jpg"),
                      fv::makeRectificationMaps(*calibration));
  EXPECT_EQ(cv::norm(f.left, direct.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.right, direct.right, cv::NORM_INF), 0.0);
  EXPECT_THROW(fv::RectifyingSource(nullptr, calibration), fv::InvalidInput);
}

}  // namespace
