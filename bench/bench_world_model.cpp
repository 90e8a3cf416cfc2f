// A million looks: fills a World Model file in process through
// WorldModel::storeLook, the Sequencer's own call, with looks like the
// monitor loop's (a frame, a container ROI, a robust segmentation of 180
// samples, one to three classified objects, 20 a second on the clock), and
// at 1k, 10k, 100k and 1M looks reports the file size, the store time per
// look and the times of the queries the Sequencer, DefineROI and the HMI
// ask. Run by hand (docs/results.md, "Installed on a robot"):
//   build/fv_bench_world_model [LOOKS] [--keep-looks N] [--file PATH]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "bench/stored_looks.hpp"
#include "worldmodel/world_model.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using fv::bench::kContainers;
using fv::bench::kKinds;
using fv::bench::look;

struct Percentiles {
  double p50, p99, max;
};

Percentiles percentiles(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  return {us[us.size() / 2], us[us.size() * 99 / 100], us.back()};
}

double microseconds(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

/// `query` 1000 times, round-robin over its arguments; microseconds each.
Percentiles timeQuery(const std::function<void(int)>& query) {
  std::vector<double> us;
  for (int k = 0; k < 1000; ++k) {
    const auto start = Clock::now();
    query(k);
    us.push_back(microseconds(Clock::now() - start));
  }
  return percentiles(us);
}

std::uintmax_t fileBytes(const std::string& path) {
  std::error_code ec;
  std::uintmax_t bytes = fs::file_size(path, ec);
  const std::uintmax_t wal = fs::file_size(path + "-wal", ec);
  return bytes + (ec ? 0 : wal);
}

void report(fv::WorldModel& world, long looks, const std::vector<double>& storeUs, const std::string& path) {
  const Percentiles store = percentiles(storeUs);
  const fv::WorldModelStats stats = world.stats();
  std::printf("\n%ld looks stored (%lld in the file, %lld objects), file %.1f MB (%.0f bytes a look kept)\n", looks,
              static_cast<long long>(stats.looks), static_cast<long long>(stats.objects), fileBytes(path) / 1e6,
              static_cast<double>(fileBytes(path)) / std::max<std::int64_t>(stats.looks, 1));
  std::printf("  %-44s p50 %7.1f us  p99 %7.1f us  max %8.1f us\n", "storeLook (these looks)", store.p50, store.p99,
              store.max);
  const auto row = [](const char* name, const Percentiles& p) {
    std::printf("  %-44s p50 %7.1f us  p99 %7.1f us  max %8.1f us\n", name, p.p50, p.p99, p.max);
  };
  row("latestObjectsIn(container) (latestInContainer)", timeQuery([&](int k) { world.latestObjectsIn(kContainers[k % 3]); }));
  row("objectsOfClass(class, 1) (latestOfClass)", timeQuery([&](int k) { world.objectsOfClass(kKinds[k % 4].objectClass, 1); }));
  row("objectsOfClass(class, 10) (HMI's ask)", timeQuery([&](int k) { world.objectsOfClass(kKinds[k % 4].objectClass, 10); }));
  row("objectsOfColour(colour, 10)", timeQuery([&](int k) { world.objectsOfColour(kKinds[k % 4].colour, 10); }));
  row("latestIntervalOfClass(class) (grasp's recall)", timeQuery([&](int k) { world.latestIntervalOfClass(kKinds[k % 4].objectClass); }));
  row("latestContainerRoi(container) (DefineROI)", timeQuery([&](int k) { world.latestContainerRoi(kContainers[k % 3]); }));
  row("latestLookAt(container) (the scene's look)", timeQuery([&](int k) { world.latestLookAt(kContainers[k % 3]); }));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  long total = 1000000;
  fv::WorldModelOptions options;
  std::string path = (fs::temp_directory_path() / "fv-bench-world-model.db").string();
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--keep-looks" && k + 1 < argc) options.retention.keepLooks = std::atoll(argv[++k]);
    else if (arg == "--file" && k + 1 < argc) path = argv[++k];
    else if (!arg.empty() && arg[0] != '-') total = std::atol(arg.c_str());
    else {
      std::cerr << "usage: fv_bench_world_model [LOOKS] [--keep-looks N] [--file PATH]\n";
      return 2;
    }
  }
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  double now = 1.7e9;
  options.clock = [&now] { return now; };
  fv::WorldModel world(path, options);
  std::printf("World Model %s, retention: keep %lld looks per container (0: all)\n", path.c_str(),
              static_cast<long long>(options.retention.keepLooks));
  std::vector<double> storeUs;
  long next = 1000;
  for (long k = 0; k < total; ++k) {
    const fv::LookRecord l = look(static_cast<int>(k), false);
    now += 0.05;  // 20 looks a second
    const auto start = Clock::now();
    world.storeLook(l);
    storeUs.push_back(microseconds(Clock::now() - start));
    if (k + 1 == next || k + 1 == total) {
      report(world, k + 1, storeUs, path);
      storeUs.clear();
      next *= 10;
    }
  }
  return 0;
}
