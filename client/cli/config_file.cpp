#include "client/cli/config_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <CLI/CLI.hpp>

#include "base/errors.hpp"
#include "server/serve.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

constexpr const char* kSystemConfig = "/etc/friend-vision/friend-vision.conf";

const std::set<std::string>& optionKeys() {
  static const std::set<std::string> keys{"naming",    "root",      "source",     "calibration", "db",
                                          "db-max-pages", "keep-days", "keep-looks", "min-free-mb",
                                          "allow-servers"};
  return keys;
}

bool isEndpointKey(const std::string& key) {
  const std::string prefix = "endpoint.";
  if (key.rfind(prefix, 0) != 0) return false;
  const auto& skills = servableSkills();
  return std::find(skills.begin(), skills.end(), key.substr(prefix.size())) != skills.end();
}

std::string knownKeys() {
  std::string list;
  for (const std::string& k : optionKeys()) list += k + ", ";
  return list + "endpoint.<Skill> (" + [] {
    std::string skills;
    for (const std::string& s : servableSkills()) skills += (skills.empty() ? "" : ", ") + s;
    return skills;
  }() + ")";
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/// The commands whose options the file sets; others (segment, measure, ...)
/// work on files named on their command line.
const std::set<std::string>& configuredCommands() {
  static const std::set<std::string> commands{"serve", "run", "ask", "click", "evaluate", "query", "doctor"};
  return commands;
}

}  // namespace

std::string ConfigFile::get(const std::string& key) const {
  const auto found = values.find(key);
  return found == values.end() ? std::string() : found->second;
}

std::string defaultConfigPath() {
  if (const char* path = std::getenv("FRIEND_VISION_CONFIG")) return path;
  return kSystemConfig;
}

ConfigFile loadConfig(const std::string& path, bool optional) {
  ConfigFile config;
  if (path.empty() || (optional && !std::filesystem::exists(path))) return config;
  std::ifstream in(path);
  if (!in) throw RuntimeFailure("config file '" + path + "' cannot be read");
  config.path = path;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text = trimmed(line.substr(0, line.find('#')));
    if (text.empty()) continue;
    const std::string where = "config file '" + path + "' line " + std::to_string(number);
    const auto equals = text.find('=');
    if (equals == std::string::npos) throw InvalidInput(where + ": expected KEY = VALUE, got '" + text + "'");
    const std::string key = trimmed(text.substr(0, equals)), value = trimmed(text.substr(equals + 1));
    if (!optionKeys().count(key) && !isEndpointKey(key))
      throw InvalidInput(where + ": unknown key '" + key + "' (known: " + knownKeys() + ")");
    if (!config.values.emplace(key, value).second) throw InvalidInput(where + ": '" + key + "' is set twice");
  }
  return config;
}

ConfigFile configFromArguments(int argc, char** argv) {
  const std::string flag = "--config";
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == flag) {
      if (k + 1 >= argc) throw InvalidInput("--config needs a FILE");
      return loadConfig(argv[k + 1], false);
    }
    if (arg.rfind(flag + "=", 0) == 0) return loadConfig(arg.substr(flag.size() + 1), false);
  }
  return loadConfig(defaultConfigPath(), true);
}

void applyConfig(CLI::App& app, const ConfigFile& config) {
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    if (!configuredCommands().count(command->get_name())) continue;
    for (const auto& [key, value] : config.values) {
      CLI::Option* option = command->get_option_no_throw("--" + key);
      if (!option || value.empty()) continue;
      try {
        option->default_val(value);
      } catch (const CLI::Error& e) {
        throw InvalidInput("config file '" + config.path + "': " + key + " = '" + value + "': " + e.what());
      }
      option->required(false);
    }
  }
}

void addRetentionOptions(CLI::App& command, RetentionPolicy& retention) {
  const char* group = "Retention";
  command.add_option("--keep-days", retention.keepDays, "World Model: drop looks older than this many days (0: none)")
      ->check(CLI::Range(0.0, 36500.0))->capture_default_str()->group(group);
  command.add_option("--keep-looks", retention.keepLooks, "World Model: keep only this many looks per container (0: all)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40))->capture_default_str()->group(group);
}

}  // namespace fv
