// The scene an arm plans in, answered from a World Model of LOOKS stored
// looks (default 1000, round-robin over the fridge, the book shelf and the
// box, each object with its shape): in process, the WorldModel servant's
// own steps (latestLooks, then sceneOf), against over CORBA, the
// WorldModel's `scene` operation through a private omniNames and a
// `friend-vision serve --skills WorldModel` on loopback, answered and made
// a planning::Scene again (corba::toScene) as the HMI and `scene export
// --naming` do. 1000 asks each in one run: p50, p99 and max, and their
// ratio. Run by hand (docs/results.md):
//   build/fv_bench_scene [LOOKS]
#include <omniORB4/CORBA.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/data_paths.hpp"
#include "bench/stored_looks.hpp"
#include "client/processes/local_processes.hpp"
#include "client/scene/scene_from_looks.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/corba/scene_conversions.hpp"
#include "worldmodel/world_model.hpp"

namespace {

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kAsks = 1000, kWarmUp = 20;

struct Percentiles {
  double p50, p99, max;
};

/// `ask` kWarmUp times unmeasured, then kAsks times: milliseconds each.
Percentiles timeAsks(const std::function<fv::planning::Scene()>& ask, fv::planning::Scene& last) {
  for (int k = 0; k < kWarmUp; ++k) last = ask();
  std::vector<double> ms;
  for (int k = 0; k < kAsks; ++k) {
    const auto start = Clock::now();
    last = ask();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[ms.size() * 99 / 100], ms.back()};
}

std::size_t partsOf(const fv::planning::Scene& scene) {
  std::size_t parts = 0;
  for (const auto& c : scene.containers) parts += c.parts.size();
  return parts;
}

void row(const char* name, const Percentiles& p, const fv::planning::Scene& scene) {
  std::printf("  %-34s p50 %6.3f ms  p99 %6.3f ms  max %7.3f ms   %zu containers, %zu parts, %zu objects\n", name, p.p50,
              p.p99, p.max, scene.containers.size(), partsOf(scene), scene.objects.size());
}

}  // namespace

int main(int argc, char** argv) {
  const long looks = argc > 1 ? std::atol(argv[1]) : 1000;
  if (argc > 2 || looks < 3) {
    std::fprintf(stderr, "usage: fv_bench_scene [LOOKS, at least 3]\n");
    return 2;
  }
  char tmpl[] = "/tmp/fv-bench-scene-XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
  const fs::path dir = tmpl, db = dir / "world.db";
  {
    fv::WorldModel world(db.string());
    for (long k = 0; k < looks; ++k) world.storeLook(fv::bench::look(static_cast<int>(k), true));
  }
  std::printf("World Model %s: %ld looks stored, the scene of every container asked %d times each way\n",
              db.c_str(), looks, kAsks);

  fv::planning::Scene local, remote;
  fv::WorldModel world(db.string());
  const std::vector<fv::ContainerSpec> catalogue = fv::loadCatalogue(fv::catalogueDir());
  const std::vector<fv::ClassModel> models = world.classModels();
  const Percentiles inProcess = timeAsks(
      [&] { return fv::planning::sceneOf(fv::planning::latestLooks(world, catalogue, {}), catalogue, models); }, local);

  fv::NamingService naming(dir / "names");
  fv::ChildProcess server({FV_CLI, "serve", "--naming", naming.address(), "--skills", "WorldModel", "--db", db.string()},
                          (dir / "serve.log").string());
  if (server.waitForLine("READY", 60s).empty()) {
    std::fprintf(stderr, "friend-vision serve did not start; see %s\n", (dir / "serve.log").c_str());
    return 1;
  }
  fv::corba::OrbConfig config;
  config.naming = naming.address();
  CORBA::ORB_var orb = fv::corba::initOrb(config, "fv_bench_scene");
  Percentiles overCorba{};
  {
    fv::SkillDirectory skills(orb, "FRIEND");
    overCorba = timeAsks(
        [&] {
          V::PlanningScene_var answered = skills.call<V::WorldModel>(
              "WorldModel", 5000, 1, [](V::WorldModel_ptr w) { return w->scene(V::Strings()); });
          return fv::corba::toScene(answered.in());
        },
        remote);
  }
  orb->destroy();
  server.stop();
  naming.stop();
  fs::remove_all(dir);

  row("in process (latestLooks, sceneOf)", inProcess, local);
  row("over CORBA (WorldModel.scene)", overCorba, remote);
  std::printf("  CORBA / in process: p50 %.2fx, p99 %.2fx\n", overCorba.p50 / inProcess.p50, overCorba.p99 / inProcess.p99);
  const bool same = local.objects.size() == remote.objects.size() && partsOf(local) == partsOf(remote) &&
                    local.containers.size() == remote.containers.size();
  if (!same) {
    std::fprintf(stderr, "the two scenes differ\n");
    return 1;
  }
  return 0;
}
