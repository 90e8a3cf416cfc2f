#include "base/yaml_reader.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "base/errors.hpp"

namespace fv {
namespace {

/// Whether OpenCV's reader gets to the end of `path` within `deadline`,
/// tried in a child process (what it makes of the file does not matter
/// here: the real open says that).
bool parsesWithin(const std::string& path, std::chrono::milliseconds deadline) {
  const pid_t child = ::fork();
  if (child < 0) return true;  // no process to spare: open it as before
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a parent stopped while it reads takes it along
    if (::getppid() == 1) ::_exit(0);
    try {
      cv::FileStorage storage(path, cv::FileStorage::READ);
    } catch (...) {
    }
    ::_exit(0);
  }
  const auto until = std::chrono::steady_clock::now() + deadline;
  int status = 0;
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= until) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

std::chrono::milliseconds yamlDeadline() {
  if (const char* text = std::getenv("FRIEND_VISION_YAML_DEADLINE_MS")) {
    char* end = nullptr;
    const long ms = std::strtol(text, &end, 10);
    if (end != text && *end == '\0' && ms >= 100 && ms <= 600000) return std::chrono::milliseconds(ms);
  }
  return std::chrono::milliseconds(5000);
}

cv::FileStorage openYaml(const std::string& path, const std::string& kind) {
  // Checked first so the message is ours, not OpenCV's log line on stderr.
  if (!std::filesystem::is_regular_file(path)) throw InvalidInput(kind + " '" + path + "' cannot be read");
  const std::chrono::milliseconds deadline = yamlDeadline();
  if (!parsesWithin(path, deadline))
    throw InvalidInput(kind + " '" + path + "' is not valid YAML: OpenCV's reader did not get to its end within " +
                       std::to_string(deadline.count()) + " ms");
  cv::FileStorage storage;
  try {
    storage.open(path, cv::FileStorage::READ);
  } catch (const std::exception& e) {
    // cv::Exception, and std::length_error from OpenCV's parser on a
    // crafted file.
    throw InvalidInput(kind + " '" + path + "' is not valid YAML: " + e.what());
  }
  if (!storage.isOpened()) throw InvalidInput(kind + " '" + path + "' cannot be read");
  return storage;
}

}  // namespace fv
