// Across hosts: omniNames, the skill server and the Sequencer
// each on a test host of its own (a Linux network namespace; see
// netns_hosts.hpp), joined by a bridge, addresses 198.18.0.1..3. Every
// endpoint is set as an operator would set it (explicit -ORBendPoint /
// --endpoint), so the test shows that the references each process
// advertises are usable from another host, not only through loopback.
// The commands are the worked example of docs/operations-hosts.md.
// Needs root (CI runs as root); skipped with the reason otherwise.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "netns_hosts.hpp"
#include "scenario_expectations.hpp"
#include "test_support.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

using namespace std::chrono_literals;

constexpr const char* kNamingHost = "198.18.0.1";
constexpr const char* kSkillsHost = "198.18.0.2";
constexpr const char* kSequencerHost = "198.18.0.3";
constexpr int kNamingPort = 2809;  // each namespace has ports of its own: fixed ones cannot collide
constexpr int kSkillsPort = 2810;

class CrossHost : public testing::Test {
 protected:
  void SetUp() override {
    const std::string reason = test::TestNetwork::unavailableReason();
    if (!reason.empty()) GTEST_SKIP() << reason;
    const std::string name = testing::UnitTest::GetInstance()->current_test_info()->name();
    scratch = std::make_unique<test::ScratchDir>("cross-host-" + name);
    network = std::make_unique<test::TestNetwork>("fv-xhost-" + std::to_string(::getpid()));
    network->create({{"naming", kNamingHost}, {"skills", kSkillsHost}, {"sequencer", kSequencerHost}});

    const std::string names = (scratch->path() / "names").string();
    std::filesystem::create_directories(names);
    naming = ChildProcess(network->on("naming", {"omniNames", "-start", std::to_string(kNamingPort), "-datadir", names,
                                                 "-errlog", names + "/err.log", "-ORBendPoint",
                                                 "giop:tcp:" + std::string(kNamingHost) + ":" +
                                                     std::to_string(kNamingPort)}),
                          (scratch->path() / "omniNames.log").string());
    // Reached from the sequencer's host: the network itself works.
    for (int k = 0; k < 500 && !network->canConnectFrom("sequencer", kNamingHost, kNamingPort); ++k)
      std::this_thread::sleep_for(10ms);
    ASSERT_TRUE(network->canConnectFrom("sequencer", kNamingHost, kNamingPort))
        << "omniNames is not reachable at " << kNamingHost << ":" << kNamingPort << " from the sequencer's host";

    server = ChildProcess(network->on("skills", {FV_CLI, "serve", "--naming", namingAddress(), "--endpoint",
                                                 "giop:tcp:" + std::string(kSkillsHost) + ":" +
                                                     std::to_string(kSkillsPort)}),
                          serverLog());
    ASSERT_FALSE(server.waitForLine("READY", 20s).empty()) << "the skill server did not start: " << test::fileText(serverLog());
    db = (scratch->path() / "world.db").string();
  }

  void TearDown() override {
    // Processes first (a namespace lives on while a process is in it), then
    // the namespaces, then the files.
    server.stop();
    naming.stop();
    if (network) network->remove();
    if (network) {
      for (const auto& ns : leftOver()) ADD_FAILURE() << "namespace " << ns << " was not removed";
    }
    network.reset();
    scratch.reset();
  }

  static std::string namingAddress() { return "corbaname::" + std::string(kNamingHost) + ":" + std::to_string(kNamingPort); }
  std::string serverLog() const { return (scratch->path() / "server.log").string(); }
  std::vector<std::string> leftOver() const {
    const std::string list = test::shell("ip netns list").output;
    std::vector<std::string> left;
    const std::string prefix = "fv-xhost-" + std::to_string(::getpid()) + "-";
    for (std::size_t at = list.find(prefix); at != std::string::npos; at = list.find(prefix, at + 1))
      left.push_back(list.substr(at, list.find_first_of(" \n", at) - at));
    return left;
  }
  test::ShellResult nameclt(const std::string& args) const {
    return test::shell(network->onShell("sequencer", "nameclt -ORBInitRef NameService=" + namingAddress() + " " + args));
  }

  std::unique_ptr<test::ScratchDir> scratch;
  std::unique_ptr<test::TestNetwork> network;
  ChildProcess naming, server;
  std::string db;
};

TEST_F(CrossHost, TheHostsHaveNoWayOutOfTheirOwnNetwork) {
  for (const char* role : {"naming", "skills", "sequencer"}) {
    const test::ShellResult routes = test::shell("ip -n " + network->host(role).namespace_ + " -4 route show");
    EXPECT_EQ(routes.code, 0) << routes.output;
    EXPECT_EQ(routes.output.find("default"), std::string::npos) << role << ": " << routes.output;
    EXPECT_NE(routes.output.find("198.18.0.0/24 dev eth0"), std::string::npos) << role << ": " << routes.output;
  }
}

TEST_F(CrossHost, TheSequencersHostSeesTheSkillsAtTheSkillsHostsAddress) {
  const test::ShellResult list = nameclt("list FRIEND/Vision");
  ASSERT_EQ(list.code, 0) << list.output;
  for (const char* skill : {"AcquireStereo", "DefineROI", "ClosedLoopSegment", "ExtractFeatures", "Reconstruct"})
    EXPECT_NE(list.output.find(skill), std::string::npos) << list.output;

  // The reference omniNames hands out is the one the server advertised:
  // its only profile is the skills host's address and port.
  const test::ShellResult ior = nameclt("resolve FRIEND/Vision/ClosedLoopSegment");
  ASSERT_EQ(ior.code, 0) << ior.output;
  ASSERT_EQ(ior.output.rfind("IOR:", 0), 0u) << ior.output;
  std::string iorText = ior.output.substr(0, ior.output.find_first_of("\r\n"));
  const test::ShellResult profile = test::shell("catior " + iorText);
  ASSERT_EQ(profile.code, 0) << profile.output;
  EXPECT_NE(profile.output.find("IIOP 1.2 " + std::string(kSkillsHost) + " " + std::to_string(kSkillsPort)),
            std::string::npos)
      << profile.output;
  EXPECT_EQ(profile.output.find("127.0.0.1"), std::string::npos) << profile.output;
}

TEST_F(CrossHost, OnPlainTcpOnlyTheWorldModelsOwnHostMayStoreUnlessRemoteWritersAreLet) {
  // Without TLS a caller cannot be told from any other: by default a look
  // from another host is refused (issue 23), one from the WorldModel's own
  // host stored; --remote-writers lets every host that reaches the port.
  const auto worldModel = [&](const char* root, int port, std::vector<std::string> extra) {
    std::vector<std::string> argv{FV_CLI, "serve", "--naming", namingAddress(), "--root", root, "--skills",
                                  "WorldModel", "--db", (scratch->path() / (std::string(root) + ".db")).string(),
                                  "--endpoint", "giop:tcp:" + std::string(kSkillsHost) + ":" + std::to_string(port)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return ChildProcess(network->on("skills", argv), (scratch->path() / (std::string(root) + ".log")).string());
  };
  ChildProcess closed = worldModel("CLOSED", 2811, {}), open = worldModel("OPEN", 2812, {"--remote-writers"});
  ASSERT_FALSE(closed.waitForLine("READY", 20s).empty());
  ASSERT_FALSE(open.waitForLine("READY", 20s).empty());
  const auto store = [&](const char* host, const char* root) {
    return test::shell(network->onShell(host, std::string(FV_STORE_LOOK) + " " + namingAddress() + " " + root));
  };
  const test::ShellResult refused = store("sequencer", "CLOSED");
  EXPECT_EQ(refused.code, 3) << refused.output;
  EXPECT_NE(refused.output.find("refused: storeLook on plain TCP is for this host's own clients; the caller is at "
                                "giop:tcp:198.18.0.3:"),
            std::string::npos)
      << refused.output;
  const test::ShellResult local = store("skills", "CLOSED");
  EXPECT_EQ(local.code, 0) << local.output;
  EXPECT_EQ(local.output.rfind("stored frame ", 0), 0u) << local.output;
  const test::ShellResult let = store("sequencer", "OPEN");
  EXPECT_EQ(let.code, 0) << let.output;
  closed.stop();
  open.stop();
  WorldModel stored((scratch->path() / "CLOSED.db").string());
  EXPECT_EQ(stored.stats().looks, 1) << "only the WorldModel's own host's look";
}

TEST_F(CrossHost, TheScenarioRunsOnTheSequencersHostAgainstTheOtherTwo) {
  const std::string command = network->onShell(
      "sequencer", std::string(FV_CLI) + " run " + test::fixture("scenario-glass.json") + " --naming " +
                       namingAddress() + " --db " + db);
  const test::ShellResult r = test::shell(command);
  ASSERT_EQ(r.code, 0) << command << "\n" << r.output << "\nserver log:\n" << test::fileText(serverLog());
  EXPECT_NE(r.output.find("monitor: succeeded: a blue glass is in the fridge"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("grasp: succeeded: a blue glass is in the fridge"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("searched from the stored interval"), std::string::npos) << r.output;

  test::expectGlassScenarioStored(db);  // the 1024x768 pairs crossed the bridge intact
}

// Slowloris from another host (issue 23): 1100 connections, each half a
// GIOP header and never its rest, more than the server's 1024 connection
// threads. The server keeps 64 from that host (until its idle close) and
// closes the rest as it accepts them (idl/corba/connection_guard.hpp); a
// client of a third host is answered meanwhile. Without the limit all 1100
// are kept until their idle close ("refused 0, closed idle 1100"), and
// 2000 such connections keep a new client's call from an answer (the
// loopback case, which the limit leaves to the connection threads:
// docs/operations.md).
TEST_F(CrossHost, AHostPastItsConnectionLimitIsClosedAtAcceptAndAnotherHostIsStillAnswered) {
  const corba::OrbConfig defaults;
  const int count = static_cast<int>(defaults.maxConnectionThreads) + 76;
  const int perHost = static_cast<int>(defaults.maxConnectionsPerHost);
  ChildProcess attacker(network->on("sequencer", {FV_HALF_SENT, kSkillsHost, std::to_string(kSkillsPort),
                                                  std::to_string(count), "120"}),
                        (scratch->path() / "attacker.log").string());
  ASSERT_EQ(attacker.waitForLine("opened", 60s), "opened " + std::to_string(count));
  const test::ShellResult clicked = test::shell(network->onShell(
      "naming", std::string(FV_CLI) + " click 320 240 --heal-within 0 --timeout-ms 3000 --naming " + namingAddress()));
  // The default scene has nothing at that pixel: the answer after all its
  // calls (an acquire, a container search, the segmentations).
  EXPECT_EQ(clicked.code, 1) << clicked.output;
  EXPECT_NE(clicked.output.find("no object at pixel (320, 240): the nearest segmented object is 90 px away"),
            std::string::npos)
      << clicked.output;
  // Each connection closed: at accept with nothing said (past the limit),
  // or after its idle time with a GIOP CloseConnection.
  EXPECT_EQ(attacker.waitForLine("refused", 150s), "refused " + std::to_string(count - perHost) + ", closed idle " +
                                                       std::to_string(perHost) + ", still open 0");
  server.stop();
  EXPECT_NE(test::fileText(serverLog()).find(" from 198.18.0.3: it already holds " + std::to_string(perHost) +
                                             " (the limit of connections from one host)"),
            std::string::npos)
      << test::fileText(serverLog());
}

TEST_F(CrossHost, AServerAdvertisingLoopbackIsNamedButCannotBeCalledFromAnotherHost) {
  // The control for the test above: the same server with the default
  // endpoint (127.0.0.1), under a root of its own so the good one stays.
  ChildProcess loopback(network->on("skills", {FV_CLI, "serve", "--naming", namingAddress(), "--root", "LOOP"}),
                        (scratch->path() / "loopback.log").string());
  ASSERT_FALSE(loopback.waitForLine("READY", 20s).empty()) << test::fileText((scratch->path() / "loopback.log").string());
  const test::ShellResult list = nameclt("list LOOP/Vision");
  EXPECT_NE(list.output.find("AcquireStereo"), std::string::npos) << list.output;
  const test::ShellResult r = test::shell(network->onShell(
      "sequencer", std::string(FV_CLI) + " run " + test::fixture("scenario-glass.json") + " --phase monitor --root LOOP" +
                       " --naming " + namingAddress() + " --db " + db +
                       " --heal-within 2"));  // no wait heals an address no other host can reach
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("AcquireStereo is unreachable"), std::string::npos) << r.output;
  loopback.stop();
}

}  // namespace
}  // namespace fv
