// Good calls under attack (issue 23): a real `serve` on loopback, on a
// private omniNames, and good calls made to it while one attack runs at a
// time, each in a bounded loop:
//   - none (the reference, the same run);
//   - 1000 callers of awaitNewer(2^64-1, 10000), from a process of their
//     own with a connection each (the server holds 8 of them, answers the
//     rest at once: they call again);
//   - 200 slowloris connections, each half a request and never its rest,
//     opened again as soon as the server closes one.
// Two kinds of good call: over a connection the caller holds (a Sequencer
// or an HMI that is up), AcquireStereo.acquire(0) and
// WorldModel.latestOfClass in turn; and a client started afresh, a new
// process and connection (`friend-vision ask`), timed from its start to
// its exit. Printed as a table (p50, p99, max and failures per attack and
// kind). Usage:
//   build/fv_bench_attack [--seconds 20] [--json]
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/load_tally.hpp"
#include "client/processes/local_processes.hpp"
#include "tests/support/proc_files.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "tests/support/half_sent_requests.hpp"
#include "tests/support/impostor_holder.hpp"

namespace {

namespace fs = std::filesystem;
namespace V = ::FRIEND::Vision;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Plan {
  double seconds = 20;  ///< good calls made under each attack, after it has begun
  bool json = false;
  // The attacker's role, run as a process of its own.
  std::string role, naming;
  int callers = 1000;
  int connectionThreads = 0;  ///< serve's --max-connection-threads; 0: its default
};

// ---- the attacks ------------------------------------------------------------

/// An attacker's ORB on the plan's naming service, its calls bounded by `timeoutMs`.
CORBA::ORB_ptr attackerOrb(const Plan& plan, unsigned long timeoutMs) {
  fv::corba::OrbConfig config;
  config.naming = plan.naming;
  config.callTimeoutMs = timeoutMs;
  return fv::corba::initOrb(config, "fv_bench_attack");
}

/// `plan.callers` threads each making `call` again until `plan.seconds` are
/// up (a failed call pauses 10 ms); says READY once they run, and how many
/// calls were made.
void callUntilDone(const Plan& plan, const char* what, const std::function<void()>& call) {
  const auto until = Clock::now() + std::chrono::duration<double>(plan.seconds);
  std::atomic<long> calls{0};
  std::vector<std::thread> callers;
  for (int k = 0; k < plan.callers; ++k)
    callers.emplace_back([&] {
      for (; Clock::now() < until; ++calls) {
        try {
          call();
        } catch (const CORBA::Exception&) {
          std::this_thread::sleep_for(10ms);
        }
      }
    });
  std::cout << "READY" << std::endl;
  for (std::thread& t : callers) t.join();
  std::cout << what << " calls " << calls.load() << std::endl;
}

/// 1000 awaitNewer callers: each waits as long as the server holds it (10
/// s for 8 of them), then calls again.
int runAwaitFlood(const Plan& plan) {
  CORBA::ORB_var orb = attackerOrb(plan, 15000);
  CORBA::Object_var object = fv::corba::resolvePath(orb, fv::corba::skillPath("FRIEND", "AcquireStereo"));
  V::AcquireStereo_var camera = V::AcquireStereo::_narrow(object);
  callUntilDone(plan, "awaitNewer", [&] {
    V::FrameRef_var ref;
    camera->awaitNewer(~0ull, 10000, ref.out());
  });
  orb->destroy();
  return 0;
}

/// 100 callers of ClosedLoopSegment.segment, each naming a frame of a
/// holder served here that answers each band of rows 1.5 s late: the
/// server fetches at most 2 such frames at once, each within its 15 s, and
/// the rest wait their turn (findings 4 and 5).
int runSlowHolders(const Plan& plan) {
  CORBA::ORB_var orb = attackerOrb(plan, 30000);
  fv::test::ImpostorHolder slow;
  slow.bandDelayMs = 1500;
  const fv::test::ServedImpostor served(orb, slow);
  CORBA::Object_var object = fv::corba::resolvePath(orb, fv::corba::skillPath("FRIEND", "ClosedLoopSegment"));
  V::ClosedLoopSegment_var segment = V::ClosedLoopSegment::_narrow(object);
  std::atomic<std::uint64_t> nextFrame{1000};
  callUntilDone(plan, "segment", [&] {
    V::HeldRegion held;
    held.frame.store = "fv-attack-ring";
    held.frame.id = nextFrame++;  // a frame nobody fetched yet: no cache answers it
    held.frame.source = V::AcquireStereo::_duplicate(served.holder.in());
    held.side = V::LEFT;
    held.region = {0, 0, 64, 64};
    held.format = V::BGR8;
    V::ImageInput crop;
    crop.held(held);
    V::HeldSegmentation_var never = segment->segment(crop, held.region, {V::ROBUST, 20, false, {0, 0}, false});
  });
  orb->destroy();
  return 0;
}

/// 200 slowloris connections until `stop`: one the server closes is opened again.
void runSlowloris(int port, const std::atomic<bool>& stop, std::atomic<long>& reopened) {
  std::vector<pollfd> open;
  for (int k = 0; k < 200; ++k) open.push_back({fv::test::halfSentConnection("127.0.0.1", port), POLLIN, 0});
  while (!stop) {
    ::poll(open.data(), open.size(), 100);
    for (pollfd& p : open) {
      char byte;
      if (p.fd >= 0 && !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      if (p.fd >= 0 && ::recv(p.fd, &byte, 1, MSG_DONTWAIT) > 0) continue;  // a CloseConnection message: closed next
      if (p.fd >= 0) ::close(p.fd);
      p.fd = fv::test::halfSentConnection("127.0.0.1", port);
      p.revents = 0;
      ++reopened;
    }
  }
  for (const pollfd& p : open)
    if (p.fd >= 0) ::close(p.fd);
}

// ---- the good calls -----------------------------------------------------------

struct GoodCalls {
  fv::load::OpTally held, fresh;  ///< over a held connection; a client started afresh
};

/// Good calls for `seconds`: over `skills`' held connections, and every
/// second a client started afresh.
GoodCalls goodCalls(fv::SkillDirectory& skills, const std::string& naming, double seconds, const fs::path& dir) {
  GoodCalls out;
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  std::thread fresh([&] {
    while (Clock::now() < until) {
      const auto started = Clock::now();
      out.fresh.run([&] {
        fv::ChildProcess ask({FV_CLI, "ask", "glass", "--heal-within", "0", "--naming", naming},
                             (dir / "ask.log").string());
        const std::optional<int> code = ask.waitForExit(30s);
        if (!code || (*code != 0 && *code != 1)) throw fv::RuntimeFailure("ask did not answer");
      });
      std::this_thread::sleep_until(started + 1s);
    }
  });
  for (int k = 0; Clock::now() < until; ++k) {
    out.held.run([&] {
      if (k % 2 == 0)
        skills.call<V::AcquireStereo>("AcquireStereo", 10000, 1, [](V::AcquireStereo_ptr s) {
          V::FrameInfo_var pair = s->acquire(0);
          return 0;
        });
      else
        skills.call<V::WorldModel>("WorldModel", 10000, 1, [](V::WorldModel_ptr w) {
          V::StoredObjects_var found = w->latestOfClass("glass", 10);
          return 0;
        });
    });
    std::this_thread::sleep_for(20ms);  // a cycle's pace, not a flood of our own
  }
  fresh.join();
  return out;
}

nlohmann::json summary(const fv::load::OpTally& t) {
  return {{"calls", t.issued},
          {"answered", t.answered},
          {"p50_ms", fv::load::quantile(t.ms, 0.5)},
          {"p99_ms", fv::load::quantile(t.ms, 0.99)},
          {"max_ms", fv::load::quantile(t.ms, 1.0)},
          {"errors", t.errors}};
}

/// serve's memory and threads as an attack ends.
nlohmann::json statusJson(pid_t pid) {
  const fv::test::ProcessStatus s = fv::test::processStatus(pid);
  return {{"rss_mib", s.rssMiB}, {"hwm_mib", s.hwmMiB}, {"threads", s.threads}};
}

int runBench(const Plan& plan) {
  char folder[] = "/tmp/fv-bench-attack-XXXXXX";
  if (!::mkdtemp(folder)) throw std::runtime_error("cannot make a temporary folder");
  const fs::path dir = folder;
  fv::NamingService naming(dir / "names");
  const int port = fv::freeLoopbackPort();
  std::vector<std::string> serveArgs{FV_CLI, "serve", "--naming", naming.address(), "--db", (dir / "world.db").string(),
                                     "--endpoint", "giop:tcp:127.0.0.1:" + std::to_string(port)};
  if (plan.connectionThreads > 0) {
    serveArgs.push_back("--max-connection-threads");
    serveArgs.push_back(std::to_string(plan.connectionThreads));
  }
  fv::ChildProcess serve(serveArgs, (dir / "serve.log").string());
  if (serve.waitForLine("READY", 120s).empty()) throw std::runtime_error("serve did not start: " + (dir / "serve.log").string());
  fv::corba::OrbConfig config;
  config.naming = naming.address();
  config.callTimeoutMs = 10000;
  CORBA::ORB_var orb = fv::corba::initOrb(config, "fv_bench_attack");
  fv::SkillDirectory skills(orb, "FRIEND");
  skills.healWithin(0ms);  // a good call that fails is counted, not healed

  nlohmann::json report = nlohmann::json::object();
  report["none"] = nlohmann::json::object();
  {
    const GoodCalls g = goodCalls(skills, naming.address(), plan.seconds, dir);
    report["none"] = {{"held", summary(g.held)}, {"fresh", summary(g.fresh)}, {"serve", statusJson(serve.pid())}};
  }
  const auto underAttack = [&](const std::string& attack, const std::string& role, int callers) {
    fv::ChildProcess attacker({"/usr/bin/env", "ORBmaxGIOPConnectionPerServer=1100",
                               fs::read_symlink("/proc/self/exe").string(), "--role", role, "--naming", naming.address(),
                               "--callers", std::to_string(callers), "--seconds", std::to_string(plan.seconds + 15)},
                              (dir / (role + ".log")).string());
    if (attacker.waitForLine("READY", 60s).empty()) throw std::runtime_error("the " + attack + " attack did not start");
    std::this_thread::sleep_for(3s);  // its calls made (bounded: the attack's own start)
    const GoodCalls g = goodCalls(skills, naming.address(), plan.seconds, dir);
    report[attack] = {{"held", summary(g.held)}, {"fresh", summary(g.fresh)}, {"serve", statusJson(serve.pid())}};
    attacker.stop();
  };
  underAttack("awaitNewer x1000", "await", 1000);
  underAttack("slow holders x100", "holders", 100);
  {
    std::atomic<bool> stop{false};
    std::atomic<long> reopened{0};
    std::thread attack([&] { runSlowloris(port, stop, reopened); });
    std::this_thread::sleep_for(1s);  // its 200 connections sent
    const GoodCalls g = goodCalls(skills, naming.address(), plan.seconds, dir);
    stop = true;
    attack.join();
    report["slowloris x200"] = {{"held", summary(g.held)},
                                {"fresh", summary(g.fresh)},
                                {"reopened", reopened.load()},
                                {"serve", statusJson(serve.pid())}};
  }
  report["serve_alive"] = serve.running();
  orb->destroy();
  serve.stop();
  naming.stop();
  fs::remove_all(dir);
  if (plan.json) {
    std::cout << report.dump() << "\n";
    return 0;
  }
  std::printf("| attack | good call | calls | answered | p50 ms | p99 ms | max ms | errors |\n|---|---|---:|---:|---:|---:|---:|---|\n");
  for (const auto& [attack, kinds] : report.items()) {
    if (!kinds.is_object()) continue;
    for (const char* kind : {"held", "fresh"}) {
      const auto& k = kinds[kind];
      std::string errors;
      for (const auto& [e, n] : k["errors"].items()) errors += (errors.empty() ? "" : ", ") + e + " " + std::to_string(n.get<long>());
      std::printf("| %s | %s | %ld | %ld | %.1f | %.1f | %.1f | %s |\n", attack.c_str(),
                  std::string(kind) == "held" ? "over a held connection" : "a client started afresh",
                  k["calls"].get<long>(), k["answered"].get<long>(), k["p50_ms"].get<double>(),
                  k["p99_ms"].get<double>(), k["max_ms"].get<double>(), errors.empty() ? "-" : errors.c_str());
    }
  }
  std::printf("\n| attack | serve VmRSS at its end, MiB | peak VmHWM so far, MiB | threads |\n|---|---:|---:|---:|\n");
  for (const auto& [attack, kinds] : report.items())
    if (kinds.is_object())
      std::printf("| %s | %.0f | %.0f | %d |\n", attack.c_str(), kinds["serve"]["rss_mib"].get<double>(),
                  kinds["serve"]["hwm_mib"].get<double>(), kinds["serve"]["threads"].get<int>());
  std::printf("\nserve %s at the end\n", report["serve_alive"].get<bool>() ? "alive" : "DEAD");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Good calls to a real serve while an attack runs: none, 1000 awaitNewer callers, 100 slow holders, 200 slowloris "
      "connections");
  Plan plan;
  app.add_option("--seconds", plan.seconds, "good calls under each attack")->capture_default_str()->check(CLI::Range(1.0, 600.0));
  app.add_flag("--json", plan.json, "print one JSON object");
  app.add_option("--connection-threads", plan.connectionThreads,
                 "serve's --max-connection-threads (default: serve's own)")->check(CLI::Range(0, 100000));
  app.add_option("--role", plan.role, "internal: run as an attacker: await (awaitNewer callers), holders (slow holders)");
  app.add_option("--naming", plan.naming, "internal: the attacker's naming service");
  app.add_option("--callers", plan.callers, "internal: the attacker's callers")->check(CLI::Range(1, 5000));
  CLI11_PARSE(app, argc, argv);
  try {
    if (plan.role == "await") return runAwaitFlood(plan);
    if (plan.role == "holders") return runSlowHolders(plan);
    return runBench(plan);
  } catch (const std::exception& e) {
    std::cerr << "fv_bench_attack: " << e.what() << "\n";
    return 1;
  }
}
