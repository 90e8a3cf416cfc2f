#pragma once
// `friend-vision hmi`: the HMI as a web page (docs/hmi.md). An HTTP server
// (cpp-httplib), bound to loopback unless told otherwise, that serves the
// page's plain files (share/friend-vision/hmi) and a small JSON API, and
// talks to the skills and the World Model through the naming service like
// any other client: no CORBA in the browser.
//
//   GET  /api/frame      a new left image (JPEG); X-Frame-Id names it for a click
//   POST /api/click      {"frame": ID, "x": X, "y": Y}: the object there
//   GET  /api/scenarios  the shipped scenarios and their phases
//   POST /api/run        {"scenario": S, "phase": P}: its events as they
//                        happen (text/event-stream), then the answer
//   GET  /api/world      the latest objects per container (WorldModel servant)
//   GET  /api/ask?class=K&container=C   "is there a bottle in the fridge?"
//
// The page can do no more than this: no file paths, no scenario files from
// the browser. A bad request gets 400 with the reason; a skill that cannot
// be reached 503, a timeout 504, nothing found 404, an image that has left
// the camera's ring 410, always as {"error": "..."}; the server keeps serving.
#include <iosfwd>
#include <string>

#include "client/skill_client/skills_address.hpp"

namespace fv {

struct HmiOptions {
  SkillsAddress address;               ///< the naming service, and how its skills are healed
  std::string bind = "127.0.0.1";     ///< loopback unless told otherwise
  int port = 8080;                    ///< 0: any free port (the READY line names it)
  std::string db = "friend-vision.db";  ///< the Sequencer's World Model file (scenario runs)
  std::string pageDir;                ///< the page's files; empty: shareDir()/hmi
  std::string threeDir = "/usr/share/javascript/three";  ///< three.js (libjs-three), for the 3D view
  std::string classes = "serve-a-drink";  ///< the scenario whose object classes name what a click finds
  int timeoutMs = 5000;               ///< per remote call
};

/// Serves until SIGTERM or SIGINT; prints "READY http://HOST:PORT/" once
/// listening. InvalidInput for bad options (a missing page file, a port in
/// use), RuntimeFailure when the ORB cannot start.
void runHmi(const HmiOptions& options, std::ostream& out);

}  // namespace fv
