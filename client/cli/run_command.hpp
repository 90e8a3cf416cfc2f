#pragma once
// `friend-vision run SCENARIO`: the Sequencer on the skills of a naming
// service, with the World Model file.
#include <iosfwd>
#include <string>

#include "client/skill_client/skills_address.hpp"
#include "worldmodel/world_model.hpp"

namespace CLI { class App; }

namespace fv {

struct RunRequest {
  std::string scenario;  ///< name of a shipped scenario, or a file
  std::string phase;     ///< empty: every phase in order
  SkillsAddress address;  ///< the naming service, and how its skills are healed
  std::string db = "friend-vision.db";
  RetentionPolicy retention;  ///< what the World Model keeps of its looks
};

/// Returns true when the run succeeded. InvalidInput for a bad scenario or
/// configuration; RuntimeFailure when the naming service is unreachable.
bool runScenario(const RunRequest& request, std::ostream& out);

void addRunCommand(CLI::App& app);

}  // namespace fv
