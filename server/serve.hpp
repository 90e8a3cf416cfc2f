#pragma once
// `friend-vision serve`: activates the chosen skill servants, binds them in
// the naming service, prints one READY line and serves until SIGTERM.
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "idl/corba/orb_runtime.hpp"
#include "idl/corba/wire_limits.hpp"
#include "skills/roi/container.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {

struct ServeRequest {
  std::vector<std::string> skills;  ///< empty: all of them
  corba::OrbConfig orb;
  std::string source = "synthetic";  ///< see camera/sources/stereo_sources.hpp
  std::string calibration;           ///< YAML from `calibrate`, optional
  std::string mount;                 ///< YAML from `calibrate-mount`, optional: every pair's camera mount
  std::string catalogue;             ///< container catalogue folder (DefineROI); empty: fv::catalogueDir()
  std::string db;                    ///< World Model file; without it no WorldModel
  std::int64_t dbMaxPages = 0;       ///< quota on the file, in SQLite pages (0: none)
  /// Without TLS: let other hosts store looks too (default: this host's only).
  bool remoteWriters = false;
  RetentionPolicy retention;         ///< what the World Model keeps of its looks
  std::size_t frames = 8;            ///< AcquireStereo's ring: pairs held for the other skills
  /// How old AcquireStereo's look-ahead pair may be when answered
  /// (camera/grab_ahead.hpp); zero: each pair grabbed when asked for.
  std::chrono::milliseconds grabAhead{0};
  /// What a call may send (docs/idl.md, "Limits"); giopMaxMsgSize follows
  /// the image limit (corba::messageBytesFor).
  corba::WireLimits limits;
  int maxSceneKeypoints = FindOptions{}.maxSceneKeypoints;  ///< DefineROI's SIFT, per scene
};

/// Every skill `serve` knows, in the order they are served.
const std::vector<std::string>& servableSkills();

/// Throws InvalidInput for an unknown skill name or bad configuration,
/// RuntimeFailure when the naming service cannot be reached.
void runServe(const ServeRequest& request, std::ostream& out);

}  // namespace fv
