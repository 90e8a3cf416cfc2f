#include "bench/load_clients.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>
#include <thread>

#include "client/sequencer/scenario.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/friend_vision.hh"

namespace fv::load {
namespace {

namespace V = ::FRIEND::Vision;
using Clock = std::chrono::steady_clock;

const char* const kContainer = "fridge";

/// The client's clock: which tallies a call goes to, and when to stop.
class Schedule {
 public:
  Schedule(const ClientPlan& plan, ClientReport& report)
      : start_(Clock::now()), plan_(plan), report_(report) {}
  bool running() const { return elapsed() < plan_.warmupSeconds + plan_.seconds; }
  OpTally& op(const std::string& name) {
    return (elapsed() < plan_.warmupSeconds ? report_.warmup : report_.measured)[name];
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  Clock::time_point start_;
  const ClientPlan& plan_;
  ClientReport& report_;
};

/// A short pause after a SkillBusy acquire, as a Sequencer's retry makes:
/// without it a refused client spins on the camera.
void backOff() { std::this_thread::sleep_for(std::chrono::milliseconds(2)); }

/// The calls of a monitor cycle on its leased pair; stops at the first
/// call that did not answer. Whether the look was stored.
bool cycleOnPair(CorbaSkills& skills, const CallBudget& budget, const Scenario& scenario, Schedule& at,
                 ClientReport& report, const CyclePair& pair) {
  ContainerRoi roi;
  if (!at.op("fromContainer").run([&] { roi = skills.fromContainer(pair, kContainer, std::nullopt, budget); }))
    return false;
  CycleSegmentation seg;
  if (!at.op("segment").run([&] { seg = skills.segment(pair, roi.rect, SegmentationOptions{}, Masks::Held, budget); }))
    return false;
  std::vector<ObjectFeatures> features;
  if (!at.op("extract").run([&] { features = skills.extract(pair, seg, budget); }))
    return false;
  std::vector<std::string> classes;
  for (const ObjectFeatures& f : features) classes.push_back(classOf(f, scenario.classes));
  if (!at.op("storeLook").run([&] { storeLook(skills.directory(), pair, roi, CorbaSkills::inputOf(seg), features, classes, {}, budget); }))
    return false;
  ++report.storedLooks;
  return true;
}

/// One monitor cycle, as the Sequencer makes it: a leased pair, released
/// after its last store (or its first call that did not answer).
void sequencerCycle(CorbaSkills& skills, const CallBudget& budget, const Scenario& scenario, Schedule& at,
                    ClientReport& report) {
  std::optional<CyclePair> pair;
  if (!at.op("acquire").run([&] { pair = skills.acquire(budget, kCycleLease); })) {
    backOff();
    return;
  }
  const auto started = Clock::now();
  const bool stored = cycleOnPair(skills, budget, scenario, at, report, *pair);
  at.op("release").run([&] { skills.release(*pair, budget); });
  // "cycle": from the answered acquire to the release, of the cycles that stored their look.
  OpTally& cycle = at.op("cycle");
  ++cycle.issued;
  if (!stored) return;
  ++cycle.answered;
  cycle.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - started).count());
}

void runSequencer(SkillDirectory& directory, const CallBudget& budget, Schedule& at, ClientReport& report) {
  const Scenario scenario = loadScenario(scenarioPath("serve-a-drink"));  // its object classes
  CorbaSkills skills(directory);
  while (at.running()) sequencerCycle(skills, budget, scenario, at, report);
}

/// The whole left image of the held pair, as an HMI shows it.
void showLeftImage(SkillDirectory& skills, const CallBudget& budget, const CyclePair& pair) {
  const V::FrameRef& frame = CorbaSkills::pixelsOf(pair).heldInfo()->frame;
  const V::Rect whole = corba::toIdl(cv::Rect({0, 0}, pair.size));
  V::Image_var image = skills.call<V::AcquireStereo>(
      "AcquireStereo", budget.timeoutMs, budget.attempts,
      [&](V::AcquireStereo_ptr s) { return s->pixels(frame, V::LEFT, whole, V::BGR8); });
  if (image->data.length() != 3ull * image->width * image->height)
    throw std::runtime_error("pixels() answered " + std::to_string(image->data.length()) + " bytes for " +
                             std::to_string(image->width) + "x" + std::to_string(image->height) + " BGR8");
}

void askWorldModel(SkillDirectory& skills, const CallBudget& budget, Schedule& at) {
  at.op("latestInContainer").run([&] {
    V::StoredObjects_var found = skills.call<V::WorldModel>(
        "WorldModel", budget.timeoutMs, budget.attempts,
        [&](V::WorldModel_ptr w) { return w->latestInContainer(kContainer, "", 10); });
  });
  at.op("latestOfClass").run([&] {
    V::StoredObjects_var found = skills.call<V::WorldModel>(
        "WorldModel", budget.timeoutMs, budget.attempts,
        [&](V::WorldModel_ptr w) { return w->latestOfClass("bottle", 10); });
  });
}

/// The HMI's live image (client/hmi/hmi_server.cpp): the newest pair the
/// cycles took, a pair of its own (no lease) only while the ring is empty.
void runHmi(SkillDirectory& skills, const CallBudget& budget, Schedule& at) {
  CorbaSkills calls(skills);
  while (at.running()) {
    std::optional<CyclePair> shown;
    if (!at.op("latest").run([&] { shown = calls.latest(budget); })) {
      backOff();
      continue;
    }
    if (!shown && !at.op("acquire").run([&] { shown = calls.acquire(budget, kNoLease); })) {
      backOff();
      continue;
    }
    at.op("pixels").run([&] { showLeftImage(skills, budget, *shown); });  // FrameGone: the next round's is newer
    askWorldModel(skills, budget, at);
  }
}

}  // namespace

ClientReport runClient(const ClientPlan& plan) {
  if (plan.role != "sequencer" && plan.role != "hmi")
    throw InvalidInput("a load client is a sequencer or an hmi, not '" + plan.role + "'");
  ClientReport report;
  report.role = plan.role;
  SkillsAddress address{plan.naming};
  address.healWithin = std::chrono::milliseconds(0);  // no retry may hide an error here
  withSkills(address, "fv_bench_load", [&](SkillDirectory& skills) {
    const CallBudget budget{plan.timeoutMs, 1, {}};
    Schedule at(plan, report);
    if (plan.role == "sequencer") runSequencer(skills, budget, at, report);
    else runHmi(skills, budget, at);
  });
  return report;
}

nlohmann::json toJson(const ClientReport& r) {
  return {{"role", r.role}, {"warmup", r.warmup}, {"measured", r.measured}, {"stored_looks", r.storedLooks}};
}

ClientReport clientReportOf(const nlohmann::json& j) {
  ClientReport r;
  r.role = j.at("role").get<std::string>();
  r.warmup = j.at("warmup").get<Tallies>();
  r.measured = j.at("measured").get<Tallies>();
  r.storedLooks = j.at("stored_looks").get<long>();
  return r;
}

}  // namespace fv::load
