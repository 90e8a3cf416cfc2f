#include "client/cli/doctor_command.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "camera/calibration.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/interface_version.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "server/serve.hpp"
#include "worldmodel/schema.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;

/// The checks of the naming service and what is bound in it; they need an ORB.
class RemoteChecks {
 public:
  RemoteChecks(const DoctorRequest& request, std::vector<DoctorCheck>& checks) : request_(request), checks_(checks) {
    corba::OrbConfig config;
    config.naming = request.naming;
    config.callTimeoutMs = static_cast<unsigned long>(request.timeoutMs);
    orb_ = corba::initOrb(config, "friend-vision-doctor");
  }
  ~RemoteChecks() { orb_->destroy(); }

  /// False when it does not answer: nothing bound in it can be checked.
  bool namingService() {
    try {
      CosNaming::NamingContext_var root = corba::namingRoot(orb_);
      root->_non_existent();
      add("naming service", true, request_.naming + " answers");
      return true;
    } catch (const std::exception& e) {
      add("naming service", false, request_.naming + " does not answer (" + e.what() +
                                       "); is friend-vision-names.service running?");
    } catch (const CORBA::SystemException& e) {
      add("naming service", false, request_.naming + " does not answer (" + e._name() +
                                       "); is friend-vision-names.service running?");
    }
    return false;
  }

  /// Whether `skill` is bound and its server answers.
  bool skill(const std::string& skill) {
    const auto path = skill == "WorldModel" ? corba::worldModelPath(request_.root) : corba::skillPath(request_.root, skill);
    const std::string name = corba::joinPath(path);
    const std::string unit = "friend-vision-serve@" + skill + ".service";
    try {
      CORBA::Object_var object = corba::resolvePath(orb_, path);
      if (object->_non_existent()) {
        add(name, false, "bound, but its server no longer has the object; restart " + unit);
        return false;
      }
      corba::requireInterfaceVersion(object, corba::repositoryIdOf(skill).c_str(), name);
      add(name, true, "bound, its server answers");
      return true;
    } catch (const NotFound&) {
      add(name, false, "not bound in the naming service; start " + unit);
    } catch (const CORBA::SystemException& e) {
      add(name, false, std::string("bound, but its server does not answer (") + e._name() + "); is " + unit +
                           " running?");
    } catch (const std::exception& e) {
      add(name, false, e.what());
    }
    return false;
  }

  /// A pair from AcquireStereo: the camera (or the synthetic source) works.
  std::optional<AcquiredPair> camera() {
    const std::string what = request_.source.rfind("synthetic", 0) == 0 ? "camera (synthetic source)" : "camera";
    try {
      SkillDirectory skills(orb_, request_.root);
      skills.healWithin(std::chrono::milliseconds(0));  // doctor reports what it finds now, it does not wait
      const std::string description = skills.call<V::AcquireStereo>(
          "AcquireStereo", request_.timeoutMs, 1,
          [](V::AcquireStereo_ptr s) { return std::string(CORBA::String_var(s->sourceDescription()).in()); });
      AcquiredPair pair = acquirePair(skills, CallBudget{request_.timeoutMs, 1, {}}, kNoLease);  // only its facts are used
      const cv::Size size = pair.pixels.size();
      add(what, true, description + " delivered a " + sizeText(size.width, size.height) + " pair" +
                          (pair.frame.calibrationId.empty() ? "" : ", calibration '" + pair.frame.calibrationId + "'"));
      return pair;
    } catch (const std::exception& e) {
      add(what, false, std::string("AcquireStereo could not take a pair: ") + e.what());
    }
    return std::nullopt;
  }

 private:
  void add(const std::string& what, bool ok, const std::string& says) { checks_.push_back({what, ok, says}); }
  const DoctorRequest& request_;
  std::vector<DoctorCheck>& checks_;
  CORBA::ORB_var orb_;
};

DoctorCheck calibrationCheck(const std::string& file, const std::optional<AcquiredPair>& pair) {
  const std::string what = "calibration " + file;
  StereoCalibration calibration;
  try {
    calibration = loadCalibration(file);
  } catch (const std::exception& e) {
    return {what, false, std::string("not readable: ") + e.what()};
  }
  const std::string facts = "'" + calibration.id + "' for " +
                            sizeText(calibration.imageSize.width, calibration.imageSize.height) + " pairs";
  if (!pair) return {what, false, "readable (" + facts + "), but no pair to match it against: the camera check failed"};
  const cv::Size size = pair->pixels.size();
  if (size != calibration.imageSize)
    return {what, false, "is " + facts + ", but the camera delivers " + sizeText(size.width, size.height) +
                             ": calibrate this camera (friend-vision calibrate)"};
  if (pair->frame.calibrationId != calibration.id)
    return {what, false, "is " + facts + ", but AcquireStereo serves pairs of calibration '" +
                             pair->frame.calibrationId + "': restart friend-vision-serve@AcquireStereo.service"};
  return {what, true, "readable, " + facts + ", matches the camera's pairs"};
}

/// Writable as the WorldModel servant needs it: an existing folder, the
/// file (when there) a World Model this build can open.
DoctorCheck worldModelCheck(const std::string& file) {
  const std::string what = "World Model " + file;
  const fs::path folder = fs::absolute(file).parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return {what, false, "its folder " + folder.string() + " does not exist"};
  if (!fs::exists(file, ec))
    return ::access(folder.c_str(), W_OK) == 0
               ? DoctorCheck{what, true, "not there yet; its folder is writable, the WorldModel server will create it"}
               : DoctorCheck{what, false, "not there, and its folder " + folder.string() + " is not writable"};
  if (!fs::is_regular_file(file, ec)) return {what, false, "is not a regular file"};
  if (::access(file.c_str(), W_OK) != 0 || ::access(folder.c_str(), W_OK) != 0)
    return {what, false, "is not writable (the file and its folder must be, for the WAL journal)"};
  // The header, not an SQLite open: a doctor run as root must not leave a
  // journal file of root's that the servers' user cannot open.
  std::ifstream in(file, std::ios::binary);
  char header[100] = {};
  in.read(header, sizeof header);
  if (in.gcount() == 0) return {what, true, "writable, empty (the WorldModel server has not written it yet)"};
  if (in.gcount() < 100 || std::string(header, 16) != std::string("SQLite format 3\0", 16))
    return {what, false, "is not an SQLite file"};
  const auto byte = [&](int k) { return static_cast<unsigned>(static_cast<unsigned char>(header[k])); };
  const int version = static_cast<int>(byte(60) << 24 | byte(61) << 16 | byte(62) << 8 | byte(63));
  // A server has it open: its latest pages, the header's among them, may
  // still be in the journal, so the header's version may be an old one.
  if (fs::file_size(file + "-wal", ec) > 0 && !ec) return {what, true, "writable, open in a server (its journal is there)"};
  if (version > kSchemaVersion)
    return {what, false, "has schema version " + std::to_string(version) + ", newer than this build's " +
                             std::to_string(kSchemaVersion) + ": install the newer friend-vision"};
  return {what, true, "writable, schema version " + std::to_string(version) +
                          (version < kSchemaVersion ? " (the WorldModel server migrates it to " +
                                                          std::to_string(kSchemaVersion) + " when it opens it)"
                                                    : "")};
}

DoctorCheck freeDiskCheck(const fs::path& folder, double minFreeMb) {
  struct statvfs disk {};
  if (::statvfs(folder.c_str(), &disk) != 0) return {"free disk", false, "cannot tell for " + folder.string()};
  const double freeMb = static_cast<double>(disk.f_bavail) * disk.f_frsize / (1024.0 * 1024.0);
  std::ostringstream says;
  says << std::fixed << std::setprecision(0) << freeMb << " MB free on " << folder.string() << " (" << minFreeMb
       << " MB wanted)";
  return {"free disk", freeMb >= minFreeMb, says.str()};
}

}  // namespace

std::vector<DoctorCheck> runDoctor(const DoctorRequest& request) {
  std::vector<DoctorCheck> checks;
  std::optional<AcquiredPair> pair;
  {
    RemoteChecks remote(request, checks);
    if (remote.namingService()) {
      bool acquireAnswers = false;
      for (const std::string& skill : servableSkills()) {
        if (skill == "WorldModel" && request.db.empty()) continue;  // not configured: none served
        const bool answers = remote.skill(skill);
        if (skill == "AcquireStereo") acquireAnswers = answers;
      }
      if (acquireAnswers) pair = remote.camera();
    }
  }
  if (!request.calibration.empty()) checks.push_back(calibrationCheck(request.calibration, pair));
  if (!request.db.empty()) checks.push_back(worldModelCheck(request.db));
  const fs::path diskFolder = request.db.empty() ? fs::current_path() : fs::absolute(request.db).parent_path();
  checks.push_back(freeDiskCheck(fs::is_directory(diskFolder) ? diskFolder : fs::path("/"), request.minFreeMb));
  return checks;
}

void printChecks(const std::vector<DoctorCheck>& checks, std::ostream& out) {
  for (const DoctorCheck& c : checks) out << (c.ok ? "ok    " : "FAIL  ") << c.what << ": " << c.says << "\n";
}

void addDoctorCommand(CLI::App& app) {
  auto request = std::make_shared<DoctorRequest>();
  CLI::App* cmd = app.add_subcommand("doctor", "Check a running installation and say what is wrong");
  cmd->add_option("--naming", request->naming, "naming service, corbaname::HOST:PORT")->required();
  cmd->add_option("--root", request->root, "first naming context")->capture_default_str();
  cmd->add_option("--source", request->source, "the camera source AcquireStereo serves")->capture_default_str();
  cmd->add_option("--calibration", request->calibration, "stereo calibration YAML the camera's pairs should match");
  cmd->add_option("--db", request->db, "World Model file (the WorldModel's name is checked when given)");
  cmd->add_option("--min-free-mb", request->minFreeMb, "free disk below this fails")->capture_default_str();
  cmd->add_option("--timeout-ms", request->timeoutMs, "per remote call")->capture_default_str()->check(CLI::Range(100, 600000));
  cmd->callback([request] {
    const std::vector<DoctorCheck> checks = runDoctor(*request);
    printChecks(checks, std::cout);
    std::size_t failed = 0;
    for (const DoctorCheck& c : checks) failed += !c.ok;
    if (failed > 0)
      throw RuntimeFailure(std::to_string(failed) + " of " + std::to_string(checks.size()) + " checks failed");
    std::cout << "doctor: all " << checks.size() << " checks passed\n";
  });
}

}  // namespace fv
