// The Sequencer end to end with a real omniNames and a real skill server
// process, and its faults with real dead and hung servers: the scenario's
// events and results land in the SQLite World Model.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <thread>
#include <memory>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "proc_files.hpp"
#include "scenario_expectations.hpp"
#include "test_support.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

class Sequencer : public testing::Test {
 protected:
  void SetUp() override {
    scratch = std::make_unique<test::ScratchDir>(std::string("sequencer-") +
                                                 testing::UnitTest::GetInstance()->current_test_info()->name());
    naming = std::make_unique<NamingService>(scratch->path() / "names");
    server = ChildProcess({FV_CLI, "serve", "--naming", naming->address()},
                                (scratch->path() / "server.log").string());
    ASSERT_FALSE(server.waitForLine("READY", 30s).empty()) << "the skill server did not start";
    db = (scratch->path() / "world.db").string();
  }
  test::CliRun run(const std::string& scenario, const std::string& extra = "") {
    return test::runCli("run " + test::fixture(scenario) + " --naming " + naming->address() + " --db " + db + extra,
                        scratch->path());
  }
  std::vector<EventRecord> eventsOf(RowId run) { return WorldModel(db).eventsOf(run); }
  int count(const std::vector<EventRecord>& events, EventKind kind, const std::string& op) {
    return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const EventRecord& e) {
      return e.kind == kind && e.operation == op;
    }));
  }

  std::unique_ptr<test::ScratchDir> scratch;
  std::unique_ptr<NamingService> naming;
  ChildProcess server;
  std::string db;
};

TEST_F(Sequencer, BothPhasesRunEndToEndAndTheSecondReusesTheFirstsInterval) {
  const test::CliRun r = run("scenario-glass.json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("monitor: succeeded: a blue glass is in the fridge"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the search starts there"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("searched from the stored interval"), std::string::npos) << r.out;

  test::expectGlassScenarioStored(db);
  const std::vector<EventRecord> events = eventsOf(WorldModel(db).runs().at(0).id);
  EXPECT_EQ(count(events, EventKind::Succeeded, "acquire"), 2);
  EXPECT_EQ(count(events, EventKind::Succeeded, "recall"), 1);
  EXPECT_EQ(count(events, EventKind::Failed, "answer"), 0);
}

TEST_F(Sequencer, AHungServerTimesOutAndThePhaseFailsCleanly) {
  server.pause();  // SIGSTOP: the process is there but never answers
  const test::CliRun r = run("scenario-glass-short-timeouts.json");
  server.resume();
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  WorldModel world(db);
  const RunRecord runRecord = world.runs().at(0);
  EXPECT_EQ(runRecord.outcome, Outcome::Failed);
  const std::vector<EventRecord> events = eventsOf(runRecord.id);
  EXPECT_EQ(count(events, EventKind::Timeout, "acquire"), 3);  // the first try and two retries
  EXPECT_EQ(count(events, EventKind::Retry, "acquire"), 2);
  EXPECT_EQ(world.stats().segmentations, 0);
}

TEST_F(Sequencer, ADeadServerIsRetriedThenReported) {
  server.stop(SIGKILL);
  // --heal-within 0: only the operation's attempts, no time to wait for a restart.
  const test::CliRun r = run("scenario-glass.json", " --phase monitor --heal-within 0");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("unreachable after"), std::string::npos) << r.out;
  WorldModel world(db);
  EXPECT_EQ(world.runs().at(0).outcome, Outcome::Failed);
}

TEST_F(Sequencer, AServerRestartedOnAnotherPortIsFoundByItsName) {
  // Kill the server, start a new one on another port: the name now points
  // at the new process and the Sequencer re-resolves it.
  server.stop(SIGKILL);
  server = ChildProcess({FV_CLI, "serve", "--naming", naming->address()}, (scratch->path() / "server2.log").string());
  ASSERT_FALSE(server.waitForLine("READY", 30s).empty());
  const test::CliRun r = run("scenario-glass.json", " --phase monitor");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

TEST_F(Sequencer, AServerKilledDuringACallIsReResolvedAndTheCallRetried) {
  // The acquire request reaches a frozen server and waits for its answer;
  // a new server takes over the names; then the frozen one is killed with
  // the request on its connection: COMM_FAILURE (completion MAYBE), which
  // the Sequencer answers by re-resolving and retrying (acquire is
  // idempotent).
  server.pause();
  ChildProcess sequencer({FV_CLI, "run", test::fixture("scenario-glass.json"), "--phase", "monitor", "--naming",
                          naming->address(), "--db", db},
                         (scratch->path() / "run.log").string());
  ASSERT_FALSE(sequencer.waitForLine("  acquire", 30s).empty()) << "the acquire operation did not start";
  // The moment: its request has reached the frozen server (bytes wait
  // unread on its socket), within the call's own timeout.
  bool arrived = false;
  for (auto until = std::chrono::steady_clock::now() + 20s; !arrived && std::chrono::steady_clock::now() < until;
       std::this_thread::sleep_for(5ms))
    arrived = test::bytesWaitingForProcess(server.pid()) > 0;
  ASSERT_TRUE(arrived) << "the acquire request never reached the frozen server";
  ChildProcess successor({FV_CLI, "serve", "--naming", naming->address()}, (scratch->path() / "server2.log").string());
  ASSERT_FALSE(successor.waitForLine("READY", 30s).empty());
  ASSERT_TRUE(sequencer.running()) << "the Sequencer did not wait for the frozen server";
  server.stop(SIGKILL);
  std::string out;
  for (std::string line; !(line = sequencer.readLine(60s)).empty();) out += line + "\n";
  EXPECT_EQ(sequencer.waitForExit(30s), 0) << out;
  EXPECT_NE(out.find("COMM_FAILURE; re-resolving AcquireStereo and retrying"), std::string::npos) << out;
  EXPECT_NE(out.find("monitor: succeeded: a blue glass is in the fridge"), std::string::npos) << out;

  WorldModel world(db);
  const RunRecord runRecord = world.runs().at(0);
  EXPECT_EQ(runRecord.outcome, Outcome::Succeeded);
  const std::vector<EventRecord> events = eventsOf(runRecord.id);
  EXPECT_EQ(count(events, EventKind::Retry, "acquire"), 1);
  EXPECT_EQ(count(events, EventKind::Succeeded, "acquire"), 1);
  EXPECT_EQ(world.stats().segmentations, 1);
  server = std::move(successor);
}

TEST_F(Sequencer, InvalidArgumentStopsTheScenarioWithTheReason) {
  const test::CliRun r = run("scenario-bad-width.json");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("interval width must be in [1,60], got 0"), std::string::npos) << r.err;
  WorldModel world(db);
  EXPECT_EQ(world.runs().at(0).outcome, Outcome::Aborted);
  EXPECT_EQ(world.phasesOf(world.runs().at(0).id).at(0).outcome, Outcome::Aborted);
}

TEST_F(Sequencer, ABadScenarioFileIsRefusedBeforeAnythingRuns) {
  const std::string file = (scratch->path() / "broken.json").string();
  std::ofstream(file) << R"({"scenario":"x","phases":[{"name":"p","start":"a","operations":[{"id":"a","do":"fly","next":{"success":"succeed"}}]}]})";
  const test::CliRun r = test::runCli("run " + file + " --naming " + naming->address() + " --db " + db, scratch->path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown action 'fly'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fv
