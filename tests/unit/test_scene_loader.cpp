// The scene file loader: built-in scenes load, bad files are rejected with
// messages naming the file and the key.
#include <string>

#include <gtest/gtest.h>

#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"

namespace fv {
namespace {

// A minimal valid scene; `objects` and `extra` are spliced in.
std::string sceneText(const std::string& objects, const std::string& extra = "") {
  return R"({"format_version": 1, "name": "t", "lamp": {"position": [0, -1, 0.5], "reach": 1},
    "materials": {"white": {"rgb": [240, 240, 240]}},
    "surfaces": [{"type": "plane", "normal": "z", "centre": [0, 0, 2], "size": [3, 3], "material": "white"}],
    "objects": [)" + objects + R"(],
    "container": {"name": "box", "min": [-1, -1, 1], "max": [1, 1, 2]})" + extra + "}";
}

const std::string kGlass =
    R"({"name": "glass", "class": "glass", "colour": "blue", "parts": [
        {"type": "cylinder", "centre": [0, 0, 1], "radius": 0.036, "height": 0.126, "material": "white"}]})";

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "bad.json");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput)";
}

TEST(SceneLoader, BuiltinScenesLoad) {
  for (const std::string& name : builtinSceneNames()) {
    const Scene s = loadBuiltinScene(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.objects.empty()) << name;
    EXPECT_FALSE(s.surfaces.empty()) << name;
  }
  EXPECT_TRUE(loadBuiltinScene("fridge").modelImage.has_value());
}

TEST(SceneLoader, MinimalSceneParses) {
  const Scene s = parseScene(sceneText(kGlass), "ok.json");
  ASSERT_EQ(s.objects.size(), 1u);
  const ScenePrimitive& p = s.objects[0].parts[0];
  EXPECT_EQ(p.type, PrimitiveType::Cylinder);
  EXPECT_EQ(p.axis, 1);
  EXPECT_NEAR(p.hi[1] - p.lo[1], 0.126, 1e-12);
  EXPECT_NEAR(p.hi[0] - p.lo[0], 0.072, 1e-12);
  EXPECT_FALSE(s.modelImage.has_value());
}

TEST(SceneLoader, UnknownBuiltinListsTheNames) {
  try {
    loadBuiltinScene("kitchen");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("fridge, tray, library, microwave"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kitchen"), std::string::npos);
  }
}

TEST(SceneLoader, UnknownPrimitiveTypeNamesFileAndKey) {
  const std::string msg = errorOf(sceneText(R"({"name": "x", "class": "c", "colour": "red", "parts": [
      {"type": "sphere", "centre": [0, 0, 1], "material": "white"}]})"));
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("objects[0].parts[0].type"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sphere"), std::string::npos) << msg;
}

TEST(SceneLoader, NegativeSizeIsRejected) {
  const std::string msg = errorOf(sceneText(R"({"name": "x", "class": "c", "colour": "red", "parts": [
      {"type": "box", "centre": [0, 0, 1], "size": [0.1, -0.2, 0.1], "material": "white"}]})"));
  EXPECT_NE(msg.find("objects[0].parts[0].size"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
  const std::string radius = errorOf(sceneText(R"({"name": "x", "class": "c", "colour": "red", "parts": [
      {"type": "cylinder", "centre": [0, 0, 1], "radius": -1, "height": 0.1, "material": "white"}]})"));
  EXPECT_NE(radius.find("objects[0].parts[0].radius"), std::string::npos) << radius;
}

TEST(SceneLoader, MissingKeyIsNamed) {
  const std::string msg = errorOf(sceneText(R"({"name": "x", "class": "c", "colour": "red", "parts": [
      {"type": "cylinder", "centre": [0, 0, 1], "radius": 0.03, "material": "white"}]})"));
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'objects[0].parts[0].height'"), std::string::npos) << msg;
  const std::string container = errorOf(R"({"format_version": 1, "name": "t"})");
  EXPECT_NE(container.find("missing key 'lamp'"), std::string::npos) << container;
}

TEST(SceneLoader, OtherMistakesAreNamed) {
  EXPECT_NE(errorOf(sceneText(R"({"name": "x", "class": "c", "colour": "red", "parts": [
      {"type": "box", "centre": [0, 0, 1], "size": [1, 1, 1], "material": "gold"}]})")).find("unknown material 'gold'"),
            std::string::npos);
  EXPECT_NE(errorOf(sceneText(kGlass + "," + kGlass)).find("duplicate object name 'glass'"), std::string::npos);
  EXPECT_NE(errorOf(sceneText(kGlass, R"(, "model_image": {"centre": [0, 0, 1], "size": [0.2], "seed": 1})"))
                .find("model_image.size"),
            std::string::npos);
  EXPECT_NE(errorOf("{ not json").find("expected JSON"), std::string::npos);
  // A number past a double is nlohmann's out_of_range, not a parse error: refused the same way.
  EXPECT_NE(errorOf(R"({"format_version": 6666666666666e666666})").find("expected JSON: "), std::string::npos);
  EXPECT_NE(errorOf(sceneText(R"({"name": "a/b", "class": "c", "colour": "red", "parts": []})")).find("objects[0].name"),
            std::string::npos);
  EXPECT_THROW(loadScene("/nonexistent/scene.json"), InvalidInput);
}

TEST(SceneLoader, WholeNumbersPastTheirRangeAreRefusedBeforeTheyAreConverted) {
  // scripts/fuzz: a model image's seed of 3.4e28 converted to an unsigned
  // long (undefined), and so would a format_version of 1e102 to an int.
  EXPECT_NE(errorOf(sceneText(kGlass, R"(, "model_image": {"centre": [0, 0, 1], "size": [0.2, 0.1], "seed": 3.4e28})"))
                .find("key 'model_image.seed': expected a whole number of 0 to 9007199254740992, got 3.4e+28"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"format_version": 1e102})").find("key 'format_version': expected a whole number of 1 to 1000"),
            std::string::npos);
  EXPECT_NE(errorOf(sceneText(kGlass, R"(, "model_image": {"centre": [0, 0, 1], "size": [0.2, 0.1], "pixels": [64.5, 48], "seed": 1})"))
                .find("key 'model_image.pixels[0]': expected a whole number of 1 to 8192, got 64.5"),
            std::string::npos);
}

TEST(SceneLoader, LightingNames) {
  for (const std::string& name : lightingNames()) EXPECT_EQ(lightingByName(name).name, name);
  EXPECT_THROW(lightingByName("disco"), InvalidInput);
}

}  // namespace
}  // namespace fv
