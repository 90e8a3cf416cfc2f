#include "client/cli/evaluate_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "base/data_paths.hpp"
#include "base/english.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "client/cycle/local_skills.hpp"
#include "client/cli/shape_truth.hpp"
#include "client/reports/output_files.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/segmentation/mask_overlap.hpp"

namespace fv {
namespace {

/// The paper's own Table 1, for comparison.
struct PaperRow { const char* cls; const char* interval; int px; double cm, truthCm; };
constexpr PaperRow kPaper[] = {{"glass", "[97,117]", 91, 14.0, 12.6},
                               {"bottle", "[35,55]", 118, 27.7, 28.0},
                               {"handle", "[0,8]", 111, 18.5, 18.0}};

const PaperRow* paperRow(const std::string& cls) {
  for (const PaperRow& row : kPaper)
    if (cls == row.cls) return &row;
  return nullptr;
}

bool isTarget(const ObjectTruth& o) { return o.cls != "clutter" && o.cls != "tray"; }

/// What is compared with the truth, said in the output.
constexpr const char* kMatching =
    "each target is the segmented object whose mask overlaps its visible truth mask most (IoU above 0.3)";
constexpr const char* kMeasure =
    "height (length for a lying handle) of the box of the object's grouped blobs, in px; in cm from the top "
    "and bottom ends placed in 3D on their own: a curved end (a rim) by its cap's edge points, a straight one "
    "by the band of rows at the box's edge (length: box width at the centroid's depth)";

Evaluation evaluateObject(const ObjectTruth& truth, const CycleResult& cycle, const cv::Size& size) {
  Evaluation e = truthOf(truth);
  const Segmentation& seg = cycle.segmentation;
  double best = 0.3;  // below this IoU the object was not found
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    cv::Mat full = cv::Mat::zeros(size, CV_8UC1);
    seg.objects[k].mask.copyTo(full(seg.roi));
    const double o = intersectionOverUnion(full, truth.maskLeft);
    if (o <= best) continue;
    best = o;
    const ObjectFeatures& f = cycle.features[k];
    e.found = true;
    e.colour = f.colour;
    e.lo = f.interval.lo;
    e.hi = f.interval.hi;
    const bool lying = e.measure == "length";
    e.sizePx = lying ? f.extent.bbox.width : f.extent.bbox.height;
    e.sizeCm = f.metric ? 100.0 * (lying ? f.metric->width : f.metric->height) : 0.0;
  }
  return e;
}

/// The ROI the robot would have: the container found by its model image
/// (DefineROI) where the scene has one on its container; the whole view
/// otherwise (the tray has none). NotFound fails the evaluation: a missed
/// container is a result, not a fallback.
cv::Rect evaluationRoi(const RenderedScene& rendered, const CyclePair& pair, CycleSkills& skills,
                       const CallBudget& budget) {
  const SceneTruth& truth = rendered.truth;
  if (!truth.hasModelImage || truth.containerName.empty()) return cv::Rect({0, 0}, rendered.left.size());
  return skills.fromContainer(pair, truth.containerName, std::nullopt, budget).rect;
}

/// The container's ROI and the cycle on it, by `skills`: in process by the
/// steps of skills/cycle/vision_cycle.hpp, or by the skills of a naming
/// service, which call the same steps.
CycleResult cycleOf(const RenderedScene& rendered, CycleSkills& skills, const CallBudget& budget) {
  const CyclePair pair = skills.adopt(rendered.left, rendered.right, geometryOf(*rendered.calibration));
  const cv::Rect roi = evaluationRoi(rendered, pair, skills, budget);
  // The masks here: they are compared with the truth's.
  CycleSegmentation segmentation = skills.segment(pair, roi, SegmentationOptions{}, Masks::Answered, budget);
  std::vector<ObjectFeatures> features = skills.extract(pair, segmentation, budget);
  return {std::move(segmentation), std::move(features)};
}

std::vector<Evaluation> evaluateWith(const EvaluateRequest& request, CycleSkills& skills, const CallBudget& budget) {
  const std::vector<std::string> scenes = request.scenes.empty() ? builtinSceneNames() : request.scenes;
  const std::vector<std::string> lightings = request.lightings.empty() ? lightingNames() : request.lightings;
  std::vector<Evaluation> out;
  for (const std::string& sceneName : scenes) {
    const Scene scene = loadBuiltinScene(sceneName);
    // Each scene starts without a remembered container pose, on both paths,
    // so the table does not depend on what a server saw before; within a
    // scene, each lighting starts from the last one's pose, as a robot's
    // DefineROI does.
    skills.forgetPose("", budget);
    for (const std::string& lighting : lightings) {
      const RenderedScene rendered = renderScene(scene, lightingByName(lighting));
      const CycleResult cycle = cycleOf(rendered, skills, budget);
      for (const ObjectTruth& object : rendered.truth.objects) {
        if (!isTarget(object)) continue;
        Evaluation e = evaluateObject(object, cycle, rendered.left.size());
        e.scene = sceneName;
        e.lighting = lighting;
        out.push_back(e);
      }
    }
  }
  return out;
}

// --- shapes -------------------------------------------------------------

std::vector<std::string> scenesAndViews(const EvaluateRequest& request) {
  if (!request.scenes.empty()) return request.scenes;
  std::vector<std::string> out;
  for (const std::string& scene : builtinSceneNames()) out.push_back(scene), out.push_back(scene + "@" + kRackView);
  return out;
}

bool reconstructedClass(const std::string& cls) {
  return cls == "bottle" || cls == "glass" || cls == "handle" || cls == "book";
}

// The truth each segmented object shows (its mask's largest overlap, IoU
// above 0.3 as for Table 1), and so the class the scenario would give it.
std::vector<const ObjectTruth*> truthsOf(const CycleResult& cycle, const SceneTruth& truth, const cv::Size& size) {
  std::vector<const ObjectTruth*> out;
  for (const SegmentedObject& o : cycle.segmentation.objects) {
    cv::Mat full = cv::Mat::zeros(size, CV_8UC1);
    o.mask.copyTo(full(cycle.segmentation.roi));
    const ObjectTruth* best = nullptr;
    double bestIou = 0.3;
    for (const ObjectTruth& t : truth.objects)
      if (const double iou = intersectionOverUnion(full, t.maskLeft); iou > bestIou) best = &t, bestIou = iou;
    out.push_back(best);
  }
  return out;
}

ShapeEvaluation compared(const ObjectShape& s, const ObjectTruth& t, const ClassModel& model, const CameraMount& mount) {
  ShapeEvaluation e;
  e.object = t.name, e.cls = t.cls, e.shape = toString(model.shape);
  const TruthShape truth = truthShapeOf(model, t, mount);
  e.truthDimensions = truth.dimensions;
  if (!s.shape) {
    e.failure = s.failure;
    return e;
  }
  const ShapeEstimate& est = *s.shape;
  e.reconstructed = true;
  e.failure = est.outOfRange;
  e.dimensions = est.dimensions;
  e.positionErrorMm = 1000 * cv::norm(est.position - truth.position);
  e.axisErrorDegrees = angleDegrees(est.mainAxis(), truth.mainAxis(model.shape), model.shape == ShapeKind::LyingBar);
  for (std::size_t i = 0; i < truth.featurePoints.size(); ++i)
    e.worstPointErrorMm = std::max(e.worstPointErrorMm, 1000 * cv::norm(est.featurePoints[i] - truth.featurePoints[i]));
  const auto count = [&](double error, double sigma) { ++e.parameters, e.withinTwoSigma += error <= 2 * sigma; };
  for (int i = 0; i < 3; ++i) count(std::abs(est.position[i] - truth.position[i]), est.positionSigma[i]);
  for (std::size_t i = 0; i < est.dimensions.size(); ++i)
    count(std::abs(est.dimensions[i] - truth.dimensions[i]), est.dimensionSigmas[i]);
  count(e.axisErrorDegrees, est.axisSigmaDegrees);
  return e;
}

std::vector<ShapeEvaluation> shapesWith(const EvaluateRequest& request, CycleSkills& skills, const CallBudget& budget) {
  const std::vector<ClassModel> models = loadClassModels(classDir());
  const std::vector<std::string> lightings = request.lightings.empty() ? lightingNames() : request.lightings;
  std::vector<ShapeEvaluation> out;
  for (const std::string& sceneName : scenesAndViews(request)) {
    const Scene scene = loadBuiltinScene(sceneName);
    skills.forgetPose("", budget);
    for (const std::string& lighting : lightings) {
      const RenderedScene rendered = renderScene(scene, lightingByName(lighting));
      CyclePair pair = skills.adopt(rendered.left, rendered.right, geometryOf(*rendered.calibration));
      pair.frame.mount = rendered.truth.mount;
      const cv::Rect roi = evaluationRoi(rendered, pair, skills, budget);
      CycleSegmentation segmentation = skills.segment(pair, roi, SegmentationOptions{}, Masks::Answered, budget);
      std::vector<ObjectFeatures> features = skills.extract(pair, segmentation, budget);
      const CycleResult cycle{segmentation, features};
      const std::vector<const ObjectTruth*> truths = truthsOf(cycle, rendered.truth, rendered.left.size());
      std::vector<std::string> classes;
      for (const ObjectTruth* t : truths) classes.push_back(t && reconstructedClass(t->cls) ? t->cls : "");
      std::vector<ClassModel> wanted;
      for (const std::string& cls : classes)
        if (!cls.empty() && std::none_of(wanted.begin(), wanted.end(), [&](const ClassModel& m) { return m.name == cls; }))
          wanted.push_back(findClassModel(models, cls));
      for (const ObjectShape& s : skills.reconstruct(pair, segmentation, features, classes, wanted, budget)) {
        ShapeEvaluation e = compared(s, *truths.at(s.object), findClassModel(models, s.cls), rendered.truth.mount);
        e.scene = sceneName, e.lighting = lighting;
        out.push_back(std::move(e));
      }
    }
  }
  return out;
}

}  // namespace

std::vector<ShapeEvaluation> evaluateShapes(const EvaluateRequest& request) {
  if (request.address.naming.empty()) {
    LocalSkills inProcess(loadContainerLocator(catalogueDir()));
    return shapesWith(request, inProcess, CallBudget{});
  }
  std::vector<ShapeEvaluation> out;
  withSkills(request.address, "friend-vision-evaluate", [&](SkillDirectory& skills) {
    CorbaSkills distributed(skills);
    out = shapesWith(request, distributed, CallBudget{request.timeoutMs, 3, {}});
  });
  return out;
}

void printShapeTable(const std::vector<ShapeEvaluation>& rows, std::ostream& out) {
  out << "scene          lighting object      shape              origin mm  axis deg  dimensions mm (truth)          "
         "points mm  2-sigma\n";
  int parameters = 0, within = 0, reconstructed = 0;
  for (const ShapeEvaluation& e : rows) {
    char line[320];
    if (!e.reconstructed) {
      std::snprintf(line, sizeof line, "%-14s %-8s %-11s %-18s not reconstructed: %s\n", e.scene.c_str(), e.lighting.c_str(),
                    e.object.c_str(), e.shape.c_str(), e.failure.c_str());
      out << line;
      continue;
    }
    ++reconstructed;
    std::string dims;
    for (std::size_t i = 0; i < e.dimensions.size(); ++i)
      dims += (i ? " " : "") + fixed(1000 * e.dimensions[i], 1) + " (" + fixed(1000 * e.truthDimensions[i], 1) + ")";
    std::snprintf(line, sizeof line, "%-14s %-8s %-11s %-18s %9.1f %9.2f  %-30s %9.1f  %d/%d%s\n", e.scene.c_str(),
                  e.lighting.c_str(), e.object.c_str(), e.shape.c_str(), e.positionErrorMm, e.axisErrorDegrees,
                  dims.c_str(), e.worstPointErrorMm, e.withinTwoSigma, e.parameters,
                  e.failure.empty() ? "" : ("  (" + e.failure + ")").c_str());
    out << line;
    parameters += e.parameters, within += e.withinTwoSigma;
  }
  out << reconstructed << " of " << rows.size() << " objects reconstructed; the truth within 2 sigma for " << within
      << " of " << parameters << " parameters (" << fixed(parameters ? 100.0 * within / parameters : 0.0, 1) << " %)\n"
      << "truth: the renderer's pose and size of each object (camera/simulator, truth.json version 2), in the robot "
         "base's frame of the scene's mount; origin: a standing cylinder's bottom centre, a bar's or a box's centre\n";
}

Evaluation truthOf(const ObjectTruth& truth) {
  Evaluation e;
  e.object = truth.name;
  e.cls = truth.cls;
  e.measure = truth.cls == "handle" ? "length" : "height";
  e.truthCm = 100.0 * (truth.cls == "handle" ? truth.length : truth.height);
  e.truthColour = truth.colour;
  e.distance = truth.centre.z;
  return e;
}

bool isEvaluationTarget(const ObjectTruth& object) { return isTarget(object); }

double Evaluation::errorPercent() const {
  return found && sizeCm > 0 ? 100.0 * (sizeCm - truthCm) / truthCm : NAN;
}

std::vector<Evaluation> evaluateScenes(const EvaluateRequest& request) {
  if (request.address.naming.empty()) {
    LocalSkills inProcess(loadContainerLocator(catalogueDir()));
    return evaluateWith(request, inProcess, CallBudget{});
  }
  std::vector<Evaluation> out;
  withSkills(request.address, "friend-vision-evaluate", [&](SkillDirectory& skills) {
    CorbaSkills distributed(skills);
    out = evaluateWith(request, distributed, CallBudget{request.timeoutMs, 3, {}});
  });
  return out;
}

nlohmann::json toJson(const std::vector<Evaluation>& results) {
  nlohmann::json rows = nlohmann::json::array();
  int within = 0, measured = 0;
  double worst = 0;
  for (const Evaluation& e : results) {
    nlohmann::json row = {{"scene", e.scene},     {"lighting", e.lighting}, {"object", e.object},
                          {"class", e.cls},       {"found", e.found},       {"measure", e.measure},
                          {"distance_m", e.distance},
                          {"truth", {{"color", e.truthColour}, {"height_cm", e.truthCm}}}};
    if (e.found) {
      row["color"] = e.colour;
      row["interval"] = {e.lo, e.hi};
      row["height_px"] = e.sizePx;
      row["height_cm"] = e.sizeCm;
      if (!std::isnan(e.errorPercent())) {
        row["error_percent"] = e.errorPercent();
        ++measured;
        within += std::abs(e.errorPercent()) <= 3.0;
        row["within_3_percent"] = std::abs(e.errorPercent()) <= 3.0;
        worst = std::max(worst, std::abs(e.errorPercent()));
      }
    }
    if (const PaperRow* p = paperRow(e.cls))
      row["paper"] = {{"interval", p->interval}, {"height_px", p->px}, {"height_cm", p->cm}, {"truth_cm", p->truthCm}};
    rows.push_back(row);
  }
  return {{"objects", rows},
          {"summary", {{"objects", results.size()}, {"measured", measured}, {"within_3_percent", within},
                       {"max_error_percent", worst}, {"matching", kMatching}, {"measure", kMeasure}}}};
}

void runEvaluate(const EvaluateRequest& request, std::ostream& out) {
  if (request.shapes) {
    printShapeTable(evaluateShapes(request), out);
    return;
  }
  const std::vector<Evaluation> results = evaluateScenes(request);
  if (!request.jsonFile.empty()) {
    OutputFiles files;
    files.stageText(request.jsonFile, toJson(results).dump() + "\n");
    files.commit();
  }
  if (request.json) {
    out << toJson(results).dump() << "\n";
    return;
  }
  printEvaluationTable(results, out);
}

void printEvaluationTable(const std::vector<Evaluation>& results, std::ostream& out) {
  const nlohmann::json j = toJson(results);
  out << "scene    lighting object      colour   interval   px    cm      truth cm  error   paper (interval, px, cm / truth cm)\n";
  for (const Evaluation& e : results) {
    char line[256];
    const PaperRow* p = paperRow(e.cls);
    const std::string paper = p ? std::string(p->interval) + " " + std::to_string(p->px) + "px " + fixed(p->cm, 1) +
                                      " / " + fixed(p->truthCm, 1)
                                : "-";
    if (!e.found) {
      std::snprintf(line, sizeof line, "%-8s %-8s %-12s not found                                %-8s  %s\n",
                    e.scene.c_str(), e.lighting.c_str(), e.object.c_str(), fixed(e.truthCm, 1).c_str(), paper.c_str());
    } else {
      const std::string interval = "[" + std::to_string(e.lo) + "," + std::to_string(e.hi) + "]";
      const std::string error = std::isnan(e.errorPercent()) ? "-" : fixed(e.errorPercent(), 1) + "%";
      std::snprintf(line, sizeof line, "%-8s %-8s %-12s %-8s %-10s %-5d %-7s %-9s %-7s %s\n", e.scene.c_str(),
                    e.lighting.c_str(), e.object.c_str(), e.colour.c_str(), interval.c_str(), e.sizePx,
                    e.sizeCm > 0 ? fixed(e.sizeCm, 1).c_str() : "-", fixed(e.truthCm, 1).c_str(), error.c_str(),
                    paper.c_str());
    }
    out << line;
  }
  const auto& s = j["summary"];
  out << s["within_3_percent"].get<int>() << " of " << s["measured"].get<int>() << " measured objects within 3% of the truth ("
      << s["objects"].get<std::size_t>() << " targets); largest error " << fixed(s["max_error_percent"].get<double>(), 1)
      << "%\n"
      << "matching: " << kMatching << "\nmeasure: " << kMeasure << "\n";
}

}  // namespace fv
