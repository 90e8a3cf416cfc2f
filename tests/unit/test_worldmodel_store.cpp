// Every record type goes in and comes back exactly, in memory and on disk.
#include <opencv2/imgproc.hpp>

#include "test_worldmodel_support.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/schema.hpp"

namespace fv {
namespace {

using test::ManualClock;
using test::sampleFrame;
using test::sampleObject;
using test::sampleRoi;
using test::sampleSegmentation;

TEST(WorldModelStore, RunsPhasesAndEventsRoundTrip) {
  ManualClock clock;
  WorldModel wm(":memory:", test::withClock(clock));
  clock.set(10.25);
  const RowId run = wm.beginRun("serve-drink");
  clock.set(11.5);
  const RowId phase = wm.beginPhase(run, "monitor");
  clock.set(12.0);
  const RowId e1 = wm.logEvent(run, phase, EventKind::Started, "AcquireStereo.acquire");
  clock.set(13.0);
  const RowId e2 = wm.logEvent(run, std::nullopt, EventKind::Retry, "DefineROI.fromContainer",
                               "no pose: 3 inliers \xe2\x80\x94 retrying");
  clock.set(14.0);
  wm.endPhase(phase, Outcome::Succeeded);
  clock.set(15.0);
  wm.endRun(run, Outcome::Timeout);

  EXPECT_EQ(wm.run(run), (RunRecord{run, "serve-drink", 10.25, 15.0, Outcome::Timeout}));
  const auto phases = wm.phasesOf(run);
  ASSERT_EQ(phases.size(), 1u);
  EXPECT_EQ(phases[0], (PhaseRecord{phase, run, "monitor", 11.5, 14.0, Outcome::Succeeded}));
  const auto events = wm.eventsOf(run);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0], (EventRecord{e1, run, phase, 12.0, EventKind::Started,
                                    "AcquireStereo.acquire", ""}));
  EXPECT_EQ(events[1], (EventRecord{e2, run, std::nullopt, 13.0, EventKind::Retry,
                                    "DefineROI.fromContainer",
                                    "no pose: 3 inliers \xe2\x80\x94 retrying"}));
}

TEST(WorldModelStore, ARunInProgressHasNoEndNorOutcome) {
  WorldModel wm(":memory:");
  const RowId run = wm.beginRun("library");
  const RunRecord record = wm.run(run);
  EXPECT_FALSE(record.endedAt.has_value());
  EXPECT_FALSE(record.outcome.has_value());
}

TEST(WorldModelStore, FramesRoisSegmentationsAndObjectsRoundTrip) {
  ManualClock clock;
  clock.set(500.125);
  WorldModel wm(":memory:", test::withClock(clock));

  FrameRecord frame = sampleFrame();
  frame.id = wm.storeFrame(frame);
  frame.storedAt = 500.125;
  EXPECT_EQ(wm.frame(frame.id), frame);

  RoiRecord roi = sampleRoi(frame.id);
  roi.id = wm.storeRoi(roi);
  EXPECT_EQ(wm.roi(roi.id), roi);

  RoiRecord pixel;  // the nullable fields left empty
  pixel.frame = frame.id;
  pixel.source = RoiSource::Pixel;
  pixel.rect = {0, 0, 640, 480};
  pixel.id = wm.storeRoi(pixel);
  EXPECT_EQ(wm.roi(pixel.id), pixel);

  SegmentationRecord seg = sampleSegmentation(frame.id, roi.id);
  std::vector<ObjectRecord> objects = {sampleObject("red", "bottle"),
                                       sampleObject("blue", "", false)};
  objects[0].extent = PixelRect{118, 20, 44, 130};  // two parts; the second object has none stored
  const StoredSegmentation stored = wm.storeSegmentation(seg, objects);
  seg.id = stored.segmentation;
  seg.storedAt = 500.125;
  EXPECT_EQ(wm.segmentation(seg.id), seg);

  ASSERT_EQ(stored.objects.size(), 2u);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    objects[i].id = stored.objects[i];
    objects[i].segmentation = seg.id;
    objects[i].container = "fridge";  // taken from the ROI
  }
  const auto back = wm.objectsOf(seg.id);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0], objects[0]);
  EXPECT_EQ(back[1], objects[1]);
  EXPECT_FALSE(back[1].metric.has_value());
  EXPECT_FALSE(back[0].metric->sizeUncertainty.has_value());
  EXPECT_FALSE(back[1].extent.has_value());
}

TEST(WorldModelStore, ASegmentationWithoutRoiOrObjects) {
  WorldModel wm(":memory:");
  const RowId frame = wm.storeFrame(sampleFrame());
  SegmentationRecord seg = sampleSegmentation(frame, std::nullopt);
  seg.mode = "paper";
  const auto stored = wm.storeSegmentation(seg, {});
  EXPECT_TRUE(stored.objects.empty());
  EXPECT_FALSE(wm.segmentation(stored.segmentation).roi.has_value());
  EXPECT_TRUE(wm.objectsOf(stored.segmentation).empty());
}

TEST(WorldModelStore, AFileKeepsEverythingAcrossReopening) {
  test::TempDir dir;
  const std::string path = dir.file("world.db");
  RowId run = 0, segmentation = 0;
  {
    WorldModel wm(path);
    run = wm.beginRun("serve-drink");
    segmentation = test::lookInto(wm, "fridge", {sampleObject("green", "bottle")}).segmentation;
  }
  WorldModel wm(path);
  EXPECT_EQ(wm.run(run).scenario, "serve-drink");
  ASSERT_EQ(wm.objectsOf(segmentation).size(), 1u);
  EXPECT_EQ(wm.objectsOf(segmentation)[0].colour, "green");
  const WorldModelStats stats = wm.stats();
  EXPECT_EQ(stats.schemaVersion, kSchemaVersion);
  EXPECT_EQ(stats.runs, 1);
  EXPECT_EQ(stats.frames, 1);
  EXPECT_EQ(stats.rois, 1);
  EXPECT_EQ(stats.segmentations, 1);
  EXPECT_EQ(stats.objects, 1);
}

TEST(WorldModelStore, SkillsResultsConvertAndStore) {
  // A real segmentation of two coloured squares on grey, through the converters.
  cv::Mat image(120, 160, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::rectangle(image, cv::Rect(20, 30, 40, 50), cv::Scalar(30, 30, 220), cv::FILLED);
  cv::rectangle(image, cv::Rect(90, 30, 40, 50), cv::Scalar(220, 60, 30), cv::FILLED);
  const cv::Rect roiRect(5, 5, 150, 110);
  const Segmentation seg = segment(image, roiRect);
  ASSERT_EQ(seg.objects.size(), 2u);

  WorldModel wm(":memory:");
  FrameRecord frame = sampleFrame();
  frame.width = image.cols;
  frame.height = image.rows;
  const RowId frameId = wm.storeFrame(frame);
  RoiRecord roi = sampleRoi(frameId, "tray");
  roi.rect = toPixelRect(roiRect);
  const RowId roiId = wm.storeRoi(roi);

  MetricFeatures metric;
  metric.position = {0.1, -0.2, 0.75};
  metric.height = 0.2;
  metric.width = 0.08;
  metric.depthUncertainty = 0.003;
  metric.sizeUncertainty = 0.001;
  std::vector<ObjectRecord> objects = objectRecords(seg);
  objects[0] = toRecord(seg.objects[0], "cup", metric);
  const auto stored = wm.storeSegmentation(toRecord(seg, frameId, roiId), objects);

  const SegmentationRecord back = wm.segmentation(stored.segmentation);
  ASSERT_EQ(back.characteristic.size(), seg.characteristic.size());
  for (std::size_t i = 0; i < back.characteristic.size(); ++i) {
    EXPECT_EQ(back.characteristic[i].segmented, seg.characteristic[i].segmented);
    EXPECT_EQ(back.characteristic[i].surrounded, seg.characteristic[i].surrounded);
  }
  EXPECT_EQ(back.mode, "robust");
  const auto sightings = wm.latestObjectsIn("tray");
  ASSERT_EQ(sightings.size(), 2u);
  const ObjectRecord& first = sightings[0].object;
  EXPECT_EQ(first.objectClass, "cup");
  EXPECT_EQ(first.intervalLo, seg.objects[0].interval.lo);
  EXPECT_EQ(first.area, seg.objects[0].blobs.front().area);
  EXPECT_EQ(toCvRect(first.bbox), seg.objects[0].blobs.front().bbox);
  ASSERT_TRUE(first.metric.has_value());
  EXPECT_EQ(first.metric->z, 0.75);
  EXPECT_EQ(first.metric->sizeUncertainty, 0.001);
  EXPECT_FALSE(sightings[1].object.metric.has_value());
}

TEST(WorldModelStore, EnumNamesRoundTripAndUnknownNamesAreRejected) {
  for (Outcome o : {Outcome::Succeeded, Outcome::Failed, Outcome::Timeout, Outcome::Aborted})
    EXPECT_EQ(outcomeFromString(toString(o)), o);
  for (EventKind k : {EventKind::Started, EventKind::Succeeded, EventKind::Failed,
                      EventKind::Timeout, EventKind::Retry, EventKind::Info})
    EXPECT_EQ(eventKindFromString(toString(k)), k);
  EXPECT_EQ(roiSourceFromString("truth"), RoiSource::Truth);
  try {
    eventKindFromString("exploded");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(),
                 "unknown event kind 'exploded' (known: started, succeeded, failed, timeout, "
                 "retry, info)");
  }
}

}  // namespace
}  // namespace fv
