// Where the data is at run time (base/data_paths.hpp): found relative to
// the running program, so a copied or installed binary finds its own copy
// and one without any says what it looked for.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "cli_runner.hpp"
#include "expect_throw_with.hpp"

namespace fs = std::filesystem;
using fv::test::CliRun;
using fv::test::messageOf;
using fv::test::runProgram;
using fv::test::ScratchDir;

namespace {

/// Sets (or, with nullopt, unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value->c_str(), 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};


/// The shipped data of this build, build/share/friend-vision.
const fs::path kBuildShare = FV_BUILD_SHARE;

}  // namespace

TEST(DataPaths, FindsTheBuildTreesShareFolderFromTheTestsFolder) {
  ScopedEnv share("FRIEND_VISION_SHARE", std::nullopt);
  ScopedEnv scenes("FRIEND_VISION_SCENES", std::nullopt);
  // build/tests/test_data_paths -> build/share/friend-vision (the "../" case).
  EXPECT_TRUE(fs::equivalent(fv::shareDir(), kBuildShare)) << fv::shareDir();
  EXPECT_TRUE(fs::is_regular_file(fs::path(fv::catalogueDir()) / "box.yml")) << fv::catalogueDir();
  EXPECT_TRUE(fs::is_regular_file(fs::path(fv::scenarioDir()) / "serve-a-drink.json")) << fv::scenarioDir();
  EXPECT_TRUE(fs::is_regular_file(fs::path(fv::sceneDir()) / "fridge.json")) << fv::sceneDir();
}

TEST(DataPaths, FriendVisionShareOverridesTheProgramsFolder) {
  ScratchDir dir("data-paths-override");
  ScopedEnv share("FRIEND_VISION_SHARE", dir.path().string());
  ScopedEnv scenes("FRIEND_VISION_SCENES", std::nullopt);
  EXPECT_EQ(fv::shareDir(), dir.path().string());
  EXPECT_EQ(fv::catalogueDir(), (dir.path() / "containers").string());
  EXPECT_EQ(fv::scenarioDir(), (dir.path() / "scenarios").string());
  EXPECT_EQ(fv::sceneDir(), (dir.path() / "scenes").string());
}

TEST(DataPaths, AnEmptyFriendVisionShareCountsAsUnset) {
  ScopedEnv share("FRIEND_VISION_SHARE", "");
  EXPECT_TRUE(fs::equivalent(fv::shareDir(), kBuildShare));
}

TEST(DataPaths, AFriendVisionShareThatIsNoFolderIsAnErrorNamingIt) {
  ScratchDir dir("data-paths-bad");
  const std::string missing = (dir.path() / "no-such-folder").string();
  ScopedEnv share("FRIEND_VISION_SHARE", missing);
  const std::string message = messageOf<fv::RuntimeFailure>([] { fv::shareDir(); });
  EXPECT_NE(message.find("FRIEND_VISION_SHARE"), std::string::npos) << message;
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  // Not silently the build tree's folder instead, for any of the data.
  EXPECT_THROW(fv::catalogueDir(), fv::RuntimeFailure);
  EXPECT_THROW(fv::scenarioDir(), fv::RuntimeFailure);
}

TEST(DataPaths, FriendVisionScenesOverridesTheSceneFolderOnly) {
  ScopedEnv share("FRIEND_VISION_SHARE", std::nullopt);
  ScopedEnv scenes("FRIEND_VISION_SCENES", "/elsewhere/scenes");
  EXPECT_EQ(fv::sceneDir(), "/elsewhere/scenes");
  EXPECT_TRUE(fs::equivalent(fv::catalogueDir(), kBuildShare / "containers"));
}

TEST(DataPaths, SamplesAreFriendVisionDataElseTheSystemCache) {
  {
    ScopedEnv data("FRIEND_VISION_DATA", std::nullopt);
    EXPECT_EQ(fv::sampleDir(), FV_SAMPLE_DIR);
  }
  ScopedEnv data("FRIEND_VISION_DATA", "/my/photos");
  EXPECT_EQ(fv::sampleDir(), "/my/photos");
}

/// A copy of the CLI in a folder of its own, with or without data beside it.
class CopiedProgram : public ::testing::Test {
 protected:
  ScratchDir scratch{"data-paths-copy"};
  const fs::path root = fs::canonical(scratch.path());  // as /proc/self/exe names it

  fs::path copyProgram(const fs::path& binDir) {
    fs::create_directories(binDir);
    const fs::path program = binDir / "friend-vision";
    fs::copy_file(FV_CLI, program, fs::copy_options::overwrite_existing);
    return program;
  }
  void copyShare(const fs::path& shareParent) {
    fs::create_directories(shareParent / "share");
    fs::copy(kBuildShare, shareParent / "share" / "friend-vision", fs::copy_options::recursive);
  }
  /// Without the variables that would hide where the program looks.
  CliRun run(const fs::path& program, const std::string& args) {
    return runProgram("env -u FRIEND_VISION_SHARE -u FRIEND_VISION_SCENES " + program.string(), args,
                      scratch.path());
  }
};

TEST_F(CopiedProgram, FindsTheShareFolderBesideIt) {
  const fs::path program = copyProgram(root / "alone");
  copyShare(root / "alone");
  const fs::path out = root / "render";
  const CliRun r = run(program, "scene render tray --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / "left.png"));
  // The shipped scenarios are found too: an unknown one lists them.
  const CliRun unknown = run(program, "run no-such-scenario --naming corbaname::127.0.0.1:1");
  EXPECT_EQ(unknown.code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("serve-a-drink"), std::string::npos) << unknown.err;
}

TEST_F(CopiedProgram, FindsTheInstalledShareFolderAboveBin) {
  const fs::path prefix = root / "prefix";
  const fs::path program = copyProgram(prefix / "bin");
  copyShare(prefix);
  const CliRun unknown = run(program, "run no-such-scenario --naming corbaname::127.0.0.1:1");
  EXPECT_EQ(unknown.code, 2) << unknown.err;
  EXPECT_NE(unknown.err.find("serve-a-drink"), std::string::npos) << unknown.err;
}

TEST_F(CopiedProgram, WithoutDataFailsSayingWhereItLooked) {
  const fs::path bin = root / "bare";
  const fs::path program = copyProgram(bin);
  const fs::path out = root / "render";
  const CliRun r = run(program, "scene render tray --out " + out.string());
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(out / "left.png"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find((bin / "share" / "friend-vision").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find((root / "share" / "friend-vision").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("FRIEND_VISION_SHARE"), std::string::npos) << r.err;
  // Commands that need no data still work.
  EXPECT_EQ(run(program, "scene list").code, 0);
}
