// A short load against one real `serve`: 2 Sequencer-like and 2
// HMI-like client processes for 8 s after 3 s of warm-up, run by the load
// benchmark itself (build/fv_bench_load --json: one home for the load; this
// test reads its report and the World Model file it leaves). Asserted:
// every call answered or ended by a typed error, every call accounted,
// serve alive at the end with its memory flat after the warm-up (glibc's
// mmap threshold fixed, so that only a leak moves it), and the
// World Model holding exactly the looks whose storeLook answered. No
// timing is asserted: the speed under load is in docs/results.md.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

/// RSS growth of serve from the end of the warm-up to the end of the load
/// that still counts as flat. serve runs with glibc's mmap threshold fixed
/// at 128 kB (MALLOC_MMAP_THRESHOLD_, inherited through the benchmark):
/// with the default, glibc raises the threshold after the first large
/// free, so the 2.4 MB pixels() replies and 1 MB crops of up to 13 threads
/// come from arenas that keep what they grew to, and RSS creeps from 224 to
/// 257 MiB over a minute's load and levels off (docs/results.md, "Load");
/// with it fixed, every such buffer is unmapped when freed and RSS stayed
/// within 126..136 MiB over 40 s. Then only a leak moves it: one of a
/// look's ~1 MB transients per cycle (150-300 cycles in the 8 s) or of a
/// held pair per acquire (4.7 MB) is far above the bound, which is three
/// times the swing seen without one.
constexpr double kFlatMiB = 32.0;

class Load : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch = new test::ScratchDir("load");
    ::setenv("MALLOC_MMAP_THRESHOLD_", "131072", 1);  // for serve, see kFlatMiB
    ChildProcess bench({FV_LOAD, "--sequencers", "2", "--hmis", "2", "--seconds", "8", "--warmup", "3", "--json",
                        "--dir", (scratch->path() / "run").string()},
                       (scratch->path() / "bench.log").string());
    const std::string line = bench.waitForLine("{", 240s);
    if (!line.empty()) report = new nlohmann::json(nlohmann::json::parse(line));
    bench.waitForExit(30s);
  }
  static void TearDownTestSuite() {
    delete report;
    delete scratch;
  }
  void SetUp() override { ASSERT_NE(report, nullptr) << "fv_bench_load gave no report"; }

  const nlohmann::json& ops() const { return (*report)["ops"]; }

  static test::ScratchDir* scratch;
  static nlohmann::json* report;
};

test::ScratchDir* Load::scratch = nullptr;
nlohmann::json* Load::report = nullptr;

TEST_F(Load, EveryCallIsAnsweredOrATypedErrorAndAccounted) {
  for (const auto& [name, op] : ops().items()) {
    const auto& all = op["all"];
    long errors = 0;
    for (const auto& [kind, n] : all["errors"].items()) errors += n.get<long>();
    EXPECT_EQ(all["untyped"].get<long>(), 0) << name << ": " << all["errors"].dump();
    EXPECT_EQ(all["answered"].get<long>() + errors, all["issued"].get<long>()) << name;
  }
  EXPECT_TRUE((*report)["untyped_examples"].empty()) << (*report)["untyped_examples"].dump();
}

TEST_F(Load, EveryClientsOperationsRan) {
  for (const char* name : {"sequencer/acquire", "sequencer/fromContainer", "sequencer/segment", "sequencer/extract",
                           "sequencer/storeLook", "sequencer/release", "hmi/latest", "hmi/pixels", "hmi/latestInContainer",
                           "hmi/latestOfClass"}) {
    ASSERT_TRUE(ops().contains(name)) << name << " was never called";
    EXPECT_GT(ops()[name]["all"]["answered"].get<long>(), 0) << name << " never answered";
  }
}

// Each Sequencer-like client leases its pair at acquire and releases it
// after its store, and the HMI-like ones show the newest pair without
// taking one: no pair leaves the ring of serve's default 8 while a cycle
// still reads it (issue 23; before leases, 22 % of the cycles of this load
// lost theirs).
TEST_F(Load, NoCycleLosesItsPairWithTheDefaultRing) {
  const auto& cycles = (*report)["cycles"];
  EXPECT_GT(cycles["begun"].get<long>(), 0) << cycles.dump();
  EXPECT_EQ(cycles["lost"].get<long>(), 0) << cycles.dump() << "\n" << ops().dump();
  const auto& hmiAcquires = ops().value("hmi/acquire", nlohmann::json::object());
  // Each of the two may have found the ring empty at the start, no more.
  EXPECT_LE(hmiAcquires.value("/all/answered"_json_pointer, 0L), 2L) << "an HMI takes a pair only while the ring is empty";
}

TEST_F(Load, ServeIsAliveWithItsMemoryFlatAfterTheWarmUp) {
  const auto& serve = (*report)["serve"];
  EXPECT_TRUE(serve["alive"].get<bool>());
  const double afterWarmup = serve["after_warmup"]["rss_mib"].get<double>(), end = serve["end"]["rss_mib"].get<double>();
  EXPECT_GT(afterWarmup, 0.0) << "no sample of serve's memory after the warm-up";
  EXPECT_LT(end - afterWarmup, kFlatMiB) << "VmRSS " << afterWarmup << " MiB after warm-up, " << end
                                        << " at the end; [s, MiB] over the run: " << serve["rss_timeline"].dump();
  RecordProperty("rss_after_warmup_mib", std::to_string(afterWarmup));
  RecordProperty("rss_end_mib", std::to_string(end));
}

TEST_F(Load, TheWorldModelHoldsExactlyTheLooksStored) {
  const long stored = (*report)["looks"]["stored"].get<long>();
  EXPECT_EQ(stored, ops()["sequencer/storeLook"]["all"]["answered"].get<long>());
  WorldModelOptions readOnly;
  readOnly.readOnly = true;
  const WorldModelStats stats = WorldModel((scratch->path() / "run" / "world.db").string(), readOnly).stats();
  EXPECT_EQ(stats.frames, stored);
  EXPECT_EQ(stats.rois, stored);
  EXPECT_EQ(stats.segmentations, stored);
  EXPECT_EQ((*report)["looks"]["in_world_model"].get<long>(), stored);
}

}  // namespace
}  // namespace fv
