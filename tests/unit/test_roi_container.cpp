// Container ROI on real data: opencv-doc's box.png found in
// box_in_scene.png (corners against the hand-measured fixture), refused on
// scenes without it, and the catalogue and bad-input checks.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "skills/roi/container.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "test_support.hpp"

namespace fv {
namespace {

std::array<cv::Point2d, 4> measuredCorners() {
  std::ifstream in(test::fixture("box_in_scene_corners.csv"));
  std::array<cv::Point2d, 4> corners;
  std::string line;
  int k = 0;
  while (std::getline(in, line) && k < 4) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::string name;
    fields >> name >> corners[k].x >> corners[k].y;
    ++k;
  }
  EXPECT_EQ(k, 4) << "fixture box_in_scene_corners.csv";
  return corners;
}

double worstCornerError(const ContainerRoi& roi) {
  const auto truth = measuredCorners();
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(roi.corners[i] - truth[i]));
  return worst;
}

PathVariables samples() { return {{"FRIEND_VISION_DATA", test::sampleDir()}}; }

class BoxInScene : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    model = std::make_unique<ContainerModel>(
        findSpec(loadCatalogue(catalogueDir(), samples()), "box"));
  }
  static void TearDownTestSuite() { model.reset(); }
  void SetUp() override {
    scene = test::sampleImage("box_in_scene.png");
    ASSERT_FALSE(scene.empty());
  }
  /// The scene with the box's face painted over in flat grey.
  cv::Mat withoutBox() const {
    cv::Mat painted = scene.clone();
    std::vector<cv::Point> quad;
    for (const auto& c : measuredCorners()) quad.emplace_back(cvRound(c.x), cvRound(c.y));
    cv::fillConvexPoly(painted, quad, cv::Scalar::all(128));
    cv::polylines(painted, quad, true, cv::Scalar::all(128), 12);
    return painted;
  }
  static std::unique_ptr<ContainerModel> model;
  cv::Mat scene;
};
std::unique_ptr<ContainerModel> BoxInScene::model;

TEST_F(BoxInScene, PyramidPathPutsTheCornersOnTheBox) {
  const ContainerRoi roi = findContainer(*model, scene);
  EXPECT_EQ(roi.path, FindPath::Pyramid);
  EXPECT_EQ(roi.name, "box");
  EXPECT_LT(worstCornerError(roi), 3.0);
  EXPECT_GE(roi.inliers, 15);
  EXPECT_GT(roi.confidence, 0.3);
  EXPECT_LE(roi.confidence, 1.0);
}

TEST_F(BoxInScene, FullResolutionReferenceAgrees) {
  FindOptions options;
  options.fullResolution = true;
  const ContainerRoi roi = findContainer(*model, scene, options);
  EXPECT_EQ(roi.path, FindPath::FullResolution);
  EXPECT_LT(worstCornerError(roi), 3.0);
}

TEST_F(BoxInScene, RoiHoldsTheFaceAndTheBoxBehindIt) {
  const ContainerRoi roi = findContainer(*model, scene);
  const cv::Rect image({0, 0}, scene.size());
  EXPECT_EQ(roi.rect & image, roi.rect);
  cv::Rect2d face = cv::boundingRect(std::vector<cv::Point2f>(roi.corners.begin(), roi.corners.end()));
  EXPECT_LE(roi.rect.x, face.x + 1);
  EXPECT_LE(roi.rect.y, face.y + 1);
  EXPECT_GE(roi.rect.br().x, face.br().x - 1);
  EXPECT_GE(roi.rect.br().y, face.br().y - 1);
  // 3 cm of depth behind a face seen obliquely widens the ROI, a little.
  EXPECT_GT(roi.rect.area(), face.area());
  EXPECT_LT(roi.rect.area(), 1.5 * face.area());
}

TEST_F(BoxInScene, PoseFollowsFromTheMetricSize) {
  // 10 cm across ~166 px with the default f = 410 px (512 px wide): ~0.25 m.
  const ContainerRoi roi = findContainer(*model, scene);
  EXPECT_NEAR(roi.tvec[2], 0.25, 0.03);
  Intrinsics twiceTheFocal = Intrinsics::defaultFor(scene.size());
  twiceTheFocal.K(0, 0) *= 2, twiceTheFocal.K(1, 1) *= 2;
  EXPECT_NEAR(findContainer(*model, scene, twiceTheFocal).tvec[2], 0.50, 0.06);
}

TEST_F(BoxInScene, ConfirmsAKnownContainerFromItsPrior) {
  FindOptions options;
  // The last pose, a few pixels off: the container is where it was, the
  // robot's view not exactly.
  options.prior = cv::Matx33d(1, 0, 4, 0, 1, -3, 0, 0, 1) * findContainer(*model, scene).homography;
  const ContainerRoi roi = findContainer(*model, scene, options);
  EXPECT_EQ(roi.path, FindPath::Confirm);
  EXPECT_LT(worstCornerError(roi), 3.0);
}

TEST_F(BoxInScene, AWrongPriorFallsBackToTheSearch) {
  FindOptions options;
  options.prior = cv::Matx33d(0.5, 0, 300, 0, 0.5, 10, 0, 0, 1);
  options.searchWindow = {300, 10, 162, 112};
  const ContainerRoi roi = findContainer(*model, scene, options);
  EXPECT_EQ(roi.path, FindPath::Pyramid);
  EXPECT_LT(worstCornerError(roi), 3.0);
}

TEST_F(BoxInScene, ASceneWithoutTheBoxIsNotFoundWithTheFigures) {
  const cv::Mat smarties = test::sampleImage("smarties.png");
  try {
    findContainer(*model, smarties);
    FAIL() << "found a box in smarties.png";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("inliers, need 15"), std::string::npos) << e.what();
  }
  EXPECT_THROW(findContainer(*model, withoutBox()), NotFound);
  FindOptions full;
  full.fullResolution = true;
  EXPECT_THROW(findContainer(*model, withoutBox(), full), NotFound);
}

TEST_F(BoxInScene, APriorDoesNotConfirmABoxThatIsGone) {
  FindOptions options;
  options.prior = findContainer(*model, scene).homography;
  try {
    findContainer(*model, withoutBox(), options);
    FAIL() << "confirmed a painted-over box";
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("tracked from the prior pose"), std::string::npos) << e.what();
  }
}

TEST_F(BoxInScene, AModelAloneGivesTheModelsQuadrilateral) {
  const ContainerModel alone(modelOnlySpec(test::sampleDir() + "/box.png"));
  const ContainerRoi roi = findContainer(alone, scene);
  const cv::Rect face =
      cv::boundingRect(std::vector<cv::Point2f>(roi.corners.begin(), roi.corners.end()));
  // The same rectangle up to the rounding outwards of the ROI.
  EXPECT_LE(std::abs(roi.rect.x - face.x), 1);
  EXPECT_LE(std::abs(roi.rect.y - face.y), 1);
  EXPECT_LE(std::abs(roi.rect.br().x - face.br().x), 2);
  EXPECT_LE(std::abs(roi.rect.br().y - face.br().y), 2);
}

TEST_F(BoxInScene, BadScenesAreRefused) {
  EXPECT_THROW(findContainer(*model, cv::Mat()), InvalidInput);
  cv::Mat floating;
  scene.convertTo(floating, CV_32F);
  try {
    findContainer(*model, floating);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("8-bit grey or BGR"), std::string::npos) << e.what();
  }
  FindOptions options;
  options.minInliers = 3;
  EXPECT_THROW(findContainer(*model, scene, options), InvalidInput);
}

TEST(ContainerCatalogue, AMissingModelImageIsInvalidInput) {
  ContainerSpec spec = findSpec(loadCatalogue(catalogueDir(), samples()), "box");
  spec.modelImage = "/nonexistent/label.png";
  try {
    ContainerModel model(spec);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/label.png"), std::string::npos) << e.what();
  }
}

TEST(ContainerCatalogue, ReadsTheShippedEntry) {
  const auto catalogue = loadCatalogue(catalogueDir(), samples());
  const ContainerSpec& box = findSpec(catalogue, "box");
  EXPECT_EQ(box.modelImage, (std::filesystem::path(test::sampleDir()) / "box.png").lexically_normal().string());
  EXPECT_DOUBLE_EQ(box.modelWidth, 0.10);
  EXPECT_DOUBLE_EQ(box.boxMax.z, 0.03);
  try {
    findSpec(catalogue, "cupboard");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("it has: box, fridge, book-shelf, microwave"), std::string::npos) << e.what();
  }
}

class CatalogueFile : public testing::Test {
 protected:
  void SetUp() override {
    folder = std::filesystem::temp_directory_path() /
             ("fv_catalogue_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
              "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder);
  }
  void TearDown() override { std::filesystem::remove_all(folder); }
  std::string write(const std::string& text) {
    const std::string file = (folder / "entry.yml").string();
    std::ofstream(file) << "%YAML:1.0\n---\n" << text;
    return file;
  }
  std::filesystem::path folder;
};

TEST_F(CatalogueFile, AMissingKeyIsNamed) {
  const std::string file = write("name: shelf\nmodel:\n  image: label.png\nbox:\n  min: [0, 0, 0]\n  max: [1, 1, 1]\n");
  try {
    loadContainerSpec(file);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("model.width"), std::string::npos) << e.what();
  }
}

TEST_F(CatalogueFile, RelativeImagesAreBesideTheFileAndPlaceholdersAreResolvedWhenGiven) {
  const std::string text = "name: shelf\nmodel:\n  image: label.png\n  width: 0.2\n"
                           "box:\n  min: [-0.1, 0, 0]\n  max: [0.5, 0.4, 0.3]\n";
  EXPECT_EQ(loadContainerSpec(write(text)).modelImage, (folder / "label.png").string());
  const std::string placeholder = "name: shelf\nmodel:\n  image: \"${FV_NO_SUCH_VARIABLE}/a.png\"\n"
                                  "  width: 0.2\nbox:\n  min: [0, 0, 0]\n  max: [1, 1, 1]\n";
  // Without a value the entry still loads (its sizes and box serve a model
  // image given in memory); reading the image from it names the placeholder.
  const ContainerSpec unresolved = loadContainerSpec(write(placeholder));
  EXPECT_EQ(unresolved.modelImage, "${FV_NO_SUCH_VARIABLE}/a.png");
  try {
    ContainerModel model(unresolved);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("${FV_NO_SUCH_VARIABLE}"), std::string::npos) << e.what();
  }
  EXPECT_EQ(loadContainerSpec(write(placeholder), {{"FV_NO_SUCH_VARIABLE", "/x"}}).modelImage, "/x/a.png");
}

TEST(ContainerSearch, ALargeNoiseSceneIsSearchedWithinThePixelBudgetOnly) {
  // 2048x2048 of noise: no level finds the box; the finer retries stop at
  // the level of at most 1024x768 pixels (level 2, 512x512) instead of
  // running SIFT on the full 4 Mpx (seconds and gigabytes for a caller
  // that sends noise).
  cv::Mat noise(2048, 2048, CV_8UC1);
  cv::randu(noise, 0, 255);
  const ContainerModel model(modelOnlySpec(test::sampleDir() + "/box.png"));
  try {
    findContainer(model, noise);
    FAIL() << "expected NotFound";
  } catch (const NotFound& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SIFT on 512x512, level 2"), std::string::npos) << what;
    EXPECT_EQ(what.find("level 1"), std::string::npos) << what;
    EXPECT_EQ(what.find("SIFT on 2048x2048"), std::string::npos) << what;
  }
  FindOptions tiny;
  tiny.maxSiftPixels = 10;
  EXPECT_THROW(findContainer(model, noise, tiny), InvalidInput);
}

}  // namespace
}  // namespace fv
