#include "client/cli/scene_commands.hpp"

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "client/cli/evaluate_command.hpp"
#include "client/cli/tls_options.hpp"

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
  cmd->add_option("SCENE", render->scene, "fridge, tray or library")->required();
  cmd->add_option("--lighting", render->lighting, "neutral, dim, warm, cool or bright")->default_val("neutral");
  cmd->add_option("--out", render->out, "folder to write")->required();
  cmd->callback([render] { runRender(*render, std::cout); });

  auto evaluate = std::make_shared<EvaluateRequest>();
  CLI::App* ev = app.add_subcommand("evaluate", "The paper's Table 1 on the synthetic scenes: extracted vs ground truth");
  ev->add_option("SCENES", evaluate->scenes, "scenes (default: all)");
  ev->add_option("--lighting", evaluate->lightings, "lightings (default: all)")->delimiter(',');
  ev->add_flag("--json", evaluate->json, "print the table as JSON");
  ev->add_flag("--shapes", evaluate->shapes,
               "the objects as their classes' shapes in the robot's frame against the truth (every scene straight "
               "and @rack unless SCENES are given), instead of Table 1");
  ev->add_option("--json-file", evaluate->jsonFile, "also write the table as JSON into FILE");
  ev->add_option("--naming", evaluate->naming,
                 "corbaname::HOST:PORT: compute the cycles by the skills of this naming service (default: in process)");
  ev->add_option("--root", evaluate->root, "first naming context")->capture_default_str();
  ev->add_option("--timeout-ms", evaluate->timeoutMs, "per skill call")->capture_default_str()->check(CLI::Range(1, 600000));
  addTlsOptions(*ev, evaluate->tls);
  // In process there is no ORB for them to configure.
  for (const char* tls : {"--tls-ca", "--tls-cert"}) ev->get_option(tls)->needs(ev->get_option("--naming"));
  ev->callback([evaluate] { runEvaluate(*evaluate, std::cout); });
}

}  // namespace fv
