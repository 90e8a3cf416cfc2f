// The libdc1394 backend on a machine without a camera (this one, and every
// CI box): it must say so plainly, promptly, and never hang.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "camera/dc1394_source.hpp"
#include "camera/errors.hpp"

namespace {

using Clock = std::chrono::steady_clock;

bool cameraPresent() { return !fv::listIidcCameras().empty(); }

TEST(CameraDc1394, ListingWithoutACameraIsEmptyAndPrompt) {
  const auto start = Clock::now();
  const auto cameras = fv::listIidcCameras();
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
  if (!cameras.empty()) GTEST_SKIP() << "an IIDC camera is attached: " << fv::formatGuid(cameras[0].guid);
  EXPECT_TRUE(cameras.empty());
}

TEST(CameraDc1394, OpeningWithoutACameraThrowsNoIidcCameraFound) {
  if (cameraPresent()) GTEST_SKIP() << "an IIDC camera is attached";
  for (std::uint64_t guid : {std::uint64_t{0}, std::uint64_t{0x00b09d0100a01a9aULL}}) {
    fv::Dc1394Options options;
    options.guid = guid;
    fv::Dc1394StereoSource source(options);
    const auto start = Clock::now();
    try {
      source.open();
      FAIL() << "open() succeeded without a camera";
    } catch (const fv::CameraFailure& e) {
      EXPECT_NE(std::string(e.what()).find("no IIDC camera found"), std::string::npos) << e.what();
    }
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
    EXPECT_FALSE(source.isOpen());
  }
}

TEST(CameraDc1394, CameraFailureIsARuntimeFailure) {
  if (cameraPresent()) GTEST_SKIP() << "an IIDC camera is attached";
  fv::Dc1394StereoSource source;
  EXPECT_THROW(source.open(), fv::RuntimeFailure);
}

TEST(CameraDc1394, GrabBeforeOpenIsMisuseAndCloseIsAlwaysSafe) {
  fv::Dc1394StereoSource source;
  EXPECT_THROW(source.grab(), fv::InvalidInput);
  EXPECT_THROW(source.tile(), fv::InvalidInput);
  source.close();
  source.close();
  EXPECT_FALSE(source.isOpen());
  EXPECT_NE(source.description().find("not open"), std::string::npos);
}

TEST(CameraDc1394, OptionsAreCheckedAtConstruction) {
  fv::Dc1394Options bad;
  bad.timeoutMs = 0;
  EXPECT_THROW(fv::Dc1394StereoSource{bad}, fv::InvalidInput);
  bad.timeoutMs = 100;
  bad.ringSize = 1;
  EXPECT_THROW(fv::Dc1394StereoSource{bad}, fv::InvalidInput);
}

TEST(CameraDc1394, GuidsParseAndPrint) {
  EXPECT_EQ(fv::parseGuid("0x00b09d0100a01a9a"), 0x00b09d0100a01a9aULL);
  EXPECT_EQ(fv::parseGuid("00B09D0100A01A9A"), 0x00b09d0100a01a9aULL);
  EXPECT_EQ(fv::formatGuid(0x00b09d0100a01a9aULL), "0x00b09d0100a01a9a");
  for (const char* bad : {"", "0x", "0", "xyz", "0x00b09d0100a01a9a00", "-1", "12 34"})
    EXPECT_THROW(fv::parseGuid(bad), fv::InvalidInput) << bad;
}

}  // namespace
