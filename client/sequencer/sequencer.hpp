#pragma once
// The Sequencer: MASSiVE's discrete-event controller. It runs a scenario's
// phases operation by operation, calling the skills through one seam
// (client/cycle/cycle_skills.hpp: over CORBA or in process), follows the events each operation
// ends with (success, failure, timeout) to the next, spends retry budgets,
// prints every event as it happens, and writes every event and result to
// the World Model, which later phases and scenarios read back.
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "client/sequencer/scenario.hpp"
#include "client/cycle/cycle_skills.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {

/// What a phase's operations hand each other (sequencer.cpp).
struct Blackboard;

struct PhaseReport {
  std::string phase;
  Outcome outcome = Outcome::Failed;
  std::string answer;  ///< the expect operation's sentence, or why it failed
};

struct RunReport {
  RowId run = 0;
  bool succeeded = false;
  std::vector<PhaseReport> phases;
};

class Sequencer {
 public:
  Sequencer(const Scenario& scenario, CycleSkills& skills, WorldModel& world, std::ostream& progress);
  /// Runs one phase, or all in order (`phase` empty), stopping at the first
  /// that fails. InvalidInput from a skill (bad arguments: a scenario or
  /// configuration error, not a fault) stops the run with its reason.
  RunReport run(const std::string& phase = {});
  /// Told of every event as it is logged, besides `progress` (the web HMI
  /// streams them to the page): operation id, kind, detail.
  using Listener = std::function<void(const std::string&, EventKind, const std::string&)>;
  void onEvent(Listener listener) { listener_ = std::move(listener); }

 private:
  struct PhaseIds {
    RowId run, phase;
  };
  PhaseReport runPhase(const Phase& phase, RowId run);
  /// The operation with its retries: the event it ends with.
  OperationEvent runOperation(const Operation& op, Blackboard& board, PhaseIds ids, std::string& lastFailure);
  /// One attempt, logged; InvalidInput goes through (the scenario stops).
  OperationEvent attemptOperation(const Operation& op, Blackboard& board, PhaseIds ids, std::string& lastFailure);
  /// Where a phase goes when `op` found its pair gone (FrameLost): back to
  /// the operation that took it, a few times, then `op`'s failure.
  std::string afterLostFrame(const Operation& op, const Blackboard& board, PhaseIds ids, int reacquisitions,
                             std::string& lastFailure);
  void perform(const Operation& op, Blackboard& board, RowId run, RowId phase);
  void log(RowId run, RowId phase, EventKind kind, const std::string& operation, const std::string& detail);
  /// Logs a World Model failure, printing it only when the file cannot take it either.
  void logBesideBrokenStore(PhaseIds ids, const std::string& operation, const std::string& why);

  const Scenario& scenario_;
  CycleSkills& skills_;
  WorldModel& world_;
  std::ostream& progress_;
  Listener listener_;
};

}  // namespace fv
