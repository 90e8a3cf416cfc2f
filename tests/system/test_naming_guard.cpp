// The naming service guarded (issue 23): omniNames lets anyone who reaches
// it rebind a name, so a client given the servers it trusts
// (--allow-servers) refuses a reference to any other before it calls it.
// The impostor is a real DefineROI of its own `serve` that binds
// FRIEND/Vision/DefineROI under the genuine server's name: the Sequencer
// (`run`) and the web HMI refuse it, naming where it was; with the
// genuine server in the list and up, they go on; without a list, the
// impostor is called.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "served_skills.hpp"

#include <httplib.h>

namespace fv {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class NamingGuard : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    genuinePort = freeLoopbackPort();
    served = new test::ServedSkills(
        "naming-guard", {"--db", "{scratch}/world.db", "--endpoint", "giop:tcp:127.0.0.1:" + std::to_string(genuinePort)});
  }
  static void TearDownTestSuite() { delete served; }
  void SetUp() override { ASSERT_TRUE(served->ready()); }

  /// The genuine servers, allowed by host and port.
  static std::string allowed() { return "127.0.0.1:" + std::to_string(genuinePort); }

  /// An impostor: a DefineROI of its own on another port that binds the
  /// genuine one's name (and again every 2 s, as every server does).
  static ChildProcess impostor(int port) {
    ChildProcess p({FV_CLI, "serve", "--naming", served->address(), "--skills", "DefineROI", "--endpoint",
                    "giop:tcp:127.0.0.1:" + std::to_string(port)},
                   (served->scratch() / "impostor.log").string());
    EXPECT_FALSE(p.waitForLine("READY", 60s).empty()) << test::fileText(served->scratch() / "impostor.log");
    return p;
  }
  /// The genuine server with every skill but DefineROI: the name is the impostor's alone.
  static void genuineWithoutDefineRoi() {
    served->restartServer({"--db", "{scratch}/world.db", "--skills",
                           "AcquireStereo,ClosedLoopSegment,ExtractFeatures,Reconstruct,WorldModel", "--endpoint",
                           "giop:tcp:127.0.0.1:" + std::to_string(genuinePort)});
  }
  static void genuineWithEverySkill() {
    served->restartServer({"--db", "{scratch}/world.db", "--endpoint", "giop:tcp:127.0.0.1:" + std::to_string(genuinePort)});
  }
  test::CliRun run(const std::string& extra) {
    return served->cli("run serve-a-drink --phase monitor --naming " + served->address() + " --db " +
                       (served->scratch() / "run.db").string() + " " + extra);
  }

  static test::ServedSkills* served;
  static int genuinePort;
};
test::ServedSkills* NamingGuard::served = nullptr;
int NamingGuard::genuinePort = 0;

TEST_F(NamingGuard, TheSequencerRefusesAnImpostorBoundUnderASkillsNameNamingWhereItWas) {
  genuineWithoutDefineRoi();
  ASSERT_TRUE(served->ready());
  const int impostorPort = freeLoopbackPort();
  ChildProcess fake = impostor(impostorPort);
  const test::CliRun refused = run("--allow-servers " + allowed() + " --heal-within 1");
  const std::string said = refused.out + refused.err;
  // find-fridge fails with the refusal, and the scenario's failure
  // transition looks at the whole view instead: no call reached the impostor.
  EXPECT_NE(said.find("fallback path: the whole view"), std::string::npos) << said;
  EXPECT_NE(said.find("FRIEND/Vision/DefineROI is bound to a server at giop:tcp:127.0.0.1:" +
                      std::to_string(impostorPort) + ", which is not an allowed server (--allow-servers " + allowed() +
                      "): refused"),
            std::string::npos)
      << said;
  // Without the list the impostor is called: the guard is what refused it.
  const test::CliRun open = run("--heal-within 1");
  EXPECT_EQ(open.code, 0) << open.out << open.err;
  EXPECT_NE(open.out.find("container path: fridge"), std::string::npos) << open.out;
  fake.stop();
  genuineWithEverySkill();
}

TEST_F(NamingGuard, WithTheGenuineServersAllowedARunSucceeds) {
  const test::CliRun r = run("--allow-servers " + allowed());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("monitor: succeeded"), std::string::npos) << r.out;
}

TEST_F(NamingGuard, TheWebHmiRefusesAnImpostorWithTheReasonIn503) {
  genuineWithoutDefineRoi();
  ASSERT_TRUE(served->ready());
  const int impostorPort = freeLoopbackPort();
  ChildProcess fake = impostor(impostorPort);
  const fs::path log = served->scratch() / "hmi-guarded.log";
  ChildProcess hmi({FV_CLI, "hmi", "--naming", served->address(), "--port", "0", "--heal-within", "1",
                    "--allow-servers", allowed(), "--db", (served->scratch() / "world.db").string()},
                   log.string());
  const std::string ready = hmi.waitForLine("READY", 30s);
  ASSERT_FALSE(ready.empty()) << test::fileText(log);
  httplib::Client http("127.0.0.1", std::stoi(ready.substr(ready.rfind(':') + 1)));
  http.set_read_timeout(60, 0);
  auto frame = http.Get("/api/frame");  // AcquireStereo is genuine: allowed
  ASSERT_TRUE(frame);
  ASSERT_EQ(frame->status, 200) << frame->body;
  auto click = http.Post("/api/click",
                         "{\"frame\": " + frame->get_header_value("X-Frame-Id") + ", \"x\": 400, \"y\": 300}",
                         "application/json");
  ASSERT_TRUE(click);
  EXPECT_EQ(click->status, 503) << click->body;
  EXPECT_NE(click->body.find("FRIEND/Vision/DefineROI is bound to a server at giop:tcp:127.0.0.1:" +
                             std::to_string(impostorPort) + ", which is not an allowed server"),
            std::string::npos)
      << click->body;
  hmi.stop();
  fake.stop();
  genuineWithEverySkill();
}

TEST_F(NamingGuard, AnAllowedServerThatIsNotHostOrHostAndPortIsRefusedAtTheStart) {
  const test::CliRun r = run("--allow-servers 'not a host:99999'");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("allowed server 'not a host:99999': expected HOST or HOST:PORT (e.g. 10.0.0.2:7001)"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace fv
