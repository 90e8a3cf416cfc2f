#include "camera/simulator/synthetic_scene.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "camera/simulator/scene_raycast.hpp"

namespace fv {
namespace {

cv::Mat intrinsics(const SyntheticRig& rig) {
  const cv::Point2d c = rig.centre();
  return (cv::Mat_<double>(3, 3) << rig.focalPx, 0, c.x, 0, rig.focalPx, c.y, 0, 0, 1);
}

// [t]x, for the essential matrix.
cv::Mat cross(const cv::Mat& t) {
  const double x = t.at<double>(0), y = t.at<double>(1), z = t.at<double>(2);
  return (cv::Mat_<double>(3, 3) << 0, -z, y, z, 0, -x, -y, x, 0);
}

void checkRig(const SyntheticRig& rig) {
  if (rig.imageSize.width < 2 || rig.imageSize.height < 2 || !(rig.focalPx > 0) || !(rig.baseline > 0)) {
    throw InvalidInput("synthetic rig: expected an image of at least 2x2, a positive focal length and baseline, got " +
                       std::to_string(rig.imageSize.width) + "x" + std::to_string(rig.imageSize.height) +
                       ", f " + std::to_string(rig.focalPx) + ", B " + std::to_string(rig.baseline));
  }
}

cv::Point2d project(const SyntheticRig& rig, const cv::Vec3d& p, double eyeX) {
  const cv::Point2d c = rig.centre();
  return {c.x + rig.focalPx * (p[0] - eyeX) / p[2], c.y + rig.focalPx * p[1] / p[2]};
}

// The image box of a scene-frame box (its 8 corners in the camera's
// frame), clipped to the image. Corners behind the camera are clipped at a
// near plane first.
cv::Rect projectBox(const SyntheticRig& rig, const CameraMount& camera, const cv::Vec3d& lo, const cv::Vec3d& hi) {
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    cv::Vec3d p = camera.toCamera({i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
    p[2] = std::max(p[2], 0.05);
    corners.push_back(project(rig, p, 0.0));
  }
  return cv::boundingRect(corners) & cv::Rect(cv::Point(0, 0), rig.imageSize);
}

// The model image resampled to about its on-screen size (area averaging,
// so the ray caster's single sample per pixel does not alias), linear RGB.
cv::Mat screenTexture(const cv::Mat& bgr, const SceneModelImage& m, const SyntheticRig& rig,
                      const CameraMount& camera) {
  const double px = rig.focalPx * m.size.width / std::max(camera.toCamera(m.centre)[2], 0.05);
  const int w = std::clamp(int(px * 1.5), 2, bgr.cols);
  const int h = std::max(2, int(std::lround(double(w) * bgr.rows / bgr.cols)));
  cv::Mat small, rgb, linear;
  cv::resize(bgr, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(linear, CV_32FC3, 1.0 / 255);
  cv::pow(linear, 2.2, linear);
  return linear;
}

// Exposure: optics blur in linear light, gamma, sensor noise, 8 bits, BGR.
cv::Mat develop(const cv::Mat& radiance, const RenderOptions& options, double sigma, std::uint64_t seed) {
  cv::Mat lin = radiance;
  if (options.blurSigma > 0) cv::GaussianBlur(radiance, lin, cv::Size(0, 0), options.blurSigma);
  cv::Mat encoded;
  cv::min(cv::max(lin, 0.0), 1.0, encoded);
  cv::pow(encoded, 1 / 2.2, encoded);
  encoded *= 255.0;
  if (options.noise && sigma > 0) {
    cv::Mat noise(encoded.size(), CV_32FC3);
    cv::RNG rng(seed);  // fixed seed: the same scene gives the same bytes
    rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
    encoded += noise;
  }
  cv::Mat rgb8, bgr8;
  encoded.convertTo(rgb8, CV_8UC3);  // rounds and saturates
  cv::cvtColor(rgb8, bgr8, cv::COLOR_RGB2BGR);
  return bgr8;
}

cv::Mat maskOf(const cv::Mat& labels, int object) {
  cv::Mat mask;
  cv::compare(labels, object + 1, mask, cv::CMP_EQ);
  return mask;
}

// The silhouette (hidden parts included) of one object: pixel count and box.
void silhouetteStats(const std::vector<std::uint64_t>& bits, cv::Size size, int object, ObjectTruth& t) {
  const std::uint64_t bit = std::uint64_t(1) << object;
  int minX = size.width, minY = size.height, maxX = -1, maxY = -1, count = 0;
  for (int y = 0; y < size.height; ++y) {
    const std::uint64_t* row = &bits[std::size_t(y) * size.width];
    for (int x = 0; x < size.width; ++x) {
      if (!(row[x] & bit)) continue;
      ++count;
      minX = std::min(minX, x), maxX = std::max(maxX, x);
      minY = std::min(minY, y), maxY = std::max(maxY, y);
    }
  }
  t.projectedPixelsLeft = count;
  t.projectedBoxLeft = count ? cv::Rect(minX, minY, maxX - minX + 1, maxY - minY + 1) : cv::Rect();
}

ObjectTruth objectTruth(const SceneObject& o, int index, const detail::RaycastView& left,
                        const detail::RaycastView& right, const SyntheticRig& rig, const CameraMount& camera) {
  ObjectTruth t;
  t.name = o.name, t.cls = o.cls, t.colour = o.colour;
  cv::Vec3d lo = o.parts[0].lo, hi = o.parts[0].hi;
  for (const ScenePrimitive& p : o.parts)
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p.lo[i]), hi[i] = std::max(hi[i], p.hi[i]);
  const cv::Vec3d scene = o.toScene((lo + hi) * 0.5);
  const cv::Vec3d centre = camera.toCamera(scene);
  t.centre = {centre[0], centre[1], centre[2]};
  t.rotation = camera.rotation.t() * o.rotation;
  const CameraMount base = sceneToBase();
  const cv::Vec3d inBase = base.toBase(scene);
  t.baseCentre = {inBase[0], inBase[1], inBase[2]};
  t.baseRotation = base.rotation * o.rotation;
  t.size = hi - lo;
  t.width = t.size[0], t.height = t.size[1];
  t.length = std::max({t.size[0], t.size[1], t.size[2]});
  t.maskLeft = maskOf(left.labels, index);
  t.maskRight = maskOf(right.labels, index);
  t.bboxLeft = cv::boundingRect(t.maskLeft);
  t.bboxRight = cv::boundingRect(t.maskRight);
  t.visiblePixelsLeft = cv::countNonZero(t.maskLeft);
  silhouetteStats(left.silhouettes, rig.imageSize, index, t);
  t.disparity = rig.focalPx * rig.baseline / centre[2];
  return t;
}

void modelTruth(const SceneModelImage& m, const SyntheticRig& rig, const CameraMount& camera, SceneTruth& truth) {
  truth.hasModelImage = true;
  truth.modelSize = m.size;
  const double w = m.size.width / 2, h = m.size.height / 2;
  const cv::Vec3d offsets[4] = {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}};  // TL TR BR BL
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d p = camera.toCamera(m.centre + offsets[i]);
    truth.modelCorners[i] = {p[0], p[1], p[2]};
    truth.modelCornersLeft[i] = project(rig, p, 0.0);
    truth.modelCornersRight[i] = project(rig, p, rig.baseline);
  }
}

}  // namespace

cv::Point2d SyntheticRig::centre() const {
  if (principal.x >= 0 && principal.y >= 0) return principal;
  return {(imageSize.width - 1) / 2.0, (imageSize.height - 1) / 2.0};
}

cv::Mat builtinSceneModelImage(const std::string& name) {
  const Scene scene = loadBuiltinScene(name);
  if (!scene.modelImage) throw InvalidInput("the built-in scene '" + name + "' has no model image");
  return modelTexture(scene.modelImage->seed, scene.modelImage->pixels);
}

StereoCalibration syntheticCalibration(const SyntheticRig& rig) {
  checkRig(rig);
  StereoCalibration c;
  c.id = "synthetic-bumblebee2-" + std::to_string(rig.imageSize.width) + "x" + std::to_string(rig.imageSize.height);
  c.imageSize = rig.imageSize;
  c.baseline = rig.baseline;
  c.focalPx = rig.focalPx;
  c.K1 = intrinsics(rig);
  c.K2 = c.K1.clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = c.D1.clone();
  c.R = cv::Mat::eye(3, 3, CV_64F);
  // OpenCV's convention: X_right = R X_left + T, the right camera at +B.
  c.T = (cv::Mat_<double>(3, 1) << -rig.baseline, 0, 0);
  c.E = cross(c.T) * c.R;
  c.F = c.K2.inv().t() * c.E * c.K1.inv();
  c.F /= c.F.at<double>(2, 2) != 0 ? c.F.at<double>(2, 2) : 1.0;
  c.R1 = cv::Mat::eye(3, 3, CV_64F);
  c.R2 = cv::Mat::eye(3, 3, CV_64F);
  c.P1 = cv::Mat::zeros(3, 4, CV_64F);
  c.K1.copyTo(c.P1(cv::Rect(0, 0, 3, 3)));
  c.P2 = c.P1.clone();
  c.P2.at<double>(0, 3) = -rig.focalPx * rig.baseline;
  const cv::Point2d pc = rig.centre();
  // As stereoRectify writes it: Z = f * B / d with d = x_left - x_right.
  c.Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -pc.x, 0, 1, 0, -pc.y, 0, 0, 0, rig.focalPx, 0, 0,
         1.0 / rig.baseline, 0);
  return c;
}

std::vector<std::string> lightingNames() { return {"neutral", "dim", "warm", "cool", "bright"}; }

Lighting lightingByName(const std::string& name) {
  // Lamp colours are linear RGB gains: tungsten (~2800 K) is heavy in red
  // and poor in blue, daylight (~6500 K and skylight) the other way round.
  // The ambient takes a weaker share of the cast, as light bounced off the
  // white walls does.
  if (name == "neutral") return {name, {1.0, 1.0, 1.0}, 1.0, {1.0, 1.0, 1.0}, 0.22};
  if (name == "dim") return {name, {1.0, 0.97, 0.92}, 0.3, {1.0, 1.0, 1.0}, 0.06};
  if (name == "warm") return {name, {1.0, 0.72, 0.42}, 1.0, {1.0, 0.85, 0.7}, 0.2};
  if (name == "cool") return {name, {0.78, 0.9, 1.12}, 1.0, {0.85, 0.93, 1.1}, 0.24};
  if (name == "bright") return {name, {1.0, 1.0, 1.0}, 1.8, {1.0, 1.0, 1.0}, 0.4};
  std::string list;
  for (const std::string& n : lightingNames()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput("lighting: expected one of " + list + ", got '" + name + "'");
}

const ObjectTruth& SceneTruth::object(const std::string& name) const {
  for (const ObjectTruth& o : objects)
    if (o.name == name) return o;
  throw InvalidInput("scene truth: expected an object of scene '" + scene + "', got '" + name + "'");
}

RenderedScene renderScene(const Scene& scene, const Lighting& lighting, const RenderOptions& options) {
  const SyntheticRig& rig = options.rig;
  checkRig(rig);
  RenderedScene out;
  const CameraMount camera = cameraInScene(scene.view);
  const CameraMount rightCamera = compose(camera, {cv::Matx33d::eye(), {rig.baseline, 0, 0}});
  cv::Mat texture;
  if (scene.modelImage) {
    out.modelImage = modelTexture(scene.modelImage->seed, scene.modelImage->pixels);
    texture = screenTexture(out.modelImage, *scene.modelImage, rig, camera);
  }
  const detail::RaycastView left = detail::raycastView(scene, texture, lighting, rig, camera, true);
  const detail::RaycastView right = detail::raycastView(scene, texture, lighting, rig, rightCamera, false);
  out.left = develop(left.radiance, options, scene.noiseSigma, scene.seed * 2 + 1);
  out.right = develop(right.radiance, options, scene.noiseSigma, scene.seed * 2 + 2);
  out.calibration = std::make_shared<const StereoCalibration>(syntheticCalibration(rig));

  SceneTruth& t = out.truth;
  t.scene = scene.name, t.lighting = lighting.name, t.view = scene.view.name;
  t.mount = cameraMountOf(scene);
  t.imageSize = rig.imageSize, t.focalPx = rig.focalPx, t.baseline = rig.baseline, t.principal = rig.centre();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    t.objects.push_back(objectTruth(scene.objects[i], int(i), left, right, rig, camera));
  t.containerName = scene.container.name;
  t.containerBoxLeft = projectBox(rig, camera, scene.container.lo, scene.container.hi);
  if (scene.modelImage) modelTruth(*scene.modelImage, rig, camera, t);
  return out;
}

}  // namespace fv
