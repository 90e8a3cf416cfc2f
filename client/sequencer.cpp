#include "client/sequencer.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "client/english.hpp"
#include "client/skill_calls.hpp"
#include "skills/rect_text.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv {

/// Project types only: what a skill answered is converted once, when it
/// arrives (client/skill_calls.hpp).
struct Blackboard {
  std::optional<AcquiredPair> pair;
  RowId frameId = 0;
  cv::Rect roi;
  std::optional<RowId> roiId;
  std::optional<Segmentation> segmentation;
  std::vector<ObjectFeatures> features;
  std::vector<std::string> classes;  ///< per feature, "" when unclassified
  std::optional<HueInterval> recalled;
  std::string answer;
};

namespace {

constexpr int kMaxSteps = 200;  ///< a scenario that loops forever is a scenario error

std::string param(const Operation& op, const char* key, const std::string& fallback = {}) {
  return op.params.value(key, fallback);
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string describeObject(const ObjectFeatures& f) {
  return f.colour + " " + toString(f.interval);
}

}  // namespace

Sequencer::Sequencer(const Scenario& scenario, SkillDirectory& skills, WorldModel& world, std::ostream& progress)
    : scenario_(scenario), skills_(skills), world_(world), progress_(progress) {}

void Sequencer::log(RowId run, RowId phase, EventKind kind, const std::string& operation, const std::string& detail) {
  world_.logEvent(run, phase, kind, operation, detail);
  progress_ << "  " << std::left << std::setw(16) << operation << std::setw(10) << toString(kind) << detail << std::endl;
}

RunReport Sequencer::run(const std::string& only) {
  RunReport report;
  report.run = world_.beginRun(scenario_.name);
  report.succeeded = true;
  try {
    for (const Phase& phase : scenario_.phases) {
      if (!only.empty() && phase.name != only) continue;
      report.phases.push_back(runPhase(phase, report.run));
      if (report.phases.back().outcome != Outcome::Succeeded) {
        report.succeeded = false;
        break;
      }
    }
  } catch (const InvalidInput&) {
    world_.endRun(report.run, Outcome::Aborted);
    throw;
  }
  world_.endRun(report.run, report.succeeded ? Outcome::Succeeded : Outcome::Failed);
  return report;
}

PhaseReport Sequencer::runPhase(const Phase& phase, RowId run) {
  PhaseReport report{phase.name, Outcome::Failed, {}};
  const RowId phaseId = world_.beginPhase(run, phase.name);
  progress_ << scenario_.name << " / " << phase.name << (phase.question.empty() ? "" : ": " + phase.question) << std::endl;
  Blackboard board;
  std::string current = phase.start;
  std::string lastFailure;
  try {
    for (int step = 0; current != kSucceed && current != kFail; ++step) {
      if (step == kMaxSteps) throw InvalidInput("phase '" + phase.name + "' ran " + std::to_string(kMaxSteps) + " operations without ending: a loop in the scenario");
      const Operation& op = phase.operation(current);
      const OperationEvent event = runOperation(op, board, {run, phaseId}, lastFailure);
      const auto next = op.next.find(event);
      current = next != op.next.end() ? next->second : std::string(kFail);
    }
  } catch (const InvalidInput& e) {
    world_.endPhase(phaseId, Outcome::Aborted);
    throw;
  }
  report.outcome = current == kSucceed ? Outcome::Succeeded : Outcome::Failed;
  report.answer = report.outcome == Outcome::Succeeded ? board.answer : lastFailure;
  world_.endPhase(phaseId, report.outcome);
  progress_ << phase.name << ": " << toString(report.outcome) << (report.answer.empty() ? "" : ": " + report.answer) << std::endl;
  return report;
}

OperationEvent Sequencer::runOperation(const Operation& op, Blackboard& board, PhaseIds ids, std::string& lastFailure) {
  OperationEvent event = OperationEvent::Failure;
  for (int attempt = 0; attempt <= op.retries && event != OperationEvent::Success; ++attempt) {
    if (attempt > 0)
      log(ids.run, ids.phase, EventKind::Retry, op.id,
          "attempt " + std::to_string(attempt + 1) + " of " + std::to_string(op.retries + 1));
    event = attemptOperation(op, board, ids, lastFailure);
  }
  return event;
}

OperationEvent Sequencer::attemptOperation(const Operation& op, Blackboard& board, PhaseIds ids,
                                           std::string& lastFailure) {
  log(ids.run, ids.phase, EventKind::Started, op.id, op.action);
  const auto started = std::chrono::steady_clock::now();
  try {
    perform(op, board, ids.run, ids.phase);
  } catch (const OperationTimeout& e) {
    lastFailure = op.id + ": " + e.what();
    log(ids.run, ids.phase, EventKind::Timeout, op.id, e.what());
    return OperationEvent::Timeout;
  } catch (const InvalidInput& e) {
    log(ids.run, ids.phase, EventKind::Failed, op.id, std::string("invalid argument, the scenario stops: ") + e.what());
    throw;
  } catch (const RuntimeFailure& e) {
    lastFailure = op.id + ": " + e.what();
    log(ids.run, ids.phase, EventKind::Failed, op.id, e.what());
    return OperationEvent::Failure;
  }
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started);
  log(ids.run, ids.phase, EventKind::Succeeded, op.id, board.answer + " (" + std::to_string(ms.count()) + " ms)");
  return OperationEvent::Success;
}

namespace {

/// One operation being performed: what it may use and where it answers.
struct Step {
  const Operation& op;
  Blackboard& board;
  const Scenario& scenario;
  SkillDirectory& skills;
  WorldModel& world;
  CallBudget budget;
  std::string& said;  ///< the answer the event log shows
};

const AcquiredPair& requireFrame(const Step& s) {
  if (!s.board.pair) throw InvalidInput(s.op.id + ": no frame yet (acquire first)");
  return *s.board.pair;
}

const Segmentation& requireSegmentation(const Step& s) {
  if (!s.board.segmentation) throw InvalidInput(s.op.id + ": nothing segmented yet");
  return *s.board.segmentation;
}

void acquire(Step& s) {
  s.board.pair = acquirePair(s.skills, s.budget);
  const FrameRecord frame = frameRecordOf(s.board.pair->frame, s.board.pair->pixels.size(), "AcquireStereo");
  s.board.frameId = s.world.storeFrame(frame);
  s.board.roi = cv::Rect(0, 0, frame.width, frame.height);
  s.said = std::to_string(frame.width) + "x" + std::to_string(frame.height) + " pair #" +
           std::to_string(s.board.pair->frame.sequence);
}

/// The fallback when a container was not found: the event log says so, and
/// tests of the container path look for it.
void fullViewRoi(Step& s) {
  requireFrame(s);
  RoiRecord roi;
  roi.frame = s.board.frameId;
  roi.source = RoiSource::Pixel;
  roi.container = param(s.op, "container");
  roi.rect = toPixelRect(s.board.roi);
  s.board.roiId = s.world.storeRoi(roi);
  s.said = "fallback path: the whole view " + toString(s.board.roi);
}

/// Where the World Model last saw `container`: its model image's corners.
std::optional<ContainerLocator::Corners> lastSeen(WorldModel& world, const std::string& container) {
  const std::optional<RoiRecord> roi = world.latestContainerRoi(container);
  if (!roi || roi->corners.size() != 4) return std::nullopt;
  ContainerLocator::Corners corners;
  for (std::size_t k = 0; k < 4; ++k) corners[k] = {roi->corners[k].x, roi->corners[k].y};
  return corners;
}

/// The container by its model image. DefineROI starts from the pose it
/// remembers, else from where the World Model last saw the container (a
/// restarted server confirms instead of searching), else it searches.
void roiOfContainer(Step& s) {
  const AcquiredPair& pair = requireFrame(s);
  const std::string container = param(s.op, "container");
  const ContainerRoi roi =
      containerRoi(s.skills, pair.pixels, pair.geometry, container, s.budget, lastSeen(s.world, container));
  s.board.roi = roi.rect;
  s.board.roiId = s.world.storeRoi(toRecord(roi, s.board.frameId));
  s.said = "container path: " + roi.name + " at " + toString(roi.rect) + " (" + std::to_string(roi.inliers) +
           " inliers, " + toString(roi.path) + ")";
}

void segmentOperation(Step& s) {
  const AcquiredPair& pair = requireFrame(s);
  SegmentationOptions options;
  options.mode = param(s.op, "mode", "robust") == "paper" ? SegmentationMode::Paper : SegmentationMode::Robust;
  options.width = s.op.params.value("width", 20);
  std::string seedNote;
  if (param(s.op, "seed") == "recalled" && s.board.recalled) {
    options.seed = *s.board.recalled;
    seedNote = ", searched from the stored interval " + toString(*s.board.recalled);
  }
  s.board.segmentation = segmentRoi(s.skills, pair.pixels, s.board.roi, options, s.budget);
  const std::vector<SegmentedObject>& objects = s.board.segmentation->objects;
  s.said = std::to_string(objects.size()) + " objects";
  for (std::size_t k = 0; k < objects.size(); ++k)
    s.said += std::string(k ? ", " : ": ") + objects[k].colour + " " + toString(objects[k].interval);
  s.said += seedNote;
}

void featuresOperation(Step& s) {
  const Segmentation& seg = requireSegmentation(s);
  const AcquiredPair& pair = requireFrame(s);
  s.board.features = extractFeatures(s.skills, pair.pixels, pair.geometry, seg, s.budget);
  int measured = 0;
  for (const auto& f : s.board.features) measured += f.metric.has_value();
  s.said = std::to_string(s.board.features.size()) + " objects, " + std::to_string(measured) + " measured in 3D";
}

void classify(Step& s) {
  s.board.classes.clear();
  s.said.clear();
  for (const ObjectFeatures& f : s.board.features) {
    s.board.classes.push_back(classOf(f, s.scenario.classes));
    const std::string& cls = s.board.classes.back();
    s.said += (s.said.empty() ? "" : ", ") + (cls.empty() ? describeObject(f) + " unclassified" : f.colour + " " + cls);
  }
}

void store(Step& s) {
  const Segmentation& seg = requireSegmentation(s);
  const std::vector<ObjectRecord> objects =
      objectRecords(seg, {s.board.features, s.board.classes, param(s.op, "container")});
  const StoredSegmentation stored = s.world.storeSegmentation(toRecord(seg, s.board.frameId, s.board.roiId), objects);
  s.said = "segmentation " + std::to_string(stored.segmentation) + " with " + std::to_string(stored.objects.size()) + " objects";
}

std::string whereAndSize(const MetricFeatures& m) {
  return " at (" + fixed(m.position.x(), 3) + ", " + fixed(m.position.y(), 3) + ", " + fixed(m.position.z(), 3) +
         ") m, " + fixed(100 * m.height, 1) + " cm high and " + fixed(100 * m.width, 1) + " cm wide";
}

void expect(Step& s) {
  const std::string cls = param(s.op, "class"), colour = param(s.op, "colour"), where = param(s.op, "where");
  for (std::size_t k = 0; k < s.board.classes.size(); ++k) {
    const ObjectFeatures& f = s.board.features[k];
    if (s.board.classes[k] != cls || (!colour.empty() && f.colour != colour)) continue;
    s.said = withArticle(f.colour + " " + cls) + " is " + where + (f.metric ? whereAndSize(*f.metric) : "");
    if (s.op.params.value("metric", false) && !f.metric) throw RuntimeFailure("the " + cls + " was not measured in 3D");
    return;
  }
  throw NotFound("no " + (colour.empty() ? "" : colour + " ") + cls + " " + where);
}

void recall(Step& s) {
  const std::string cls = param(s.op, "class");
  const std::optional<StoredInterval> stored = s.world.latestIntervalOfClass(cls);
  if (!stored) throw NotFound("no " + cls + " in the World Model yet: run the monitor phase first");
  s.board.recalled = HueInterval{stored->lo, stored->hi};
  s.said = "the " + cls + " was stored " + fixed(stored->ageSeconds, 1) + " s ago with interval " +
           toString(*s.board.recalled) + "; the search starts there";
}

using Action = void (*)(Step&);

const std::map<std::string, Action>& actions() {
  static const std::map<std::string, Action> table{
      {"acquire", acquire},   {"roi.container", roiOfContainer}, {"roi.full", fullViewRoi},
      {"segment", segmentOperation}, {"features", featuresOperation}, {"classify", classify},
      {"store", store},       {"expect", expect},                {"recall", recall}};
  return table;
}

}  // namespace

void Sequencer::perform(const Operation& op, Blackboard& board, RowId run, RowId phase) {
  const auto action = actions().find(op.action);
  if (action == actions().end()) throw InvalidInput("unknown action '" + op.action + "'");
  // Connection faults (a dead or restarted server) are retried inside one
  // attempt of the operation: its retries plus two re-resolutions.
  CallBudget budget{op.timeoutMs, op.retries + 2, [&](const std::string& why) { log(run, phase, EventKind::Retry, op.id, why); }};
  Step step{op, board, scenario_, skills_, world_, std::move(budget), board.answer};
  action->second(step);
}

}  // namespace fv
