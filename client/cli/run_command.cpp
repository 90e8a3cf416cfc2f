#include "client/cli/run_command.hpp"

#include <chrono>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "client/cli/config_file.hpp"
#include "client/cli/client_options.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/sequencer/scenario.hpp"
#include "client/sequencer/sequencer.hpp"
#include "idl/corba/orb_runtime.hpp"

namespace fv {

bool runScenario(const RunRequest& request, std::ostream& out) {
  const Scenario scenario = loadScenario(scenarioPath(request.scenario));
  if (!request.phase.empty()) scenario.phase(request.phase);  // fails early on an unknown phase
  WorldModelOptions worldOptions;
  worldOptions.retention = request.retention;
  WorldModel world(request.db, worldOptions);
  bool succeeded = false;
  withSkills(request.address, "friend-vision-run", [&](SkillDirectory& skills) {
    CorbaSkills calls(skills);
    Sequencer sequencer(scenario, calls, world, out);
    const RunReport report = sequencer.run(request.phase);
    succeeded = report.succeeded;
    out << "run " << report.run << " " << (succeeded ? "succeeded" : "failed") << "; World Model: " << request.db << "\n";
  });
  return succeeded;
}

void addRunCommand(CLI::App& app) {
  auto request = std::make_shared<RunRequest>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario's phases on the skills of a naming service");
  cmd->add_option("SCENARIO", request->scenario, "serve-a-drink, library, prepare-a-meal, or a scenario file")->required();
  cmd->add_option("--phase", request->phase, "one phase only (default: all in order)");
  addSkillsAddressOptions(*cmd, request->address);
  cmd->add_option("--db", request->db, "World Model file")->capture_default_str();
  addRetentionOptions(*cmd, request->retention);
  cmd->callback([request] {
    if (!runScenario(*request, std::cout)) throw RuntimeFailure("scenario " + request->scenario + " failed");
  });
}

}  // namespace fv
