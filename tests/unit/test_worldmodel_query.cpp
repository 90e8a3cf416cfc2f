// The queries a scenario makes, with exact counts, ordering and ages.
#include "test_worldmodel_support.hpp"

namespace fv {
namespace {

using test::lookInto;
using test::ManualClock;
using test::sampleObject;

std::vector<RowId> idsOf(const std::vector<ObjectSighting>& sightings) {
  std::vector<RowId> ids;
  for (const auto& s : sightings) ids.push_back(s.object.id);
  return ids;
}

class WorldModelQuery : public ::testing::Test {
 protected:
  ManualClock clock;
  WorldModel wm{":memory:", test::withClock(clock)};
};

TEST_F(WorldModelQuery, LatestObjectsInAContainerAreThoseOfItsLatestLook) {
  clock.set(100);
  lookInto(wm, "fridge", {sampleObject("red", "bottle"), sampleObject("green", "bottle")});
  clock.set(200);
  const auto shelf = lookInto(wm, "shelf", {sampleObject("blue", "book")});
  clock.set(300);
  const auto fridge = lookInto(wm, "fridge", {sampleObject("yellow", "bottle"),
                                              sampleObject("red", "glass"),
                                              sampleObject("green", "bottle")});
  clock.set(310);
  const auto inFridge = wm.latestObjectsIn("fridge");
  EXPECT_EQ(idsOf(inFridge), fridge.objects);  // in stored order
  for (const auto& s : inFridge) {
    EXPECT_EQ(s.object.container, "fridge");
    EXPECT_EQ(s.storedAt, 300);
    EXPECT_EQ(s.ageSeconds, 10);
  }
  EXPECT_EQ(idsOf(wm.latestObjectsIn("shelf")), shelf.objects);
  EXPECT_TRUE(wm.latestObjectsIn("microwave").empty());
}

TEST_F(WorldModelQuery, AnEmptyLatestLookMeansTheContainerIsEmpty) {
  lookInto(wm, "fridge", {sampleObject("red", "bottle")});
  lookInto(wm, "fridge", {});
  EXPECT_TRUE(wm.latestObjectsIn("fridge").empty());
}

TEST_F(WorldModelQuery, WhereAContainerWasLastSeenIsItsLatestContainerRoi) {
  EXPECT_FALSE(wm.latestContainerRoi("fridge").has_value());
  const RowId frame = wm.storeFrame(test::sampleFrame());
  wm.storeRoi(test::sampleRoi(frame, "fridge"));
  RoiRecord later = test::sampleRoi(frame, "fridge");
  later.rect = {110, 55, 300, 200};
  const RowId latest = wm.storeRoi(later);
  wm.storeRoi(test::sampleRoi(frame, "shelf"));
  RoiRecord clicked = test::sampleRoi(frame, "fridge");  // a click names no container pose
  clicked.source = RoiSource::Pixel;
  clicked.corners.clear();
  wm.storeRoi(clicked);
  const std::optional<RoiRecord> seen = wm.latestContainerRoi("fridge");
  ASSERT_TRUE(seen.has_value());
  EXPECT_EQ(seen->id, latest);
  EXPECT_EQ(seen->rect.x, 110);
  ASSERT_EQ(seen->corners.size(), 4u);
  EXPECT_EQ(seen->corners[1].x, 400.0 / 3.0);
  EXPECT_FALSE(wm.latestContainerRoi("microwave").has_value());
}

TEST_F(WorldModelQuery, ByClassAndColourNewestFirstWithLimit) {
  const auto a = lookInto(wm, "fridge", {sampleObject("red", "bottle"), sampleObject("blue", "glass")});
  const auto b = lookInto(wm, "tray", {sampleObject("red", "glass"), sampleObject("red", "bottle")});
  const auto c = lookInto(wm, "fridge", {sampleObject("green", "bottle", false)});

  EXPECT_EQ(idsOf(wm.objectsOfClass("bottle")),
            (std::vector<RowId>{c.objects[0], b.objects[1], a.objects[0]}));
  EXPECT_EQ(idsOf(wm.objectsOfClass("glass")), (std::vector<RowId>{b.objects[0], a.objects[1]}));
  EXPECT_EQ(idsOf(wm.objectsOfColour("red")),
            (std::vector<RowId>{b.objects[1], b.objects[0], a.objects[0]}));
  EXPECT_EQ(idsOf(wm.objectsOfColour("red", 2)), (std::vector<RowId>{b.objects[1], b.objects[0]}));
  EXPECT_TRUE(wm.objectsOfClass("meal-tray").empty());
  EXPECT_TRUE(wm.objectsOfColour("Red").empty());  // names are exact
}

TEST_F(WorldModelQuery, AgeComesFromTheStoredTimeAndTheClock) {
  clock.set(1000.0);
  lookInto(wm, "fridge", {sampleObject("red", "bottle")});
  clock.set(1090.5);
  const auto sightings = wm.objectsOfClass("bottle");
  ASSERT_EQ(sightings.size(), 1u);
  EXPECT_EQ(sightings[0].storedAt, 1000.0);
  EXPECT_EQ(sightings[0].ageSeconds, 90.5);
  clock.set(1100.0);
  EXPECT_EQ(wm.objectsOfClass("bottle")[0].ageSeconds, 100.0);
}

TEST_F(WorldModelQuery, LatestIntervalOfAColourOrClass) {
  EXPECT_FALSE(wm.latestIntervalOfColour("red").has_value());
  clock.set(10);
  ObjectRecord older = sampleObject("red", "bottle");
  older.intervalLo = 0;
  older.intervalHi = 20;
  lookInto(wm, "fridge", {older});
  clock.set(20);
  ObjectRecord newer = sampleObject("red", "glass");
  newer.intervalLo = 175;
  newer.intervalHi = 15;
  const RowId newerId = lookInto(wm, "tray", {newer}).objects[0];
  clock.set(25);

  const auto red = wm.latestIntervalOfColour("red");
  ASSERT_TRUE(red.has_value());
  EXPECT_EQ(red->lo, 175);
  EXPECT_EQ(red->hi, 15);
  EXPECT_EQ(red->object, newerId);
  EXPECT_EQ(red->ageSeconds, 5);
  const auto bottle = wm.latestIntervalOfClass("bottle");
  ASSERT_TRUE(bottle.has_value());
  EXPECT_EQ(bottle->lo, 0);
  EXPECT_EQ(bottle->hi, 20);
  EXPECT_EQ(bottle->ageSeconds, 15);
  EXPECT_FALSE(wm.latestIntervalOfClass("book").has_value());
}

TEST_F(WorldModelQuery, EventsOfARunInTimeOrderThenLoggingOrder) {
  const RowId run = wm.beginRun("serve-drink");
  const RowId other = wm.beginRun("library");
  const RowId phase = wm.beginPhase(run, "grasp");
  clock.set(5);
  const RowId late = wm.logEvent(run, phase, EventKind::Succeeded, "ExtractFeatures.extract");
  clock.set(3);  // a clock may step back (NTP); time order still wins
  const RowId early = wm.logEvent(run, phase, EventKind::Started, "ExtractFeatures.extract");
  const RowId tie = wm.logEvent(run, std::nullopt, EventKind::Info, "Sequencer", "same time");
  wm.logEvent(other, std::nullopt, EventKind::Failed, "DefineROI.fromContainer");

  std::vector<RowId> ids;
  for (const EventRecord& e : wm.eventsOf(run)) ids.push_back(e.id);
  EXPECT_EQ(ids, (std::vector<RowId>{early, tie, late}));
  EXPECT_EQ(wm.eventsOf(other).size(), 1u);
}

TEST_F(WorldModelQuery, RunsAreListedOldestFirst) {
  const RowId a = wm.beginRun("serve-drink");
  const RowId b = wm.beginRun("library");
  wm.endRun(a, Outcome::Failed);
  const RowId c = wm.beginRun("serve-drink");
  const auto runs = wm.runs();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].id, a);
  EXPECT_EQ(runs[0].outcome, Outcome::Failed);
  EXPECT_EQ(runs[1].id, b);
  EXPECT_EQ(runs[2].id, c);
  EXPECT_EQ(wm.phasesOf(b).size(), 0u);
}

TEST_F(WorldModelQuery, StatsCountEveryTable) {
  const RowId run = wm.beginRun("serve-drink");
  wm.logEvent(run, wm.beginPhase(run, "monitor"), EventKind::Started, "AcquireStereo.acquire");
  lookInto(wm, "fridge", {sampleObject("red", "bottle"), sampleObject("red", "bottle")});
  const WorldModelStats s = wm.stats();
  EXPECT_EQ(s.runs, 1);
  EXPECT_EQ(s.phases, 1);
  EXPECT_EQ(s.events, 1);
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.rois, 1);
  EXPECT_EQ(s.segmentations, 1);
  EXPECT_EQ(s.objects, 2);
}

}  // namespace
}  // namespace fv
