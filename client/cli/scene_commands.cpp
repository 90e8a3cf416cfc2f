#include "client/cli/scene_commands.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "client/cli/evaluate_command.hpp"
#include "client/cli/client_options.hpp"
#include "client/reports/output_files.hpp"
#include "client/scene/gltf_scene.hpp"
#include "client/scene/moveit_scene.hpp"
#include "client/scene/scene_from_looks.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/scene_conversions.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

struct RenderRequest {
  std::string scene, lighting = "neutral", out;
};

void runRender(const RenderRequest& r, std::ostream& out) {
  const RenderedScene rendered = renderScene(loadBuiltinScene(r.scene), lightingByName(r.lighting));
  writeRenderedScene(rendered, r.out);
  out << "scene '" << r.scene << "' under '" << r.lighting << "' written to " << r.out << " ("
      << rendered.truth.objects.size() << " objects; left.png, right.png, truth.json, masks/)\n";
}

struct ExportRequest {
  std::string db, moveit, gltf;
  SkillsAddress address;  ///< naming empty: from the file `db`
  std::vector<std::string> containers;
  int timeoutMs = 10000;
};

// The scene from a World Model file, or from the WorldModel of a naming
// service (its `scene` operation, the same sceneOf on its side).
planning::Scene sceneFor(const ExportRequest& r) {
  if (!r.address.naming.empty()) {
    planning::Scene scene;
    withSkills(r.address, "friend-vision-scene", [&](SkillDirectory& skills) {
      ::FRIEND::Vision::Strings names;
      names.length(static_cast<CORBA::ULong>(r.containers.size()));
      for (std::size_t k = 0; k < r.containers.size(); ++k) names[CORBA::ULong(k)] = r.containers[k].c_str();
      ::FRIEND::Vision::PlanningScene_var answered = skills.call<::FRIEND::Vision::WorldModel>(
          "WorldModel", r.timeoutMs, 3, [&](::FRIEND::Vision::WorldModel_ptr w) { return w->scene(names); }, {});
      scene = corba::toScene(answered.in());
    });
    return scene;
  }
  const std::vector<ContainerSpec> catalogue = loadCatalogue(catalogueDir());
  if (!std::filesystem::is_regular_file(r.db))
    throw InvalidInput("scene export: the World Model file '" + r.db + "' does not exist");
  WorldModelOptions options;
  options.readOnly = true;
  WorldModel world(r.db, options);
  return planning::sceneOf(planning::latestLooks(world, catalogue, r.containers), catalogue, world.classModels());
}

// The scene of the World Model file: each container's latest look (the
// catalogue's containers that were looked at, or those asked for), both
// files written together or neither.
void runExport(const ExportRequest& r, std::ostream& out) {
  if (r.moveit.empty() && r.gltf.empty()) throw InvalidInput("scene export: give --moveit FILE, --gltf FILE or both");
  const planning::Scene scene = sceneFor(r);
  OutputFiles files;
  if (!r.moveit.empty()) {
    std::ostringstream text;
    planning::writeMoveItScene(scene, text);
    files.stageText(r.moveit, text.str());
  }
  if (!r.gltf.empty()) files.stageText(r.gltf, planning::gltfOf(scene));
  files.commit();
  for (const planning::Container& c : scene.containers)
    out << c.name << ": " << c.parts.size() << " parts"
        << (c.parts.empty() ? " (its look has no pose from both images)" : "") << ", seen "
        << std::lround(c.ageSeconds) << " s ago\n";
  for (const planning::Object& o : scene.objects) out << o.id << " in the " << o.container << ": " << shapeWords(o.shape) << "\n";
  for (const std::string* file : {&r.moveit, &r.gltf})
    if (!file->empty()) out << "written " << *file << "\n";
}

}  // namespace

void addSceneCommands(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "The synthetic FRIEND scenes (the default when no camera is attached)");
  scene->require_subcommand(1);
  scene->add_subcommand("list", "List the built-in scenes and lightings")->callback([] {
    std::cout << "scenes:";
    for (const auto& s : builtinSceneNames()) std::cout << " " << s;
    std::cout << "\nlightings:";
    for (const auto& l : lightingNames()) std::cout << " " << l;
    std::cout << "\n";
  });
  auto render = std::make_shared<RenderRequest>();
  CLI::App* cmd = scene->add_subcommand("render", "Render a scene's stereo pair with its ground truth into a folder");
  cmd->add_option("SCENE", render->scene, "fridge, tray, library or microwave")->required();
  cmd->add_option("--lighting", render->lighting, "neutral, dim, warm, cool or bright")->default_val("neutral");
  cmd->add_option("--out", render->out, "folder to write")->required();
  cmd->callback([render] { runRender(*render, std::cout); });

  auto exported = std::make_shared<ExportRequest>();
  CLI::App* ex = scene->add_subcommand(
      "export", "The scene an arm plans in, from a World Model file: containers' parts and objects' shapes in the "
                "robot's frame, as MoveIt's .scene text and/or glTF 2.0 binary (docs/scene.md)");
  CLI::Option* db = ex->add_option("--db", exported->db, "the World Model file (read only)");
  CLI::Option* naming = addSkillsAddressOptions(*ex, exported->address,
                                                "corbaname::HOST:PORT: ask the WorldModel of this naming service instead");
  db->excludes(naming);
  ex->add_option("--timeout-ms", exported->timeoutMs, "per call")->capture_default_str()->check(CLI::Range(1, 600000));
  for (const char* option : {"--root", "--tls-ca", "--tls-cert", "--heal-within"}) ex->get_option(option)->needs(naming);
  ex->add_option("--container", exported->containers, "a container (default: every one looked at); repeatable");
  ex->add_option("--moveit", exported->moveit, "write MoveIt's planning scene text (.scene) here");
  ex->add_option("--gltf", exported->gltf, "write glTF 2.0 binary (.glb) here");
  ex->callback([exported] {
    if (exported->db.empty() && exported->address.naming.empty())
      throw InvalidInput("scene export: give --db FILE or --naming corbaname::HOST:PORT");
    runExport(*exported, std::cout);
  });

  auto evaluate = std::make_shared<EvaluateRequest>();
  CLI::App* ev = app.add_subcommand("evaluate", "The paper's Table 1 on the synthetic scenes: extracted vs ground truth");
  ev->add_option("SCENES", evaluate->scenes, "scenes (default: all)");
  ev->add_option("--lighting", evaluate->lightings, "lightings (default: all)")->delimiter(',');
  ev->add_flag("--json", evaluate->json, "print the table as JSON");
  ev->add_flag("--shapes", evaluate->shapes,
               "the objects as their classes' shapes in the robot's frame against the truth (every scene straight "
               "and @rack unless SCENES are given), instead of Table 1");
  ev->add_option("--json-file", evaluate->jsonFile, "also write the table as JSON into FILE");
  CLI::Option* evNaming = addSkillsAddressOptions(
      *ev, evaluate->address,
      "corbaname::HOST:PORT: compute the cycles by the skills of this naming service (default: in process)");
  ev->add_option("--timeout-ms", evaluate->timeoutMs, "per skill call")->capture_default_str()->check(CLI::Range(1, 600000));
  // In process there is no ORB for them to configure.
  for (const char* option : {"--tls-ca", "--tls-cert", "--heal-within"}) ev->get_option(option)->needs(evNaming);
  ev->callback([evaluate] { runEvaluate(*evaluate, std::cout); });
}

}  // namespace fv
