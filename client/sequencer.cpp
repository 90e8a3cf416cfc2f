#include "client/sequencer.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "idl/friend_vision.hh"
#include "server/idl_conversions.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

struct Sequencer::Blackboard {
  V::StereoFrame_var frame;
  RowId frameId = 0;
  cv::Rect roi;
  std::optional<RowId> roiId;
  V::Segmentation_var segmentation;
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

double sizeCm(const ObjectFeatures& f, const std::string& measure) {
  if (!f.metric) return 0.0;
  return 100.0 * (measure == "length" ? f.metric->width : f.metric->height);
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
      OperationEvent event = OperationEvent::Failure;
      for (int attempt = 0; attempt <= op.retries; ++attempt) {
        if (attempt > 0) log(run, phaseId, EventKind::Retry, op.id, "attempt " + std::to_string(attempt + 1) + " of " + std::to_string(op.retries + 1));
        log(run, phaseId, EventKind::Started, op.id, op.action);
        const auto started = std::chrono::steady_clock::now();
        try {
          perform(op, board, run, phaseId);
          event = OperationEvent::Success;
        } catch (const OperationTimeout& e) {
          event = OperationEvent::Timeout;
          lastFailure = op.id + ": " + e.what();
          log(run, phaseId, EventKind::Timeout, op.id, e.what());
        } catch (const InvalidInput& e) {
          log(run, phaseId, EventKind::Failed, op.id, std::string("invalid argument, the scenario stops: ") + e.what());
          throw;
        } catch (const RuntimeFailure& e) {
          event = OperationEvent::Failure;
          lastFailure = op.id + ": " + e.what();
          log(run, phaseId, EventKind::Failed, op.id, e.what());
        }
        if (event == OperationEvent::Success) {
          const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started).count();
          log(run, phaseId, EventKind::Succeeded, op.id, board.answer + " (" + std::to_string(ms) + " ms)");
          break;
        }
      }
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

void Sequencer::perform(const Operation& op, Blackboard& board, RowId run, RowId phase) {
  const int attempts = op.retries + 2;
  auto onRetry = [&](const std::string& why) { log(run, phase, EventKind::Retry, op.id, why); };
  std::string& said = board.answer;
  if (op.action == "acquire") {
    board.frame = skills_.call<V::AcquireStereo>("AcquireStereo", op.timeoutMs, attempts,
                                                [](V::AcquireStereo_ptr s) { return s->acquire(); }, onRetry);
    FrameRecord frame;
    frame.stamp = toSeconds(corba::toTimePoint(board.frame->stamp));
    frame.source = "AcquireStereo";
    frame.calibrationId = board.frame->calibrationId.in();
    frame.width = static_cast<int>(board.frame->left.width);
    frame.height = static_cast<int>(board.frame->left.height);
    board.frameId = world_.storeFrame(frame);
    board.roi = cv::Rect(0, 0, frame.width, frame.height);
    said = std::to_string(frame.width) + "x" + std::to_string(frame.height) + " pair #" +
           std::to_string(board.frame->frameNumber);
  } else if (op.action == "roi.container" || op.action == "roi.full") {
    if (!board.frame.operator->()) throw InvalidInput(op.id + ": no frame yet (acquire first)");
    RoiRecord roi;
    roi.frame = board.frameId;
    if (op.action == "roi.full") {
      roi.source = RoiSource::Pixel;
      roi.container = param(op, "container");
      said = "the whole view";
    } else {
      const std::string container = param(op, "container");
      V::ROI_var found = skills_.call<V::DefineROI>("DefineROI", op.timeoutMs, attempts, [&](V::DefineROI_ptr s) {
        return s->fromContainer(board.frame->left, container.c_str());
      }, onRetry);
      board.roi = corba::toRect(found->box);
      roi.source = RoiSource::Container;
      roi.container = container;
      roi.inliers = found->inliers;
      roi.confidence = found->confidence;
      for (CORBA::ULong k = 0; k < found->corners.length(); ++k) roi.corners.push_back({found->corners[k].x, found->corners[k].y});
      said = container + " at " + std::to_string(board.roi.x) + "," + std::to_string(board.roi.y) + " " +
             std::to_string(board.roi.width) + "x" + std::to_string(board.roi.height) + " (" +
             std::to_string(found->inliers) + " inliers)";
    }
    roi.rect = toPixelRect(board.roi);
    board.roiId = world_.storeRoi(roi);
  } else if (op.action == "segment") {
    if (!board.frame.operator->()) throw InvalidInput(op.id + ": no frame yet (acquire first)");
    const cv::Mat left = corba::toMat(board.frame->left, "left image");
    V::SegmentRequest request{param(op, "mode", "robust") == "paper" ? V::PAPER : V::ROBUST,
                              static_cast<CORBA::Short>(op.params.value("width", 20)), false, {0, 0}};
    std::string seedNote;
    if (param(op, "seed") == "recalled" && board.recalled) {
      request.seeded = true;
      request.seed = corba::toIdl(*board.recalled);
      seedNote = ", searched from the stored interval " + toString(*board.recalled);
    }
    const V::Image crop = corba::toIdl(left(board.roi).clone());
    board.segmentation = skills_.call<V::ClosedLoopSegment>("ClosedLoopSegment", op.timeoutMs, attempts,
        [&](V::ClosedLoopSegment_ptr s) { return s->segment(crop, corba::toIdl(board.roi), request); }, onRetry);
    said = std::to_string(board.segmentation->objects.length()) + " objects";
    for (CORBA::ULong k = 0; k < board.segmentation->objects.length(); ++k)
      said += std::string(k ? ", " : ": ") + board.segmentation->objects[k].colour.in() + " " +
              toString(corba::toInterval(board.segmentation->objects[k].interval));
    said += seedNote;
  } else if (op.action == "features") {
    if (!board.segmentation.operator->()) throw InvalidInput(op.id + ": nothing segmented yet");
    const cv::Rect band = rightBandFor(board.roi);
    const cv::Mat right = corba::toMat(board.frame->right, "right image");
    const V::Image rightBand = corba::toIdl(right(band).clone());
    V::FeatureList_var list = skills_.call<V::ExtractFeatures>("ExtractFeatures", op.timeoutMs, attempts,
        [&](V::ExtractFeatures_ptr s) {
          return s->extract(board.segmentation.in(), rightBand, corba::toIdl(band), board.frame->pairGeometry);
        }, onRetry);
    board.features.clear();
    for (CORBA::ULong k = 0; k < list->length(); ++k) board.features.push_back(corba::toFeatures(list[k]));
    int measured = 0;
    for (const auto& f : board.features) measured += f.metric.has_value();
    said = std::to_string(board.features.size()) + " objects, " + std::to_string(measured) + " measured in 3D";
  } else if (op.action == "classify") {
    board.classes.assign(board.features.size(), "");
    said.clear();
    for (std::size_t k = 0; k < board.features.size(); ++k) {
      const ObjectFeatures& f = board.features[k];
      for (const ObjectClass& c : scenario_.classes) {
        const double cm = sizeCm(f, c.measure);
        if (c.colour == f.colour && cm >= c.minCm && cm <= c.maxCm) {
          board.classes[k] = c.name;
          break;
        }
      }
      said += (k ? ", " : "") + (board.classes[k].empty() ? describeObject(f) + " unclassified"
                                                          : f.colour + " " + board.classes[k]);
    }
  } else if (op.action == "store") {
    if (!board.segmentation.operator->()) throw InvalidInput(op.id + ": nothing segmented yet");
    const Segmentation seg = corba::toSegmentation(board.segmentation.in());
    std::vector<ObjectRecord> objects;
    for (std::size_t k = 0; k < seg.objects.size(); ++k) {
      if (seg.objects[k].blobs.empty()) continue;
      const std::optional<MetricFeatures> metric = k < board.features.size() ? board.features[k].metric : std::nullopt;
      ObjectRecord record = toRecord(seg.objects[k], k < board.classes.size() ? board.classes[k] : "", metric);
      record.container = param(op, "container");
      objects.push_back(record);
    }
    const StoredSegmentation stored = world_.storeSegmentation(toRecord(seg, board.frameId, board.roiId), objects);
    said = "segmentation " + std::to_string(stored.segmentation) + " with " + std::to_string(stored.objects.size()) + " objects";
  } else if (op.action == "expect") {
    const std::string cls = param(op, "class"), colour = param(op, "colour"), where = param(op, "where");
    for (std::size_t k = 0; k < board.classes.size(); ++k) {
      const ObjectFeatures& f = board.features[k];
      if (board.classes[k] != cls || (!colour.empty() && f.colour != colour)) continue;
      said = "a " + f.colour + " " + cls + " is " + where;
      if (f.metric) {
        const auto& m = *f.metric;
        said += " at (" + fixed(m.position.x(), 3) + ", " + fixed(m.position.y(), 3) + ", " + fixed(m.position.z(), 3) +
                ") m, " + fixed(100 * m.height, 1) + " cm high and " + fixed(100 * m.width, 1) + " cm wide";
      }
      if (op.params.value("metric", false) && !f.metric) throw RuntimeFailure("the " + cls + " was not measured in 3D");
      return;
    }
    throw NotFound("no " + (colour.empty() ? "" : colour + " ") + cls + " " + where);
  } else if (op.action == "recall") {
    const std::string cls = param(op, "class");
    const std::optional<StoredInterval> stored = world_.latestIntervalOfClass(cls);
    if (!stored) throw NotFound("no " + cls + " in the World Model yet: run the monitor phase first");
    board.recalled = HueInterval{stored->lo, stored->hi};
    said = "the " + cls + " was stored " + fixed(stored->ageSeconds, 1) + " s ago with interval " +
           toString(*board.recalled) + "; the search starts there";
  } else {
    throw InvalidInput("unknown action '" + op.action + "'");
  }
}

}  // namespace fv
