// Who may call: a real `serve` (every skill and the WorldModel)
// over omniORB's SSL transport on loopback, with certificates made by
// scripts/make-certs. A client with a certificate of the project CA is
// served; one without a certificate, or with one of another CA, is refused
// in the handshake; a reader's certificate may query the World Model but
// its storeLook is refused with NotAllowed, naming why.
//
// Each client is a process of its own (an ORB's SSL settings are the
// process's): the CLI, openssl s_client, or a fork of this test with an ORB
// made after the fork (inClient).
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <string>

#include "served_skills.hpp"
#include "smarties_look.hpp"
#include "worldmodel/world_model.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;
using namespace std::chrono_literals;

/// What a client saw, as one line: its answer or the exception's name.
using ClientWork = std::function<std::string(CORBA::ORB_ptr)>;

std::string describe(const CORBA::SystemException& e) {
  const char* minor = e.NP_minorString();
  return std::string(e._name()) + (minor ? std::string(" ") + minor : "");
}

/// Runs `work` in a forked child with an ORB of its own on `naming` and
/// `tls`; what it returned or the exception it raised, "" if it hung.
std::string inClient(const std::string& naming, const corba::TlsConfig& tls, const ClientWork& work) {
  int out[2];
  if (::pipe(out) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(out[0]);
    std::string said;
    try {
      corba::OrbConfig config;
      config.naming = naming;
      config.tls = tls;
      config.callTimeoutMs = 20000;
      CORBA::ORB_var orb = corba::initOrb(config, "test-ssl-client");
      try {
        said = work(orb);
      } catch (const V::NotAllowed& e) {
        said = std::string("NotAllowed: ") + e.info.reason.in();
      } catch (const CORBA::SystemException& e) {
        said = describe(e);
      }
      orb->destroy();
    } catch (const std::exception& e) {
      said = std::string("error: ") + e.what();
    }
    (void)!::write(out[1], said.data(), said.size());
    ::_exit(0);
  }
  ::close(out[1]);
  std::string said;
  pollfd p{out[0], POLLIN, 0};
  char chunk[512];
  while (::poll(&p, 1, 60000) > 0) {
    const ssize_t n = ::read(out[0], chunk, sizeof chunk);
    if (n <= 0) break;
    said.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  ::kill(pid, SIGKILL);  // only if it hung: it has exited after writing
  ::waitpid(pid, nullptr, 0);
  return said;
}

template <class T>
typename T::_ptr_type resolve(CORBA::ORB_ptr orb, const std::vector<std::string>& path) {
  CORBA::Object_var object = corba::resolvePath(orb, path);
  return T::_narrow(object);
}

std::string acquireFrame(CORBA::ORB_ptr orb) {
  V::AcquireStereo_var camera = resolve<V::AcquireStereo>(orb, corba::skillPath("FRIEND", "AcquireStereo"));
  const V::FrameInfo_var frame = camera->acquire(0);
  return "frame " + std::to_string(frame->width) + "x" + std::to_string(frame->height);
}

std::string cupsSeen(CORBA::ORB_ptr orb) {
  V::WorldModel_var world = resolve<V::WorldModel>(orb, corba::worldModelPath("FRIEND"));
  V::StoredObjects_var cups = world->latestOfClass("cup", 10);
  return "cups " + std::to_string(cups->length());
}

std::string storeSmarties(CORBA::ORB_ptr orb) {
  V::WorldModel_var world = resolve<V::WorldModel>(orb, corba::worldModelPath("FRIEND"));
  V::StoredLook_var stored = world->storeLook(test::smartiesLook());
  return "stored " + std::to_string(stored->objects.length()) + " objects";
}

class Ssl : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    files = new test::ScratchDir("ssl-files");
    makeCerts("project");
    makeCerts("foreign");
    // A CA file trusting both: a foreign client that knows our server's CA,
    // so what refuses it is the server, not its own check of the server.
    std::ofstream both(file("both-ca.pem"));
    both << std::ifstream(file("project/ca.pem")).rdbuf() << std::ifstream(file("foreign/ca.pem")).rdbuf();
    port = freeLoopbackPort();
    served = new test::ServedSkills("ssl", {"--db", file("world.db"), "--endpoint", endpoint(), "--tls-ca",
                                            file("project/ca.pem"), "--tls-cert", file("project/server.pem")});
  }
  static void TearDownTestSuite() {
    delete served;
    delete files;
  }
  void SetUp() override { ASSERT_TRUE(served->ready()) << "serve over SSL did not start; see " << served->scratch(); }

  static void makeCerts(const std::string& name) {
    const test::CliRun r = test::runProgram(FV_MAKE_CERTS, file(name), files->path());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static std::string file(const std::string& name) { return (files->path() / name).string(); }
  static std::string endpoint() { return "giop:ssl:127.0.0.1:" + std::to_string(port); }
  static corba::TlsConfig tls(const std::string& ca, const std::string& cert) { return {file(ca), file(cert)}; }
  static std::string client(const corba::TlsConfig& tls, const ClientWork& work) {
    return inClient(served->address(), tls, work);
  }
  /// openssl s_client's complaint when the server ends the handshake with
  /// a certificate from `args` ("" when it accepts it).
  static std::string handshakeAlert(const std::string& args) {
    const test::CliRun r = test::runProgram(
        "sleep 1 | openssl", "s_client -connect 127.0.0.1:" + std::to_string(port) + " -CAfile " +
                                 file("project/ca.pem") + " " + args,
        files->path());
    // "...:SSL routines:ssl3_read_bytes:tlsv13 alert certificate required:../ssl/..."
    const auto at = r.err.find(" alert ");
    if (at == std::string::npos) return "";
    const auto from = r.err.rfind(':', at) + 1;
    return r.err.substr(from, r.err.find(':', at) - from);
  }
  static std::int64_t framesStored() {
    WorldModelOptions options;
    options.readOnly = true;
    return WorldModel(file("world.db"), options).stats().frames;
  }

  static test::ScratchDir* files;  ///< certificates and the World Model file
  static test::ServedSkills* served;
  static int port;
};

test::ScratchDir* Ssl::files = nullptr;
test::ServedSkills* Ssl::served = nullptr;
int Ssl::port = 0;

TEST_F(Ssl, AClientWithACertificateOfTheCaIsServed) {
  EXPECT_EQ(client(tls("project/ca.pem", "project/hmi.pem"), acquireFrame), "frame 1024x768");
  EXPECT_EQ(handshakeAlert("-cert " + file("project/hmi.pem")), "");
}

TEST_F(Ssl, AWriterStoresAndTheHmiFindsItOverSsl) {
  EXPECT_EQ(client(tls("project/ca.pem", "project/sequencer.pem"), storeSmarties), "stored 5 objects");
  const test::CliRun r = served->cli("ask cup --container tray --naming " + served->address() + " --tls-ca " +
                                     file("project/ca.pem") + " --tls-cert " + file("project/hmi.pem"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("an orange cup is in the tray, seen ", 0), 0u) << r.out;
}

TEST_F(Ssl, TheSequencerRunsAScenarioOverSsl) {
  const test::CliRun r = served->cli("run serve-a-drink --naming " + served->address() + " --db " +
                                     (served->scratch() / "run.db").string() + " --tls-ca " + file("project/ca.pem") +
                                     " --tls-cert " + file("project/sequencer.pem"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" succeeded; World Model: "), std::string::npos) << r.out;
}

TEST_F(Ssl, SkillsInOtherProcessesCallEachOtherOverSsl) {
  // DefineROI and the others fetch the held pair from AcquireStereo's
  // process: a server is a client too, with its own certificate.
  test::ServedSkills camera("ssl-camera", {"--skills", "AcquireStereo", "--tls-ca", file("project/ca.pem"),
                                           "--tls-cert", file("project/server.pem")});
  ASSERT_TRUE(camera.ready());
  ChildProcess others({FV_CLI, "serve", "--naming", camera.address(), "--skills",
                       "DefineROI,ClosedLoopSegment,ExtractFeatures,Reconstruct", "--tls-ca", file("project/ca.pem"), "--tls-cert",
                       file("project/server.pem")},
                      (camera.scratch() / "others.log").string());
  ASSERT_FALSE(others.waitForLine("READY", 60s).empty());
  const test::CliRun r = camera.cli("run serve-a-drink --naming " + camera.address() + " --db " +
                                    (camera.scratch() / "run.db").string() + " --tls-ca " + file("project/ca.pem") +
                                    " --tls-cert " + file("project/sequencer.pem"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("container path: fridge at "), std::string::npos) << r.out;
}

TEST_F(Ssl, ATlsClientCallsPlainTcpOnlyToTheNamingServicesAddress) {
  // A plain server bound in the naming service (127.0.0.1) from another
  // address (127.0.0.2, loopback too): a plain client calls it, a TLS one
  // resolves its name over plain TCP but does not call it.
  test::ServedSkills plain("ssl-plain", {"--skills", "WorldModel", "--db", file("plain.db"), "--endpoint",
                                         "giop:tcp:127.0.0.2:"});
  ASSERT_TRUE(plain.ready());
  EXPECT_EQ(inClient(plain.address(), {}, cupsSeen), "cups 0");
  EXPECT_EQ(inClient(plain.address(), tls("project/ca.pem", "project/sequencer.pem"), cupsSeen),
            "TRANSIENT TRANSIENT_NoUsableProfile");
}

TEST_F(Ssl, AClientCertificateCannotPoseAsAServer) {
  // An HMI's certificate has no serverAuth: a server started with it is
  // not believed by the clients, whatever it serves.
  test::ServedSkills impostor("ssl-impostor", {"--skills", "WorldModel", "--db", file("impostor.db"), "--tls-ca",
                                               file("project/ca.pem"), "--tls-cert", file("project/hmi.pem")});
  ASSERT_TRUE(impostor.ready());
  EXPECT_EQ(inClient(impostor.address(), tls("project/ca.pem", "project/sequencer.pem"), cupsSeen),
            "TRANSIENT TRANSIENT_ConnectFailed");
}

TEST_F(Ssl, AClientWithoutACertificateIsRefused) {
  // No SSL at all: the reference has no plain TCP address to call.
  EXPECT_EQ(client({}, acquireFrame), "TRANSIENT TRANSIENT_ConnectFailed");
  // Healed for a second (the default is 30 s), each retry told, then refused.
  const test::CliRun r = served->cli("ask cup --heal-within 1 --naming " + served->address());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("re-resolving WorldModel and retrying \\(attempt 2, ")));
  EXPECT_TRUE(std::regex_search(r.err, std::regex("\nfriend-vision: WorldModel is unreachable after [0-9]+ attempts in "
                                                   "1\\.[0-9] s: TRANSIENT \\(TRANSIENT_ConnectFailed\\)\n$")))
      << r.err;
  // SSL without a certificate: the server ends the handshake.
  EXPECT_EQ(handshakeAlert(""), "tlsv13 alert certificate required");
  const test::CliRun caOnly = served->cli("ask cup --naming " + served->address() + " --tls-ca " + file("project/ca.pem"));
  EXPECT_EQ(caOnly.code, 2);
  EXPECT_EQ(caOnly.err, "friend-vision: --tls-ca needs --tls-cert FILE, this process's certificate of the CA "
                        "(scripts/make-certs)\n");
}

TEST_F(Ssl, ACertificateOfAnotherCaIsRefused) {
  // TLS 1.3: the server checks the client's certificate after the
  // client's side of the handshake is done, so its alert meets the client
  // either still connecting or waiting for its first reply.
  const std::string foreign = client(tls("both-ca.pem", "foreign/sequencer.pem"), cupsSeen);
  EXPECT_TRUE(foreign == "TRANSIENT TRANSIENT_ConnectFailed" || foreign == "COMM_FAILURE COMM_FAILURE_WaitingForReply")
      << "the server must refuse a client certificate of another CA; the client saw: " << foreign;
  EXPECT_EQ(handshakeAlert("-cert " + file("foreign/hmi.pem")), "tlsv1 alert unknown ca");
  // A server of another CA is refused by the client just as well.
  EXPECT_EQ(client(tls("foreign/ca.pem", "foreign/hmi.pem"), cupsSeen), "TRANSIENT TRANSIENT_ConnectFailed");
  const test::CliRun r = served->cli("ask cup --naming " + served->address() + " --tls-ca " + file("project/ca.pem") +
                                     " --tls-cert " + file("foreign/hmi.pem"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "friend-vision: the certificate '" + file("foreign/hmi.pem") + "' is not valid for the CA '" +
                       file("project/ca.pem") + "': unable to get local issuer certificate\n");
}

TEST_F(Ssl, AReaderMayQueryButItsStoreIsRefusedNamingWhy) {
  const auto reader = tls("project/ca.pem", "project/hmi.pem");
  const std::int64_t before = framesStored();
  EXPECT_EQ(client(reader, cupsSeen).rfind("cups ", 0), 0u);
  EXPECT_EQ(client(reader, storeSmarties),
            "NotAllowed: storeLook needs a client certificate with OU=world-model-writer; the caller's is "
            "CN=hmi,OU=world-model-reader,O=friend-vision");
  EXPECT_EQ(framesStored(), before) << "a refused store kept something";
  EXPECT_TRUE(served->server().running());
}

TEST_F(Ssl, WithTlsAServerOffersNoPlainEndpoint) {
  const test::CliRun r = served->cli("serve --naming " + served->address() + " --endpoint giop:tcp:127.0.0.1: --tls-ca " +
                                     file("project/ca.pem") + " --tls-cert " + file("project/server.pem"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "friend-vision: endpoint 'giop:tcp:127.0.0.1:' is not SSL: with --tls-ca a server listens on "
                   "giop:ssl:HOST:PORT only\n");
}

}  // namespace
}  // namespace fv
