#pragma once
// /etc/friend-vision/friend-vision.conf: the one configuration of an
// installed robot (docs/install.md). `KEY = VALUE`, one a line, '#' starts a
// comment. A key is the long option it stands for (naming, root, source,
// calibration, db, db-max-pages, keep-days, keep-looks, min-free-mb), or
// endpoint.<Skill> for `serve --skills <Skill>`'s --endpoint. The options
// of a command line override it.
#include <map>
#include <string>

namespace CLI { class App; }

namespace fv {

struct RetentionPolicy;

struct ConfigFile {
  std::string path;                          ///< empty: none was read
  std::map<std::string, std::string> values; ///< key -> value, as written

  /// The value of `key`, or "" when the file does not set it.
  std::string get(const std::string& key) const;
};

/// Where the configuration is: $FRIEND_VISION_CONFIG when set (empty: no
/// file at all), else /etc/friend-vision/friend-vision.conf.
std::string defaultConfigPath();

/// Reads `path`. InvalidInput naming the file and line for a line that is
/// not KEY = VALUE, an unknown key (listing the known ones) or a key given
/// twice; RuntimeFailure when the file cannot be read. When `optional` and
/// the file does not exist, an empty ConfigFile.
ConfigFile loadConfig(const std::string& path, bool optional);

/// The file given by `--config FILE` (or `--config=FILE`) anywhere in argv,
/// which must exist, else defaultConfigPath() when it exists.
ConfigFile configFromArguments(int argc, char** argv);

/// Makes every value of `config` the default of the option of that name of
/// the commands that talk to an installation (serve, run, ask, click,
/// evaluate, query, doctor): a required option the file sets is not
/// required, and one given on the command line wins.
void applyConfig(CLI::App& app, const ConfigFile& config);

/// --keep-days and --keep-looks (config keys keep-days, keep-looks) of the
/// commands that write a World Model (serve, run).
void addRetentionOptions(CLI::App& command, RetentionPolicy& retention);

}  // namespace fv
