// One heal policy for every client (issue 23): each client of the naming
// service (run, ask, click, evaluate --naming, scene export --naming and
// the web HMI), started while its server or the naming service is down,
// says that it retries, and answers once the server is started again or
// the naming service comes back empty and the servers bind themselves
// again, within the policy's 30 s. Real processes: omniNames, serve, the
// client; the moment of the fault is the client's own first retry line,
// never a clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "served_skills.hpp"

#include <httplib.h>

namespace fv {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::vector<std::string> kServeArgs{"--db", "{scratch}/world.db"};

enum class Fault { ServerDown, NamingServiceDown };

std::string faultName(Fault fault) { return fault == Fault::ServerDown ? "ServerDown" : "NamingServiceDown"; }

struct Client {
  std::string name;
  /// Its command line after the program; "{naming}" and "{scratch}" replaced.
  std::vector<std::string> args;
  std::string answers;  ///< what its standard output holds when it answered
};

void PrintTo(const Client& client, std::ostream* os) { *os << client.name; }

/// One serve (every skill, a World Model) on a private naming service,
/// with a look stored for `ask` to find.
class HealingFixture : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    served = new test::ServedSkills("client-healing", kServeArgs);
    const SceneTruth truth = renderScene(loadBuiltinScene("fridge"), lightingByName("neutral")).truth;
    for (const ObjectTruth& o : truth.objects)
      if (o.cls == "bottle") bottle = {o.bboxLeft.x + o.bboxLeft.width / 2, o.bboxLeft.y + o.bboxLeft.height / 2};
    if (!served->ready()) return;
    // A look in the World Model for `ask` to find.
    const test::CliRun r = served->cli("run serve-a-drink --phase monitor --naming " + served->address() + " --db " +
                                       (served->scratch() / "world.db").string());
    stored = r.code == 0;
  }
  static void TearDownTestSuite() { delete served; }
  void SetUp() override {
    ASSERT_TRUE(served->ready());
    ASSERT_TRUE(stored) << "the run that stores a look for ask failed";
  }

  static std::string expanded(std::string arg) {
    for (const auto& [key, value] : {std::pair<std::string, std::string>{"{naming}", served->address()},
                                     {"{scratch}", served->scratch().string()},
                                     {"{bottle-x}", std::to_string(bottle.x)},
                                     {"{bottle-y}", std::to_string(bottle.y)}})
      if (const auto at = arg.find(key); at != std::string::npos) arg.replace(at, key.size(), value);
    return arg;
  }

  /// The fault made: the server or the naming service SIGKILLed.
  static void breakIt(Fault fault) {
    if (fault == Fault::ServerDown) served->server().stop(SIGKILL);
    else served->naming().stop(SIGKILL);
  }
  /// The fault mended: the server started again, or the naming service
  /// started again empty (the servers bind themselves again every 2 s).
  static void mend(Fault fault) {
    if (fault == Fault::ServerDown) served->restartServer(kServeArgs);
    else served->naming().restartEmpty(served->scratch() / ("names-" + std::to_string(++restarts)));
  }

  /// Waits until what the client `said` so far tells a retry, or
  /// `running` stops being true; within the heal window, the longest the
  /// client retries for.
  static bool saysItRetries(const std::function<std::string()>& said, const std::function<bool()>& running) {
    for (auto until = std::chrono::steady_clock::now() + 30s; std::chrono::steady_clock::now() < until;) {
      if (said().find("and retrying") != std::string::npos) return true;
      if (!running()) return false;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

  static test::ServedSkills* served;
  static bool stored;
  static int restarts;
  static cv::Point bottle;  ///< the bottle's middle in the left image, for click
};
test::ServedSkills* HealingFixture::served = nullptr;
bool HealingFixture::stored = false;
int HealingFixture::restarts = 0;
cv::Point HealingFixture::bottle;

class ClientHealing : public HealingFixture, public testing::WithParamInterface<std::tuple<Client, Fault>> {};
class HmiHealing : public HealingFixture, public testing::WithParamInterface<Fault> {};

TEST_P(ClientHealing, AClientStartedWhileItsPeerIsDownSaysItRetriesAndAnswersOnceItIsBack) {
  const auto& [client, fault] = GetParam();
  std::vector<std::string> argv{FV_CLI};
  for (const std::string& arg : client.args) argv.push_back(expanded(arg));
  const fs::path log = served->scratch() / (client.name + ".log");
  breakIt(fault);
  ChildProcess process(argv, log.string());
  std::string out;  // a run tells its retries in its event log, on standard output; the others on standard error
  const auto said = [&] {
    for (std::string line; !(line = process.readLine(10ms)).empty();) out += line + "\n";
    return out + test::fileText(log);
  };
  const bool retried = saysItRetries(said, [&] { return process.running(); });
  mend(fault);
  ASSERT_TRUE(served->ready());
  EXPECT_TRUE(retried) << client.name << " never said it retries:\n" << out << test::fileText(log);
  for (std::string line; !(line = process.readLine(120s)).empty();) out += line + "\n";
  EXPECT_EQ(process.waitForExit(60s), std::optional<int>(0)) << out << test::fileText(log);
  EXPECT_NE(out.find(client.answers), std::string::npos) << out << test::fileText(log);
}

// The web HMI, a server of its own: a page's request while the camera's
// server is down is answered once it is back.
TEST_P(HmiHealing, APagesRequestWhileItsPeerIsDownIsAnsweredOnceItIsBack) {
  const Fault fault = GetParam();
  const fs::path log = served->scratch() / "hmi.log";
  ChildProcess hmi({FV_CLI, "hmi", "--naming", served->address(), "--port", "0", "--db",
                    (served->scratch() / "world.db").string()},
                   log.string());
  const std::string ready = hmi.waitForLine("READY", 30s);
  ASSERT_FALSE(ready.empty()) << test::fileText(log);
  const int port = std::stoi(ready.substr(ready.rfind(':') + 1));
  breakIt(fault);
  auto frame = std::async(std::launch::async, [port] {
    httplib::Client http("127.0.0.1", port);
    http.set_read_timeout(120, 0);
    auto r = http.Get("/api/frame");
    return r ? r->status : -1;
  });
  const bool retried = saysItRetries([&] { return test::fileText(log); },
                                     [&] { return frame.wait_for(0s) != std::future_status::ready; });
  mend(fault);
  ASSERT_TRUE(served->ready());
  EXPECT_TRUE(retried) << test::fileText(log);
  EXPECT_EQ(frame.get(), 200) << test::fileText(log);
}

INSTANTIATE_TEST_SUITE_P(
    EveryClient, ClientHealing,
    testing::Combine(
        testing::Values(
            Client{"run", {"run", "serve-a-drink", "--phase", "monitor", "--naming", "{naming}", "--db", "{scratch}/run.db"},
                   "monitor: succeeded: a green bottle is in the fridge"},
            Client{"ask", {"ask", "glass", "--container", "fridge", "--naming", "{naming}"}, "glass"},
            Client{"click", {"click", "{bottle-x}", "{bottle-y}", "--naming", "{naming}", "--json"}, "\"roi\""},
            Client{"evaluate", {"evaluate", "fridge", "--lighting", "neutral", "--naming", "{naming}", "--json"},
                   "\"fridge\""},
            Client{"scene-export",
                   {"scene", "export", "--naming", "{naming}", "--moveit", "{scratch}/scene.scene"}, "scene.scene"}),
        testing::Values(Fault::ServerDown, Fault::NamingServiceDown)),
    [](const testing::TestParamInfo<std::tuple<Client, Fault>>& info) {
      std::string name = std::get<0>(info.param).name;
      name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
      return name + "_" + faultName(std::get<1>(info.param));
    });

INSTANTIATE_TEST_SUITE_P(EveryFault, HmiHealing, testing::Values(Fault::ServerDown, Fault::NamingServiceDown),
                         [](const testing::TestParamInfo<Fault>& info) { return faultName(info.param); });

}  // namespace
}  // namespace fv
