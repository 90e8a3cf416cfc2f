#include "client/sequencer/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "skills/features/object_features.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void bad(const std::string& file, const std::string& what) {
  throw InvalidInput("scenario " + file + ": " + what);
}

std::string required(const nlohmann::json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string() || j[key].get<std::string>().empty())
    bad(file, where + " needs a non-empty string '" + key + "'");
  return j[key].get<std::string>();
}

/// `key` of `j` as a whole number of `lo` to `hi`, or `fallback` when it
/// is absent; text, a fraction or a number past the range is refused before
/// it is converted (a float of 1e102 as an int was undefined, scripts/fuzz).
int wholeNumber(const nlohmann::json& j, const char* key, int fallback, int lo, int hi, const std::string& file,
                const std::string& where) {
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j[key];
  const double x = v.is_number() ? v.get<double>() : std::nan("");
  if (!(x >= lo && x <= hi) || x != std::floor(x))
    bad(file, where + ": " + key + " must be a whole number of " + std::to_string(lo) + " to " + std::to_string(hi) +
                  ", got " + v.dump().substr(0, 40));
  return static_cast<int>(x);
}

/// The operation's own parameters that the Sequencer reads, each of its type.
void checkParameters(const nlohmann::json& j, const std::string& file, const std::string& where) {
  for (const char* key : {"container", "class", "colour", "mode", "seed", "where"})
    if (j.contains(key) && !j[key].is_string()) bad(file, where + ": " + key + " must be a string");
  for (const char* key : {"metric", "grasp"})
    if (j.contains(key) && !j[key].is_boolean()) bad(file, where + ": " + key + " must be true or false");
  // A hue interval's width travels as a short; the skill says which are
  // valid (SweepSpec), as for any caller.
  wholeNumber(j, "width", 20, -32768, 32767, file, where);
}

OperationEvent eventFromString(const std::string& text, const std::string& file, const std::string& where) {
  if (text == "success") return OperationEvent::Success;
  if (text == "failure") return OperationEvent::Failure;
  if (text == "timeout") return OperationEvent::Timeout;
  bad(file, where + ": unknown event '" + text + "' (events: success, failure, timeout)");
}

Operation parseOperation(const nlohmann::json& j, const std::string& file, const std::string& phase) {
  Operation op;
  op.id = required(j, "id", file, "an operation of phase '" + phase + "'");
  const std::string where = "operation '" + op.id + "' of phase '" + phase + "'";
  op.action = required(j, "do", file, where);
  if (std::find(knownActions().begin(), knownActions().end(), op.action) == knownActions().end())
    bad(file, where + ": unknown action '" + op.action + "'");
  op.timeoutMs = wholeNumber(j, "timeout_ms", op.timeoutMs, 1, 3600000, file, where);
  op.retries = wholeNumber(j, "retries", op.retries, 0, 100, file, where);
  checkParameters(j, file, where);
  if (!j.contains("next") || !j["next"].is_object()) bad(file, where + " needs 'next' (event -> operation)");
  for (const auto& [event, target] : j["next"].items()) op.next[eventFromString(event, file, where)] = target.get<std::string>();
  if (!op.next.count(OperationEvent::Success)) bad(file, where + " says nothing of what follows success");
  op.params = j;
  return op;
}

Phase parsePhase(const nlohmann::json& j, const std::string& file) {
  Phase phase;
  phase.name = required(j, "name", file, "a phase");
  phase.question = j.value("question", "");
  phase.start = required(j, "start", file, "phase '" + phase.name + "'");
  for (const nlohmann::json& o : j.value("operations", nlohmann::json::array())) {
    Operation op = parseOperation(o, file, phase.name);
    if (!phase.operations.emplace(op.id, op).second) bad(file, "phase '" + phase.name + "' has two operations '" + op.id + "'");
  }
  if (!phase.operations.count(phase.start)) bad(file, "phase '" + phase.name + "' starts at '" + phase.start + "', which it does not define");
  for (const auto& [id, op] : phase.operations)
    for (const auto& [event, target] : op.next)
      if (target != kSucceed && target != kFail && !phase.operations.count(target))
        bad(file, "operation '" + id + "' of phase '" + phase.name + "' leads on " + toString(event) + " to '" + target +
                      "', which the phase does not define");
  return phase;
}

ObjectClass parseClass(const nlohmann::json& j, const std::string& file) {
  ObjectClass c;
  c.name = required(j, "name", file, "a class");
  c.colour = required(j, "colour", file, "class '" + c.name + "'");
  c.measure = j.contains("length_cm") ? "length" : "height";
  const nlohmann::json range = j.value(c.measure + "_cm", nlohmann::json::array());
  if (!range.is_array() || range.size() != 2) bad(file, "class '" + c.name + "' needs height_cm or length_cm as [min, max]");
  c.minCm = range[0].get<double>();
  c.maxCm = range[1].get<double>();
  if (!(c.minCm > 0 && c.maxCm > c.minCm)) bad(file, "class '" + c.name + "' has an empty size range");
  return c;
}

}  // namespace

const char* toString(OperationEvent event) {
  switch (event) {
    case OperationEvent::Success: return "success";
    case OperationEvent::Failure: return "failure";
    case OperationEvent::Timeout: return "timeout";
  }
  return "?";
}

const Operation& Phase::operation(const std::string& id) const { return operations.at(id); }

const Phase& Scenario::phase(const std::string& wanted) const {
  std::string known;
  for (const Phase& p : phases) {
    if (p.name == wanted) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw InvalidInput("scenario '" + name + "' has no phase '" + wanted + "' (phases: " + known + ")");
}

const std::vector<std::string>& knownActions() {
  static const std::vector<std::string> actions{"acquire", "roi.container", "roi.full", "segment", "features",
                                                "classify", "reconstruct", "store", "expect", "recall"};
  return actions;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("scenario file " + path + " cannot be read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    bad(path, std::string("not valid JSON: ") + e.what());
  }
  Scenario s;
  s.file = path;
  try {
    s.name = required(j, "scenario", path, "the file");
    s.description = j.value("description", "");
    for (const nlohmann::json& c : j.value("classes", nlohmann::json::array())) s.classes.push_back(parseClass(c, path));
    for (const nlohmann::json& p : j.value("phases", nlohmann::json::array())) s.phases.push_back(parsePhase(p, path));
  } catch (const nlohmann::json::exception& e) {
    bad(path, std::string("a value of the wrong type: ") + e.what());
  }
  if (s.phases.empty()) bad(path, "has no phases");
  return s;
}

namespace {

std::vector<fs::path> shippedScenarioFiles(const std::string& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::string scenarioPath(const std::string& nameOrPath) {
  if (fs::exists(nameOrPath)) return nameOrPath;
  const std::string folder = scenarioDir();
  const fs::path shipped = fs::path(folder) / (nameOrPath + ".json");
  if (fs::exists(shipped)) return shipped.string();
  std::string known;
  for (const fs::path& file : shippedScenarioFiles(folder)) known += (known.empty() ? "" : ", ") + file.stem().string();
  throw InvalidInput("no scenario '" + nameOrPath + "' (shipped: " + known + ")");
}

std::vector<Scenario> shippedScenarios() {
  std::vector<Scenario> out;
  for (const fs::path& file : shippedScenarioFiles(scenarioDir())) out.push_back(loadScenario(file.string()));
  return out;
}

bool sizeFits(const ObjectClass& c, double metres) { return 100 * metres >= c.minCm && 100 * metres <= c.maxCm; }

std::string classOf(const ObjectFeatures& f, const std::vector<ObjectClass>& classes) {
  for (const ObjectClass& c : classes) {
    const double metres = !f.metric ? 0.0 : c.measure == "length" ? f.metric->width : f.metric->height;
    if (c.colour == f.colour && sizeFits(c, metres)) return c.name;
  }
  return "";
}

const ObjectClass* classByColour(const ObjectFeatures& f, const std::vector<ObjectClass>& classes) {
  for (const ObjectClass& c : classes)
    if (c.colour == f.colour) return &c;
  return nullptr;
}

}  // namespace fv
