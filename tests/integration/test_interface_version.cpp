// Peers of another interface version (docs/idl.md, Versions): a client of
// today's IDL refuses a peer built from the version-1 IDL at first contact,
// by name and version, never with MARSHAL or BAD_OPERATION; and what a
// version-1 client sees of a server of today's. The old peer is
// fv_v1_peer (tests/support/idl_v1), a process of its own.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "client/processes/local_processes.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "expect_throw_with.hpp"
#include "idl/corba/interface_version.hpp"
#include "idl/friend_vision.hh"
#include "served_skills.hpp"

namespace fv {
namespace {

namespace V = ::FRIEND::Vision;

constexpr const char* kOldDefineRoi = "FRIEND/Vision/DefineROI speaks interface version 1, this client speaks 6";
constexpr const char* kOldWorldModel = "FRIEND/WorldModel speaks interface version 1, this client speaks 6";

/// A naming service on which a version-1 DefineROI and WorldModel are bound.
class OldPeer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new test::ScratchDir("interface-version");
    naming_ = new NamingService(scratch_->path() / "names");
    peer_ = new ChildProcess({FV_V1_PEER, "serve", naming_->address()}, (scratch_->path() / "peer.log").string());
    ready_ = !peer_->waitForLine("READY", std::chrono::seconds(30)).empty();
    corba::OrbConfig config;
    config.naming = naming_->address();
    orb_ = corba::initOrb(config, "test");
  }
  static void TearDownTestSuite() {
    orb_->destroy();
    delete peer_;
    delete naming_;
    delete scratch_;
  }
  void SetUp() override { ASSERT_TRUE(ready_) << "the version-1 peer did not start"; }
  static test::CliRun cli(const std::string& args) { return test::runCli(args, scratch_->path()); }

  static test::ScratchDir* scratch_;
  static NamingService* naming_;
  static ChildProcess* peer_;
  static bool ready_;
  static CORBA::ORB_ptr orb_;
};
test::ScratchDir* OldPeer::scratch_ = nullptr;
NamingService* OldPeer::naming_ = nullptr;
ChildProcess* OldPeer::peer_ = nullptr;
bool OldPeer::ready_ = false;
CORBA::ORB_ptr OldPeer::orb_ = CORBA::ORB::_nil();

TEST_F(OldPeer, TheSequencersDirectoryRefusesItByNameAndVersion) {
  SkillDirectory skills(orb_, "FRIEND");
  const auto forget = [](V::DefineROI_ptr s) {
    s->forgetPose("");
    return 0;
  };
  try {
    skills.call<V::DefineROI>("DefineROI", 5000, 3, forget);
    ADD_FAILURE() << "a version-1 DefineROI was accepted";
  } catch (const corba::InterfaceVersionMismatch& e) {
    EXPECT_STREQ(e.what(), kOldDefineRoi);
    EXPECT_EQ(e.peerVersion(), 1u);
  }
  // A typed refusal, not a connection fault: the client does not retry it
  // and says the same the next time.
  EXPECT_THROW_WITH(skills.call<V::DefineROI>("DefineROI", 5000, 3, forget), InvalidInput, kOldDefineRoi);
}

TEST_F(OldPeer, AskAndClickRefuseIt) {
  test::CliRun r = cli("ask bottle --naming " + naming_->address());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.err, std::string("friend-vision: ") + kOldWorldModel + "\n");
  r = cli("click 10 10 --naming " + naming_->address());
  EXPECT_EQ(r.code, 1) << r.out;
  // click asks AcquireStereo for the image first, which is not bound here.
  EXPECT_NE(r.err.find("AcquireStereo is unreachable"), std::string::npos) << r.err;
}

TEST_F(OldPeer, DoctorSaysWhichNameSpeaksAnOlderVersion) {
  const test::CliRun r =
      cli("doctor --naming " + naming_->address() + " --db " + (scratch_->path() / "world.db").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(std::string("FAIL  FRIEND/Vision/DefineROI: ") + kOldDefineRoi + "\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(std::string("FAIL  FRIEND/WorldModel: ") + kOldWorldModel + "\n"), std::string::npos) << r.out;
}

TEST(InterfaceVersion, EveryRepositoryIdCarriesTheVersion) {
  const std::string major = ":" + std::to_string(V::INTERFACE_VERSION) + ".0";
  for (const char* id : {V::AcquireStereo::_PD_repoId, V::DefineROI::_PD_repoId, V::ClosedLoopSegment::_PD_repoId,
                         V::ExtractFeatures::_PD_repoId, V::Reconstruct::_PD_repoId, V::WorldModel::_PD_repoId, V::Skill::_PD_repoId,
                         V::InvalidArgument::_PD_repoId, V::FrameGone::_PD_repoId, V::NotAllowed::_PD_repoId})
    EXPECT_EQ(std::string(id).substr(std::string(id).size() - major.size()), major) << id;
  EXPECT_STREQ(V::DefineROI::_PD_repoId, "IDL:FRIEND/Vision/DefineROI:6.0");
}

TEST(InterfaceVersion, AVersion1ClientFindsNoWorldModelOfItsVersionInANewServer) {
  test::ServedSkills served("interface-version-new", {"--skills", "WorldModel", "--db", "{scratch}/world.db"});
  ASSERT_TRUE(served.ready());
  ChildProcess client({FV_V1_PEER, "call", served.address()});
  EXPECT_EQ(client.readLine(std::chrono::seconds(30)), "narrow: nil");
  EXPECT_EQ(client.waitForExit(std::chrono::seconds(10)), 0);
  // And today's client is served.
  SkillDirectory skills(served.orb(), "FRIEND");
  const auto found = skills.call<V::WorldModel>("WorldModel", 5000, 1, [](V::WorldModel_ptr w) {
    V::StoredObjects_var objects = w->latestOfClass("bottle", 1);
    return objects->length();
  });
  EXPECT_EQ(found, 0u);
}

}  // namespace
}  // namespace fv
