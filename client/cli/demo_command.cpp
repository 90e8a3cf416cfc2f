#include "client/cli/demo_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "client/cli/evaluate_command.hpp"
#include "client/cli/run_command.hpp"
#include "client/processes/local_processes.hpp"
#include "client/reports/output_files.hpp"
#include "client/reports/segmentation_report.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct DemoRequest {
  std::string out = "out";  ///< World Model file, report, server logs
  bool json = false;
};

/// Ctrl-C or SIGTERM: stop every child by its pid, then leave.
extern "C" void stopChildrenAndExit(int signal) {
  for (pid_t pid : ChildProcess::started()) ::kill(pid, SIGTERM);
  ::_exit(128 + signal);
}

std::string selfExecutable() { return fs::read_symlink("/proc/self/exe").string(); }

/// The skills, each in a process of its own (as on a robot, where they may
/// sit on different hosts).
std::vector<ChildProcess> startSkillServers(const NamingService& naming, const fs::path& logs) {
  std::vector<ChildProcess> servers;
  for (const char* skills : {"AcquireStereo", "DefineROI", "ClosedLoopSegment", "ExtractFeatures", "Reconstruct"}) {
    servers.emplace_back(std::vector<std::string>{selfExecutable(), "serve", "--naming", naming.address(), "--skills", skills},
                         (logs / (std::string(skills) + ".log")).string());
    if (servers.back().waitForLine("READY", 60s).empty())
      throw RuntimeFailure(std::string("the ") + skills + " server did not start; see " + (logs / skills).string() + ".log");
  }
  return servers;
}

/// The latest sightings of the scenario's classes, beside the truth.
std::vector<Evaluation> compareWithTruth(WorldModel& world, const SceneTruth& truth) {
  std::vector<Evaluation> rows;
  for (const ObjectTruth& o : truth.objects) {
    if (!isEvaluationTarget(o)) continue;
    Evaluation e = truthOf(o);
    e.scene = truth.scene;
    e.lighting = truth.lighting;
    const auto seen = world.objectsOfClass(o.cls, 1);
    if (!seen.empty()) {
      const ObjectRecord& r = seen.front().object;
      e.found = true;
      e.colour = r.colour;
      e.lo = r.intervalLo;
      e.hi = r.intervalHi;
      const bool lying = e.measure == "length";
      const PixelRect box = r.extent.value_or(r.bbox);  // the grouped parts, as evaluate measures
      e.sizePx = lying ? box.width : box.height;
      if (r.metric) e.sizeCm = 100.0 * (lying ? r.metric->width : r.metric->height);
    }
    rows.push_back(e);
  }
  return rows;
}

void writeReport(WorldModel& world, const RenderedScene& scene, const fs::path& file) {
  // The picture of the last segmentation's ROI, segmented again in process
  // for its masks (the World Model keeps features, not masks).
  // Row ids count up from 1 and nothing is deleted: the last ROI has the
  // id of the ROI count.
  cv::Rect roi({0, 0}, scene.left.size());
  if (const std::int64_t count = world.stats().rois; count > 0) roi = toCvRect(world.roi(count).rect);
  SegmentationOptions options;
  const Segmentation robust = segment(scene.left, roi, options);
  options.mode = SegmentationMode::OpenLoop;
  OutputFiles files;
  files.stage(file.string(), renderReport(scene.left, robust, segment(scene.left, roi, options)));
  files.commit();
}

int runDemo(const DemoRequest& request) {
  ::signal(SIGINT, stopChildrenAndExit);
  ::signal(SIGTERM, stopChildrenAndExit);
  const fs::path out = fs::absolute(request.out);
  fs::create_directories(out / "logs");
  const fs::path db = out / "friend-vision.db";
  fs::remove(db);
  fs::remove(db.string() + "-wal");
  fs::remove(db.string() + "-shm");
  char tmpl[] = "/tmp/friend-vision-names-XXXXXX";
  if (!::mkdtemp(tmpl)) throw RuntimeFailure("cannot make a temporary folder for the naming service");
  const fs::path namesDir(tmpl);
  std::ostream& progress = request.json ? std::cerr : std::cout;
  bool succeeded = false;
  {
    NamingService naming(namesDir);
    progress << "naming service: omniNames on " << naming.address() << " (data in " << namesDir.string() << ")\n";
    std::vector<ChildProcess> servers = startSkillServers(naming, out / "logs");
    progress << "skill servers: AcquireStereo, DefineROI, ClosedLoopSegment, ExtractFeatures, Reconstruct, one process each\n";
    RunRequest run;
    run.scenario = "serve-a-drink";
    run.address.naming = naming.address();
    run.db = db.string();
    succeeded = runScenario(run, progress);
    for (ChildProcess& s : servers) s.stop();
    naming.stop();
  }
  fs::remove_all(namesDir);

  WorldModel world(db.string());
  const RenderedScene scene = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral"));
  const std::vector<Evaluation> rows = compareWithTruth(world, scene.truth);
  writeReport(world, scene, out / "demo-report.png");
  if (request.json) {
    nlohmann::json j = toJson(rows);
    j["succeeded"] = succeeded;
    j["world_model"] = db.string();
    j["report"] = (out / "demo-report.png").string();
    std::cout << j.dump() << "\n";
  } else {
    printEvaluationTable(rows, std::cout);
    std::cout << "World Model: " << db.string() << "; report: " << (out / "demo-report.png").string() << "\n";
  }
  return succeeded ? 0 : 1;
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto request = std::make_shared<DemoRequest>();
  CLI::App* cmd = app.add_subcommand("demo", "The whole distributed system on this machine: serve-a-drink on the synthetic fridge");
  cmd->add_option("--out", request->out, "folder for the World Model, the report and the server logs")->capture_default_str();
  cmd->add_flag("--json", request->json, "print the objects as JSON (progress goes to stderr)");
  cmd->callback([request] {
    if (runDemo(*request) != 0) throw RuntimeFailure("serve-a-drink did not find the bottle; see the events above");
  });
}

}  // namespace fv
