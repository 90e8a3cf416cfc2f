#pragma once
// What the integration tests of a real server share: a private omniNames
// on a free loopback port, one `friend-vision serve` with the test's
// arguments on it, and a client ORB of the test's own to call it. Every
// process is stopped by its pid when this goes.
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "idl/corba/orb_runtime.hpp"

namespace fv::test {

class ServedSkills {
 public:
  /// `name` names the scratch folder; `args` follow `serve --naming NS`,
  /// "{scratch}" in them replaced by that folder (e.g. "{scratch}/world.db").
  ServedSkills(const std::string& name, const std::vector<std::string>& args,
               std::chrono::seconds readyWithin = std::chrono::seconds(60))
      : scratch_(std::make_unique<ScratchDir>(name)),
        naming_(std::make_unique<NamingService>(scratch_->path() / "names")),
        readyWithin_(readyWithin) {
    start(args);
  }
  ~ServedSkills() {
    server_.stop();
    if (!CORBA::is_nil(orb_)) orb_->destroy();
  }
  ServedSkills(const ServedSkills&) = delete;
  ServedSkills& operator=(const ServedSkills&) = delete;

  /// Stops the server by its pid and starts another with `args`: a restart.
  void restartServer(const std::vector<std::string>& args) {
    server_.stop();
    start(args);
  }
  bool ready() const { return !readyLine_.empty(); }
  /// The server's READY line, "" when it did not start.
  const std::string& readyLine() const { return readyLine_; }
  std::string address() const { return naming_->address(); }
  const std::filesystem::path& scratch() const { return scratch_->path(); }
  ChildProcess& server() { return server_; }
  NamingService& naming() { return *naming_; }
  CliRun cli(const std::string& args) const { return runCli(args, scratch_->path()); }

  /// The client ORB (made at the first call; one per process).
  CORBA::ORB_ptr orb(unsigned long callTimeoutMs = 30000) {
    if (CORBA::is_nil(orb_)) {
      corba::OrbConfig config;
      config.naming = naming_->address();
      config.callTimeoutMs = callTimeoutMs;
      orb_ = corba::initOrb(config, "test");
    }
    return orb_.in();
  }
  /// The skill (or "WorldModel") the server bound under the root FRIEND.
  template <class T>
  typename T::_ptr_type resolve(const std::string& skill) {
    CORBA::Object_var object = corba::resolvePath(
        orb(), skill == "WorldModel" ? corba::worldModelPath("FRIEND") : corba::skillPath("FRIEND", skill));
    return T::_narrow(object);
  }

 private:
  void start(const std::vector<std::string>& args) {
    std::vector<std::string> command{FV_CLI, "serve", "--naming", naming_->address()};
    for (std::string arg : args) {
      if (const auto at = arg.find("{scratch}"); at != std::string::npos) arg.replace(at, 9, scratch_->path().string());
      command.push_back(arg);
    }
    server_ = ChildProcess(command, (scratch_->path() / ("serve-" + std::to_string(++starts_) + ".log")).string());
    readyLine_ = server_.waitForLine("READY", readyWithin_);
  }

  std::unique_ptr<ScratchDir> scratch_;
  std::unique_ptr<NamingService> naming_;
  std::chrono::seconds readyWithin_;
  ChildProcess server_;
  std::string readyLine_;
  int starts_ = 0;
  CORBA::ORB_var orb_ = CORBA::ORB::_nil();
};

}  // namespace fv::test
