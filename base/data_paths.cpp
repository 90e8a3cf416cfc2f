#include "base/data_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "base/errors.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

const char* nonEmptyEnv(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

}  // namespace

std::string shareDir() {
  constexpr const char* kVariable = "FRIEND_VISION_SHARE";
  if (const char* explicitDir = nonEmptyEnv(kVariable)) {
    std::error_code ec;
    if (fs::is_directory(explicitDir, ec)) return explicitDir;
    throw RuntimeFailure(std::string("data folder: ") + kVariable + "='" + explicitDir +
                         "' is not a folder");
  }
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw RuntimeFailure(std::string("data folder: cannot tell where the program is (/proc/self/exe: ") +
                         ec.message() + "); set " + kVariable);
  const fs::path bin = program.parent_path();
  const fs::path candidates[] = {bin / "share" / "friend-vision",
                                 (bin / ".." / "share" / "friend-vision").lexically_normal()};
  std::string tried;
  for (const fs::path& dir : candidates) {
    if (fs::is_directory(dir, ec)) return dir.string();
    tried += (tried.empty() ? "" : ", ") + dir.string();
  }
  throw RuntimeFailure("data folder: expected share/friend-vision beside or above the program, found none of " +
                       tried + " (" + kVariable + " is not set)");
}

std::string catalogueDir() { return (fs::path(shareDir()) / "containers").string(); }

std::string classDir() { return (fs::path(shareDir()) / "classes").string(); }

std::string scenarioDir() { return (fs::path(shareDir()) / "scenarios").string(); }

std::string sceneDir() {
  if (const char* dir = nonEmptyEnv("FRIEND_VISION_SCENES")) return dir;
  return (fs::path(shareDir()) / "scenes").string();
}

std::string sampleDir() {
  if (const char* dir = nonEmptyEnv("FRIEND_VISION_DATA")) return dir;
  std::error_code ec;
  if (fs::is_directory(FV_SAMPLE_DIR, ec)) return FV_SAMPLE_DIR;
  // An installed robot has no setup cache: the catalogue's model images
  // were copied beside the other data when the package was built.
  return (fs::path(shareDir()) / "models").string();
}

}  // namespace fv
