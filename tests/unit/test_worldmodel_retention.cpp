// Months of service: the World Model's retention drops the looks
// its policy does not keep (with their frame, ROI, segmentation and
// objects), always keeps the newest look of each container and the looks
// that answered a run, gives the space back, and stores the characteristic
// compactly. A version 5 file migrates keeping everything.
#include <filesystem>

#include "test_worldmodel_support.hpp"
#include "worldmodel/characteristic_blob.hpp"
#include "worldmodel/schema.hpp"
#include "worldmodel/sqlite.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv {
namespace {

WorldModelOptions keeping(double days, std::int64_t looks, const test::ManualClock& clock = {}) {
  WorldModelOptions options = test::withClock(clock);
  options.retention.keepDays = days;
  options.retention.keepLooks = looks;
  return options;
}

StoredLook storeInto(WorldModel& wm, const std::string& container, const std::string& colour = "green") {
  return wm.storeLook({test::sampleFrame(), test::sampleRoi(0, container), test::sampleSegmentation(0, std::nullopt),
                       {test::sampleObject(colour, "bottle")}, "", std::nullopt});
}

std::int64_t pragma(const std::string& path, const std::string& name) {
  sql::Connection raw(path, sql::Connection::Access::ReadOnly);
  sql::Statement row(raw, ("PRAGMA " + name).c_str());
  return row.step() ? row.int64(0) : -1;
}

TEST(WorldModelRetention, KeepsTheNewestLooksOfEachContainerWithEverythingTheyNeed) {
  WorldModel wm(":memory:", keeping(0, 3));
  std::vector<StoredLook> fridge;
  for (int k = 0; k < 10; ++k) fridge.push_back(storeInto(wm, "fridge"));
  storeInto(wm, "shelf");
  storeInto(wm, "shelf");
  const WorldModelStats stats = wm.stats();
  EXPECT_EQ(stats.looks, 5);  // 3 of the fridge, both of the shelf
  EXPECT_EQ(stats.frames, 5);
  EXPECT_EQ(stats.rois, 5);
  EXPECT_EQ(stats.segmentations, 5);
  EXPECT_EQ(stats.objects, 5);
  EXPECT_THROW(wm.segmentation(fridge[6].segmentation.segmentation), InvalidInput);  // dropped
  EXPECT_EQ(wm.segmentation(fridge[7].segmentation.segmentation).characteristic,
            test::sampleSegmentation(0, std::nullopt).characteristic);
  EXPECT_EQ(wm.latestObjectsIn("fridge").at(0).object.id, fridge[9].segmentation.objects.at(0));
}

TEST(WorldModelRetention, OldLooksGoButTheNewestOfEachContainerStays) {
  test::ManualClock clock;
  WorldModel wm(":memory:", keeping(7, 0, clock));
  const StoredLook oldFridge = storeInto(wm, "fridge");
  const StoredLook oldShelf = storeInto(wm, "shelf");
  storeInto(wm, "fridge");
  const RowId run = wm.beginRun("serve-a-drink");
  wm.logEvent(run, std::nullopt, EventKind::Info, "old event");
  clock.set(1000 + 8 * 86400.0);
  const RowId recent = wm.logEvent(run, std::nullopt, EventKind::Info, "new event");
  storeInto(wm, "fridge");
  EXPECT_THROW(wm.segmentation(oldFridge.segmentation.segmentation), InvalidInput);
  EXPECT_EQ(wm.stats().looks, 2);  // the old shelf look (its newest), the new fridge look
  EXPECT_EQ(wm.latestObjectsIn("shelf").at(0).object.id, oldShelf.segmentation.objects.at(0));
  const auto events = wm.eventsOf(run);
  ASSERT_EQ(events.size(), 1u);  // the old event is older than 7 days
  EXPECT_EQ(events[0].id, recent);
}

TEST(WorldModelRetention, AnObjectARunAnsweredWithIsKeptWhateverItsAge) {
  test::ManualClock clock;
  WorldModel wm(":memory:", keeping(1, 1, clock));
  const RowId run = wm.beginRun("serve-a-drink");
  const StoredLook answered = storeInto(wm, "fridge");
  wm.recordAnswer(run, answered.segmentation.objects.at(0));
  wm.recordAnswer(run, answered.segmentation.objects.at(0));  // twice is once
  const StoredLook other = storeInto(wm, "fridge");
  storeInto(wm, "fridge");
  clock.set(1000 + 30 * 86400.0);
  storeInto(wm, "fridge");
  storeInto(wm, "fridge");
  EXPECT_EQ(wm.objectsOf(answered.segmentation.segmentation).at(0).id, answered.segmentation.objects.at(0));
  EXPECT_THROW(wm.segmentation(other.segmentation.segmentation), InvalidInput);
  EXPECT_EQ(wm.stats().looks, 2);  // the answered one and the newest
  EXPECT_TRUE(test::contains(test::messageOf<InvalidInput>([&] { wm.recordAnswer(run, 999); }), "unknown object 999"));
  EXPECT_TRUE(test::contains(test::messageOf<InvalidInput>([&] { wm.recordAnswer(77, 1); }), "unknown run 77"));
}

TEST(WorldModelRetention, TheDroppedLooksSpaceGoesBackToTheDisk) {
  test::TempDir dir;
  const std::string all = dir.file("all.db"), bounded = dir.file("bounded.db"), twenty = dir.file("twenty.db");
  {
    WorldModel keepsAll(all), keepsTwenty(bounded, keeping(0, 20)), storesTwenty(twenty);
    for (int k = 0; k < 400; ++k) storeInto(keepsAll, "fridge"), storeInto(keepsTwenty, "fridge");
    for (int k = 0; k < 20; ++k) storeInto(storesTwenty, "fridge");
    EXPECT_EQ(keepsTwenty.stats().looks, 20);
  }
  EXPECT_EQ(pragma(bounded, "auto_vacuum"), 2);  // INCREMENTAL
  EXPECT_EQ(pragma(bounded, "freelist_count"), 0);
  // As small as a file that only ever had its 20 looks, but for a few pages
  // (incremental vacuum's pointer map, pages the deletes left half full);
  // under a third of the one keeping all 400.
  EXPECT_LE(pragma(bounded, "page_count"), pragma(twenty, "page_count") + 3);
  EXPECT_LT(pragma(bounded, "page_count") * 3, pragma(all, "page_count"));
}

TEST(WorldModelRetention, AnOlderFileSwitchesToIncrementalVacuumWhenRetentionIsAsked) {
  test::TempDir dir;
  const std::string path = dir.file("old.db");
  {
    sql::Connection raw(path, sql::Connection::Access::ReadWrite);
    raw.exec("CREATE TABLE before_retention (x)", "making a table");
  }
  { WorldModel plain(path); }
  EXPECT_EQ(pragma(path, "auto_vacuum"), 0);  // no retention asked: left as it was
  { WorldModel bounded(path, keeping(30, 0)); }
  EXPECT_EQ(pragma(path, "auto_vacuum"), 2);
}

TEST(WorldModelRetention, ANegativePolicyIsRefused) {
  EXPECT_TRUE(test::contains(test::messageOf<InvalidInput>([] { WorldModel wm(":memory:", keeping(-1, 0)); }),
                             "retention must not be negative, got -1.000000 days and 0 looks"));
}

TEST(WorldModelCharacteristic, IsStoredAsABlobAThirdOfItsJsonAndReadBackExactly) {
  const auto samples = test::sampleSegmentation(0, std::nullopt).characteristic;
  const std::vector<unsigned char> blob = encodeCharacteristic(samples);
  std::string json = "[";
  for (const CharacteristicCount& c : samples)
    json += "[" + std::to_string(c.segmented) + "," + std::to_string(c.surrounded) + "],";
  EXPECT_LT(blob.size() * 3, json.size());
  EXPECT_EQ(decodeCharacteristic(blob, "test"), samples);

  test::TempDir dir;
  const std::string path = dir.file("blob.db");
  WorldModel wm(path);
  const StoredLook look = storeInto(wm, "fridge");
  sql::Connection raw(path, sql::Connection::Access::ReadOnly);
  sql::Statement row(raw, "SELECT typeof(characteristic), length(characteristic) FROM segmentations");
  ASSERT_TRUE(row.step());
  EXPECT_EQ(row.text(0), "blob");
  EXPECT_EQ(row.int64(1), static_cast<std::int64_t>(blob.size()));
  EXPECT_EQ(wm.segmentation(look.segmentation.segmentation).characteristic, samples);
}

TEST(WorldModelCharacteristic, ABlobThatIsNotOneIsAStorageFailure) {
  EXPECT_TRUE(test::contains(test::messageOf<StorageFailure>([] { decodeCharacteristic({7, 1}, "characteristic of x"); }),
                             "corrupt characteristic of x in the world model: expected format byte 1, got 7"));
  EXPECT_TRUE(test::contains(test::messageOf<StorageFailure>([] { decodeCharacteristic({1, 0x85}, "c"); }),
                             "a number is cut short"));
  EXPECT_TRUE(test::contains(test::messageOf<StorageFailure>([] { decodeCharacteristic({1, 6, 8}, "c"); }),
                             "a sample with n8 > n or n < 0"));  // n = 3, n - n8 = 4
}

TEST(WorldModelRetention, AVersion5FileMigratesKeepingItsLooksAndTheirJsonCharacteristics) {
  test::TempDir dir;
  const std::string path = dir.file("v5.db");
  {
    sql::Connection raw(path, sql::Connection::Access::ReadWrite);
    for (const Migration& step : migrations())
      if (step.version <= 5) raw.exec(step.sql, "writing a version 5 file");
    raw.exec(R"sql(
INSERT INTO frames VALUES (1, 9.5, 'bumblebee', 'bb2', 640, 480, 12.5);
INSERT INTO rois VALUES (1, 1, 'container', 'fridge', 10, 20, 100, 80, '[]', 17, 0.5);
INSERT INTO segmentations VALUES (1, 1, 1, 'robust', 20, '[[10,4],[12,6]]', 13.0);
INSERT INTO objects (id, segmentation, container, class, colour, interval_lo, interval_hi, increment, uncertainty,
  area, bbox_x, bbox_y, bbox_width, bbox_height, centroid_x, centroid_y, hu1, hu2, hu3, hu4, hu5, hu6, hu7)
  VALUES (1, 1, 'fridge', 'bottle', 'green', 40, 60, 40, 0.25, 500, 20, 30, 10, 50, 25.0, 55.0,
          0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7);
INSERT INTO looks VALUES (1, 'run 1 phase 1 look 1', NULL, 1, 1, 1, 13.0);
PRAGMA user_version = 5;
)sql",
             "writing version 5 rows");
  }
  WorldModel wm(path, keeping(0, 2));
  EXPECT_EQ(wm.stats().schemaVersion, kSchemaVersion);
  EXPECT_EQ(wm.segmentation(1).characteristic, (std::vector<CharacteristicCount>{{10, 4}, {12, 6}}));
  EXPECT_EQ(wm.latestObjectsIn("fridge").at(0).object.id, 1);
  storeInto(wm, "fridge");
  EXPECT_EQ(wm.stats().looks, 2);  // the old look counts as the fridge's
  storeInto(wm, "fridge");
  EXPECT_THROW(wm.segmentation(1), InvalidInput);  // now the oldest of three: dropped
  EXPECT_EQ(wm.stats().looks, 2);
}

}  // namespace
}  // namespace fv
