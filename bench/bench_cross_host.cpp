// The monitor cycle across hosts on 1 Gbit/s links
// (docs/results.md "Speed across hosts"). Test hosts of its own: Linux
// network namespaces joined by a bridge (tests/support/netns_hosts.hpp: addresses of
// 198.18.0.0/15, no route out), every link limited to 1 Gbit/s by a tbf
// qdisc on both of its ends (this kernel has tbf, not netem). Three layouts:
//   camera-and-skills  omniNames and one `serve` of every skill on "camera",
//                  the Sequencer on "sequencer": skills share the camera's
//                  process and read the held pair in memory;
//   three-hosts    omniNames and AcquireStereo (acting as a Bumblebee: its
//                  RAW16 frame kept) on "camera", the other skills in one
//                  `serve` on "skills", the Sequencer on "sequencer";
//   three-hosts-look-ahead  the same with `serve --grab-ahead 100`: the
//                  skills host fetches the next pair during this cycle
//                  (camera/grab_ahead.hpp); the in-process cycle gets the
//                  same look-ahead.
// The Sequencer's side is this process: its main thread enters the
// "sequencer" namespace before its ORB starts, and it runs serve-a-drink's
// monitor phase with the Sequencer itself (acquire, find the fridge, segment,
// features, classify, store, answer), a World Model file of its own. Per
// cycle: wall time (p50, p99, mean), the age of its pair when its look was
// stored, and the bytes each host's link carried (its interface's
// counters). Beside it, in the same run, the same cycle in process
// (bench/in_process_cycle.hpp), in alternating blocks of back-to-back cycles.
//
// Needs root (ip netns, tc). Not registered with ctest: run it by hand,
//   build/fv_bench_cross_host [CYCLES [LAYOUT]]   (default 200, every layout)
// Traffic goes only between the namespaces it made, which it removes.
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "bench/in_process_cycle.hpp"
#include "client/processes/local_processes.hpp"
#include "client/skill_client/corba_skills.hpp"
#include "client/sequencer/scenario.hpp"
#include "client/sequencer/sequencer.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "tests/support/netns_hosts.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kCamera = "198.18.0.1";
constexpr const char* kSkills = "198.18.0.2";
constexpr const char* kSequencer = "198.18.0.3";
constexpr int kNamingPort = 2809;
constexpr const char* kLimit = "tbf rate 1gbit burst 256kb latency 50ms";

struct Stats {
  double p50 = 0, p99 = 0, mean = 0;
};

Stats statsOf(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * (ms.size() - 1) + 0.5))]; };
  return {at(0.50), at(0.99), std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size()};
}

/// Bytes received and sent by eth0 of `ns`, from `ip -s -j link`.
std::pair<double, double> counters(const std::string& ns) {
  const fv::test::ShellResult r = fv::test::shell("ip -n " + ns + " -s -j link show eth0");
  const nlohmann::json j = nlohmann::json::parse(r.output);
  const auto& s = j.at(0).at("stats64");
  return {s.at("rx").at("bytes").get<double>(), s.at("tx").at("bytes").get<double>()};
}

void mustRun(const std::string& command) {
  const fv::test::ShellResult r = fv::test::shell(command);
  if (r.code != 0) throw std::runtime_error(command + ": " + r.output);
}

/// Limits every link to 1 Gbit/s on both ends: each host's eth0 and its
/// port on the switch.
void limitLinks(const fv::test::TestNetwork& net, const std::vector<std::string>& roles) {
  const std::string sw = net.namespaces().front();  // the switch is made first
  for (std::size_t k = 0; k < roles.size(); ++k) {
    mustRun("tc -n " + net.host(roles[k]).namespace_ + " qdisc add dev eth0 root " + kLimit);
    mustRun("tc -n " + sw + " qdisc add dev p" + std::to_string(k + 1) + " root " + kLimit);
  }
}

/// This thread (the main one, before the ORB exists) joins `ns`.
void enterNamespace(const std::string& ns) {
  const int fd = ::open(("/run/netns/" + ns).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) throw std::runtime_error("cannot enter namespace " + ns);
  ::close(fd);
}

std::string endpoint(const char* host, int port) { return "giop:tcp:" + std::string(host) + ":" + std::to_string(port); }

/// Each operation's wall time, Started to its end, by the Sequencer's events.
class OperationTimes {
 public:
  void note(const std::string& op, fv::EventKind kind) {
    const auto now = Clock::now();
    if (kind == fv::EventKind::Started) {
      started_[op] = now;
    } else if (kind == fv::EventKind::Succeeded || kind == fv::EventKind::Failed) {
      const auto s = started_.find(op);
      if (s == started_.end()) return;
      const double ms = std::chrono::duration<double, std::milli>(now - s->second).count();
      ms_[op].push_back(ms);
      inCycle_ += ms;
    }
  }
  /// The part of a cycle of `cycleMs` spent outside its operations (the
  /// Sequencer's own work: events, the blackboard, the run's rows).
  void endCycle(double cycleMs) {
    ms_["(between operations)"].push_back(cycleMs - inCycle_);
    inCycle_ = 0;
  }
  void clear() {
    ms_.clear();
    inCycle_ = 0;
  }
  const std::map<std::string, std::vector<double>>& durations() const { return ms_; }

 private:
  std::map<std::string, Clock::time_point> started_;
  std::map<std::string, std::vector<double>> ms_;
  double inCycle_ = 0;
};

struct Layout {
  std::string name;
  bool threeHosts;
  int grabAheadMs;  ///< `serve --grab-ahead`, and the same for the in-process cycle
};

/// Cycles run back to back in blocks of this many, CORBA and in process
/// taking turns: a monitor loop's cycles follow each other with no pause,
/// which the look-ahead depends on, and both sides still share the drift of
/// this machine. The first cycle of a block finds its look-ahead pair stale
/// (older than 100 ms) and grabs afresh; it is counted like the others.
constexpr int kBlock = 20;

/// The frame row of the look last stored.
fv::RowId latestFrame(fv::WorldModel& world) {
  const std::vector<fv::ObjectSighting> seen = world.latestObjectsIn("fridge");
  if (seen.empty()) throw std::runtime_error("the monitor cycle stored no object in the fridge");
  return seen.front().frame;
}

/// How old each pair stored after `after` up to `last` was when its look
/// was stored, in ms (one writer: the rows are consecutive).
std::vector<double> agesOfPairs(fv::WorldModel& world, fv::RowId after, fv::RowId last) {
  std::vector<double> ages;
  for (fv::RowId id = after + 1; id <= last; ++id) {
    const fv::FrameRecord frame = world.frame(id);
    ages.push_back((frame.storedAt - frame.stamp) * 1000.0);
  }
  return ages;
}

/// One layout's run: the network, the servers, `cycles` monitor cycles.
void runLayout(const Layout& layout, int cycles, const fs::path& dir) {
  fv::test::TestNetwork net("fv-bxh-" + std::to_string(::getpid()));
  std::vector<std::pair<std::string, std::string>> hosts{{"camera", kCamera}, {"sequencer", kSequencer}};
  if (layout.threeHosts) hosts.insert(hosts.begin() + 1, {"skills", kSkills});
  net.create(hosts);
  std::vector<std::string> roles;
  for (const auto& [role, address] : hosts) roles.push_back(role);
  limitLinks(net, roles);

  const fs::path names = dir / (layout.name + "-names");
  fs::create_directories(names);
  fv::ChildProcess naming(net.on("camera", {"omniNames", "-start", std::to_string(kNamingPort), "-datadir", names.string(),
                                            "-errlog", (names / "err.log").string(), "-ORBendPoint",
                                            endpoint(kCamera, kNamingPort)}),
                          (dir / (layout.name + "-omniNames.log")).string());
  for (int k = 0; k < 500 && !net.canConnectFrom("sequencer", kCamera, kNamingPort); ++k) std::this_thread::sleep_for(10ms);
  const std::string ns = "corbaname::" + std::string(kCamera) + ":" + std::to_string(kNamingPort);
  std::vector<fv::ChildProcess> servers;
  auto serve = [&](const std::string& role, const char* address, int port, std::vector<std::string> extra) {
    std::vector<std::string> argv{FV_CLI, "serve", "--naming", ns, "--endpoint", endpoint(address, port)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    servers.emplace_back(net.on(role, argv), (dir / (layout.name + "-" + role + ".log")).string());
    if (servers.back().waitForLine("READY", 60s).empty()) throw std::runtime_error(role + " serve did not start");
  };
  if (layout.threeHosts) {
    serve("camera", kCamera, 2810,
          {"--skills", "AcquireStereo", "--source", "synthetic:fridge:neutral:raw", "--grab-ahead",
           std::to_string(layout.grabAheadMs)});
    serve("skills", kSkills, 2811, {"--skills", "DefineROI,ClosedLoopSegment,ExtractFeatures"});
  } else {
    serve("camera", kCamera, 2810, {"--source", "synthetic:fridge:neutral:raw"});
  }

  // The Sequencer's side, here. A thread of its own enters the namespace,
  // so that this process's main thread keeps the machine's own.
  std::vector<double> cycleMs, localMs, ageMs;
  std::map<std::string, std::vector<double>> operationMs;
  fv::bench::InProcessTimes localSteps;
  std::map<std::string, std::pair<double, double>> before, after;
  std::thread sequencerSide([&] {
    enterNamespace(net.host("sequencer").namespace_);
    fv::corba::OrbConfig config;
    config.naming = ns;
    config.endpoint = std::string("giop:tcp:") + kSequencer + ":";  // any free port of its own host
    CORBA::ORB_var orb = fv::corba::initOrb(config, "fv_bench_cross_host");
    {
      fv::SkillDirectory skills(orb, "FRIEND");
      fv::WorldModel world((dir / (layout.name + "-world.db")).string());
      const fv::Scenario scenario = fv::loadScenario(fv::scenarioPath("serve-a-drink"));
      std::ostringstream log;
      fv::CorbaSkills calls(skills);
      fv::Sequencer sequencer(scenario, calls, world, log);
      OperationTimes operations;
      sequencer.onEvent([&](const std::string& op, fv::EventKind kind, const std::string&) { operations.note(op, kind); });
      fv::bench::InProcessCycle local("synthetic:fridge:neutral:raw", (dir / (layout.name + "-local.db")).string(),
                                      std::chrono::milliseconds(layout.grabAheadMs));
      fv::bench::InProcessTimes ignored;
      // Warm: the first sight of the fridge searches; later cycles confirm.
      for (int k = 0; k < 3; ++k) {
        if (!sequencer.run("monitor").succeeded) throw std::runtime_error("monitor failed: " + log.str());
        local.run(ignored);
      }
      operations.clear();
      const fv::RowId warmFrame = latestFrame(world);
      for (const std::string& role : roles) before[role] = counters(net.host(role).namespace_);
      for (int k = 0; k < cycles; k += kBlock) {
        const int n = std::min(kBlock, cycles - k);
        for (int j = 0; j < n; ++j) {
          const auto t = Clock::now();
          if (!sequencer.run("monitor").succeeded) throw std::runtime_error("monitor failed: " + log.str());
          cycleMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
          operations.endCycle(cycleMs.back());
          log.str("");
        }
        for (int j = 0; j < n; ++j) {
          const auto t = Clock::now();
          local.run(localSteps);
          localMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
        }
      }
      for (const std::string& role : roles) after[role] = counters(net.host(role).namespace_);
      ageMs = agesOfPairs(world, warmFrame, latestFrame(world));
      operationMs = operations.durations();
    }
    orb->destroy();
  });
  sequencerSide.join();
  for (auto& s : servers) s.stop();
  naming.stop();

  const Stats remote = statsOf(cycleMs), inProcess = statsOf(localMs);
  std::printf("%s (%d cycles in blocks of %d, 1 Gbit/s links, --grab-ahead %d)\n", layout.name.c_str(), cycles,
              kBlock, layout.grabAheadMs);
  std::printf("  monitor cycle over CORBA: p50 %.1f ms, p99 %.1f ms, mean %.1f ms\n", remote.p50, remote.p99, remote.mean);
  std::printf("  in process, same run:     p50 %.1f ms, p99 %.1f ms, mean %.1f ms\n", inProcess.p50, inProcess.p99,
              inProcess.mean);
  std::printf("  ratio CORBA / in process: p50 %.2f, p99 %.2f, mean %.2f\n", remote.p50 / inProcess.p50,
              remote.p99 / inProcess.p99, remote.mean / inProcess.mean);
  for (const auto& [op, ms] : operationMs) {
    const Stats s = statsOf(ms);
    std::printf("    %-16s p50 %5.1f ms, p99 %5.1f ms (%zu)\n", op.c_str(), s.p50, s.p99, ms.size());
  }
  std::printf("    in process, mean: acquire %.1f ms, find-fridge %.1f ms, segment and features %.1f ms, store %.1f ms\n",
              localSteps.acquire / cycles, localSteps.roi / cycles, localSteps.cycle / cycles, localSteps.store / cycles);
  const Stats age = statsOf(ageMs);
  std::printf("  pair's age when stored:   p50 %.1f ms, p99 %.1f ms, mean %.1f ms (%zu looks)\n", age.p50, age.p99,
              age.mean, ageMs.size());
  for (const std::string& role : roles) {
    const double rx = (after[role].first - before[role].first) / cycles, tx = (after[role].second - before[role].second) / cycles;
    std::printf("  %-9s link per cycle: received %9.0f B, sent %9.0f B\n", role.c_str(), rx, tx);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int cycles = argc > 1 ? std::max(10, std::atoi(argv[1])) : 200;
  const std::string only = argc > 2 ? argv[2] : "";
  // The skills compute on one OpenCV thread in `serve` (client/cli/main.cpp);
  // the in-process cycle of the comparison must too, or it would be a
  // different computation (and OpenCV's idle workers would spin beside
  // the servers).
  cv::setNumThreads(1);
  const std::string reason = fv::test::TestNetwork::unavailableReason();
  if (!reason.empty()) {
    std::cerr << "fv_bench_cross_host: " << reason << "\n";
    return 2;
  }
  char tmpl[] = "/tmp/fv-bench-cross-host-XXXXXX";
  if (!::mkdtemp(tmpl)) return 1;
  const fs::path dir = tmpl;
  int rc = 0;
  try {
    for (const Layout& layout : {Layout{"camera-and-skills", false, 0}, Layout{"three-hosts", true, 0},
                                  Layout{"three-hosts-look-ahead", true, 100}}) {
      if (only.empty() || only == layout.name) runLayout(layout, cycles, dir);
    }
  } catch (const std::exception& e) {
    std::cerr << "fv_bench_cross_host: " << e.what() << " (logs in " << dir.string() << ")\n";
    rc = 1;
  }
  if (rc == 0) fs::remove_all(dir);
  return rc;
}
