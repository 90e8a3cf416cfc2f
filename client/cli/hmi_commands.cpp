#include "client/cli/hmi_commands.hpp"

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "client/cli/client_options.hpp"
#include "client/hmi/hmi_actions.hpp"
#include "client/hmi/hmi_server.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/skill_client/skill_calls.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

struct HmiRequest {
  SkillsAddress address;
  std::string container, objectClass, colour, db, classes = "serve-a-drink";
  int x = -1, y = -1, limit = 10, timeoutMs = 10000;
  bool json = false;
};

void printObjects(const V::StoredObjects& found, const std::string& where, bool json) {
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (CORBA::ULong k = 0; k < found.length(); ++k) list.push_back(toJson(found[k]));
    std::cout << nlohmann::json{{"objects", list}}.dump() << "\n";
    return;
  }
  for (CORBA::ULong k = 0; k < found.length(); ++k) std::cout << sentence(found[k], where) << "\n";
}

template <class Work>
void withOrb(const HmiRequest& r, Work&& work) {
  withSkills(r.address, "friend-vision-hmi", std::forward<Work>(work));
}

void runAsk(const HmiRequest& r) {
  withOrb(r, [&](SkillDirectory& skills) {
    const V::StoredObjects matching =
        storedObjectsOfClass(skills, r.objectClass, r.container, r.limit, CallBudget{r.timeoutMs, 3, {}});
    const std::string where = r.container.empty() ? "was seen" : "is in the " + r.container;
    if (matching.length() == 0)
      throw NotFound("no " + r.objectClass + (r.container.empty() ? " in the World Model" : " in the " + r.container));
    printObjects(matching, where, r.json);
  });
}

void runClick(const HmiRequest& r) {
  withOrb(r, [&](SkillDirectory& skills) {
    const CallBudget budget{r.timeoutMs, 3, {}};
    CorbaSkills calls(skills);
    const CyclePair pair = calls.acquire(budget, kCycleLease);
    const ClickResult click = clickObject(calls, pair, {r.x, r.y}, objectClassesOf(r.classes), budget);
    calls.release(pair, budget);
    const nlohmann::json out = toJson(click);
    if (r.json) {
      std::cout << out.dump() << "\n";
      return;
    }
    const cv::Rect& box = click.roi.box;
    std::cout << "ROI " << box.x << "," << box.y << " " << box.width << "x" << box.height << " after "
              << click.roi.iterations << " segmentations:";
    for (const auto& o : out["objects"]) std::cout << " " << o["color"].get<std::string>();
    std::cout << "\n" << out["answer"].get<std::string>() << "\n";
  });
}

void runQuery(const HmiRequest& r) {
  WorldModelOptions options;
  options.readOnly = true;
  WorldModel world(r.db, options);
  std::vector<ObjectSighting> found = !r.container.empty() ? world.latestObjectsIn(r.container)
                                      : !r.objectClass.empty() ? world.objectsOfClass(r.objectClass, r.limit)
                                      : world.objectsOfColour(r.colour, r.limit);
  V::StoredObjects list;
  list.length(static_cast<CORBA::ULong>(found.size()));
  for (std::size_t k = 0; k < found.size(); ++k) list[k] = corba::toIdl(found[k]);
  printObjects(list, r.container.empty() ? "was seen" : "is in the " + r.container, r.json);
}

}  // namespace

void addHmiCommands(CLI::App& app) {
  auto r = std::make_shared<HmiRequest>();
  CLI::App* ask = app.add_subcommand("ask", "HMI: is there an object of a class (in a container)? Asks the WorldModel servant");
  ask->add_option("CLASS", r->objectClass, "bottle, glass, handle, book, ...")->required();
  ask->add_option("--container", r->container, "fridge, shelf, ...");
  addSkillsAddressOptions(*ask, r->address);
  ask->add_option("--timeout-ms", r->timeoutMs, "per remote call")->check(CLI::Range(100, 600000))->capture_default_str();
  ask->add_flag("--json", r->json, "print JSON");
  ask->callback([r] { runAsk(*r); });

  CLI::App* click = app.add_subcommand("click", "HMI: the object under a pixel of the camera's left image (DefineROI.fromPixel)");
  click->add_option("X", r->x, "column")->required();
  click->add_option("Y", r->y, "row")->required();
  addSkillsAddressOptions(*click, r->address);
  click->add_option("--timeout-ms", r->timeoutMs, "per remote call")->check(CLI::Range(100, 600000))->capture_default_str();
  click->add_flag("--json", r->json, "print JSON");
  click->add_option("--classes", r->classes, "the scenario whose object classes name what is found")->capture_default_str();
  click->callback([r] { runClick(*r); });

  auto h = std::make_shared<HmiOptions>();
  CLI::App* hmi = app.add_subcommand("hmi", "The HMI as a web page: the camera's image, click an object, run phases, ask the World Model (docs/hmi.md)");
  addSkillsAddressOptions(*hmi, h->address);
  hmi->add_option("--port", h->port, "HTTP port (0: any free port; the READY line names it)")
      ->check(CLI::Range(0, 65535))->capture_default_str();
  hmi->add_option("--bind", h->bind, "address to listen on (loopback unless told otherwise)")->capture_default_str();
  hmi->add_option("--db", h->db, "World Model file of the scenario runs started from the page")->capture_default_str();
  hmi->add_option("--timeout-ms", h->timeoutMs, "per remote call")->check(CLI::Range(100, 600000))->capture_default_str();
  hmi->add_option("--classes", h->classes, "the scenario whose object classes name what a click finds")
      ->capture_default_str();
  hmi->add_option("--page", h->pageDir, "folder of the page's files (default: share/friend-vision/hmi beside the program)");
  hmi->add_option("--three", h->threeDir, "three.js's folder (Debian's libjs-three), for the 3D view of the scene")
      ->capture_default_str();
  hmi->callback([h] { runHmi(*h, std::cout); });

  CLI::App* query = app.add_subcommand("query", "The World Model file: latest objects in a container, of a class or colour");
  query->add_option("--db", r->db, "World Model file")->required();
  auto* c = query->add_option("--container", r->container, "objects of the latest look into this container");
  auto* k = query->add_option("--class", r->objectClass, "latest objects of this class");
  auto* x = query->add_option("--colour", r->colour, "latest objects of this colour");
  c->excludes(k)->excludes(x);
  k->excludes(x);
  query->add_option("--limit", r->limit, "at most this many")->capture_default_str();
  query->add_flag("--json", r->json, "print JSON");
  query->callback([r] {
    if (r->container.empty() && r->objectClass.empty() && r->colour.empty())
      throw InvalidInput("query needs --container, --class or --colour");
    runQuery(*r);
  });
}

}  // namespace fv
