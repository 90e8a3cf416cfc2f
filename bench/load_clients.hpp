#pragma once
// The clients of the load benchmark (bench/bench_load.cpp), each run as a
// process of its own with its own ORB, so each has connections of its own
// to `serve`, as a Sequencer and an HMI on a robot do.
//   sequencer  the monitor cycle with the Sequencer's calls
//              (client/skill_client/skill_calls.hpp): acquire, the fridge's ROI, segment,
//              features, classify, storeLook into the WorldModel servant;
//   hmi        what an HMI showing the camera does: pixels() of the whole
//              left image of a pair it holds (a new pair every few images,
//              or when the held one left the ring), and the World Model's
//              questions (latestInContainer, latestOfClass).
// Every call has one attempt (no retry hides an error) and a timeout.
#include <string>

#include "bench/load_tally.hpp"

namespace fv::load {

struct ClientPlan {
  std::string role;    ///< "sequencer" or "hmi"
  std::string naming;  ///< corbaname::HOST:PORT
  double warmupSeconds = 3, seconds = 8;
  int timeoutMs = 30000;  ///< per call: far above any answer under this load
};

/// What one client did: calls of the warm-up and of the measured time
/// apart, and the looks it stored (sequencers).
struct ClientReport {
  std::string role;
  Tallies warmup, measured;
  long storedLooks = 0;
};

/// Runs the client until its time is up. Throws for a plan it cannot run
/// (an unknown role, a naming service it cannot reach at all).
ClientReport runClient(const ClientPlan& plan);

nlohmann::json toJson(const ClientReport& report);
ClientReport clientReportOf(const nlohmann::json& j);

}  // namespace fv::load
