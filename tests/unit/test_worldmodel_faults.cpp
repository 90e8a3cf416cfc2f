// Misuse is refused with a message naming what is wrong; a failing file
// loses nothing already stored and stores nothing half.
#include <cmath>
#include <fstream>
#include <limits>

#include "test_worldmodel_support.hpp"
#include "worldmodel/schema.hpp"
#include "worldmodel/sqlite.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv {
namespace {

using test::lookInto;
using test::messageOf;
using test::sampleFrame;
using test::sampleObject;
using test::sampleRoi;
using test::sampleSegmentation;

TEST(WorldModelFaults, UnknownIdsAreNamed) {
  WorldModel wm(":memory:");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.endRun(42, Outcome::Failed); }), "unknown run 42");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.beginPhase(7, "grasp"); }), "unknown run 7");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.endPhase(3, Outcome::Failed); }), "unknown phase 3");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.logEvent(9, std::nullopt, EventKind::Info, "x"); }),
            "unknown run 9");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeRoi(sampleRoi(5)); }), "unknown frame 5");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.run(1); }), "unknown run 1");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.eventsOf(1); }), "unknown run 1");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.objectsOf(1); }), "unknown segmentation 1");
  const RowId frame = wm.storeFrame(sampleFrame());
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeSegmentation(sampleSegmentation(frame, 77), {}); }),
            "unknown ROI 77");
  EXPECT_EQ(messageOf<InvalidInput>(
                [&] { wm.storeSegmentation(sampleSegmentation(frame + 1, std::nullopt), {}); }),
            "unknown frame 2");
}

TEST(WorldModelFaults, AnExtentThatDoesNotHoldItsDominantBlobIsRefused) {
  WorldModel wm(":memory:");
  ObjectRecord object = sampleObject("green", "bottle");  // bbox 40x90 at 120,60
  object.extent = PixelRect{120, 70, 40, 130};
  EXPECT_EQ(messageOf<InvalidInput>([&] { test::lookInto(wm, "fridge", {object}); }),
            "object 0: object extent 40x130 at 120,70 does not hold its dominant blob's box 40x90 at 120,60");
  EXPECT_EQ(wm.stats().objects, 0);
}

TEST(WorldModelFaults, ALookIsStoredWholeOrNotAtAll) {
  WorldModel wm(":memory:");
  LookRecord look{sampleFrame(), sampleRoi(0), sampleSegmentation(0, std::nullopt), {sampleObject("red", "cup")}, {}, std::nullopt};
  const StoredLook stored = wm.storeLook(look);
  EXPECT_EQ(wm.roi(stored.roi).frame, stored.frame);
  EXPECT_EQ(wm.segmentation(stored.segmentation.segmentation).roi, stored.roi);
  ASSERT_EQ(stored.segmentation.objects.size(), 1u);
  EXPECT_EQ(wm.objectsOf(stored.segmentation.segmentation).at(0).container, "fridge");  // the ROI's

  look.roi.rect = {500, 50, 300, 200};  // past the 640-pixel frame: found after the frame went in
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeLook(look); }).rfind("ROI rect", 0), 0u);
  look.roi.rect = {100, 50, 300, 200};
  look.objects[0].area = 0;  // the last row of the look is the bad one
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeLook(look); }), "object 0: object area must be positive, got 0");
  const WorldModelStats s = wm.stats();
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.rois, 1);
  EXPECT_EQ(s.segmentations, 1);
  EXPECT_EQ(s.objects, 1);
}

TEST(WorldModelFaults, ALookStoredAgainUnderItsKeyIsStoredOnce) {
  // A writer that lost the reply to a committed store (its server killed)
  // stores again under the same key: it gets the first ids, nothing doubles.
  WorldModel wm(":memory:");
  LookRecord look{sampleFrame(), sampleRoi(0), sampleSegmentation(0, std::nullopt),
                  {sampleObject("red", "cup"), sampleObject("green", "bottle")}, "host 1 look 1", std::nullopt};
  const StoredLook first = wm.storeLook(look);
  const StoredLook again = wm.storeLook(look);
  EXPECT_EQ(again.frame, first.frame);
  EXPECT_EQ(again.roi, first.roi);
  EXPECT_EQ(again.segmentation.segmentation, first.segmentation.segmentation);
  EXPECT_EQ(again.segmentation.objects, first.segmentation.objects);
  look.key = "host 1 look 2";
  EXPECT_NE(wm.storeLook(look).frame, first.frame);
  look.key.clear();  // no key: every store is a look of its own
  wm.storeLook(look);
  wm.storeLook(look);
  const WorldModelStats s = wm.stats();
  EXPECT_EQ(s.looks, 4);
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(s.segmentations, 4);
  EXPECT_EQ(s.objects, 8);
  look.phase = 99;
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeLook(look); }), "unknown phase 99");
  EXPECT_EQ(wm.stats().frames, 4);
}

TEST(WorldModelFaults, AnotherLookUnderAKeyAlreadyStoredIsAnErrorAndStoresNothing) {
  // A probe (issue 23) stored a different look under a used key and got the
  // first look's ids back, as a success: the second look was lost.
  WorldModel wm(":memory:");
  const LookRecord first{sampleFrame(), sampleRoi(0), sampleSegmentation(0, std::nullopt),
                         {sampleObject("red", "cup")}, "host 1 look 1", std::nullopt};
  const StoredLook stored = wm.storeLook(first);
  LookRecord later = first, moved = first, other = first;
  later.frame.stamp += 0.05;                       // another pair
  moved.roi.rect.x += 1;                           // another ROI
  other.objects.push_back(sampleObject("green", "bottle"));  // other objects
  for (const LookRecord* look : {&later, &moved, &other})
    EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeLook(*look); }),
              "look key of 13 bytes is already stored with another look (frame " + std::to_string(stored.frame) +
                  "): a key names one look, stored once");
  EXPECT_EQ(wm.storeLook(first).frame, stored.frame);  // the same look again is still its first store
  const WorldModelStats s = wm.stats();
  EXPECT_EQ(s.looks, 1);
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.objects, 1);
}

TEST(WorldModelFaults, RunsAndPhasesEndOnceAndPhasesStayInTheirRun) {
  WorldModel wm(":memory:");
  const RowId run = wm.beginRun("serve-drink");
  const RowId other = wm.beginRun("library");
  const RowId phase = wm.beginPhase(run, "monitor");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.logEvent(other, phase, EventKind::Info, "x"); }),
            "phase 1 belongs to run 1, not to run 2");
  wm.endPhase(phase, Outcome::Succeeded);
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.endPhase(phase, Outcome::Failed); }),
            "phase 1 has already ended");
  wm.endRun(run, Outcome::Succeeded);
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.endRun(run, Outcome::Failed); }),
            "run 1 has already ended");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.beginPhase(run, "grasp"); }),
            "run 1 has already ended");
  EXPECT_EQ(wm.run(run).outcome, Outcome::Succeeded);  // the first end stands
}

TEST(WorldModelFaults, EmptyNamesAreRefused) {
  WorldModel wm(":memory:");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.beginRun(""); }), "scenario must not be empty");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.beginRun(" \t"); }), "scenario must not be empty");
  const RowId run = wm.beginRun("library");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.beginPhase(run, ""); }), "phase name must not be empty");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.logEvent(run, std::nullopt, EventKind::Info, ""); }),
            "event operation must not be empty");
  FrameRecord frame = sampleFrame();
  frame.source = "";
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeFrame(frame); }), "frame source must not be empty");
  RoiRecord roi = sampleRoi(wm.storeFrame(sampleFrame()), "");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeRoi(roi); }),
            "container name of a container ROI must not be empty");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.latestObjectsIn(""); }), "container name must not be empty");
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.objectsOfClass(""); }), "object class must not be empty");
  EXPECT_EQ(wm.stats().runs, 1);
}

TEST(WorldModelFaults, BadNumbersAreRefusedNamingTheField) {
  WorldModel wm(":memory:");
  const RowId frame = wm.storeFrame(sampleFrame());
  const RowId roi = wm.storeRoi(sampleRoi(frame));
  const auto storeObject = [&](const ObjectRecord& o) {
    return messageOf<InvalidInput>(
        [&] { wm.storeSegmentation(sampleSegmentation(frame, roi), {sampleObject("red", "cup"), o}); });
  };
  ObjectRecord o = sampleObject("red", "cup");
  o.metric->height = std::nan("");
  EXPECT_TRUE(test::contains(storeObject(o), "object 1: object metric height must be a finite number"));
  o = sampleObject("red", "cup");
  o.metric->width = -0.1;
  EXPECT_TRUE(test::contains(storeObject(o), "object 1: object metric width must not be negative"));
  o = sampleObject("red", "cup");
  o.intervalHi = 180;
  EXPECT_EQ(storeObject(o), "object 1: object interval hi 180 is outside the hue range 0..179");
  o = sampleObject("red", "cup");
  o.intervalLo = -1;
  EXPECT_EQ(storeObject(o), "object 1: object interval lo -1 is outside the hue range 0..179");
  o = sampleObject("red", "cup");
  o.hu[3] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(test::contains(storeObject(o), "object Hu moment 4 must be a finite number"));
  o = sampleObject("red", "cup");
  o.container = "shelf";
  EXPECT_EQ(storeObject(o), "object 1 says container 'shelf' but its ROI is of 'fridge'");

  FrameRecord f = sampleFrame();
  f.width = 0;
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeFrame(f); }),
            "frame must have a positive size, got 0x480");
  f = sampleFrame();
  f.stamp = std::nan("");
  EXPECT_TRUE(test::contains(messageOf<InvalidInput>([&] { wm.storeFrame(f); }), "frame stamp must be a finite number"));
  RoiRecord r = sampleRoi(frame);
  r.rect = {600, 400, 50, 50};
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeRoi(r); }),
            "ROI rect (600,400 50x50) is not inside frame 1 of 640x480");
  SegmentationRecord s = sampleSegmentation(frame, roi);
  s.mode = "magic";
  EXPECT_TRUE(test::contains(messageOf<InvalidInput>([&] { wm.storeSegmentation(s, {}); }), "unknown segmentation mode 'magic'"));
  s = sampleSegmentation(frame, roi);
  s.characteristic[4] = {3, 4};
  EXPECT_EQ(messageOf<InvalidInput>([&] { wm.storeSegmentation(s, {}); }),
            "characteristic sample 4: need 0 <= n8 <= n, got n=3 n8=4");
  const WorldModelStats stats = wm.stats();
  EXPECT_EQ(stats.segmentations, 0);
  EXPECT_EQ(stats.objects, 0);
}

TEST(WorldModelFaults, AFailureMidTransactionStoresNothingOfIt) {
  test::TempDir dir;
  const std::string path = dir.file("world.db");
  WorldModel wm(path);
  lookInto(wm, "fridge", {sampleObject("red", "bottle")});
  {
    // Injected fault: a trigger (another connection's) that fails the third
    // object of any segmentation, after the segmentation row and two
    // objects were written.
    sql::Connection raw(path, sql::Connection::Access::ReadWrite);
    raw.exec("CREATE TRIGGER third_fails BEFORE INSERT ON objects "
             "WHEN (SELECT count(*) FROM objects WHERE segmentation = NEW.segmentation) >= 2 "
             "BEGIN SELECT RAISE(ABORT, 'injected failure'); END",
             "injecting a fault");
  }
  const auto message = messageOf<StorageFailure>([&] {
    lookInto(wm, "fridge", {sampleObject("green", "bottle"), sampleObject("green", "bottle"),
                            sampleObject("green", "bottle")});
  });
  EXPECT_TRUE(test::contains(message, "storing a segmentation failed, nothing of it was stored"));
  EXPECT_TRUE(test::contains(message, "injected failure"));
  const WorldModelStats stats = wm.stats();
  EXPECT_EQ(stats.segmentations, 1);
  EXPECT_EQ(stats.objects, 1);
  EXPECT_EQ(wm.latestObjectsIn("fridge").at(0).object.colour, "red");
  EXPECT_EQ(stats.frames, 2);  // the frame and ROI were earlier operations
}

TEST(WorldModelFaults, ADiskFullRollsBackAndKeepsWhatWasStored) {
  test::TempDir dir;
  const std::string path = dir.file("world.db");
  const RowId kept = lookInto(WorldModel(path), "fridge", {sampleObject("red", "bottle")}).segmentation;

  WorldModelOptions small;
  small.maxPages = 1;  // SQLite raises a limit below the size to the size: no growth at all
  std::int64_t stored = 0;
  std::string message;
  {
    WorldModel wm(path, small);
    try {
      for (;; ++stored) wm.storeFrame(sampleFrame());
    } catch (const StorageFailure& e) {
      message = e.what();
    }
    EXPECT_TRUE(test::contains(message, "storing a frame failed, nothing of it was stored"));
    EXPECT_TRUE(test::contains(message, "full"));
    // A segmentation with many objects fails half way through its inserts.
    std::vector<ObjectRecord> many(300, sampleObject("green", "glass"));
    const RowId frame = 1;
    const auto full = messageOf<StorageFailure>(
        [&] { wm.storeSegmentation(sampleSegmentation(frame, std::nullopt), many); });
    EXPECT_TRUE(test::contains(full, "storing a segmentation failed, nothing of it was stored"));
    EXPECT_TRUE(test::contains(full, "disk or the file's size limit is full"));
  }
  WorldModel wm(path);
  const WorldModelStats stats = wm.stats();
  EXPECT_EQ(stats.frames, 1 + stored);
  EXPECT_EQ(stats.segmentations, 1);
  EXPECT_EQ(stats.objects, 1);
  EXPECT_EQ(wm.objectsOf(kept).at(0).colour, "red");
  for (RowId id = 1; id <= stats.frames; ++id) EXPECT_EQ(wm.frame(id).source, "bumblebee");
  // With room again, storing works.
  EXPECT_NO_THROW(wm.storeSegmentation(sampleSegmentation(1, std::nullopt),
                                       std::vector<ObjectRecord>(300, sampleObject("green", "glass"))));
}

TEST(WorldModelFaults, AFileThatIsNotADatabaseIsNamed) {
  test::TempDir dir;
  const std::string path = dir.file("notes.txt");
  std::ofstream(path) << "this is a shopping list, not a world model\n" << std::string(4096, 'x');
  const auto message = messageOf<StorageFailure>([&] { WorldModel wm(path); });
  EXPECT_TRUE(test::contains(message, path));
  EXPECT_TRUE(test::contains(message, "not a database"));
}

TEST(WorldModelFaults, AnUnopenablePathIsNamed) {
  test::TempDir dir;
  const std::string missing = dir.file("no-such-folder/world.db");
  auto message = messageOf<StorageFailure>([&] { WorldModel wm(missing); });
  EXPECT_TRUE(test::contains(message, "cannot open world model '" + missing + "'"));
  EXPECT_TRUE(test::contains(message, "folder exists and is writable"));
  message = messageOf<StorageFailure>([&] { WorldModel wm(dir.file("")); });  // a folder
  EXPECT_TRUE(test::contains(message, "cannot open world model"));
}

TEST(WorldModelFaults, AReadOnlyWorldModelRefusesWritesAndMigrations) {
  test::TempDir dir;
  const std::string path = dir.file("world.db");
  EXPECT_TRUE(test::contains(messageOf<StorageFailure>([&] {
                WorldModelOptions ro;
                ro.readOnly = true;
                WorldModel wm(path, ro);
              }), "cannot open world model"));  // read-only never creates
  lookInto(WorldModel(path), "fridge", {sampleObject("red", "bottle")});
  WorldModelOptions ro;
  ro.readOnly = true;
  WorldModel viewer(path, ro);
  EXPECT_EQ(viewer.latestObjectsIn("fridge").size(), 1u);
  EXPECT_EQ(messageOf<StorageFailure>([&] { viewer.beginRun("library"); }),
            "world model '" + path + "' was opened read-only: beginning a run is not possible");

  const std::string old = dir.file("old.db");
  {
    sql::Connection raw(old, sql::Connection::Access::ReadWrite);
    raw.exec("CREATE TABLE t (x); PRAGMA user_version = 1", "making an old file");
  }
  EXPECT_TRUE(test::contains(messageOf<StorageFailure>([&] { WorldModel wm(old, ro); }), "has schema version 1 and needs migrating to " + std::to_string(kSchemaVersion) + ", which a read-only open cannot do"));
}

TEST(WorldModelFaults, BadOptionsAreRefused) {
  WorldModelOptions options;
  options.busyTimeoutMs = -1;
  EXPECT_EQ(messageOf<InvalidInput>([&] { WorldModel wm(":memory:", options); }),
            "busy timeout must not be negative, got -1 ms");
}

}  // namespace
}  // namespace fv
