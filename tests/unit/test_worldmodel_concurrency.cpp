// Two connections on one file, as the Sequencer and the WorldModel servant
// in another process have: WAL lets one read while the other writes, the
// busy timeout lets writers take turns, and a reader never sees half an
// operation.
#include <atomic>
#include <chrono>
#include <thread>

#include "test_worldmodel_support.hpp"
#include "worldmodel/sqlite.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv {
namespace {

using test::lookInto;
using test::sampleObject;

constexpr int kObjectsPerLook = 3;

std::vector<ObjectRecord> threeBottles() {
  return std::vector<ObjectRecord>(kObjectsPerLook, sampleObject("green", "bottle"));
}

TEST(WorldModelConcurrency, OneWritesWhileTheOtherReads) {
  test::TempDir dir;
  const std::string path = dir.file("shared.db");
  WorldModel sequencer(path);
  WorldModel servant(path);
  constexpr int kLooks = 150;
  std::atomic<bool> done{false};
  std::atomic<int> reads{0};

  std::thread writer([&] {
    for (int i = 0; i < kLooks; ++i) lookInto(sequencer, "fridge", threeBottles());
    done = true;
  });
  // Every snapshot holds whole segmentations only.
  while (!done) {
    const auto inFridge = servant.latestObjectsIn("fridge");
    EXPECT_TRUE(inFridge.empty() || inFridge.size() == kObjectsPerLook) << inFridge.size();
    const WorldModelStats stats = servant.stats();
    EXPECT_EQ(stats.objects, kObjectsPerLook * stats.segmentations);
    ++reads;
  }
  writer.join();
  EXPECT_GT(reads.load(), 0);
  const WorldModelStats stats = servant.stats();
  EXPECT_EQ(stats.segmentations, kLooks);
  EXPECT_EQ(stats.objects, kObjectsPerLook * kLooks);
}

TEST(WorldModelConcurrency, TwoWritersTakeTurns) {
  test::TempDir dir;
  const std::string path = dir.file("shared.db");
  WorldModel a(path), b(path);
  constexpr int kRuns = 100;
  std::thread other([&] {
    for (int i = 0; i < kRuns; ++i) b.beginRun("library");
  });
  for (int i = 0; i < kRuns; ++i) a.beginRun("serve-drink");
  other.join();
  EXPECT_EQ(a.runs().size(), 2u * kRuns);
}

TEST(WorldModelConcurrency, AWriterWaitsForALockWithinTheBusyTimeout) {
  test::TempDir dir;
  const std::string path = dir.file("shared.db");
  WorldModel wm(path);
  sql::Connection other(path, sql::Connection::Access::ReadWrite);
  other.exec("BEGIN IMMEDIATE", "locking");
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    other.exec("COMMIT", "unlocking");
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(wm.beginRun("serve-drink"));
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(250));
  release.join();
}

TEST(WorldModelConcurrency, ALockHeldPastTheBusyTimeoutIsAClearFailure) {
  test::TempDir dir;
  const std::string path = dir.file("shared.db");
  WorldModelOptions impatient;
  impatient.busyTimeoutMs = 50;
  WorldModel wm(path, impatient);
  sql::Connection other(path, sql::Connection::Access::ReadWrite);
  other.exec("BEGIN IMMEDIATE", "locking");
  try {
    wm.beginRun("serve-drink");
    FAIL() << "wrote through another connection's lock";
  } catch (const StorageFailure& e) {
    EXPECT_TRUE(test::contains(e.what(), "held the lock past the busy timeout"));
  }
  other.exec("ROLLBACK", "unlocking");
  EXPECT_NO_THROW(wm.beginRun("serve-drink"));
}

}  // namespace
}  // namespace fv
