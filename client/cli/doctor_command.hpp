#pragma once
// `friend-vision doctor`: checks a running installation and says what is
// wrong in words (docs/install.md, "Check"): the naming service, every
// skill's name and server, the camera, the calibration, the World Model
// file and the free disk. Exit 0 when every check passes, 1 otherwise.
#include <iosfwd>
#include <string>
#include <vector>

namespace CLI { class App; }

namespace fv {

struct DoctorRequest {
  std::string naming;              ///< corbaname::HOST:PORT
  std::string root = "FRIEND";
  std::string source = "synthetic";  ///< what AcquireStereo is configured with
  std::string calibration;         ///< YAML the camera's pairs should match; empty: none
  std::string db;                  ///< the World Model file; empty: none served
  double minFreeMb = 1024;         ///< free space below this on the World Model's disk fails
  int timeoutMs = 5000;            ///< per remote call
};

struct DoctorCheck {
  std::string what;  ///< "naming service", "FRIEND/Vision/DefineROI", ...
  bool ok = false;
  std::string says;  ///< what was found, or what is wrong and what to do
};

/// Every check, in order; a check that depends on a failed one says so.
std::vector<DoctorCheck> runDoctor(const DoctorRequest& request);

/// "ok    what: says" / "FAIL  what: says", one a line.
void printChecks(const std::vector<DoctorCheck>& checks, std::ostream& out);

void addDoctorCommand(CLI::App& app);

}  // namespace fv
