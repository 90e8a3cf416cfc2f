// Faults, each with real processes: a skill server SIGKILLed in
// the middle of a scenario and started again; a remote World Model whose
// reply is lost after it committed; omniNames killed and restarted on its
// data folder (and restarted empty); the Sequencer SIGKILLed after each
// event of its run in turn, many times over; a World Model file on a disk
// that is full or read-only. Each test asserts what the World Model holds
// afterwards, row by row. The heal times are printed ("[ measured ]"),
// never asserted: docs/results.md reports them.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mount.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "scenario_expectations.hpp"
#include "proc_files.hpp"
#include "served_skills.hpp"
#include "smarties_look.hpp"
#include "test_support.hpp"
#include "world_model_checks.hpp"
#include "worldmodel/storage_failure.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;
using Clock = std::chrono::system_clock;  // the World Model's event times are the system clock's

double secondsSinceEpoch(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

void reportMeasured(const std::string& what, double seconds) {
  char text[160];
  std::snprintf(text, sizeof text, "[ measured ] %s: %.2f s", what.c_str(), seconds);
  std::cout << text << std::endl;
  testing::Test::RecordProperty(what, std::to_string(seconds));
}

/// A process's stdout as it comes, kept for the assertions' messages.
class Transcript {
 public:
  explicit Transcript(ChildProcess& process) : process_(process) {}
  /// Reads up to and including the first line starting with `prefix`;
  /// false when the output ended (or `within` passed) first.
  bool until(const std::string& prefix, std::chrono::milliseconds within = 60s) {
    for (std::string line; !(line = process_.readLine(within)).empty();) {
      text_ += line + "\n";
      if (line.rfind(prefix, 0) == 0) return true;
    }
    return false;
  }
  /// Reads to the end; the exit code (-1 for a signal, none after `within`).
  std::optional<int> finish(std::chrono::milliseconds within = 120s) {
    for (std::string line; !(line = process_.readLine(within)).empty();) text_ += line + "\n";
    return process_.waitForExit(30s);
  }
  const std::string& text() const { return text_; }
  bool has(const std::string& part) const { return text_.find(part) != std::string::npos; }

 private:
  ChildProcess& process_;
  std::string text_;
};

/// The first event of `kind` logged at or after `after` (seconds since the
/// epoch); 0 when there is none.
double firstEventAfter(const std::string& db, EventKind kind, double after) {
  WorldModel world(db);
  for (const RunRecord& run : world.runs())
    for (const EventRecord& e : world.eventsOf(run.id))
      if (e.kind == kind && e.time >= after) return e.time;
  return 0.0;
}

/// The checks every World Model must pass after any fault.
void expectSoundFile(const std::string& db, const std::string& when) {
  EXPECT_EQ(test::integrityOf(db), "ok") << when;
  EXPECT_EQ(test::halfLookRows(db), 0) << when;
  EXPECT_EQ(test::phasesWithSeveralLooks(db), 0) << when;
  EXPECT_EQ(test::incompleteSucceededRuns(db, 2), 0) << when;
}

/// The glass scenario's results, each once, after a fault healed.
void expectEachLookOnce(const std::string& db) {
  test::expectGlassScenarioStored(db);  // one run, both phases succeeded, 2 segmentations, 2 glasses
  const WorldModelStats s = WorldModel(db).stats();
  EXPECT_EQ(s.looks, 2);
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.rois, 2);
  expectSoundFile(db, "after the fault healed");
}

class Faults : public testing::Test {
 protected:
  /// One `serve` (every skill) on a private omniNames; `args` follow `serve --naming NS`.
  void serve(const std::string& name, const std::vector<std::string>& args = {}) {
    skills = std::make_unique<test::ServedSkills>(name, args);
    ASSERT_TRUE(skills->ready()) << "serve did not start";
    db = (skills->scratch() / "world.db").string();
  }
  /// `friend-vision run` of the glass scenario (monitor, then grasp) on `db`.
  ChildProcess sequencer(const std::string& log, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{FV_CLI, "run", test::fixture("scenario-glass.json"), "--naming",
                                  skills->address(), "--db", db};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return ChildProcess(argv, (skills->scratch() / log).string());
  }

  std::unique_ptr<test::ServedSkills> skills;
  std::string db;
};

// --- 1. a skill server SIGKILLed in the middle of a scenario -------------

TEST_F(Faults, ASkillServerKilledMidScenarioAndStartedAgainLeavesEachLookOnce) {
  serve("faults-kill-serve");
  ChildProcess run = sequencer("run.log");
  Transcript out(run);
  // The pair is taken: segment and features, on the pair held in this
  // server's ring, come next (tens of ms). The server dies with the pair.
  ASSERT_TRUE(out.until("  acquire         succeeded")) << out.text();
  skills->server().stop(SIGKILL);
  const auto killed = Clock::now();
  skills->restartServer({});
  ASSERT_TRUE(skills->ready()) << "serve did not start again";
  const auto ready = Clock::now();
  ASSERT_EQ(out.finish(), 0) << out.text();

  // Segment's call, or features' if segment was done before the kill.
  EXPECT_TRUE(out.has("re-resolving ClosedLoopSegment and retrying") ||
              out.has("re-resolving ExtractFeatures and retrying"))
      << out.text();
  EXPECT_TRUE(out.has("the pair is gone with the server that held it: the look starts again at 'acquire'"))
      << out.text();
  expectEachLookOnce(db);
  reportMeasured("skill server kill -> READY again", std::chrono::duration<double>(ready - killed).count());
  reportMeasured("skill server READY -> first operation succeeded",
                 firstEventAfter(db, EventKind::Succeeded, secondsSinceEpoch(ready)) - secondsSinceEpoch(ready));
}

TEST_F(Faults, ASegmentServerKilledDuringItsCallAndTheCameraServerWithThePairAreBothStartedAgain) {
  // Two servers, as on two hosts: the camera's, which holds the pairs, and
  // the one that segments. The second is frozen, so the segment request
  // waits on its connection; both are then SIGKILLed and started again.
  serve("faults-kill-two", {"--skills", "AcquireStereo"});
  const std::vector<std::string> segmenter{FV_CLI, "serve", "--naming", skills->address(), "--skills",
                                           "DefineROI,ClosedLoopSegment,ExtractFeatures,Reconstruct"};
  ChildProcess other(segmenter, (skills->scratch() / "segmenter-1.log").string());
  ASSERT_FALSE(other.waitForLine("READY", 60s).empty());
  other.pause();
  ChildProcess run = sequencer("run.log");
  Transcript out(run);
  ASSERT_TRUE(out.until("  segment         started")) << out.text();
  // The moment: the segment request has reached the frozen server (bytes
  // wait unread on its socket), bounded by the call's own timeout.
  bool arrived = false;
  for (auto until = Clock::now() + 20s; !arrived && Clock::now() < until; std::this_thread::sleep_for(5ms))
    arrived = test::bytesWaitingForProcess(other.pid()) > 0;
  ASSERT_TRUE(arrived) << "the segment request never reached the frozen server\n" << out.text();
  other.stop(SIGKILL);
  skills->server().stop(SIGKILL);
  const auto killed = Clock::now();
  other = ChildProcess(segmenter, (skills->scratch() / "segmenter-2.log").string());
  ASSERT_FALSE(other.waitForLine("READY", 60s).empty());
  skills->restartServer({"--skills", "AcquireStereo"});
  ASSERT_TRUE(skills->ready());
  const auto ready = Clock::now();
  ASSERT_EQ(out.finish(), 0) << out.text();

  EXPECT_TRUE(out.has("COMM_FAILURE; re-resolving ClosedLoopSegment and retrying (attempt 2")) << out.text();
  EXPECT_TRUE(out.has("frame gone: ROI crop: the AcquireStereo holding frame")) << out.text();
  EXPECT_TRUE(out.has("the pair is gone with the server that held it: the look starts again at 'acquire' (1 of 3)"))
      << out.text();
  expectEachLookOnce(db);
  reportMeasured("two servers kill -> both READY again", std::chrono::duration<double>(ready - killed).count());
  reportMeasured("two servers READY -> first operation succeeded",
                 firstEventAfter(db, EventKind::Succeeded, secondsSinceEpoch(ready)) - secondsSinceEpoch(ready));
}

// --- 1b. the remote World Model: a reply lost after the commit -----------

/// A keyed look stored through the naming service with the Sequencer's
/// own recovery: re-resolve and retry on a dead or restarting server.
StoredLook storeLook(SkillDirectory& directory, const V::Look& look, int timeoutMs) {
  return fv::storeLook(directory, look, CallBudget{timeoutMs, 3, {}});
}

/// The World Model served alone, on {scratch}/served.db.
const std::vector<std::string> kWorldModelServer{"--skills", "WorldModel", "--db", "{scratch}/served.db"};

TEST_F(Faults, ALookWhoseReplyWasLostIsStoredOnceWhenItsWriterStoresItAgain) {
  skills = std::make_unique<test::ServedSkills>("faults-lost-reply", kWorldModelServer);
  ASSERT_EQ(skills->readyLine(), "READY FRIEND/WorldModel");
  const std::string wm = (skills->scratch() / "served.db").string();
  SkillDirectory directory(skills->orb(), "FRIEND");
  directory.healWithin(30s);

  V::Look look = test::smartiesLook();
  look.key = "test-host 4242 look 1";
  // Another process holds the file's write lock: the store waits for it in
  // the servant past the caller's 1 s timeout, so the caller never hears
  // that it then committed.
  {
    sql::Connection holder(wm, sql::Connection::Access::ReadWrite);
    holder.exec("BEGIN IMMEDIATE", "holding the write lock");
    EXPECT_THROW(storeLook(directory, look, 1000), OperationTimeout);
    holder.exec("COMMIT", "letting the store go");
  }
  for (int k = 0; k < 500 && test::countOf(wm, "SELECT count(*) FROM looks") == 0; ++k) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(test::countOf(wm, "SELECT count(*) FROM looks"), 1) << "the store did not commit after the lock went";
  // The server dies, and starts again: the writer stores the look again.
  skills->server().stop(SIGKILL);
  // The store again from a thread of its own: servers are started from
  // the test's main thread, since a child dies with the thread that forked
  // it (PR_SET_PDEATHSIG).
  StoredLook again;
  std::string failure;
  std::thread writer([&] {
    try {
      again = storeLook(directory, look, 5000);  // TRANSIENT until the new server is bound, retried
    } catch (const std::exception& e) {
      failure = e.what();
    }
  });
  skills->restartServer(kWorldModelServer);
  writer.join();
  ASSERT_EQ(failure, "");

  const std::vector<ObjectRecord> objects = WorldModel(wm).objectsOf(again.segmentation.segmentation);
  ASSERT_EQ(objects.size(), 5u);
  EXPECT_EQ(again.segmentation.objects, (std::vector<RowId>{objects[0].id, objects[1].id, objects[2].id, objects[3].id, objects[4].id}));
  const WorldModelStats s = WorldModel(wm).stats();
  EXPECT_EQ(s.looks, 1);
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.segmentations, 1);
  EXPECT_EQ(s.objects, 5);
  EXPECT_EQ(test::countOf(wm, "SELECT count(*) FROM looks WHERE key = 'test-host 4242 look 1'"), 1);
  EXPECT_EQ(test::integrityOf(wm), "ok");
}

TEST_F(Faults, LooksStoredWhileTheWorldModelServerIsKilledAndStartedAgainAreEachStoredOnce) {
  skills = std::make_unique<test::ServedSkills>("faults-wm-kills", kWorldModelServer);
  ASSERT_TRUE(skills->ready());
  const std::string wm = (skills->scratch() / "served.db").string();
  SkillDirectory directory(skills->orb(), "FRIEND");
  directory.healWithin(30s);

  // A writer stores looks one after another, each under a key of its own,
  // while the server is SIGKILLed and started again.
  constexpr int kLooks = 200, kKills = 5;
  std::atomic<int> stored{0};
  std::thread writer([&] {
    V::Look look = test::smartiesLook();
    for (int k = 1; k <= kLooks; ++k) {
      look.key = ("writer look " + std::to_string(k)).c_str();
      storeLook(directory, look, 5000);
      stored = k;
    }
  });
  // The moments come from the writer's progress: kill k right after look
  // k * share + share / 2 of its share of the writing has been answered,
  // while the next one's store is on its way (the writer goes on at once).
  constexpr int kShare = kLooks / (kKills + 1);
  int kills = 0;
  double slowestRestart = 0;
  for (; kills < kKills; ++kills) {
    const int at = kills * kShare + kShare / 2;
    while (stored < at) std::this_thread::sleep_for(1ms);
    skills->server().stop(SIGKILL);
    const auto killed = Clock::now();
    skills->restartServer(kWorldModelServer);
    slowestRestart = std::max(slowestRestart, std::chrono::duration<double>(Clock::now() - killed).count());
    if (!skills->ready()) break;
  }
  writer.join();
  ASSERT_TRUE(skills->ready()) << "the World Model server did not start again";
  reportMeasured("World Model server kill -> READY again, slowest of " + std::to_string(kills), slowestRestart);

  const WorldModelStats s = WorldModel(wm).stats();
  EXPECT_EQ(s.looks, kLooks);
  EXPECT_EQ(s.frames, kLooks);
  EXPECT_EQ(s.objects, 5 * kLooks);
  EXPECT_EQ(test::countOf(wm, "SELECT count(DISTINCT key) FROM looks"), kLooks);
  EXPECT_EQ(test::halfLookRows(wm), 0);
  EXPECT_EQ(test::integrityOf(wm), "ok");
}

// --- 2. omniNames killed and restarted ------------------------------------

TEST_F(Faults, ASequencerStartedWhileOmniNamesIsDownRunsOnceItIsBackOnItsData) {
  // Names re-bound only once an hour: what the Sequencer finds after the
  // restart is what omniNames kept in its data folder.
  serve("faults-names-log", {"--rebind-every", "3600"});
  skills->naming().stop(SIGKILL);
  ChildProcess run = sequencer("run.log");
  Transcript out(run);
  ASSERT_TRUE(out.until("  acquire         retry")) << out.text();  // the moment: it has met the fault
  skills->naming().restart();
  const auto back = Clock::now();
  ASSERT_EQ(out.finish(), 0) << out.text();

  EXPECT_TRUE(out.has("the naming service does not answer")) << out.text();
  test::expectGlassScenarioStored(db);
  EXPECT_EQ(WorldModel(db).stats().looks, 2);
  expectSoundFile(db, "after omniNames' restart");
  reportMeasured("omniNames restarted on its data -> first operation succeeded",
                 firstEventAfter(db, EventKind::Succeeded, secondsSinceEpoch(back)) - secondsSinceEpoch(back));
}

TEST_F(Faults, OmniNamesRestartedEmptyIsFilledAgainByTheServersAndTheScenarioRuns) {
  serve("faults-names-empty");  // re-binds every 2 s
  skills->naming().stop(SIGKILL);
  skills->naming().restartEmpty(skills->scratch() / "names-lost");
  const auto back = Clock::now();
  ChildProcess run = sequencer("run.log");
  Transcript out(run);
  ASSERT_EQ(out.finish(), 0) << out.text();
  test::expectGlassScenarioStored(db);
  EXPECT_EQ(WorldModel(db).stats().looks, 2);
  reportMeasured("omniNames restarted empty -> first operation succeeded",
                 firstEventAfter(db, EventKind::Succeeded, secondsSinceEpoch(back)) - secondsSinceEpoch(back));
}

// --- 3. the Sequencer SIGKILLed after each event of its run in turn ------

TEST_F(Faults, ASequencerKilledAfterEachEventOfItsRunLeavesOnlyWholeLooksAndRuns) {
  serve("faults-kill-sequencer");
  // The moments come from the run's own progress, never from a clock: a
  // clean run prints a line at each event (its phases, every operation's
  // end), and each killed run is killed right after one of those lines,
  // before the last, so that every kill lands while the Sequencer runs and
  // the kills step through every stage of a run, its stores included.
  int cleanLines = 0;
  {
    ChildProcess clean = sequencer("clean.log");
    while (!clean.readLine(60s).empty()) ++cleanLines;
    ASSERT_EQ(clean.waitForExit(120s), 0);
  }
  ASSERT_GE(cleanLines, 3) << "a clean run prints its phases and operations";
  const RowId cleanRun = WorldModel(db).runs().at(0).id;

  constexpr int kKills = 25;
  int killed = 0;
  for (int k = 0; k < kKills; ++k) {
    const int afterLine = 1 + k * (cleanLines - 1) / kKills;  // spread over lines 1 to the one before last
    ChildProcess run = sequencer("killed.log");
    for (int line = 1; line <= afterLine; ++line)
      ASSERT_FALSE(run.readLine(60s).empty()) << "run " << k + 1 << " printed no line " << line;
    killed += run.running();
    run.stop(SIGKILL);
    expectSoundFile(db, "after kill " + std::to_string(k + 1) + " (after line " + std::to_string(afterLine) + ")");
  }
  ChildProcess last = sequencer("last.log");
  ASSERT_EQ(last.waitForExit(120s), 0);

  WorldModel world(db);
  const std::vector<RunRecord> runs = world.runs();
  int succeeded = 0;
  for (const RunRecord& r : runs) succeeded += r.outcome == Outcome::Succeeded;
  EXPECT_EQ(runs.size(), static_cast<std::size_t>(kKills + 2));  // the clean one, the killed ones, the last
  const WorldModelStats s = world.stats();
  // Every succeeded run holds its two looks and nothing of a look is half
  // there; a killed run holds only the looks it finished.
  EXPECT_EQ(s.frames, s.looks);
  EXPECT_EQ(s.rois, s.looks);
  EXPECT_EQ(s.segmentations, s.looks);
  EXPECT_GE(s.looks, 2 * succeeded);
  EXPECT_LE(s.looks, 2 * static_cast<std::int64_t>(runs.size()));
  EXPECT_EQ(test::countOf(db, "SELECT count(*) FROM runs WHERE outcome = 'succeeded'"), succeeded);
  EXPECT_EQ(test::looksUnlikeThoseOf(db, cleanRun), 0) << "a look with objects missing";
  expectSoundFile(db, "at the end");
  std::cout << "[ measured ] " << kKills << " Sequencers killed, spread over lines 1 to " << cleanLines - 1 << " of "
            << cleanLines << "; " << runs.size() << " runs, " << succeeded << " succeeded, " << s.looks << " looks"
            << std::endl;
  EXPECT_EQ(killed, kKills) << "a Sequencer that has a line still to print is running";
}

// --- 4. a World Model on a disk that is full or read-only ------------------

/// A tmpfs of its own (needs root): a real disk that fills up and can be
/// remounted read-only. Unmounted by the destructor.
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& name)
      : folder_(std::make_unique<test::ScratchDir>(name)), at_(folder_->path() / "disk") {
    std::filesystem::create_directories(at_);
    if (::geteuid() != 0) {
      error_ = "needs root to mount a tmpfs";
    } else if (::mount("tmpfs", at_.c_str(), "tmpfs", 0, "size=8m") != 0) {
      error_ = std::string("cannot mount a tmpfs: ") + std::strerror(errno);
    }
  }
  ~SmallDisk() {
    if (error_.empty()) ::umount2(at_.c_str(), MNT_DETACH);
  }
  const std::string& error() const { return error_; }
  std::string file(const std::string& name) const { return (at_ / name).string(); }

  /// Fills the disk with a file of its own but for `room` bytes.
  void fill(std::size_t room) {
    writeUntilFull(file("reserve"), room);
    writeUntilFull(file("filler"), SIZE_MAX);
    std::filesystem::remove(file("reserve"));
  }
  void makeRoom() { std::filesystem::remove(file("filler")); }
  /// Remounts it read-only (true) or writable (false); false when refused.
  bool readOnly(bool ro) {
    return ::mount(nullptr, at_.c_str(), nullptr, MS_REMOUNT | (ro ? MS_RDONLY : 0), "size=8m") == 0;
  }

 private:
  static void writeUntilFull(const std::string& path, std::size_t most) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    static const char block[4096] = {};
    std::size_t written = 0;
    while (written < most) {
      const ssize_t n = ::write(fd, block, std::min(sizeof block, most - written));
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  std::unique_ptr<test::ScratchDir> folder_;
  std::filesystem::path at_;
  std::string error_;
};

TEST_F(Faults, ARunOnAFullDiskStopsNamingTheFileAndLosesNothingItCommitted) {
  SmallDisk disk("faults-full-run");
  if (!disk.error().empty()) GTEST_SKIP() << disk.error();
  serve("faults-full-run-serve");
  db = disk.file("world.db");
  const auto run = [&] { return skills->cli("run " + test::fixture("scenario-glass.json") + " --naming " + skills->address() + " --db " + db); };
  ASSERT_EQ(run().code, 0);
  disk.fill(128 * 1024);  // room for a part of a run, not for all of it
  const test::CliRun full = run();
  disk.makeRoom();

  EXPECT_EQ(full.code, 1) << full.out << full.err;
  EXPECT_NE(full.err.find("world model '" + db + "'"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("database or disk is full; the disk or the file's size limit is full"), std::string::npos)
      << full.err;
  expectSoundFile(db, "after the disk was full");
  {
    WorldModel world(db);
    ASSERT_EQ(world.runs().size(), 2u);
    EXPECT_EQ(world.runs().at(0).outcome, Outcome::Succeeded);  // the run before, whole
    EXPECT_FALSE(world.runs().at(1).outcome.has_value());       // stopped, as a killed run is
    EXPECT_EQ(test::countOf(db, "SELECT count(*) FROM looks l JOIN phases p ON p.id = l.phase WHERE p.run = 1"), 2);
  }
  ASSERT_EQ(run().code, 0) << "no run once there is room again";
  expectSoundFile(db, "after the run once there was room");
  const WorldModelStats s = WorldModel(db).stats();
  std::cout << "[ measured ] the run on the full disk stored " << s.looks - 4 << " looks and " << s.events
            << " events in all before it stopped with: " << full.err;
  EXPECT_EQ(s.runs, 3);
}

TEST_F(Faults, AWorldModelServerOnAFullDiskAnswersStoreFailedAndStoresAgainOnceThereIsRoom) {
  SmallDisk disk("faults-full-serve");
  if (!disk.error().empty()) GTEST_SKIP() << disk.error();
  const std::string wm = disk.file("served.db");
  test::ServedSkills served("faults-full-serve-wm", {"--skills", "WorldModel", "--db", wm});
  ASSERT_TRUE(served.ready());
  V::WorldModel_var world = served.resolve<V::WorldModel>("WorldModel");
  // Room for a few looks: each writes ~25 pages to the WAL (its rows and
  // every index they are in, the retention's among them).
  disk.fill(256 * 1024);
  const V::Look look = test::smartiesLook();
  int stored = 0;
  std::string reason;
  while (reason.empty() && stored < 2000) {
    try {
      V::StoredLook_var ids = world->storeLook(look);
      ++stored;
    } catch (const V::StoreFailed& e) {
      reason = e.info.reason.in();
    }
  }
  ASSERT_FALSE(reason.empty()) << stored << " looks fitted in the room left";
  EXPECT_NE(reason.find("storing a look failed, nothing of it was stored: world model '" + wm + "'"),
            std::string::npos)
      << reason;
  EXPECT_NE(reason.find("database or disk is full"), std::string::npos) << reason;
  V::StoredObjects_var found = world->latestInContainer("tray", "", 10);
  ASSERT_GT(stored, 0) << "not one look fitted in the room left";
  EXPECT_EQ(found->length(), 5u);  // still serving what it holds
  disk.makeRoom();
  V::StoredLook_var after = world->storeLook(look);  // the same server, no restart
  const WorldModelStats s = WorldModel(wm).stats();
  EXPECT_EQ(s.looks, stored + 1);
  EXPECT_EQ(s.frames, stored + 1);
  EXPECT_EQ(s.objects, 5 * (stored + 1));
  EXPECT_EQ(test::integrityOf(wm), "ok");
}

TEST_F(Faults, AReadOnlyDiskIsNamedByRunAndServeAndNothingStoredIsLost) {
  SmallDisk disk("faults-read-only");
  if (!disk.error().empty()) GTEST_SKIP() << disk.error();
  serve("faults-read-only-serve");
  db = disk.file("world.db");
  const auto run = [&] { return skills->cli("run " + test::fixture("scenario-glass.json") + " --naming " + skills->address() + " --db " + db); };
  ASSERT_EQ(run().code, 0);
  ASSERT_TRUE(disk.readOnly(true)) << std::strerror(errno);
  const test::CliRun refused = run();
  ChildProcess server({FV_CLI, "serve", "--skills", "WorldModel", "--db", db, "--naming", skills->address()},
                      disk.file("../serve.log"));
  const std::optional<int> serveCode = server.waitForExit(30s);
  std::ifstream serveLog(disk.file("../serve.log"));
  const std::string serveErr(std::istreambuf_iterator<char>(serveLog), {});
  ASSERT_TRUE(disk.readOnly(false));

  EXPECT_EQ(refused.code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("world model '" + db + "'"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("unable to open database file; the file system holding it is mounted read-only"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(serveCode, std::optional<int>(1)) << serveErr;
  EXPECT_NE(serveErr.find("world model '" + db + "'"), std::string::npos) << serveErr;
  EXPECT_NE(serveErr.find("the file system holding it is mounted read-only"), std::string::npos) << serveErr;
  std::cout << "[ measured ] run on a read-only disk: " << refused.err << "[ measured ] serve on it: " << serveErr;
  expectSoundFile(db, "after the read-only disk");
  const WorldModelStats s = WorldModel(db).stats();
  EXPECT_EQ(s.runs, 1);
  EXPECT_EQ(s.looks, 2);
}

}  // namespace
}  // namespace fv
