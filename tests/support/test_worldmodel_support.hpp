#pragma once
// Shared by the World Model tests: a temporary folder, a clock the test
// sets, and sample records with awkward values (thirds, tiny and huge
// numbers) so that "round trip exactly" means something.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "expect_throw_with.hpp"
#include "worldmodel/records.hpp"
#include "worldmodel/world_model.hpp"

namespace fv::test {

/// Whether `text` holds `part`, saying both when it does not.
inline ::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

/// A folder from mkdtemp, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "fv-wm-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// A clock the test moves by hand; copies share the time.
struct ManualClock {
  std::shared_ptr<double> now = std::make_shared<double>(1000.0);
  WorldClock clock() const {
    auto shared = now;
    return [shared] { return *shared; };
  }
  void set(double seconds) const { *now = seconds; }
};

inline WorldModelOptions withClock(const ManualClock& clock) {
  WorldModelOptions options;
  options.clock = clock.clock();
  return options;
}

inline FrameRecord sampleFrame() {
  FrameRecord f;
  f.stamp = 1702483200.0 + 1.0 / 3.0;
  f.source = "bumblebee";
  f.calibrationId = "bb2-2023-12";
  f.width = 640;
  f.height = 480;
  return f;
}

inline RoiRecord sampleRoi(RowId frame, const std::string& container = "fridge") {
  RoiRecord r;
  r.frame = frame;
  r.source = RoiSource::Container;
  r.container = container;
  r.rect = {100, 50, 300, 200};
  r.corners = {{100.25, 50.5}, {400.0 / 3.0, 50.0}, {399.9, 249.1}, {1e-300, 249.0}};
  r.inliers = 42;
  r.confidence = 0.875;
  return r;
}

inline SegmentationRecord sampleSegmentation(RowId frame, std::optional<RowId> roi) {
  SegmentationRecord s;
  s.frame = frame;
  s.roi = roi;
  s.mode = "robust";
  s.width = 20;
  for (int i = 0; i < 180; ++i) s.characteristic.push_back({1000 + i * 7, i * 5});
  s.characteristic[0] = {0, 0};
  s.characteristic[1] = {5000000000LL, 4999999999LL};  // beyond 32 bits
  return s;
}

inline ObjectRecord sampleObject(const std::string& colour, const std::string& objectClass,
                                 bool metric = true) {
  ObjectRecord o;
  o.objectClass = objectClass;
  o.colour = colour;
  o.intervalLo = 170;  // wraps past 179
  o.intervalHi = 10;
  o.increment = 170;
  o.uncertainty = 0.1 + 0.2;
  o.area = 1234;
  o.bbox = {120, 60, 40, 90};
  o.centroid = {140.0 + 1.0 / 3.0, 105.5};
  o.hu = {0.2, 1e-5, 3e-9, -4e-12, 5e-22, -6e-15, 7.0 / 3.0 * 1e-20};
  if (metric) o.metric = MetricRecord{-0.05, 0.125, 0.9 + 1e-12, 0.21, 0.07, 0.004, std::nullopt};
  return o;
}

/// Adds a frame, a container ROI and a segmentation with `objects`.
inline StoredSegmentation lookInto(WorldModel& wm, const std::string& container,
                                   const std::vector<ObjectRecord>& objects) {
  const RowId frame = wm.storeFrame(sampleFrame());
  const RowId roi = wm.storeRoi(sampleRoi(frame, container));
  return wm.storeSegmentation(sampleSegmentation(frame, roi), objects);
}

inline StoredSegmentation lookInto(WorldModel&& wm, const std::string& container,
                                   const std::vector<ObjectRecord>& objects) {
  return lookInto(wm, container, objects);
}

}  // namespace fv::test
