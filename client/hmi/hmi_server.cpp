#include "client/hmi/hmi_server.hpp"

#include <atomic>
#include <cstdio>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "client/hmi/hmi_actions.hpp"
#include "client/hmi/hmi_scene.hpp"
#include "client/scene/gltf_scene.hpp"
#include "client/scene/moveit_scene.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/sequencer/scenario.hpp"
#include "client/sequencer/sequencer.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/corba/scene_conversions.hpp"
#include "worldmodel/world_model.hpp"

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace fv {
namespace {

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;
using Clock = std::chrono::steady_clock;

/// A request the HMI will not do now (a scenario already running): 409.
class Conflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- answers ---------------------------------------------------------------

void reply(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void fail(httplib::Response& res, int status, const std::string& why) { reply(res, status, {{"error", why}}); }

/// Runs `work`, answering each kind of failure with its status and the
/// reason in words (the page shows it; nothing escapes to httplib).
template <class Work>
void answer(httplib::Response& res, Work&& work) {
  try {
    work();
  } catch (const InvalidInput& e) {
    fail(res, 400, e.what());
  } catch (const Conflict& e) {
    fail(res, 409, e.what());
  } catch (const FrameLost& e) {
    fail(res, 410, std::string("the image on screen has left the camera's ring (") + e.what() +
                       "): take a new image and point again");
  } catch (const OperationTimeout& e) {
    fail(res, 504, e.what());  // "DefineROI did not answer within 5000 ms"
  } catch (const NotFound& e) {
    fail(res, 404, std::string("nothing found: ") + e.what());
  } catch (const RuntimeFailure& e) {
    fail(res, 503, e.what());
  } catch (const std::exception& e) {
    fail(res, 500, std::string("internal error: ") + e.what());
  } catch (...) {
    fail(res, 500, "internal error: an unexpected CORBA exception");
  }
}

// ---- what a request carries --------------------------------------------------

nlohmann::json jsonBody(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  // A JSON content type also keeps other web sites' pages out: a
  // cross-origin POST of it needs a preflight this server never grants.
  if (type.rfind("application/json", 0) != 0)
    throw InvalidInput("expected a JSON body (Content-Type: application/json), got Content-Type '" + type + "'");
  nlohmann::json body = nlohmann::json::parse(req.body, nullptr, false);
  if (body.is_discarded()) throw InvalidInput("the body is not valid JSON");
  if (!body.is_object()) throw InvalidInput("the body must be a JSON object, got " + std::string(body.type_name()));
  return body;
}

long integerField(const nlohmann::json& body, const char* key) {
  const auto it = body.find(key);
  if (it == body.end()) throw InvalidInput(std::string("'") + key + "' is missing");
  if (!it->is_number_integer())
    throw InvalidInput(std::string("'") + key + "' must be an integer, got " + it->dump());
  return it->get<long>();
}

/// A name from the page (scenario, phase, class, container): short, of
/// lower-case letters, digits and '-', checked before it goes anywhere.
std::string checkedName(const std::string& value, const char* key) {
  constexpr std::size_t kMaxName = 40;
  const bool ok = !value.empty() && value.size() <= kMaxName &&
                  value.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos;
  if (!ok)
    throw InvalidInput(std::string("'") + key + "' must be 1 to 40 of a-z, 0-9 and '-', got '" +
                       value.substr(0, kMaxName) + (value.size() > kMaxName ? "...'" : "'"));
  return value;
}

std::string nameField(const nlohmann::json& body, const char* key) {
  const auto it = body.find(key);
  if (it == body.end()) throw InvalidInput(std::string("'") + key + "' is missing");
  if (!it->is_string()) throw InvalidInput(std::string("'") + key + "' must be a string, got " + it->dump());
  return checkedName(it->get<std::string>(), key);
}

std::string nameParam(const httplib::Request& req, const char* key) {
  if (!req.has_param(key)) throw InvalidInput(std::string("the query parameter '") + key + "' is missing");
  return checkedName(req.get_param_value(key), key);
}

// ---- the images shown -------------------------------------------------------

/// The pairs whose left image the page was sent, by the id it was sent
/// with: a click names the image it was made on.
class ShownFrames {
 public:
  static constexpr std::size_t kKept = 8;  ///< as many as AcquireStereo's default ring
  std::uint64_t add(CyclePair pair) {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.emplace_back(next_, std::move(pair));
    if (frames_.size() > kKept) frames_.pop_front();
    return next_++;
  }
  /// Whether `heldKey` names the pair of the last image sent.
  bool isLast(const std::string& heldKey) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !heldKey.empty() && heldKey == last_;
  }
  void setLast(std::string heldKey) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = std::move(heldKey);
  }
  CyclePair get(std::uint64_t id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, pair] : frames_)
      if (key == id) return pair;
    throw InvalidInput("no image " + std::to_string(id) + " is on screen (the last " + std::to_string(kKept) +
                       " images sent are known): take a new image");
  }

 private:
  mutable std::mutex mutex_;
  std::deque<std::pair<std::uint64_t, CyclePair>> frames_;
  std::uint64_t next_ = 1;
  std::string last_;  ///< the held pair of the last image sent
};

// ---- server-sent events -----------------------------------------------------

std::string sseEvent(const std::string& name, const nlohmann::json& data) {
  return "event: " + name + "\ndata: " + data.dump() + "\n\n";
}

/// Holds the one scenario run there may be at a time, until released.
class RunSlot {
 public:
  std::shared_ptr<void> take() {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true))
      throw Conflict("a scenario phase is running: wait for its answer");
    return std::shared_ptr<void>(nullptr, [this](void*) { busy_ = false; });
  }

 private:
  std::atomic<bool> busy_{false};
};

// ---- the HMI ------------------------------------------------------------------

class Hmi {
 public:
  Hmi(const HmiOptions& options, CORBA::ORB_ptr orb)
      : options_(options), allowed_(options.address.allowedServers), orb_(CORBA::ORB::_duplicate(orb)),
        scenarios_(shippedScenarios()), classes_(objectClassesOf(options.classes)) {
    loadPage();
    for (const Scenario& s : scenarios_)
      for (const Phase& p : s.phases)
        for (const auto& [id, op] : p.operations)
          if (op.params.contains("container")) containers_.insert(op.params.value("container", ""));
  }

  /// httplib matches a route as a regular expression: a page file's dots are meant literally.
  static std::string literalRoute(const std::string& path) {
    std::string out;
    for (char c : path) out += c == '.' ? std::string("\\.") : std::string(1, c);
    return out;
  }

  void route(httplib::Server& http) {
    for (const auto& [path, file] : page_)
      http.Get(literalRoute(path), [&file = file](const httplib::Request&, httplib::Response& res) {
        res.set_header("Content-Security-Policy", "default-src 'self'; img-src 'self' blob:");
        res.set_content(file.body, file.type);
      });
    http.Get("/api/frame", [this](const httplib::Request&, httplib::Response& res) { answer(res, [&] { frame(res); }); });
    http.Post("/api/click", [this](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { click(req, res); });
    });
    http.Get("/api/scenarios", [this](const httplib::Request&, httplib::Response& res) {
      answer(res, [&] { reply(res, 200, scenarioList()); });
    });
    http.Post("/api/run", [this](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { run(req, res); });
    });
    http.Get("/api/world", [this](const httplib::Request&, httplib::Response& res) { answer(res, [&] { world(res); }); });
    http.Get("/api/ask", [this](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] { ask(req, res); });
    });
    // The scene an arm plans in, as files to download (docs/scene.md).
    http.Get("/api/scene.glb", [this](const httplib::Request&, httplib::Response& res) {
      answer(res, [&] { download(res, planning::gltfOf(scene()), "model/gltf-binary", "friend-vision.glb"); });
    });
    http.Get("/api/scene.json", [this](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] {
        std::string whyNone;
        const std::optional<ImageCamera> camera = cameraOfFrame(req, whyNone);
        reply(res, 200, sceneJson(scene(), camera, whyNone));
      });
    });
    http.Get("/api/scene.scene", [this](const httplib::Request&, httplib::Response& res) {
      answer(res, [&] {
        std::ostringstream text;
        planning::writeMoveItScene(scene(), text);
        download(res, text.str(), "text/plain; charset=utf-8", "friend-vision.scene");
      });
    });
  }

 private:
  struct PageFile {
    std::string body, type;
  };

  static std::optional<std::string> fileText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream body;
    body << in.rdbuf();
    return body.str();
  }

  /// The page's plain files, read once: only these are served, so no path
  /// from the browser ever reaches the file system. three.js (Debian's
  /// libjs-three) draws the 3D view; without it the page says so and shows
  /// the scene as a table only.
  void loadPage() {
    const fs::path dir = options_.pageDir.empty() ? fs::path(shareDir()) / "hmi" : fs::path(options_.pageDir);
    const std::map<std::string, std::pair<std::string, std::string>> files{
        {"/", {"index.html", "text/html; charset=utf-8"}},
        {"/hmi.css", {"hmi.css", "text/css; charset=utf-8"}},
        {"/hmi.js", {"hmi.js", "text/javascript; charset=utf-8"}},
        {"/hmi-scene.js", {"hmi-scene.js", "text/javascript; charset=utf-8"}}};
    for (const auto& [path, file] : files) {
      const std::optional<std::string> body = fileText(dir / file.first);
      if (!body) throw InvalidInput("the HMI page file " + (dir / file.first).string() + " cannot be read");
      page_[path] = {*body, file.second};
    }
    const fs::path three = options_.threeDir;
    for (const auto& [path, file] : std::map<std::string, std::string>{
             {"/three/three.min.js", "build/three.min.js"},
             {"/three/GLTFLoader.js", "examples/js/loaders/GLTFLoader.js"},
             {"/three/OrbitControls.js", "examples/js/controls/OrbitControls.js"}}) {
      const std::optional<std::string> body = fileText(three / file);
      if (body)
        page_[path] = {*body, "text/javascript; charset=utf-8"};
      else
        std::fprintf(stderr, "hmi: no %s: the page shows the scene without its 3D view\n",
                     (three / file).string().c_str());
    }
  }

  /// The camera of the image on screen that `req` names (?frame=ID), to
  /// draw the scene on it; none, and `whyNone` says why, without an id or
  /// when the pair carries no calibration.
  std::optional<ImageCamera> cameraOfFrame(const httplib::Request& req, std::string& whyNone) const {
    if (!req.has_param("frame")) {
      whyNone = "no image named (ask with ?frame=ID of an image from /api/frame)";
      return std::nullopt;
    }
    const std::string text = req.get_param_value("frame");
    if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos)
      throw InvalidInput("'frame' must be an image id from /api/frame, got '" + text.substr(0, 20) + "'");
    const CyclePair pair = shown_.get(std::stoull(text));
    if (!pair.geometry.known()) {
      whyNone = "image " + text + " carries no calibration";
      return std::nullopt;
    }
    return ImageCamera{pair.frame.mount, pair.geometry, pair.size};
  }

  CallBudget budget() const { return CallBudget{options_.timeoutMs, 2, {}}; }

  /// The skills of the naming service, healed as every client's are.
  SkillDirectory directory() const {
    SkillDirectory skills(orb_, options_.address.root);
    followPolicy(skills, options_.address, allowed_, "hmi");
    return skills;
  }

  /// The live image: the newest pair the camera took for a cycle when the
  /// page has not shown it yet, so that a live HMI beside the Sequencer
  /// takes no pairs of its own; else (no cycle runs, or the newest left
  /// the ring before its pixels came) one taken now, without a lease.
  std::pair<CyclePair, cv::Mat> livePair(SkillDirectory& skills) {
    CorbaSkills calls(skills);
    if (std::optional<CyclePair> newest = calls.latest(budget()); newest && !shown_.isLast(heldKey(*newest))) {
      try {
        cv::Mat left = heldLeftImage(skills, CorbaSkills::pixelsOf(*newest), budget());
        return {std::move(*newest), std::move(left)};
      } catch (const FrameLost&) {
      }
    }
    CyclePair taken = calls.acquire(budget(), kNoLease);
    cv::Mat left = heldLeftImage(skills, CorbaSkills::pixelsOf(taken), budget());
    return {std::move(taken), std::move(left)};
  }

  /// Which held pair `pair` is: its ring and handle.
  static std::string heldKey(const CyclePair& pair) {
    const auto* info = CorbaSkills::pixelsOf(pair).heldInfo();
    return info ? std::string(info->frame.store.in()) + "#" + std::to_string(info->frame.id) : "";
  }

  void frame(httplib::Response& res) {
    SkillDirectory skills = directory();
    auto [pair, left] = livePair(skills);
    shown_.setLast(heldKey(pair));
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", left, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
    const std::uint64_t id = shown_.add(std::move(pair));
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Frame-Id", std::to_string(id));
    res.set_header("X-Frame-Width", std::to_string(left.cols));
    res.set_header("X-Frame-Height", std::to_string(left.rows));
    res.set_content(std::string(jpeg.begin(), jpeg.end()), "image/jpeg");
  }

  void click(const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = jsonBody(req);
    const long id = integerField(body, "frame");
    const long x = integerField(body, "x"), y = integerField(body, "y");
    if (id < 1) throw InvalidInput("'frame' must be an image id from /api/frame, got " + std::to_string(id));
    const CyclePair pair = shown_.get(static_cast<std::uint64_t>(id));
    const cv::Size size = pair.size;
    if (x < 0 || y < 0 || x >= size.width || y >= size.height)
      throw InvalidInput("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is not inside the " +
                         std::to_string(size.width) + "x" + std::to_string(size.height) + " image");
    const auto started = Clock::now();
    SkillDirectory skills = directory();
    CorbaSkills calls(skills);
    nlohmann::json out = toJson(clickObject(calls, pair, {int(x), int(y)}, classes_, budget()));
    out["frame"] = id;
    out["server_ms"] = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
    reply(res, 200, out);
  }

  nlohmann::json scenarioList() const {
    nlohmann::json list = nlohmann::json::array();
    for (const Scenario& s : scenarios_) {
      nlohmann::json phases = nlohmann::json::array();
      for (const Phase& p : s.phases) phases.push_back({{"name", p.name}, {"question", p.question}});
      list.push_back({{"name", s.name}, {"description", s.description}, {"phases", phases}});
    }
    std::set<std::string> classes;  // what the World Model may hold: every scenario's
    for (const Scenario& s : scenarios_)
      for (const ObjectClass& c : s.classes) classes.insert(c.name);
    return {{"scenarios", list}, {"containers", containers_}, {"classes", classes}};
  }

  const Scenario& scenarioNamed(const std::string& name) const {
    std::string known;
    for (const Scenario& s : scenarios_) {
      if (s.name == name) return s;
      known += (known.empty() ? "" : ", ") + s.name;
    }
    throw InvalidInput("no shipped scenario '" + name + "' (shipped: " + known + ")");
  }

  void run(const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = jsonBody(req);
    const Scenario& scenario = scenarioNamed(nameField(body, "scenario"));
    const Phase& phase = scenario.phase(nameField(body, "phase"));
    std::shared_ptr<void> slot = runs_.take();
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider("text/event-stream",
                                     [this, &scenario, &phase, slot](std::size_t, httplib::DataSink& sink) mutable {
                                       streamPhase(scenario, phase, sink);
                                       // Free before the stream's end is sent: a client that has the
                                       // answer may start the next phase at once (httplib drops this
                                       // provider, and its copy of the slot, only later).
                                       slot.reset();
                                       sink.done();
                                       return true;
                                     });
  }

  /// Runs `phase` with the Sequencer, writing each event to `sink` as it
  /// happens, then the answer (or why there is none).
  void streamPhase(const Scenario& scenario, const Phase& phase, httplib::DataSink& sink) {
    const auto send = [&sink](const std::string& text) { sink.write(text.data(), text.size()); };
    const auto started = Clock::now();
    send(sseEvent("phase", {{"scenario", scenario.name}, {"phase", phase.name}, {"question", phase.question}}));
    try {
      WorldModel world(options_.db);
      SkillDirectory skills = directory();
      CorbaSkills calls(skills);
      std::ostringstream printed;  // the page gets the events one by one instead
      Sequencer sequencer(scenario, calls, world, printed);
      sequencer.onEvent([&](const std::string& operation, EventKind kind, const std::string& detail) {
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - started).count();
        send(sseEvent("event", {{"operation", operation}, {"kind", toString(kind)}, {"detail", detail}, {"ms", ms}}));
      });
      const RunReport report = sequencer.run(phase.name);
      const PhaseReport& done = report.phases.at(0);
      send(sseEvent("answer", {{"succeeded", report.succeeded},
                               {"outcome", toString(done.outcome)},
                               {"answer", done.answer},
                               {"run", report.run}}));
    } catch (const std::exception& e) {
      send(sseEvent("error", {{"error", e.what()}}));
    } catch (...) {
      send(sseEvent("error", {{"error", "internal error: an unexpected CORBA exception"}}));
    }
  }

  void world(httplib::Response& res) {
    SkillDirectory skills = directory();
    nlohmann::json list = nlohmann::json::array();
    for (const std::string& container : containers_) {
      V::StoredObjects_var found = skills.call<V::WorldModel>(
          "WorldModel", options_.timeoutMs, 2,
          [&](V::WorldModel_ptr w) { return w->latestInContainer(container.c_str(), "", 50); });
      nlohmann::json objects = nlohmann::json::array();
      for (CORBA::ULong k = 0; k < found->length(); ++k) {
        nlohmann::json o = toJson(found[k]);
        o["sentence"] = sentence(found[k], "is in the " + container);
        objects.push_back(o);
      }
      list.push_back({{"container", container}, {"objects", objects}});
    }
    reply(res, 200, {{"containers", list}});
  }

  /// Every container's latest look as the WorldModel answers it.
  planning::Scene scene() {
    SkillDirectory skills = directory();
    V::PlanningScene_var answered = skills.call<V::WorldModel>(
        "WorldModel", options_.timeoutMs, 2, [&](V::WorldModel_ptr w) { return w->scene(V::Strings()); });
    return corba::toScene(answered.in());
  }

  static void download(httplib::Response& res, const std::string& body, const char* type, const char* name) {
    res.set_header("Content-Disposition", std::string("attachment; filename=\"") + name + "\"");
    res.set_content(body, type);
  }

  void ask(const httplib::Request& req, httplib::Response& res) {
    const std::string cls = nameParam(req, "class"), container = nameParam(req, "container");
    SkillDirectory skills = directory();
    const V::StoredObjects found = storedObjectsOfClass(skills, cls, container, 10, budget());
    nlohmann::json objects = nlohmann::json::array();
    for (CORBA::ULong k = 0; k < found.length(); ++k) objects.push_back(toJson(found[k]));
    const std::string words =
        found.length() ? "Yes: " + sentence(found[0], "is in the " + container) + "."
                       : "No: the World Model knows of no " + cls + " in the " + container +
                             " (run a phase that looks into it first).";
    reply(res, 200, {{"found", found.length() > 0}, {"answer", words}, {"objects", objects}});
  }

  const HmiOptions& options_;
  const ServerAllowList allowed_;  ///< parsed once, at the start: a bad entry stops the HMI there
  CORBA::ORB_var orb_;
  std::vector<Scenario> scenarios_;
  std::vector<ObjectClass> classes_;
  std::set<std::string> containers_;
  std::map<std::string, PageFile> page_;
  ShownFrames shown_;
  RunSlot runs_;
};

/// Every request in one line on stderr: what the page asked and what it got.
void logRequest(const httplib::Request& req, const httplib::Response& res) {
  std::fprintf(stderr, "hmi: %s %s -> %d\n", req.method.c_str(), req.path.c_str(), res.status);
}

int listenOn(httplib::Server& http, const HmiOptions& options) {
  if (options.port < 0 || options.port > 65535)
    throw InvalidInput("--port must be 0 (any free port) to 65535, got " + std::to_string(options.port));
  if (options.port == 0) {
    const int port = http.bind_to_any_port(options.bind);
    if (port > 0) return port;
  } else if (http.bind_to_port(options.bind, options.port)) {
    return options.port;
  }
  throw InvalidInput("cannot listen on " + options.bind + ":" + std::to_string(options.port) +
                     " (the port is in use, or the address is not one of this host)");
}

void serveHttp(const HmiOptions& options, CORBA::ORB_ptr orb, std::ostream& out) {
  Hmi hmi(options, orb);
  httplib::Server http;
  http.set_payload_max_length(64 * 1024);  // a click or a run is a few bytes
  // httplib's default adds SO_REUSEPORT, which lets a second hmi bind the
  // same port and share its requests; a port in use must be an error.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  hmi.route(http);
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.empty()) fail(res, res.status, "no such page or operation: " + req.method + " " + req.path);
  });
  http.set_logger(logRequest);
  const int port = listenOn(http, options);
  std::thread listener([&http] { http.listen_after_bind(); });
  out << "READY http://" << options.bind << ":" << port << "/" << std::endl;
  corba::waitForTerminationSignal();  // blocked in every thread since runHmi began
  http.stop();
  listener.join();
}

}  // namespace

void runHmi(const HmiOptions& options, std::ostream& out) {
  corba::blockTerminationSignals();
  corba::OrbConfig config;
  config.naming = options.address.naming;
  config.tls = options.address.tls;
  config.root = options.address.root;
  CORBA::ORB_var orb = corba::initOrb(config, "friend-vision-hmi");
  try {
    serveHttp(options, orb, out);
  } catch (...) {
    orb->destroy();
    throw;
  }
  orb->destroy();
}

}  // namespace fv
