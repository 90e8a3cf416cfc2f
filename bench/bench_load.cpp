// Load: several Sequencer-like and HMI-like clients against one
// real `serve` for a bounded time, on loopback. A private omniNames on a
// free loopback port and one `friend-vision serve` (every skill and the
// WorldModel, the default synthetic fridge, a World Model file in a folder
// of its own) are started, and stopped by their pids at the end. Each
// client is a process of its own (this program with --role, its own ORB,
// so its own connections to serve: bench/load_clients.hpp says what each
// does). Every call is counted: answered, or ended by an error of a kind
// (the IDL exception, or what else ended it). serve's VmRSS, VmHWM and
// thread count are sampled from /proc/PID/status every 200 ms.
//
// Prints per operation: calls issued and answered in the measured time
// (after the warm-up), calls/s, p50, p99 and max wall time of the answered
// calls, errors by kind; every call of the run accounted; serve's memory
// after warm-up and at the end; the looks stored against the looks the
// World Model's file holds. --json prints the same as one JSON object
// (tests/system/test_load.cpp reads it).
//
//   build/fv_bench_load [--sequencers N] [--hmis M] [--seconds S] [--warmup W] [--frames F] [--json] [--dir DIR]
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/load_clients.hpp"
#include "client/processes/local_processes.hpp"
#include "tests/support/proc_files.hpp"
#include "worldmodel/world_model.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using fv::load::OpTally;
using fv::load::Tallies;

struct LoadPlan {
  int sequencers = 2, hmis = 2;
  double seconds = 20, warmup = 5;
  int timeoutMs = 30000;
  int frames = 0;  ///< serve's ring of held pairs (--frames), 0: serve's default
  bool json = false;
  std::string dir;  ///< kept when given; else a temporary folder, removed
};

/// One reading of serve's /proc/PID/status, `t` seconds after the clients started.
struct Sample : fv::test::ProcessStatus {
  double t = 0;
};

Sample readStatus(pid_t pid, double t) {
  Sample s;
  static_cast<fv::test::ProcessStatus&>(s) = fv::test::processStatus(pid);
  s.t = t;
  return s;
}

/// Samples serve's memory and threads every 200 ms on a thread of its own.
class ServeMonitor {
 public:
  explicit ServeMonitor(pid_t pid) : pid_(pid), start_(Clock::now()), thread_([this] { loop(); }) {}
  ~ServeMonitor() { stop(); }
  void stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<Sample> samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

 private:
  void loop() {
    while (!done_) {
      const Sample s = readStatus(pid_, std::chrono::duration<double>(Clock::now() - start_).count());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        samples_.push_back(s);
      }
      std::this_thread::sleep_for(200ms);
    }
  }
  pid_t pid_;
  Clock::time_point start_;
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::vector<Sample> samples_;
  std::thread thread_;
};

/// serve's VmRSS about every `step` seconds of the run: whether it levels off.
nlohmann::json timelineOf(const std::vector<Sample>& samples, double step) {
  nlohmann::json out = nlohmann::json::array();
  double next = 0;
  for (const Sample& s : samples)
    if (s.t >= next) {
      out.push_back({s.t, s.rssMiB});
      next = s.t + step;
    }
  return out;
}

/// serve's figures over the run.
struct ServeFigures {
  bool alive = false;
  Sample beforeLoad, afterWarmup, end;
  nlohmann::json rssTimeline;  ///< [t_s, MiB] about every 2 s
  double rssMaxMiB = 0;
  int threadsMax = 0;
};

ServeFigures figuresOf(const Sample& before, const std::vector<Sample>& samples, double warmup) {
  ServeFigures f;
  f.beforeLoad = before;
  if (samples.empty()) return f;
  f.afterWarmup = samples.back();
  for (auto s = samples.rbegin(); s != samples.rend() && s->t >= warmup; ++s) f.afterWarmup = *s;
  f.end = samples.back();
  f.rssTimeline = timelineOf(samples, 2.0);
  for (const Sample& s : samples) {
    f.rssMaxMiB = std::max(f.rssMaxMiB, s.rssMiB);
    f.threadsMax = std::max(f.threadsMax, s.threads);
  }
  return f;
}

/// Everything the clients did, merged per "role/operation".
struct Merged {
  Tallies measured, all;
  long storedLooks = 0;
};

void merge(Merged& m, const fv::load::ClientReport& r) {
  for (const auto& [op, t] : r.measured) {
    m.measured[r.role + "/" + op].add(t);
    m.all[r.role + "/" + op].add(t);
  }
  for (const auto& [op, t] : r.warmup) m.all[r.role + "/" + op].add(t);
  m.storedLooks += r.storedLooks;
}

/// The running load: omniNames, serve, the clients.
class LoadRun {
 public:
  explicit LoadRun(const LoadPlan& plan) : plan_(plan), dir_(folderFor(plan)) {}
  ~LoadRun() {
    if (plan_.dir.empty() && ok_) fs::remove_all(dir_);
  }

  nlohmann::json run() {
    fv::NamingService naming(dir_ / "names");
    fv::ChildProcess serve(serveArgs(naming.address()), (dir_ / "serve.log").string());
    if (serve.waitForLine("READY", 120s).empty())
      throw std::runtime_error("friend-vision serve did not start; see " + (dir_ / "serve.log").string());
    const Sample before = readStatus(serve.pid(), 0);
    ServeMonitor monitor(serve.pid());
    const Merged merged = runClients(naming.address());
    monitor.stop();
    ServeFigures figures = figuresOf(before, monitor.samples(), plan_.warmup);
    figures.alive = serve.running();
    const long inFile = looksInFile();
    nlohmann::json out = report(merged, figures, inFile, serve.pid());
    serve.stop();
    naming.stop();
    ok_ = true;
    return out;
  }

 private:
  static fs::path folderFor(const LoadPlan& plan) {
    if (!plan.dir.empty()) {
      fs::create_directories(plan.dir);
      return plan.dir;
    }
    char tmpl[] = "/tmp/fv-bench-load-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
    return tmpl;
  }
  std::string db() const { return (dir_ / "world.db").string(); }

  std::vector<std::string> serveArgs(const std::string& naming) const {
    std::vector<std::string> args{FV_CLI, "serve", "--naming", naming, "--db", db()};
    if (plan_.frames > 0) args.insert(args.end(), {"--frames", std::to_string(plan_.frames)});
    return args;
  }

  std::vector<std::string> clientArgs(const std::string& role, const std::string& naming) const {
    return {fs::read_symlink("/proc/self/exe").string(), "--role", role, "--naming", naming,
            "--seconds", std::to_string(plan_.seconds), "--warmup", std::to_string(plan_.warmup),
            "--timeout-ms", std::to_string(plan_.timeoutMs)};
  }

  /// Starts every client at once, then reads each one's report (one JSON line).
  Merged runClients(const std::string& naming) {
    std::vector<fv::ChildProcess> clients;
    for (int k = 0; k < plan_.sequencers + plan_.hmis; ++k) {
      const std::string role = k < plan_.sequencers ? "sequencer" : "hmi";
      clients.emplace_back(clientArgs(role, naming), (dir_ / ("client-" + std::to_string(k) + ".log")).string());
    }
    const auto within = std::chrono::milliseconds(
        static_cast<long>(1000 * (plan_.warmup + plan_.seconds) + 2 * plan_.timeoutMs + 30000));
    Merged merged;
    for (std::size_t k = 0; k < clients.size(); ++k) {
      const std::string line = clients[k].waitForLine("{", within);
      if (line.empty())
        throw std::runtime_error("load client " + std::to_string(k) + " gave no report; see " +
                                 (dir_ / ("client-" + std::to_string(k) + ".log")).string());
      merge(merged, fv::load::clientReportOf(nlohmann::json::parse(line)));
    }
    return merged;
  }

  long looksInFile() const {
    fv::WorldModelOptions options;
    options.readOnly = true;
    return static_cast<long>(fv::WorldModel(db(), options).stats().frames);
  }

  nlohmann::json report(const Merged& m, const ServeFigures& f, long inFile, pid_t pid) const;

  LoadPlan plan_;
  fs::path dir_;
  bool ok_ = false;
};

nlohmann::json sampleJson(const Sample& s) {
  return {{"t_s", s.t}, {"rss_mib", s.rssMiB}, {"hwm_mib", s.hwmMiB}, {"threads", s.threads}};
}


/// The untyped errors among `errors` (kinds the operation has no IDL exception for).
long untypedOf(const std::map<std::string, long>& errors) {
  long n = 0;
  for (const auto& [kind, count] : errors) n += fv::load::isTyped(kind) ? 0 : count;
  return n;
}

/// The Sequencers' measured cycles: begun (the acquire answered), lost
/// (ended by FrameGone: the pair or its segmentation left its ring before
/// the cycle's last read), stored, and the wall time of a stored one.
nlohmann::json cyclesOf(const Merged& m, double seconds) {
  const auto op = [&](const std::string& name) {
    const auto found = m.measured.find("sequencer/" + name);
    return found == m.measured.end() ? OpTally{} : found->second;
  };
  long lost = 0;
  for (const char* step : {"fromContainer", "segment", "extract", "storeLook"}) {
    const auto errors = op(step).errors;
    if (const auto gone = errors.find("FrameGone"); gone != errors.end()) lost += gone->second;
  }
  const OpTally cycle = op("cycle");
  return {{"begun", op("acquire").answered}, {"lost", lost}, {"stored", op("storeLook").answered},
          {"looks_per_s", op("storeLook").answered / seconds},
          {"p50_ms", fv::load::quantile(cycle.ms, 0.50)}, {"p99_ms", fv::load::quantile(cycle.ms, 0.99)}};
}

nlohmann::json LoadRun::report(const Merged& m, const ServeFigures& f, long inFile, pid_t pid) const {
  nlohmann::json ops = nlohmann::json::object();
  std::vector<std::string> examples;
  for (const auto& [name, all] : m.all) {
    const auto found = m.measured.find(name);
    const OpTally measured = found == m.measured.end() ? OpTally{} : found->second;
    ops[name] = {{"measured", {{"issued", measured.issued}, {"answered", measured.answered},
                               {"calls_per_s", measured.answered / plan_.seconds},
                               {"p50_ms", fv::load::quantile(measured.ms, 0.50)},
                               {"p99_ms", fv::load::quantile(measured.ms, 0.99)},
                               {"max_ms", fv::load::quantile(measured.ms, 1.0)}, {"errors", measured.errors}}},
                 {"all", {{"issued", all.issued}, {"answered", all.answered}, {"errors", all.errors},
                          {"untyped", untypedOf(all.errors)}}}};
    examples.insert(examples.end(), all.untypedExamples.begin(), all.untypedExamples.end());
  }
  return {{"sequencers", plan_.sequencers}, {"hmis", plan_.hmis}, {"cycles", cyclesOf(m, plan_.seconds)}, {"seconds", plan_.seconds}, {"frames", plan_.frames},
          {"warmup_s", plan_.warmup}, {"clients", "processes"}, {"folder", dir_.string()},
          {"ops", ops}, {"untyped_examples", examples},
          {"serve", {{"pid", pid}, {"alive", f.alive}, {"before_load", sampleJson(f.beforeLoad)},
                     {"after_warmup", sampleJson(f.afterWarmup)}, {"end", sampleJson(f.end)},
                     {"rss_max_mib", f.rssMaxMiB}, {"threads_max", f.threadsMax}, {"rss_timeline", f.rssTimeline}}},
          {"looks", {{"stored", m.storedLooks}, {"in_world_model", inFile}}}};
}

std::string errorsText(const nlohmann::json& errors) {
  std::string out;
  for (const auto& [kind, n] : errors.items()) out += (out.empty() ? "" : ", ") + kind + " " + std::to_string(n.get<long>());
  return out.empty() ? "-" : out;
}

void printTable(const nlohmann::json& r) {
  const int frames = r["frames"].get<int>();
  std::printf("load: %d sequencers, %d HMIs (processes of their own), %.0f s measured after %.0f s of warm-up, "
              "a ring of %s held pairs\n\n",
              r["sequencers"].get<int>(), r["hmis"].get<int>(), r["seconds"].get<double>(), r["warmup_s"].get<double>(),
              frames > 0 ? std::to_string(frames).c_str() : "serve's default");
  std::printf("| operation | calls | calls/s | p50 ms | p99 ms | max ms | errors (measured) | whole run: issued = answered + errors |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---|---|\n");
  for (const auto& [name, op] : r["ops"].items()) {
    const auto& m = op["measured"];
    const auto& a = op["all"];
    std::printf("| %s | %ld | %.1f | %.1f | %.1f | %.1f | %s | %ld = %ld + %s |\n", name.c_str(),
                m["issued"].get<long>(), m["calls_per_s"].get<double>(), m["p50_ms"].get<double>(),
                m["p99_ms"].get<double>(), m["max_ms"].get<double>(), errorsText(m["errors"]).c_str(),
                a["issued"].get<long>(), a["answered"].get<long>(), errorsText(a["errors"]).c_str());
  }
  const auto& s = r["serve"];
  auto rss = [&](const char* k) { return s[k]["rss_mib"].get<double>(); };
  std::printf("\nserve (pid %d, %s): VmRSS %.1f MiB before the load, %.1f MiB after warm-up, %.1f MiB at the end "
              "(%+.1f MiB), at most %.1f MiB; VmHWM %.1f MiB; threads %d before, %d after warm-up, %d at most, %d at the end\n",
              s["pid"].get<int>(), s["alive"].get<bool>() ? "alive at the end" : "DEAD at the end", rss("before_load"),
              rss("after_warmup"), rss("end"), rss("end") - rss("after_warmup"), s["rss_max_mib"].get<double>(),
              s["end"]["hwm_mib"].get<double>(), s["before_load"]["threads"].get<int>(),
              s["after_warmup"]["threads"].get<int>(), s["threads_max"].get<int>(), s["end"]["threads"].get<int>());
  std::string timeline;
  for (const auto& point : s["rss_timeline"])
    timeline += (timeline.empty() ? "" : ", ") + std::to_string(std::lround(point[0].get<double>())) + " s " +
                std::to_string(std::lround(point[1].get<double>()));
  std::printf("serve VmRSS MiB over the run: %s\n", timeline.c_str());
  std::printf("looks: %ld stored (storeLook answered), %ld in the World Model's file\n",
              r["looks"]["stored"].get<long>(), r["looks"]["in_world_model"].get<long>());
  const auto& c = r["cycles"];
  std::printf("cycles measured: %ld begun, %ld lost (FrameGone), %ld stored, %.1f looks/s; a stored cycle p50 %.1f ms, "
              "p99 %.1f ms\n",
              c["begun"].get<long>(), c["lost"].get<long>(), c["stored"].get<long>(), c["looks_per_s"].get<double>(),
              c["p50_ms"].get<double>(), c["p99_ms"].get<double>());
  for (const auto& e : r["untyped_examples"]) std::printf("untyped: %s\n", e.get<std::string>().c_str());
}

int runAsClient(const fv::load::ClientPlan& plan) {
  const fv::load::ClientReport report = fv::load::runClient(plan);
  std::cout << fv::load::toJson(report).dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Several Sequencer-like and HMI-like clients against one serve on loopback, for a bounded time");
  LoadPlan plan;
  fv::load::ClientPlan client;
  app.add_option("--sequencers", plan.sequencers, "Sequencer-like client processes")->capture_default_str()->check(CLI::Range(0, 64));
  app.add_option("--hmis", plan.hmis, "HMI-like client processes")->capture_default_str()->check(CLI::Range(0, 64));
  app.add_option("--seconds", plan.seconds, "measured time, after the warm-up")->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  app.add_option("--warmup", plan.warmup, "warm-up time")->capture_default_str()->check(CLI::Range(0.0, 600.0));
  app.add_option("--timeout-ms", plan.timeoutMs, "per call")->capture_default_str()->check(CLI::Range(100, 600000));
  app.add_option("--frames", plan.frames, "serve's ring of held pairs (serve --frames; default: serve's)")->check(CLI::Range(1, 1024));
  app.add_flag("--json", plan.json, "print one JSON object");
  app.add_option("--dir", plan.dir, "folder for the World Model, logs (kept)");
  app.add_option("--role", client.role, "internal: run as one client (sequencer or hmi)");
  app.add_option("--naming", client.naming, "internal: the client's naming service");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!client.role.empty()) {
      client.seconds = plan.seconds;
      client.warmupSeconds = plan.warmup;
      client.timeoutMs = plan.timeoutMs;
      return runAsClient(client);
    }
    if (plan.sequencers + plan.hmis == 0) throw fv::InvalidInput("no clients: give --sequencers or --hmis");
    LoadRun run(plan);
    const nlohmann::json report = run.run();
    if (plan.json) std::cout << report.dump() << "\n";
    else printTable(report);
    return 0;
  } catch (const fv::InvalidInput& e) {
    std::cerr << "fv_bench_load: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fv_bench_load: " << e.what() << "\n";
    return 1;
  }
}
