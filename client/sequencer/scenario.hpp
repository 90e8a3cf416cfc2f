#pragma once
// Task knowledge as data: a scenario file per scenario, its phases, their
// operations and the events that follow each (success, failure, timeout),
// retry budgets and fallbacks. The Sequencer (client/sequencer/sequencer.hpp) is the
// discrete-event controller that runs them. Format: docs/operations.md.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fv {

/// An operation's outcome, the events of the discrete-event controller.
enum class OperationEvent { Success, Failure, Timeout };
const char* toString(OperationEvent event);

/// Where an event leads: another operation's id, or one of these.
inline constexpr const char* kSucceed = "succeed";
inline constexpr const char* kFail = "fail";

struct Operation {
  std::string id;
  std::string action;         ///< acquire, roi.container, roi.full, segment, ...
  nlohmann::json params;      ///< the operation's own keys (container, mode, ...)
  int timeoutMs = 10000;      ///< per remote call
  int retries = 0;            ///< extra attempts after a failure or timeout
  std::map<OperationEvent, std::string> next;
};

struct Phase {
  std::string name, question, start;
  std::map<std::string, Operation> operations;
  const Operation& operation(const std::string& id) const;
};

/// What an object of a class looks like: its colour and a metric size range.
struct ObjectClass {
  std::string name, colour;
  std::string measure;  ///< "height" or "length"
  double minCm = 0, maxCm = 0;
};

struct ObjectFeatures;
/// The first of `classes` whose colour and size range fit `f`, "" for none
/// (the Sequencer's classify, and the load benchmark's Sequencer-like clients).
std::string classOf(const ObjectFeatures& f, const std::vector<ObjectClass>& classes);

/// The first of `classes` of `f`'s colour whatever its size, nullptr for
/// none: what an object may be when its features' size cannot tell (a
/// bottle half hidden behind a glass from the rack; the box of rows a
/// tilted camera sees is not the height along the robot's vertical).
const ObjectClass* classByColour(const ObjectFeatures& f, const std::vector<ObjectClass>& classes);

/// Whether `metres` lies in `c`'s size range.
bool sizeFits(const ObjectClass& c, double metres);

struct Scenario {
  std::string name, description, file;
  std::vector<ObjectClass> classes;
  std::vector<Phase> phases;
  /// InvalidInput naming the phases there are.
  const Phase& phase(const std::string& name) const;
};

/// The actions the Sequencer knows.
const std::vector<std::string>& knownActions();

/// Loads and checks a scenario: every action known, every event's target an
/// operation of the phase or succeed/fail, every phase's start defined.
/// InvalidInput naming the file and what is wrong.
Scenario loadScenario(const std::string& path);

/// A scenario by name from the shipped folder (fv::scenarioDir(), a copy of
/// client/sequencer/scenarios beside the program), or a path.
std::string scenarioPath(const std::string& nameOrPath);

/// Every scenario of the shipped folder, loaded, in name order (what a
/// client that must not read arbitrary files, the web HMI, may run).
std::vector<Scenario> shippedScenarios();

}  // namespace fv
