#include "client/hmi_commands.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "client/english.hpp"
#include "client/skill_calls.hpp"
#include "client/skill_directory.hpp"
#include "client/tls_options.hpp"
#include "idl/friend_vision.hh"
#include "server/idl_conversions.hpp"
#include "server/orb_runtime.hpp"
#include "server/world_model_servant.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

struct HmiRequest {
  std::string naming, root = "FRIEND", container, objectClass, colour, db;
  int x = -1, y = -1, limit = 10, timeoutMs = 10000;
  bool json = false;
  corba::TlsConfig tls;
};

nlohmann::json toJson(const V::StoredObject& o) {
  nlohmann::json j = {{"id", o.id}, {"container", o.container.in()}, {"class", o.objectClass.in()},
                      {"color", o.features.colour.in()}, {"interval", {o.features.interval.lo, o.features.interval.hi}},
                      {"age_s", o.ageSeconds}, {"bbox", {o.features.dominant.bbox.x, o.features.dominant.bbox.y,
                                                         o.features.dominant.bbox.width, o.features.dominant.bbox.height}}};
  if (o.features.metric.known)
    j["position_m"] = {o.features.metric.x, o.features.metric.y, o.features.metric.z},
    j["height_cm"] = 100 * o.features.metric.height, j["width_cm"] = 100 * o.features.metric.width;
  return j;
}

std::string sentence(const V::StoredObject& o, const std::string& where) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2)
    << withArticle(std::string(o.features.colour.in()) + " " + o.objectClass.in()) << " " << where;
  if (o.features.metric.known)
    s << " at (" << o.features.metric.x << ", " << o.features.metric.y << ", " << o.features.metric.z << ") m, "
      << std::setprecision(1) << 100 * o.features.metric.height << " cm high";
  s << std::setprecision(0) << ", seen " << o.ageSeconds << " s ago";
  return s.str();
}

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
  withSkills(r.naming, r.root, r.tls, "friend-vision-hmi", std::forward<Work>(work));
}

void runAsk(const HmiRequest& r) {
  withOrb(r, [&](SkillDirectory& skills) {
    V::StoredObjects_var found = skills.call<V::WorldModel>("WorldModel", r.timeoutMs, 3, [&](V::WorldModel_ptr w) {
      return r.container.empty() ? w->latestOfClass(r.objectClass.c_str(), r.limit)
                                 : w->latestInContainer(r.container.c_str(), "", 1000);
    });
    V::StoredObjects matching;
    for (CORBA::ULong k = 0; k < found->length(); ++k)
      if (r.objectClass == found[k].objectClass.in()) {
        matching.length(matching.length() + 1);
        matching[matching.length() - 1] = found[k];
      }
    const std::string where = r.container.empty() ? "was seen" : "is in the " + r.container;
    if (matching.length() == 0)
      throw NotFound("no " + r.objectClass + (r.container.empty() ? " in the World Model" : " in the " + r.container));
    printObjects(matching, where, r.json);
  });
}

void runClick(const HmiRequest& r) {
  withOrb(r, [&](SkillDirectory& skills) {
    const CallBudget budget{r.timeoutMs, 3, {}};
    const AcquiredPair pair = acquirePair(skills, budget);
    const ClickRoi roi = clickRoi(skills, pair.pixels, r.x, r.y, budget);
    const cv::Rect box = roi.box;
    const Segmentation seg = segmentRoi(skills, pair.pixels, box, SegmentationOptions{}, budget);
    nlohmann::json out = {{"roi", {{"x", box.x}, {"y", box.y}, {"width", box.width}, {"height", box.height}}},
                          {"iterations", roi.iterations}, {"objects", nlohmann::json::array()}};
    for (const SegmentedObject& o : seg.objects)
      out["objects"].push_back({{"color", o.colour}, {"interval", {o.interval.lo, o.interval.hi}}});
    if (r.json) {
      std::cout << out.dump() << "\n";
      return;
    }
    std::cout << "ROI " << box.x << "," << box.y << " " << box.width << "x" << box.height << " after "
              << roi.iterations << " segmentations:";
    for (const auto& o : out["objects"]) std::cout << " " << o["color"].get<std::string>();
    std::cout << "\n";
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
  ask->add_option("--naming", r->naming, "naming service, corbaname::HOST:PORT")->required();
  ask->add_option("--root", r->root, "first naming context")->capture_default_str();
  ask->add_flag("--json", r->json, "print JSON");
  addTlsOptions(*ask, r->tls);
  ask->callback([r] { runAsk(*r); });

  CLI::App* click = app.add_subcommand("click", "HMI: the object under a pixel of the camera's left image (DefineROI.fromPixel)");
  click->add_option("X", r->x, "column")->required();
  click->add_option("Y", r->y, "row")->required();
  click->add_option("--naming", r->naming, "naming service, corbaname::HOST:PORT")->required();
  click->add_option("--root", r->root, "first naming context")->capture_default_str();
  click->add_flag("--json", r->json, "print JSON");
  addTlsOptions(*click, r->tls);
  click->callback([r] { runClick(*r); });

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
