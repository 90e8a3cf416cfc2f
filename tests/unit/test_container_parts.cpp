// A container's inner geometry (its catalogue entry's parts: walls,
// shelves) placed where DefineROI finds the container, in the robot base's
// frame: within 1 cm of where the scene's truth puts it, in every built-in
// scene with a container, straight and from the rack, under every
// lighting; cutting no object of the scene; and the catalogue's parts
// refused with their reason when they are not a container's.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/simulator/scene.hpp"
#include "camera/simulator/synthetic_scene.hpp"
#include "expect_throw_with.hpp"
#include "skills/roi/container.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "skills/roi/container_parts.hpp"
#include "cli_runner.hpp"
#include "container_truth.hpp"

namespace fv {
namespace {

Intrinsics intrinsicsOf(const SceneTruth& t) {
  Intrinsics in;
  in.K = cv::Matx33d(t.focalPx, 0, t.principal.x, 0, t.focalPx, t.principal.y, 0, 0, 1);
  return in;
}

PlacedBox boxOf(const ScenePrimitive& p, const std::string& name) {
  // A plane is a box 1 mm thick along its normal.
  cv::Vec3d size = p.hi - p.lo;
  if (p.type == PrimitiveType::Plane) size[p.axis] = 0.001;
  const CameraMount toBase = sceneToBase();
  return {name, toBase.toBase(0.5 * (p.lo + p.hi)), toBase.rotation, size};
}

struct Case {
  std::string scene, container;
};

class ContainerParts : public testing::TestWithParam<Case> {};

TEST_P(ContainerParts, LieWithinOneCentimetreOfTheTruthAndCutNoObject) {
  const Case& c = GetParam();
  const ContainerSpec spec = findSpec(loadCatalogue(catalogueDir()), c.container);
  ASSERT_GE(spec.parts.size(), 5u);
  for (const std::string& view : {c.scene, c.scene + "@" + std::string(kRackView)}) {
    const Scene scene = loadBuiltinScene(view);
    for (const std::string& lighting : lightingNames()) {
      SCOPED_TRACE(view + " under " + lighting);
      const RenderedScene r = renderScene(scene, lightingByName(lighting));
      const ContainerModel model(spec, r.modelImage);
      const ContainerRoi roi = findContainer(model, r.left, intrinsicsOf(r.truth));
      const RectifiedGeometry g{r.truth.focalPx, r.truth.principal.x, r.truth.principal.y, r.truth.baseline};
      const auto start = std::chrono::steady_clock::now();
      const CameraMount placed = modelToBase(model, roi, r.left, r.right, g, r.truth.mount);
      const double poseMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const std::vector<PlacedBox> found = placedParts(spec, placed);
      const std::vector<PlacedBox> truth = placedParts(spec, test::trueModelToBase(r.truth));
      ASSERT_EQ(found.size(), spec.parts.size());
      const CameraMount trueModel = test::trueModelToBase(r.truth);
      const cv::Matx33d turn = placed.rotation.t() * trueModel.rotation;
      const double degrees = std::acos(std::min(1.0, (cv::trace(turn) - 1) / 2)) * 180 / CV_PI;
      double worst = 0, deepest = -1;
      for (std::size_t k = 0; k < found.size(); ++k) {
        SCOPED_TRACE(found[k].name);
        const double corner = test::worstCornerDistance(found[k], truth[k]);
        worst = std::max(worst, corner);
        EXPECT_LE(corner, 0.010);
        // The part is the scene's: placed by the truth it meets one of its
        // surfaces (a wall, a shelf; the data's only check against the
        // scene file).
        bool meets = false;
        for (std::size_t s = 0; s < scene.surfaces.size(); ++s)
          meets = meets || overlapDepth(truth[k], boxOf(scene.surfaces[s], "surface")) > 0;
        EXPECT_TRUE(meets) << "no surface of " << view << " where the catalogue puts it";
        deepest = std::max(deepest, test::expectCutsNoObject(found[k], r.truth));
      }
      std::printf("[figures] %s %-8s model %.1f mm and %.2f deg off, %zu parts' worst corner %.1f mm from the truth, "
                  "deepest into an object %.1f mm; the stereo pose took %.1f ms\n",
                  view.c_str(), lighting.c_str(), 1000 * cv::norm(placed.translation - trueModel.translation), degrees,
                  found.size(), 1000 * worst, 1000 * deepest, poseMs);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ContainerParts,
                         testing::Values(Case{"fridge", "fridge"}, Case{"library", "book-shelf"},
                                         Case{"microwave", "microwave"}),
                         [](const auto& info) { return info.param.scene; });

// --- the catalogue's parts ------------------------------------------------

class BadParts : public testing::Test {
 protected:
  std::string entry(const std::string& parts) {
    const std::filesystem::path file = scratch.path() / "c.yml";
    // A line "upright: ..." goes into the model's map, the rest after the box.
    const bool model = parts.rfind("upright", 0) == 0;
    std::ofstream(file) << "%YAML:1.0\n---\nname: c\nmodel:\n  image: m.png\n  width: 0.2\n"
                        << (model ? "  " + parts : "") << "box:\n  min: [-0.2, 0.0, -0.4]\n  max: [0.2, 0.5, 0.0]\n"
                        << (model ? "" : parts);
    return file.string();
  }
  test::ScratchDir scratch{"container-parts"};
};

TEST_F(BadParts, AreRefusedNamingTheFileThePartAndWhy) {
  EXPECT_EQ(loadContainerSpec(entry("parts:\n  - { name: wall, min: [-0.25, 0, -0.4], max: [-0.2, 0.5, 0] }\n")).parts.size(),
            1u);
  EXPECT_EQ(loadContainerSpec(entry("")).parts.size(), 0u);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"parts:\n  - { name: wall, min: [0, 0, 0], max: [0, 0.5, 0.1] }\n",
       "key 'parts[0]': 'wall': expected min below max on every axis"},
      {"parts:\n  - { name: wall, min: [1.5, 0, -0.4], max: [1.6, 0.5, 0] }\n",
       "key 'parts[0]': 'wall' is not inside its model's frame: a part lies within 25 cm of the container's box"},
      {"parts:\n  - { name: a, min: [0, 0, 0], max: [0.1, 0.1, 0.1] }\n  - { name: a, min: [0, 0, 0], max: [0.1, 0.1, 0.1] }\n",
       "key 'parts[1]': two parts are called 'a'"},
      {"parts:\n  - { min: [0, 0, 0], max: [0.1, 0.1, 0.1] }\n", "parts[0].name"},
      {"parts: 3\n", "key 'parts': expected a list of {name, min, max}"},
      {"upright: maybe\n", "key 'model.upright': expected true or false, got 'maybe'"},
  };
  for (const auto& [parts, says] : cases) {
    SCOPED_TRACE(parts);
    const std::string message = test::messageOf<InvalidInput>([&] { loadContainerSpec(entry(parts)); });
    EXPECT_NE(message.find(says), std::string::npos) << message;
  }
}

TEST(PlacedParts, ANotRigidPoseIsRefused) {
  ContainerSpec spec;
  spec.name = "c";
  spec.parts = {{"wall", {0, 0, 0}, {0.1, 0.1, 0.1}}};
  CameraMount scaled;
  scaled.rotation = cv::Matx33d::eye() * 1.1;
  const std::string message = test::messageOf<InvalidInput>([&] { placedParts(spec, scaled); });
  EXPECT_EQ(message.rfind("the container 'c''s pose", 0), 0u) << message;
  const PlacedBox a{"a", {0, 0, 0}, cv::Matx33d::eye(), {1, 1, 1}}, b{"b", {0.9, 0, 0}, cv::Matx33d::eye(), {1, 1, 1}};
  EXPECT_NEAR(overlapDepth(a, b), 0.1, 1e-12);
  const PlacedBox far{"far", {3, 0, 0}, cv::Matx33d::eye(), {1, 1, 1}};
  EXPECT_LT(overlapDepth(a, far), 0);
}

}  // namespace
}  // namespace fv
