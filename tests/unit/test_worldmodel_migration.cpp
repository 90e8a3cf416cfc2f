// Schema versions: a version 1 file written by hand (the first release's
// DDL, copied here on purpose so that later edits to schema.cpp cannot
// change what "version 1" means) migrates to the current version keeping
// its rows; a file from a newer build is refused.
#include "test_worldmodel_support.hpp"
#include "worldmodel/schema.hpp"
#include "worldmodel/sqlite.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv {
namespace {


constexpr const char* kVersion1Ddl = R"sql(
CREATE TABLE runs (id INTEGER PRIMARY KEY, scenario TEXT NOT NULL CHECK (scenario <> ''),
  started_at REAL NOT NULL, ended_at REAL, outcome TEXT);
CREATE TABLE phases (id INTEGER PRIMARY KEY, run INTEGER NOT NULL REFERENCES runs(id),
  name TEXT NOT NULL CHECK (name <> ''), started_at REAL NOT NULL, ended_at REAL, outcome TEXT);
CREATE TABLE events (id INTEGER PRIMARY KEY, run INTEGER NOT NULL REFERENCES runs(id),
  phase INTEGER REFERENCES phases(id), time REAL NOT NULL, kind TEXT NOT NULL,
  operation TEXT NOT NULL CHECK (operation <> ''), detail TEXT NOT NULL DEFAULT '');
CREATE TABLE frames (id INTEGER PRIMARY KEY, stamp REAL NOT NULL,
  source TEXT NOT NULL CHECK (source <> ''), calibration TEXT NOT NULL DEFAULT '',
  width INTEGER NOT NULL CHECK (width > 0), height INTEGER NOT NULL CHECK (height > 0),
  stored_at REAL NOT NULL);
CREATE TABLE rois (id INTEGER PRIMARY KEY, frame INTEGER NOT NULL REFERENCES frames(id),
  source TEXT NOT NULL CHECK (source IN ('container', 'pixel', 'truth')), container TEXT,
  x INTEGER NOT NULL, y INTEGER NOT NULL,
  width INTEGER NOT NULL CHECK (width > 0), height INTEGER NOT NULL CHECK (height > 0),
  corners TEXT NOT NULL DEFAULT '[]', inliers INTEGER, confidence REAL);
CREATE TABLE segmentations (id INTEGER PRIMARY KEY, frame INTEGER NOT NULL REFERENCES frames(id),
  roi INTEGER REFERENCES rois(id), mode TEXT NOT NULL, width INTEGER NOT NULL,
  characteristic TEXT NOT NULL, stored_at REAL NOT NULL);
CREATE TABLE objects (id INTEGER PRIMARY KEY,
  segmentation INTEGER NOT NULL REFERENCES segmentations(id), container TEXT, class TEXT,
  colour TEXT NOT NULL,
  interval_lo INTEGER NOT NULL CHECK (interval_lo BETWEEN 0 AND 179),
  interval_hi INTEGER NOT NULL CHECK (interval_hi BETWEEN 0 AND 179),
  increment INTEGER NOT NULL, uncertainty REAL NOT NULL, area INTEGER NOT NULL CHECK (area > 0),
  bbox_x INTEGER NOT NULL, bbox_y INTEGER NOT NULL,
  bbox_width INTEGER NOT NULL, bbox_height INTEGER NOT NULL,
  centroid_x REAL NOT NULL, centroid_y REAL NOT NULL,
  hu1 REAL NOT NULL, hu2 REAL NOT NULL, hu3 REAL NOT NULL, hu4 REAL NOT NULL,
  hu5 REAL NOT NULL, hu6 REAL NOT NULL, hu7 REAL NOT NULL);
PRAGMA user_version = 1;
)sql";

// Rows as the first release wrote them (constants in the text: this is a
// fixture, not the store).
constexpr const char* kVersion1Rows = R"sql(
INSERT INTO runs VALUES (1, 'serve-drink', 10.0, 20.0, 'succeeded');
INSERT INTO phases VALUES (1, 1, 'monitor', 11.0, 19.0, 'succeeded');
INSERT INTO events VALUES (1, 1, 1, 12.0, 'started', 'AcquireStereo.acquire', '');
INSERT INTO frames VALUES (1, 9.5, 'bumblebee', 'bb2', 640, 480, 12.5);
INSERT INTO rois VALUES (1, 1, 'container', 'fridge', 10, 20, 100, 80, '[[10.5,20.0]]', 17, 0.5);
INSERT INTO segmentations VALUES (1, 1, 1, 'robust', 20, '[[10,4],[12,6]]', 13.0);
INSERT INTO objects VALUES (1, 1, 'fridge', 'bottle', 'green', 40, 60, 40, 0.25, 500,
  20, 30, 10, 50, 25.0, 55.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7);
)sql";

void writeFile(const std::string& path, const std::string& sql) {
  sql::Connection raw(path, sql::Connection::Access::ReadWrite);
  raw.exec(sql, "writing a fixture");
}

int versionOf(const std::string& path) {
  sql::Connection raw(path, sql::Connection::Access::ReadOnly);
  return schemaVersionOf(raw);
}

TEST(WorldModelMigration, StepsAreNumberedInOrderUpToTheCurrentVersion) {
  const auto& steps = migrations();
  ASSERT_EQ(static_cast<int>(steps.size()), kSchemaVersion);
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_EQ(steps[k].version, int(k) + 1);
}

TEST(WorldModelMigration, ANewFileGetsTheCurrentVersion) {
  test::TempDir dir;
  const std::string path = dir.file("new.db");
  WorldModel wm(path);
  EXPECT_EQ(wm.stats().schemaVersion, kSchemaVersion);
  EXPECT_EQ(versionOf(path), kSchemaVersion);
}

TEST(WorldModelMigration, AVersion1FileMigratesKeepingItsRows) {
  test::TempDir dir;
  const std::string path = dir.file("v1.db");
  writeFile(path, std::string(kVersion1Ddl) + kVersion1Rows);
  ASSERT_EQ(versionOf(path), 1);

  WorldModel wm(path);
  EXPECT_EQ(versionOf(path), kSchemaVersion);
  EXPECT_EQ(wm.run(1), (RunRecord{1, "serve-drink", 10.0, 20.0, Outcome::Succeeded}));
  EXPECT_EQ(wm.eventsOf(1).at(0).operation, "AcquireStereo.acquire");
  EXPECT_EQ(wm.frame(1).calibrationId, "bb2");
  EXPECT_EQ(wm.roi(1).corners.at(0), (PixelPoint{10.5, 20.0}));
  EXPECT_EQ(wm.segmentation(1).characteristic.at(1), (CharacteristicCount{12, 6}));
  const auto old = wm.latestObjectsIn("fridge");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].object.colour, "green");
  EXPECT_EQ(old[0].object.hu[6], 0.7);
  EXPECT_FALSE(old[0].object.metric.has_value());  // version 1 had no stereo

  // The new columns work, and so do the indexes.
  const auto stored = test::lookInto(wm, "fridge", {test::sampleObject("red", "bottle")});
  EXPECT_EQ(wm.objectsOf(stored.segmentation).at(0).metric->z, 0.9 + 1e-12);
  sql::Connection raw(path, sql::Connection::Access::ReadOnly);
  sql::Statement index(raw, "SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name = ?1");
  EXPECT_TRUE(index.bindAll(std::string("objects_by_class")).step());
  EXPECT_EQ(index.int64(0), 1);
}

TEST(WorldModelMigration, AVersion2FileGetsOnlyTheMissingStep) {
  test::TempDir dir;
  const std::string path = dir.file("v2.db");
  writeFile(path, std::string(kVersion1Ddl) + migrations()[1].sql + "PRAGMA user_version = 2;");
  WorldModel wm(path);
  EXPECT_EQ(wm.stats().schemaVersion, kSchemaVersion);
}

TEST(WorldModelMigration, AVersion4FileGetsTheLooksTableAndKeepsItsLooksWithoutRows) {
  test::TempDir dir;
  const std::string path = dir.file("v4.db");
  writeFile(path, std::string(kVersion1Ddl) + kVersion1Rows + migrations()[1].sql + migrations()[2].sql +
                      migrations()[3].sql + "PRAGMA user_version = 4;");
  WorldModel wm(path);
  EXPECT_EQ(wm.stats().schemaVersion, kSchemaVersion);
  EXPECT_EQ(wm.stats().looks, 0);  // the version 4 look is there, with no row of its own
  EXPECT_EQ(wm.latestObjectsIn("fridge").size(), 1u);
  LookRecord look{test::sampleFrame(), test::sampleRoi(0), test::sampleSegmentation(0, std::nullopt),
                  {test::sampleObject("red", "cup")}, "v5 look", std::nullopt};
  const StoredLook stored = wm.storeLook(look);
  EXPECT_EQ(wm.storeLook(look).frame, stored.frame);
  EXPECT_EQ(wm.stats().looks, 1);
}

TEST(WorldModelMigration, AFileFromANewerBuildIsRefusedAndLeftAlone) {
  test::TempDir dir;
  const std::string path = dir.file("future.db");
  writeFile(path, "CREATE TABLE from_the_future (x); PRAGMA user_version = 99;");
  try {
    WorldModel wm(path);
    FAIL() << "opened a newer file";
  } catch (const StorageFailure& e) {
    EXPECT_EQ(std::string(e.what()), "world model '" + path +
                                         "' has schema version 99, newer than this build's " +
                                         std::to_string(kSchemaVersion) +
                                         "; use a newer friend-vision");
  }
  EXPECT_EQ(versionOf(path), 99);
}

TEST(WorldModelMigration, AFailingStepLeavesTheFileAtItsOldVersion) {
  test::TempDir dir;
  const std::string path = dir.file("clash.db");
  // A version 1 file where someone already added a column named like the
  // one version 2 adds: the step fails, and nothing of the migration stays.
  writeFile(path, std::string(kVersion1Ddl) + "ALTER TABLE objects ADD COLUMN z REAL;");
  EXPECT_THROW(WorldModel wm(path), StorageFailure);
  EXPECT_EQ(versionOf(path), 1);
}

}  // namespace
}  // namespace fv
