// The Sequencer's logic with scripted skills and no process: the events an
// operation ends with and where they lead (retries, a fallback transition,
// the timeout event), a lost pair taken again, connection faults healed
// within the heal bound and given up after it, and each look stored once,
// whole. The skills answer through the seam of client/cycle/cycle_skills.hpp
// (tests/support/scripted_skills.hpp); the World Model is a real file.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "cli_runner.hpp"
#include "client/sequencer/sequencer.hpp"
#include "scripted_skills.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;
using test::ScriptedSkills;

/// A monitor phase and a grasp phase, as the shipped scenarios have them,
/// on the made-up pair's green square (a "box" of any size).
constexpr const char* kScenario = R"({
  "scenario": "logic",
  "classes": [{"name": "box", "colour": "green", "height_cm": [1, 1000]}],
  "phases": [
    {"name": "monitor", "question": "is there a box in the fridge?", "start": "acquire",
     "operations": [
       {"id": "acquire", "do": "acquire", "timeout_ms": 100, "retries": 1,
        "next": {"success": "find-fridge", "failure": "fail", "timeout": "fail"}},
       {"id": "find-fridge", "do": "roi.container", "container": "fridge", "timeout_ms": 100, "retries": 1,
        "next": {"success": "segment", "failure": "whole-view", "timeout": "whole-view"}},
       {"id": "whole-view", "do": "roi.full", "container": "fridge",
        "next": {"success": "segment", "failure": "fail"}},
       {"id": "segment", "do": "segment", "timeout_ms": 100, "retries": 2,
        "next": {"success": "features", "failure": "fail", "timeout": "fail"}},
       {"id": "features", "do": "features", "timeout_ms": 100, "retries": 1,
        "next": {"success": "classify", "failure": "fail", "timeout": "fail"}},
       {"id": "classify", "do": "classify", "next": {"success": "store", "failure": "fail"}},
       {"id": "store", "do": "store", "container": "fridge", "next": {"success": "answer", "failure": "fail"}},
       {"id": "answer", "do": "expect", "class": "box", "where": "in the fridge",
        "next": {"success": "succeed", "failure": "fail"}}]},
    {"name": "grasp", "question": "where is the box?", "start": "recall",
     "operations": [
       {"id": "recall", "do": "recall", "class": "box", "next": {"success": "acquire", "failure": "fail"}},
       {"id": "acquire", "do": "acquire", "next": {"success": "find-fridge", "failure": "fail"}},
       {"id": "find-fridge", "do": "roi.container", "container": "fridge",
        "next": {"success": "segment", "failure": "fail"}},
       {"id": "segment", "do": "segment", "seed": "recalled", "next": {"success": "features", "failure": "fail"}},
       {"id": "features", "do": "features", "next": {"success": "succeed", "failure": "fail"}}]}
  ]
})";

const std::string kTransient = "TRANSIENT (TRANSIENT_ConnectFailedNoProfiles)";

class SequencerLogic : public testing::Test {
 protected:
  SequencerLogic()
      : scratch(std::string("sequencer-logic-") + testing::UnitTest::GetInstance()->current_test_info()->name()),
        world((scratch.path() / "world.db").string()) {
    const std::string file = (scratch.path() / "logic.json").string();
    std::ofstream(file) << kScenario;
    scenario = loadScenario(file);
  }

  RunReport run(const std::string& phase = "monitor") {
    Sequencer sequencer(scenario, skills, world, printed);
    report = sequencer.run(phase);
    return report;
  }

  /// What `operation` logged, in order: "Kind: detail", without the
  /// milliseconds a success reports.
  std::vector<std::string> eventsOf(const std::string& operation) {
    static const std::regex ms(R"( \(\d+ ms\)$)");
    std::vector<std::string> out;
    for (const EventRecord& e : world.eventsOf(report.run))
      if (e.operation == operation) out.push_back(std::string(toString(e.kind)) + ": " + std::regex_replace(e.detail, ms, ""));
    return out;
  }
  int count(const std::string& operation, EventKind kind) {
    int n = 0;
    for (const EventRecord& e : world.eventsOf(report.run)) n += e.operation == operation && e.kind == kind;
    return n;
  }
  const PhaseReport& phase() const { return report.phases.at(0); }

  test::ScratchDir scratch;
  WorldModel world;
  Scenario scenario;
  ScriptedSkills skills;
  std::ostringstream printed;
  RunReport report;
};

TEST_F(SequencerLogic, AWholeLookIsStoredOnceAndTheQuestionAnswered) {
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(phase().answer,
            "a green box is in the fridge at (-0.112, -0.087, 12.500) m, 125.0 cm high and 100.0 cm wide");
  EXPECT_EQ(eventsOf("acquire"), (std::vector<std::string>{"started: acquire", "succeeded: 128x96 pair #0"}));
  EXPECT_EQ(eventsOf("store"),
            (std::vector<std::string>{"started: store", "succeeded: segmentation 1 with 1 objects (look 'run 1 phase 1 look 1')"}));
  const WorldModelStats stats = world.stats();
  EXPECT_EQ(stats.looks, 1);
  EXPECT_EQ(stats.frames, 1);
  EXPECT_EQ(stats.segmentations, 1);
  EXPECT_EQ(stats.objects, 1);
  EXPECT_EQ(skills.calls(ScriptedSkills::kAcquire), 1);
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 1);
  EXPECT_EQ(count("whole-view", EventKind::Started), 0) << "the container was found: no fallback";
}

TEST_F(SequencerLogic, AnAnswerThatMustGiveTheGraspFrameFailsWithoutAShape) {
  // The monitor's expect asking for the grasp frame: nothing reconstructed
  // the box, so there is no frame to give and no answer.
  std::string text = kScenario;
  const std::string plain = R"("class": "box", "where": "in the fridge",)";
  text.replace(text.find(plain), plain.size(), R"("class": "box", "where": "in the fridge", "grasp": true,)");
  const std::string file = (scratch.path() / "grasp.json").string();
  std::ofstream(file) << text;
  scenario = loadScenario(file);
  EXPECT_FALSE(run().succeeded);
  EXPECT_EQ(phase().answer, "answer: the box has no box shape, so no grasp frame");
  EXPECT_EQ(world.stats().looks, 1) << "the look was stored before the answer";
}

TEST_F(SequencerLogic, AnOperationsNumbersAndParametersOfTheWrongKindAreRefusedAtLoad) {
  // scripts/fuzz: a timeout_ms of 1e102 was converted to an int (undefined);
  // a width or flag of the wrong kind only failed when the phase ran.
  const auto errorWith = [&](const std::string& from, const std::string& to) {
    std::string text = kScenario;
    text.replace(text.find(from), from.size(), to);
    const std::string file = (scratch.path() / "wrong.json").string();
    std::ofstream(file) << text;
    try {
      loadScenario(file);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string acquire = R"("do": "acquire", "timeout_ms": 100,)", segment = R"("do": "segment", "timeout_ms": 100,)";
  EXPECT_NE(errorWith(acquire, R"("do": "acquire", "timeout_ms": 1e102,)")
                .find("operation 'acquire' of phase 'monitor': timeout_ms must be a whole number of 1 to 3600000, got 1e+102"),
            std::string::npos);
  EXPECT_NE(errorWith(R"("do": "acquire", "timeout_ms": 100, "retries": 1,)", R"("do": "acquire", "timeout_ms": 100, "retries": 2.5,)").find("retries must be a whole number of 0 to 100, got 2.5"),
            std::string::npos);
  EXPECT_NE(errorWith(segment, R"("do": "segment", "width": 4e5, "timeout_ms": 100,)").find("width must be a whole number of -32768 to 32767, got 400000.0"),
            std::string::npos);
  EXPECT_NE(errorWith(R"("where": "in the fridge",)", R"("where": "in the fridge", "grasp": "yes",)").find("grasp must be true or false"),
            std::string::npos);
  EXPECT_NE(errorWith(R"("container": "fridge", "timeout_ms")", R"("container": 7, "timeout_ms")").find("container must be a string"),
            std::string::npos);
}

TEST_F(SequencerLogic, AFailedAttemptIsRetriedWithinTheOperationsRetries) {
  skills.fail(ScriptedSkills::kSegment, SkillFailure("SkillBusy", "busy: segmenting for another caller"), 2);
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(eventsOf("segment"), (std::vector<std::string>{
                                     "started: segment", "failed: busy: segmenting for another caller",
                                     "retry: attempt 2 of 3", "started: segment",
                                     "failed: busy: segmenting for another caller", "retry: attempt 3 of 3",
                                     "started: segment", "succeeded: 1 objects: green [46,66]"}));
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 3);
  EXPECT_EQ(world.stats().looks, 1);
}

TEST_F(SequencerLogic, RetriesSpentFailThePhaseWithTheLastReasonAndStoreNothing) {
  skills.fail(ScriptedSkills::kSegment, SkillFailure("SkillBusy", "busy: segmenting for another caller"), 3);
  EXPECT_FALSE(run().succeeded);
  EXPECT_EQ(phase().outcome, Outcome::Failed);
  EXPECT_EQ(phase().answer, "segment: busy: segmenting for another caller");
  EXPECT_EQ(count("segment", EventKind::Failed), 3);
  EXPECT_EQ(count("features", EventKind::Started), 0);
  EXPECT_EQ(world.stats().looks, 0);
  EXPECT_EQ(world.stats().frames, 0) << "nothing of a look is kept before its store";
}

TEST_F(SequencerLogic, AContainerNotFoundTakesTheFailureTransitionToTheWholeView) {
  skills.noContainer(2);
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(eventsOf("find-fridge"),
            (std::vector<std::string>{"started: roi.container", "failed: the fridge is not in view",
                                      "retry: attempt 2 of 2", "started: roi.container",
                                      "failed: the fridge is not in view"}));
  EXPECT_EQ(eventsOf("whole-view"),
            (std::vector<std::string>{"started: roi.full", "succeeded: fallback path: the whole view 128x96 at 0,0"}));
  ASSERT_EQ(world.stats().rois, 1);
  const RoiRecord stored = world.roi(1);
  EXPECT_EQ(stored.source, RoiSource::Pixel);
  EXPECT_EQ(stored.container, "fridge");
  EXPECT_EQ(stored.rect, (PixelRect{0, 0, 128, 96}));
  EXPECT_FALSE(world.latestContainerRoi("fridge")) << "the fridge was not seen by its model image";
}

TEST_F(SequencerLogic, NoAnswerWithinTheTimeoutIsTheTimeoutEventAndItsTransition) {
  skills.delay(ScriptedSkills::kRoi, 300ms);
  skills.delay(ScriptedSkills::kRoi, 300ms);
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(eventsOf("find-fridge"),
            (std::vector<std::string>{"started: roi.container", "timeout: no answer within the timeout",
                                      "retry: attempt 2 of 2", "started: roi.container",
                                      "timeout: no answer within the timeout"}));
  EXPECT_EQ(count("whole-view", EventKind::Succeeded), 1) << "the timeout event leads to the whole view";
}

TEST_F(SequencerLogic, AnAnswerWithinTheTimeoutSucceedsAndSaysHowLongItTook) {
  skills.delay(ScriptedSkills::kSegment, 60ms);
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(count("segment", EventKind::Timeout), 0);
  std::smatch took;
  const std::string printedText = printed.str();
  ASSERT_TRUE(std::regex_search(printedText, took, std::regex(R"(segment +succeeded 1 objects: green \[46,66\] \((\d+) ms\))")))
      << printedText;
  EXPECT_GE(std::stoi(took[1]), 60);
}

TEST_F(SequencerLogic, ALostPairSendsThePhaseBackToItsAcquireAndTheLookIsStoredOnce) {
  skills.fail(ScriptedSkills::kExtract, FrameLost("frame gone: pair 0 left the ring"));
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(eventsOf("features"),
            (std::vector<std::string>{
                "started: features", "failed: frame gone: pair 0 left the ring",
                "retry: the pair is gone with the server that held it: the look starts again at 'acquire' (1 of 3)",
                "started: features", "succeeded: 1 objects, 1 measured in 3D"}));
  EXPECT_EQ(eventsOf("acquire"), (std::vector<std::string>{"started: acquire", "succeeded: 128x96 pair #0",
                                                           "started: acquire", "succeeded: 128x96 pair #1"}));
  EXPECT_EQ(count("features", EventKind::Retry), 1) << "no retry of the operation itself: only a new pair helps";
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 2) << "the look starts again with the new pair";
  EXPECT_EQ(world.stats().looks, 1);
  EXPECT_EQ(world.stats().frames, 1);
}

// A pair is leased to its cycle (issue 23): each pair the Sequencer
// acquires is released once, when the next acquire replaces it or the
// phase ends, however it ends.
TEST_F(SequencerLogic, EveryPairIsLeasedForACycleAndReleasedOnceByTheNextAcquireOrThePhasesEnd) {
  skills.fail(ScriptedSkills::kExtract, FrameLost("frame gone: pair 0 left the ring"));
  ASSERT_TRUE(run().succeeded) << printed.str();
  EXPECT_EQ(skills.released(), (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(skills.leasesAsked(), (std::vector<std::chrono::milliseconds>{kCycleLease, kCycleLease}));
  skills.fail(ScriptedSkills::kSegment, RuntimeFailure("the crop is too complex"), 3);
  EXPECT_FALSE(run().succeeded);
  EXPECT_EQ(skills.released(), (std::vector<std::uint64_t>{0, 1, 2})) << "a failed phase releases its pair too";
}

TEST_F(SequencerLogic, PairsLostMoreThanThreeTimesFailTheOperation) {
  skills.fail(ScriptedSkills::kExtract, FrameLost("frame gone: pair left the ring"), 4);
  EXPECT_FALSE(run().succeeded);
  EXPECT_EQ(count("acquire", EventKind::Succeeded), 4);
  EXPECT_EQ(count("features", EventKind::Retry), 3);
  EXPECT_EQ(phase().answer, "features: frame gone: pair left the ring");
  EXPECT_EQ(world.stats().looks, 0);
}

TEST_F(SequencerLogic, AConnectionFaultIsReResolvedAndRetriedWithinTheHealBound) {
  skills.healing().within(30s);
  skills.fail(ScriptedSkills::kAcquire, ConnectionFault(kTransient), 5);
  ASSERT_TRUE(run().succeeded) << printed.str();
  const std::string again = kTransient + "; re-resolving AcquireStereo and retrying ";
  EXPECT_EQ(eventsOf("acquire"),
            (std::vector<std::string>{"started: acquire", "retry: " + again + "(attempt 2, 0.0 s after the first fault)",
                                      "retry: " + again + "(attempt 3, 0.2 s after the first fault)",
                                      "retry: " + again + "(attempt 4, 0.6 s after the first fault)",
                                      "retry: " + again + "(attempt 5, 1.4 s after the first fault)",
                                      "retry: " + again + "(attempt 6, 2.4 s after the first fault)",
                                      "succeeded: 128x96 pair #0"}));
  EXPECT_EQ(skills.reResolutions(ScriptedSkills::kAcquire), 5);
  EXPECT_EQ(skills.calls(ScriptedSkills::kAcquire), 6);
  EXPECT_EQ(skills.paused(), 3400ms) << "200, 400, 800, then 1000 ms between tries";
}

TEST_F(SequencerLogic, AConnectionFaultIsGivenUpAfterTheHealBoundAndFailsTheOperation) {
  skills.healing().within(2s);
  skills.fail(ScriptedSkills::kAcquire, ConnectionFault(kTransient), 100);
  EXPECT_FALSE(run().succeeded);
  const std::string gaveUp = "AcquireStereo is unreachable after 5 attempts in 2.4 s: " + kTransient;
  EXPECT_EQ(phase().answer, "acquire: " + gaveUp);
  EXPECT_EQ(count("acquire", EventKind::Failed), 2) << "each attempt of the operation heals, then fails";
  EXPECT_EQ(count("acquire", EventKind::Retry), 2 * 4 + 1) << "4 re-resolutions per attempt, 1 retry of the operation";
  EXPECT_EQ(eventsOf("acquire").back(), "failed: " + gaveUp);
  EXPECT_EQ(skills.calls(ScriptedSkills::kAcquire), 10);
  EXPECT_EQ(world.stats().looks, 0);
}

TEST_F(SequencerLogic, WithoutAHealBoundAConnectionFaultGetsTheOperationsAttemptsOnly) {
  skills.fail(ScriptedSkills::kAcquire, ConnectionFault(kTransient), 100);
  EXPECT_FALSE(run().succeeded);
  // acquire has 1 retry: each of its 2 attempts makes retries + 2 = 3 connection attempts.
  EXPECT_EQ(phase().answer, "acquire: AcquireStereo is unreachable after 3 attempts in 0.6 s: " + kTransient);
  EXPECT_EQ(skills.calls(ScriptedSkills::kAcquire), 6);
}

TEST_F(SequencerLogic, InvalidInputStopsTheScenarioWithItsReason) {
  skills.fail(ScriptedSkills::kSegment, InvalidInput("width 99 is out of range 4..40"));
  Sequencer sequencer(scenario, skills, world, printed);
  EXPECT_THROW(sequencer.run(), InvalidInput);
  const std::vector<RunRecord> runs = world.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].outcome, Outcome::Aborted);
  report.run = runs[0].id;
  EXPECT_EQ(eventsOf("segment"), (std::vector<std::string>{
                                     "started: segment",
                                     "failed: invalid argument, the scenario stops: width 99 is out of range 4..40"}));
  EXPECT_EQ(skills.calls(ScriptedSkills::kSegment), 1) << "a configuration error is not retried";
}

TEST_F(SequencerLogic, ALaterPhaseStartsFromWhatAnEarlierOneStored) {
  ASSERT_TRUE(run("monitor").succeeded) << printed.str();
  ASSERT_TRUE(run("grasp").succeeded) << printed.str();
  ASSERT_EQ(skills.seeds().size(), 2u);
  EXPECT_FALSE(skills.seeds()[0]) << "the monitor phase searches the whole hue circle";
  ASSERT_TRUE(skills.seeds()[1]);
  EXPECT_EQ(toString(*skills.seeds()[1]), "[46,66]") << "the grasp phase starts from the stored interval";
  ASSERT_TRUE(skills.lastSeenGiven()) << "DefineROI is told where the World Model last saw the fridge";
  EXPECT_EQ((*skills.lastSeenGiven())[2], cv::Point2d(110, 86));
}

}  // namespace
}  // namespace fv
