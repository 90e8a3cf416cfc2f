#include "client/sequencer/sequencer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "base/english.hpp"
#include "base/rect_text.hpp"
#include "skills/scene/planning_scene.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv {

/// Project types only: what a skill answered is converted once, when it
/// arrives (client/cycle/cycle_skills.hpp). The look being made (frame, ROI,
/// segmentation, features) stays here, not in the World Model, until the
/// store operation writes it whole: a Sequencer killed in the middle, or a
/// look begun again after its pair was lost, leaves no half of a look.
struct Blackboard {
  std::optional<CyclePair> pair;
  std::string acquiredBy;  ///< the operation that took the pair: where a lost pair is taken again
  FrameRecord frame;
  cv::Rect roi;
  std::optional<RoiRecord> roiRecord;
  std::optional<CycleSegmentation> segmentation;
  std::vector<ObjectFeatures> features;
  std::vector<std::string> classes;  ///< per feature, "" when unclassified
  /// Per feature: classed by its colour alone, its size left to its
  /// reconstructed shape (Reconstruct keeps the class or takes it back).
  std::vector<bool> bySizeOfShape;
  /// Per reconstructed object (ObjectShape::object indexes the features):
  /// its shape in the robot's base frame, or why none.
  std::vector<ObjectShape> shapes;
  std::optional<HueInterval> recalled;
  int looksStored = 0;
  /// The World Model's id of each feature's object, once the look is stored.
  std::map<std::size_t, RowId> storedObjectOf;
  std::string answer;
};

namespace {

/// A release waits this long at most: the lease ends in its time anyway.
constexpr int kReleaseTimeoutMs = 2000;

/// Ends the lease on the board's pair: its cycle has read and stored what
/// it needed. A release that fails is let go (the lease ends in its time),
/// and so is the pair.
void releasePairOf(Blackboard& board, CycleSkills& skills) {
  if (!board.pair) return;
  try {
    skills.release(*board.pair, CallBudget{kReleaseTimeoutMs, 1, {}});
  } catch (const std::exception&) {
  }
  board.pair.reset();
}

}  // namespace

namespace {

constexpr int kMaxSteps = 200;  ///< a scenario that loops forever is a scenario error
/// A pair lost with its server is taken again this many times a phase; a
/// server that keeps losing them is a failure, not a fault to heal.
constexpr int kMaxReacquisitions = 3;

/// Where `event` of `op` leads; an event the scenario does not name fails the phase.
std::string nextAfter(const Operation& op, OperationEvent event) {
  const auto next = op.next.find(event);
  return next != op.next.end() ? next->second : std::string(kFail);
}

std::string param(const Operation& op, const char* key, const std::string& fallback = {}) {
  return op.params.value(key, fallback);
}

std::string describeObject(const ObjectFeatures& f) {
  return f.colour + " " + toString(f.interval);
}

}  // namespace

Sequencer::Sequencer(const Scenario& scenario, CycleSkills& skills, WorldModel& world, std::ostream& progress)
    : scenario_(scenario), skills_(skills), world_(world), progress_(progress) {}

void Sequencer::log(RowId run, RowId phase, EventKind kind, const std::string& operation, const std::string& detail) {
  world_.logEvent(run, phase, kind, operation, detail);
  progress_ << "  " << std::left << std::setw(16) << operation << std::setw(10) << toString(kind) << detail << std::endl;
  if (listener_) listener_(operation, kind, detail);
}

void Sequencer::logBesideBrokenStore(PhaseIds ids, const std::string& operation, const std::string& why) {
  try {
    log(ids.run, ids.phase, EventKind::Failed, operation, why);
  } catch (const StorageFailure&) {
    // The file takes no event either (full, read-only): the reason is still printed.
    progress_ << "  " << std::left << std::setw(16) << operation << std::setw(10) << toString(EventKind::Failed)
              << why << std::endl;
  }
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
  struct ReleaseAtTheEnd {  // however the phase ends
    Blackboard& board;
    CycleSkills& skills;
    ~ReleaseAtTheEnd() { releasePairOf(board, skills); }
  } releaseAtTheEnd{board, skills_};
  std::string current = phase.start;
  std::string lastFailure;
  int reacquisitions = 0;
  try {
    for (int step = 0; current != kSucceed && current != kFail; ++step) {
      if (step == kMaxSteps) throw InvalidInput("phase '" + phase.name + "' ran " + std::to_string(kMaxSteps) + " operations without ending: a loop in the scenario");
      const Operation& op = phase.operation(current);
      try {
        current = nextAfter(op, runOperation(op, board, {run, phaseId}, lastFailure));
      } catch (const FrameLost& e) {
        current = afterLostFrame(op, board, {run, phaseId}, ++reacquisitions, lastFailure);
      }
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

std::string Sequencer::afterLostFrame(const Operation& op, const Blackboard& board, PhaseIds ids, int reacquisitions,
                                      std::string& lastFailure) {
  if (board.acquiredBy.empty() || reacquisitions > kMaxReacquisitions) return nextAfter(op, OperationEvent::Failure);
  lastFailure.clear();
  log(ids.run, ids.phase, EventKind::Retry, op.id,
      "the pair is gone with the server that held it: the look starts again at '" + board.acquiredBy + "' (" +
          std::to_string(reacquisitions) + " of " + std::to_string(kMaxReacquisitions) + ")");
  return board.acquiredBy;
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
  } catch (const FrameLost& e) {
    lastFailure = op.id + ": " + e.what();
    log(ids.run, ids.phase, EventKind::Failed, op.id, e.what());
    throw;  // no retry of this operation helps: the phase takes a new pair
  } catch (const StorageFailure& e) {
    logBesideBrokenStore(ids, op.id, e.what());
    throw;  // the World Model cannot keep what the run finds: the run stops with the file's reason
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
  CycleSkills& skills;
  WorldModel& world;
  CallBudget budget;
  std::string& said;  ///< the answer the event log shows
  RowId run, phase;
};

const CyclePair& requireFrame(const Step& s) {
  if (!s.board.pair) throw InvalidInput(s.op.id + ": no frame yet (acquire first)");
  return *s.board.pair;
}

const CycleSegmentation& requireSegmentation(const Step& s) {
  if (!s.board.segmentation) throw InvalidInput(s.op.id + ": nothing segmented yet");
  return *s.board.segmentation;
}

/// A new pair starts a new look: what was found in the last one goes,
/// and so does its lease.
void acquire(Step& s) {
  releasePairOf(s.board, s.skills);
  s.board.pair = s.skills.acquire(s.budget, kCycleLease);
  s.board.acquiredBy = s.op.id;
  s.board.frame = frameRecordOf(s.board.pair->frame, s.board.pair->size, s.board.pair->source);
  s.board.roi = cv::Rect(0, 0, s.board.frame.width, s.board.frame.height);
  s.board.roiRecord.reset();
  s.board.segmentation.reset();
  s.board.features.clear();
  s.board.classes.clear();
  s.said = std::to_string(s.board.frame.width) + "x" + std::to_string(s.board.frame.height) + " pair #" +
           std::to_string(s.board.pair->frame.sequence);
}

/// The whole view as a ROI of `container` (the fallback path).
RoiRecord wholeViewRoi(const cv::Rect& view, const std::string& container) {
  RoiRecord roi;
  roi.source = RoiSource::Pixel;
  roi.container = container;
  roi.rect = toPixelRect(view);
  return roi;
}

/// The fallback when a container was not found: the event log says so, and
/// tests of the container path look for it.
void fullViewRoi(Step& s) {
  requireFrame(s);
  s.board.roi = cv::Rect(0, 0, s.board.frame.width, s.board.frame.height);
  s.board.roiRecord = wholeViewRoi(s.board.roi, param(s.op, "container"));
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
  const CyclePair& pair = requireFrame(s);
  const std::string container = param(s.op, "container");
  const ContainerRoi roi = s.skills.fromContainer(pair, container, lastSeen(s.world, container), s.budget);
  s.board.roi = roi.rect;
  s.board.roiRecord = toRecord(roi, 0);
  s.said = "container path: " + roi.name + " at " + toString(roi.rect) + " (" + std::to_string(roi.inliers) +
           " inliers, " + toString(roi.path) + ")";
}

void segmentOperation(Step& s) {
  const CyclePair& pair = requireFrame(s);
  SegmentationOptions options;
  options.mode = param(s.op, "mode", "robust") == "paper" ? SegmentationMode::Paper : SegmentationMode::Robust;
  options.width = s.op.params.value("width", 20);
  std::string seedNote;
  if (param(s.op, "seed") == "recalled" && s.board.recalled) {
    options.seed = *s.board.recalled;
    seedNote = ", searched from the stored interval " + toString(*s.board.recalled);
  }
  // The Sequencer needs no mask: they stay with the skill, which hands them
  // to ExtractFeatures.
  s.board.segmentation = s.skills.segment(pair, s.board.roi, options, Masks::Held, s.budget);
  const std::vector<SegmentedObject>& objects = s.board.segmentation->objects;
  s.said = std::to_string(objects.size()) + " objects";
  for (std::size_t k = 0; k < objects.size(); ++k)
    s.said += std::string(k ? ", " : ": ") + objects[k].colour + " " + toString(objects[k].interval);
  s.said += seedNote;
}

void featuresOperation(Step& s) {
  const CycleSegmentation& seg = requireSegmentation(s);
  const CyclePair& pair = requireFrame(s);
  s.board.features = s.skills.extract(pair, seg, s.budget);
  s.board.shapes.clear();  // of the features before
  s.board.storedObjectOf.clear();  // new features: not stored yet
  int measured = 0;
  for (const auto& f : s.board.features) measured += f.metric.has_value();
  s.said = std::to_string(s.board.features.size()) + " objects, " + std::to_string(measured) + " measured in 3D";
}

bool hasModel(WorldModel& world, const std::string& cls) {
  const std::vector<ClassModel>& models = world.classModels();
  return std::any_of(models.begin(), models.end(), [&](const ClassModel& m) { return m.name == cls; });
}

/// By colour and size. An object of a class's colour whose features' size
/// misses the class's range is classed by colour alone when the class has
/// a shape model: the size along the robot's vertical is then its
/// reconstructed shape's (reconstructOperation), not the box of rows a
/// tilted camera sees, or the part of it a nearer object leaves visible.
void classify(Step& s) {
  s.board.classes.clear();
  s.board.bySizeOfShape.clear();
  s.said.clear();
  for (const ObjectFeatures& f : s.board.features) {
    std::string cls = classOf(f, s.scenario.classes);
    const ObjectClass* byColour = cls.empty() ? classByColour(f, s.scenario.classes) : nullptr;
    const bool pending = byColour && hasModel(s.world, byColour->name);
    if (pending) cls = byColour->name;
    s.board.classes.push_back(cls);
    s.board.bySizeOfShape.push_back(pending);
    s.said += (s.said.empty() ? "" : ", ") +
              (cls.empty() ? describeObject(f) + " unclassified"
               : pending   ? f.colour + " " + cls + "? (its shape's " + byColour->measure + " decides)"
                           : f.colour + " " + cls);
  }
}

const ObjectClass& scenarioClass(const Scenario& scenario, const std::string& name) {
  for (const ObjectClass& c : scenario.classes)
    if (c.name == name) return c;
  throw InvalidInput("scenario '" + scenario.name + "' has no class '" + name + "'");
}

/// The shape's dimension the class is sized by ("height", "length"), if
/// the shape has one of that name.
std::optional<double> sizeOfShape(const ObjectClass& c, const ShapeEstimate& e) {
  const std::vector<std::string>& names = dimensionsOf(e.shape);
  for (std::size_t k = 0; k < names.size() && k < e.dimensions.size(); ++k)
    if (names[k] == c.measure) return e.dimensions[k];
  return std::nullopt;
}

/// For an object classed by colour alone: keeps its class when its shape
/// is plausible and of the class's size, else takes class and shape back.
/// Says which.
std::string settleByShape(Step& s, const ObjectShape& shape, bool& keep) {
  const ObjectClass& c = scenarioClass(s.scenario, shape.cls);
  const std::optional<double> size = shape.shape && shape.shape->plausible() ? sizeOfShape(c, *shape.shape) : std::nullopt;
  keep = size && sizeFits(c, *size);
  if (!size) return "not a " + c.name + ": no " + c.name + " shape to size it by";
  const std::string words = fixed(100 * *size, 1) + " cm " + (c.measure == "length" ? "long" : "high");
  return keep ? "a " + c.name + " by its shape, " + words
              : "not a " + c.name + ": its shape is " + words + ", a " + c.name + " " + fixed(c.minCm, 0) + " to " +
                    fixed(c.maxCm, 0) + " cm";
}

/// Reconstruct: the classified objects as their classes' shapes in the
/// robot's base frame; the models are the World Model's.
void reconstructOperation(Step& s) {
  const CycleSegmentation& seg = requireSegmentation(s);
  const CyclePair& pair = requireFrame(s);
  if (s.board.classes.size() != s.board.features.size()) throw InvalidInput("reconstruct needs classify before it");
  std::vector<ClassModel> models;
  for (const std::string& cls : s.board.classes)
    if (!cls.empty() && std::none_of(models.begin(), models.end(), [&](const ClassModel& m) { return m.name == cls; }))
      models.push_back(s.world.classModel(cls));
  const std::vector<ObjectShape> shapes =
      s.skills.reconstruct(pair, seg, s.board.features, s.board.classes, models, s.budget);
  s.board.shapes.clear();
  s.said.clear();
  for (const ObjectShape& shape : shapes) {
    const std::string who = s.board.features.at(shape.object).colour + " " + shape.cls;
    std::string words = !shape.shape ? "not reconstructed (" + shape.failure + ")"
                        : shape.shape->plausible() ? shapeWords(*shape.shape)
                                                   : "no " + shape.cls + " shape (" + shape.shape->outOfRange + ")";
    bool keep = true;
    if (shape.object < s.board.bySizeOfShape.size() && s.board.bySizeOfShape[shape.object]) {
      words = settleByShape(s, shape, keep) + (keep ? ": " + words : "");
      if (!keep) s.board.classes[shape.object].clear();
    }
    if (keep) s.board.shapes.push_back(shape);
    s.said += (s.said.empty() ? "" : "; ") + who + ": " + words;
  }
  if (shapes.empty()) s.said = "no classified object to reconstruct";
}

/// The look, whole, in one transaction, under a key of its run, phase and
/// place in the phase: storing it again (a retried store) stores nothing.
void store(Step& s) {
  const Segmentation& seg = requireSegmentation(s);
  const std::string container = param(s.op, "container");
  LookRecord look = lookRecordOf(s.board.frame, s.board.roiRecord ? *s.board.roiRecord : wholeViewRoi(seg.roi, container),
                                 seg, {s.board.features, s.board.classes, container, s.board.shapes},
                                 "run " + std::to_string(s.run) + " phase " + std::to_string(s.phase) + " look " +
                                     std::to_string(s.board.looksStored + 1));
  look.phase = s.phase;
  const StoredLook stored = s.world.storeLook(look);
  ++s.board.looksStored;
  const std::vector<std::size_t> indexes = storedObjects(seg);
  s.board.storedObjectOf.clear();
  for (std::size_t k = 0; k < indexes.size() && k < stored.segmentation.objects.size(); ++k)
    s.board.storedObjectOf[indexes[k]] = stored.segmentation.objects[k];
  s.said = "segmentation " + std::to_string(stored.segmentation.segmentation) + " with " +
           std::to_string(stored.segmentation.objects.size()) + " objects (look '" + look.key + "')";
}

std::string whereAndSize(const MetricFeatures& m) {
  return " at (" + fixed(m.position.x(), 3) + ", " + fixed(m.position.y(), 3) + ", " + fixed(m.position.z(), 3) +
         ") m, " + fixed(100 * m.height, 1) + " cm high and " + fixed(100 * m.width, 1) + " cm wide";
}

/// Where the arm finds it: its shape's origin in the robot's base frame,
/// with the largest 1-sigma of the three coordinates.
std::string whereAndShape(const ShapeEstimate& e) {
  return " at " + whereInWords(e);
}

/// Where and how the gripper takes the object: its class's grasp frame
/// placed on the shape (the frame a scene export gives it), said as the
/// point and the approach (the gripper's z) in the robot's frame.
std::string graspInWords(const ClassModel& model, const ShapeEstimate& shape) {
  cv::Vec3d at;
  cv::Matx33d gripper;
  planning::placeGrasp(model, shape, at, gripper);
  const auto vec = [](const cv::Vec3d& v, int digits) {
    return "(" + fixed(v[0], digits) + ", " + fixed(v[1], digits) + ", " + fixed(v[2], digits) + ")";
  };
  return "; grasp at " + vec(at, 3) + " m approaching along " + vec({gripper(0, 2), gripper(1, 2), gripper(2, 2)}, 2);
}

/// The object's plausible shape, if reconstructed.
const ShapeEstimate* shapeOf(const Blackboard& board, std::size_t object) {
  for (const ObjectShape& shape : board.shapes)
    if (shape.object == object && shape.shape && shape.shape->plausible()) return &*shape.shape;
  return nullptr;
}

void expect(Step& s) {
  const std::string cls = param(s.op, "class"), colour = param(s.op, "colour"), where = param(s.op, "where");
  for (std::size_t k = 0; k < s.board.classes.size(); ++k) {
    const ObjectFeatures& f = s.board.features[k];
    if (s.board.classes[k] != cls || (!colour.empty() && f.colour != colour)) continue;
    const ShapeEstimate* shape = shapeOf(s.board, k);
    s.said = withArticle(f.colour + " " + cls) + " is " + where +
             (shape ? whereAndShape(*shape) : f.metric ? whereAndSize(*f.metric) : "");
    if (s.op.params.value("metric", false) && !f.metric) throw RuntimeFailure("the " + cls + " was not measured in 3D");
    if (s.op.params.value("grasp", false)) {
      // A grasp phase answers what the arm needs: no shape, no answer.
      if (!shape) throw RuntimeFailure("the " + cls + " has no " + cls + " shape, so no grasp frame");
      s.said += graspInWords(s.world.classModel(cls), *shape);
    }
    // The object that answered is kept by the World Model's retention.
    if (const auto stored = s.board.storedObjectOf.find(k); stored != s.board.storedObjectOf.end())
      s.world.recordAnswer(s.run, stored->second);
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
      {"segment", segmentOperation}, {"features", featuresOperation}, {"classify", classify}, {"reconstruct", reconstructOperation},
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
  Step step{op, board, scenario_, skills_, world_, std::move(budget), board.answer, run, phase};
  action->second(step);
}

}  // namespace fv
