// The ray caster: one primary ray per pixel against every primitive (scenes
// have a few dozen, so no acceleration structure is worth its code), one
// shadow ray to the lamp, ambient + Lambert + Blinn-Phong in linear light.
#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>

#include "camera/simulator/scene_raycast.hpp"

namespace fv::detail {
namespace {

constexpr double kEpsilon = 1e-6;
constexpr double kShadowOffset = 1e-4;  // lifts shadow rays off their surface (no acne)
constexpr double kInf = std::numeric_limits<double>::infinity();

// A primitive ready for intersection; textured ones carry the model image.
// A turned object's parts keep their bounds in the object's frame; rays
// are turned into it (`toLocal` = the object's rotation transposed).
struct Prim {
  PrimitiveType type;
  cv::Vec3d lo, hi;
  int axis;
  int material;  // -1: the model image
  int object;    // -1: a surface
  bool rotated = false;
  cv::Matx33d toLocal = cv::Matx33d::eye();
  cv::Vec3d pivot{0, 0, 0};
};

struct Hit {
  double t = kInf;
  cv::Vec3d normal;
  int prim = -1;
};

struct Shading {
  cv::Vec3d albedo;  // linear
  double specular, shininess;
};

bool inside(double v, double lo, double hi) { return v >= lo - kEpsilon && v <= hi + kEpsilon; }

// Slab test; the normal is that of the face the ray enters through.
bool hitBox(const Prim& p, const cv::Vec3d& o, const cv::Vec3d& d, double tmax, Hit& hit) {
  double t0 = kEpsilon, t1 = tmax;
  int entry = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < p.lo[i] || o[i] > p.hi[i]) return false;
      continue;
    }
    double a = (p.lo[i] - o[i]) / d[i], b = (p.hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    if (a > t0) t0 = a, entry = i;
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  if (entry < 0) return false;  // starts inside: never the case for our rays
  hit.t = t0;
  hit.normal = cv::Vec3d(0, 0, 0);
  hit.normal[entry] = d[entry] > 0 ? -1.0 : 1.0;
  return true;
}

// Two-sided rectangle: its normal faces the ray.
bool hitPlane(const Prim& p, const cv::Vec3d& o, const cv::Vec3d& d, double tmax, Hit& hit) {
  const int k = p.axis;
  if (std::abs(d[k]) < 1e-12) return false;
  const double t = (p.lo[k] - o[k]) / d[k];
  if (t <= kEpsilon || t >= tmax) return false;
  const cv::Vec3d q = o + t * d;
  for (int i = 0; i < 3; ++i)
    if (i != k && !inside(q[i], p.lo[i], p.hi[i])) return false;
  hit.t = t;
  hit.normal = cv::Vec3d(0, 0, 0);
  hit.normal[k] = d[k] > 0 ? -1.0 : 1.0;
  return true;
}

// Side wall (a quadratic in the two cross coordinates) and the two caps.
bool hitCylinder(const Prim& p, const cv::Vec3d& o, const cv::Vec3d& d, double tmax, Hit& hit) {
  const int k = p.axis, a = (k + 1) % 3, b = (k + 2) % 3;
  const double ca = 0.5 * (p.lo[a] + p.hi[a]), cb = 0.5 * (p.lo[b] + p.hi[b]);
  const double r = 0.5 * (p.hi[a] - p.lo[a]);
  const double oa = o[a] - ca, ob = o[b] - cb;
  bool found = false;
  const double A = d[a] * d[a] + d[b] * d[b];
  if (A > 1e-12) {
    const double B = 2 * (oa * d[a] + ob * d[b]), C = oa * oa + ob * ob - r * r;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return false;  // misses the infinite cylinder, so the caps too
    const double sq = std::sqrt(disc);
    for (double t : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
      if (t <= kEpsilon || t >= tmax || !inside(o[k] + t * d[k], p.lo[k], p.hi[k])) continue;
      hit.t = tmax = t;
      hit.normal = cv::Vec3d(0, 0, 0);
      hit.normal[a] = (oa + t * d[a]) / r;
      hit.normal[b] = (ob + t * d[b]) / r;
      found = true;
      break;
    }
  }
  if (std::abs(d[k]) < 1e-12) return found;
  for (double cap : {p.lo[k], p.hi[k]}) {
    const double t = (cap - o[k]) / d[k];
    if (t <= kEpsilon || t >= tmax) continue;
    const double qa = oa + t * d[a], qb = ob + t * d[b];
    if (qa * qa + qb * qb > r * r) continue;
    hit.t = tmax = t;
    hit.normal = cv::Vec3d(0, 0, 0);
    hit.normal[k] = d[k] > 0 ? -1.0 : 1.0;
    found = true;
  }
  return found;
}

bool intersectAligned(const Prim& p, const cv::Vec3d& o, const cv::Vec3d& d, double tmax, Hit& hit) {
  switch (p.type) {
    case PrimitiveType::Box: return hitBox(p, o, d, tmax, hit);
    case PrimitiveType::Plane: return hitPlane(p, o, d, tmax, hit);
    case PrimitiveType::Cylinder: return hitCylinder(p, o, d, tmax, hit);
  }
  return false;
}

// A rigid turn keeps the ray's parameter t, so only the normal turns back.
bool intersect(const Prim& p, const cv::Vec3d& o, const cv::Vec3d& d, double tmax, Hit& hit) {
  if (!p.rotated) return intersectAligned(p, o, d, tmax, hit);
  if (!intersectAligned(p, p.toLocal * (o - p.pivot) + p.pivot, p.toLocal * d, tmax, hit)) return false;
  hit.normal = p.toLocal.t() * hit.normal;
  return true;
}

class Caster {
 public:
  Caster(const Scene& scene, const cv::Mat& texture, const Lighting& lighting)
      : scene_(scene), texture_(texture), light_(lighting) {
    for (const ScenePrimitive& s : scene.surfaces) add(s, -1);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const SceneObject& o = scene.objects[i];
      for (const ScenePrimitive& s : o.parts) {
        add(s, static_cast<int>(i));
        prims_.back().rotated = o.rotated();
        prims_.back().toLocal = o.rotation.t();
        prims_.back().pivot = o.pivot;
      }
    }
    if (scene.modelImage) addModelImage(*scene.modelImage);
    for (const SceneMaterial& m : scene.materials)
      albedo_.emplace_back(toLinear(m.rgb[0]), toLinear(m.rgb[1]), toLinear(m.rgb[2]));
  }

  // Nearest hit; `bits` (if given) collects every object the ray meets.
  Hit trace(const cv::Vec3d& o, const cv::Vec3d& d, std::uint64_t* bits) const {
    Hit best;
    for (std::size_t i = 0; i < prims_.size(); ++i) {
      const Prim& p = prims_[i];
      Hit h;
      // With bits wanted, objects are tested to any depth (hidden ones too).
      const double limit = bits && p.object >= 0 ? kInf : best.t;
      if (!intersect(p, o, d, limit, h)) continue;
      if (bits && p.object >= 0) *bits |= std::uint64_t(1) << p.object;
      if (h.t < best.t) best = h, best.prim = static_cast<int>(i);
    }
    return best;
  }

  bool occluded(const cv::Vec3d& o, const cv::Vec3d& d, double dist) const {
    Hit h;
    for (const Prim& p : prims_)
      if (intersect(p, o, d, dist, h)) return true;
    return false;
  }

  int objectOf(const Hit& h) const { return h.prim < 0 ? -1 : prims_[h.prim].object; }

  cv::Vec3d shade(const cv::Vec3d& o, const cv::Vec3d& d, const Hit& h) const {
    if (h.prim < 0) return {0.01, 0.01, 0.01};  // nothing: a dark room beyond
    const cv::Vec3d q = o + h.t * d;
    const Shading s = shadingAt(prims_[h.prim], q);
    cv::Vec3d out = s.albedo.mul(light_.ambientColour) * light_.ambient;
    cv::Vec3d toLamp = scene_.lamp.position - q;
    const double dist = cv::norm(toLamp);
    toLamp /= dist;
    const double lambert = h.normal.dot(toLamp);
    if (lambert <= 0 || occluded(q + h.normal * kShadowOffset, toLamp, dist)) return out;
    const double reach2 = scene_.lamp.reach * scene_.lamp.reach;
    const cv::Vec3d lamp = light_.lampColour * (light_.lampIntensity * reach2 / (reach2 + dist * dist));
    out += s.albedo.mul(lamp) * lambert;
    const cv::Vec3d half = cv::normalize(toLamp - d);
    const double nh = std::max(0.0, h.normal.dot(half));
    out += lamp * (s.specular * std::pow(nh, s.shininess));
    return out;
  }

 private:
  void add(const ScenePrimitive& s, int object) {
    prims_.push_back({s.type, s.lo, s.hi, s.axis, s.material, object, false, cv::Matx33d::eye(), {0, 0, 0}});
  }

  void addModelImage(const SceneModelImage& m) {
    const cv::Vec3d half(m.size.width / 2, m.size.height / 2, 0);
    prims_.push_back({PrimitiveType::Plane, m.centre - half, m.centre + half, 2, -1, -1, false, cv::Matx33d::eye(), {0, 0, 0}});
  }

  Shading shadingAt(const Prim& p, const cv::Vec3d& q) const {
    if (p.material >= 0) {
      const SceneMaterial& m = scene_.materials[p.material];
      return {albedo_[p.material], m.specular, m.shininess};
    }
    // The model image: printed paper, bilinear lookup, a faint sheen.
    const float u = float((q[0] - p.lo[0]) / (p.hi[0] - p.lo[0]) * (texture_.cols - 1));
    const float v = float((q[1] - p.lo[1]) / (p.hi[1] - p.lo[1]) * (texture_.rows - 1));
    return {bilinear(u, v), 0.05, 30};
  }

  cv::Vec3d bilinear(float u, float v) const {
    const int x0 = std::clamp(int(u), 0, texture_.cols - 2), y0 = std::clamp(int(v), 0, texture_.rows - 2);
    const float fx = std::clamp(u - x0, 0.f, 1.f), fy = std::clamp(v - y0, 0.f, 1.f);
    const cv::Vec3f* r0 = texture_.ptr<cv::Vec3f>(y0);
    const cv::Vec3f* r1 = texture_.ptr<cv::Vec3f>(y0 + 1);
    const cv::Vec3f top = r0[x0] * (1 - fx) + r0[x0 + 1] * fx;
    const cv::Vec3f bottom = r1[x0] * (1 - fx) + r1[x0 + 1] * fx;
    const cv::Vec3f c = top * (1 - fy) + bottom * fy;
    return {c[0], c[1], c[2]};
  }

  const Scene& scene_;
  const cv::Mat& texture_;
  const Lighting& light_;
  std::vector<Prim> prims_;
  std::vector<cv::Vec3d> albedo_;
};

// A sensor's pixel gathers the light of its whole area: where an object's
// outline crosses a pixel, its value mixes the two sides, and that mix is
// what places an edge to a fraction of a pixel. So every pixel whose label
// differs from a neighbour's is the mean of four rays spread over it (its
// label stays its centre's, the masks of the truth are unchanged).
template <typename RayAt>
void antialiasObjectEdges(const Caster& caster, const cv::Vec3d& eye, const RayAt& rayAt, RaycastView& view) {
  const cv::Mat& labels = view.labels;
  cv::parallel_for_(cv::Range(0, labels.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const std::uint8_t* up = labels.ptr<std::uint8_t>(std::max(y - 1, 0));
      const std::uint8_t* here = labels.ptr<std::uint8_t>(y);
      const std::uint8_t* down = labels.ptr<std::uint8_t>(std::min(y + 1, labels.rows - 1));
      cv::Vec3f* rad = view.radiance.ptr<cv::Vec3f>(y);
      for (int x = 0; x < labels.cols; ++x) {
        const std::uint8_t l = here[x];
        const bool edge = up[x] != l || down[x] != l || (x > 0 && here[x - 1] != l) ||
                          (x + 1 < labels.cols && here[x + 1] != l);
        if (!edge) continue;
        cv::Vec3d sum(0, 0, 0);
        for (const cv::Point2d offset : {cv::Point2d(-0.25, -0.25), cv::Point2d(0.25, -0.25), cv::Point2d(-0.25, 0.25),
                                         cv::Point2d(0.25, 0.25)}) {
          const cv::Vec3d d = rayAt(x + offset.x, y + offset.y);
          sum += caster.shade(eye, d, caster.trace(eye, d, nullptr));
        }
        rad[x] = cv::Vec3f(float(sum[0] / 4), float(sum[1] / 4), float(sum[2] / 4));
      }
    }
  });
}

}  // namespace

double toLinear(double srgb255) { return std::pow(std::clamp(srgb255, 0.0, 255.0) / 255.0, 2.2); }
double toEncoded(double linear) { return 255.0 * std::pow(std::clamp(linear, 0.0, 1.0), 1 / 2.2); }

RaycastView raycastView(const Scene& scene, const cv::Mat& texture, const Lighting& lighting,
                        const SyntheticRig& rig, const CameraMount& camera, bool silhouettes) {
  const cv::Vec3d eye = camera.translation;
  const Caster caster(scene, texture, lighting);
  const cv::Size size = rig.imageSize;
  const cv::Point2d c = rig.centre();
  RaycastView view;
  view.radiance.create(size, CV_32FC3);
  view.labels.create(size, CV_8UC1);
  if (silhouettes) view.silhouettes.assign(std::size_t(size.area()), 0);
  const auto rayAt = [&](double x, double y) {
    return camera.rotation * cv::normalize(cv::Vec3d((x - c.x) / rig.focalPx, (y - c.y) / rig.focalPx, 1.0));
  };
  // Rows are independent, so the two cores share them; no allocation inside.
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      cv::Vec3f* rad = view.radiance.ptr<cv::Vec3f>(y);
      std::uint8_t* lab = view.labels.ptr<std::uint8_t>(y);
      std::uint64_t* bits = silhouettes ? &view.silhouettes[std::size_t(y) * size.width] : nullptr;
      for (int x = 0; x < size.width; ++x) {
        const cv::Vec3d d = rayAt(x, y);
        const Hit h = caster.trace(eye, d, bits ? bits + x : nullptr);
        const cv::Vec3d r = caster.shade(eye, d, h);
        rad[x] = cv::Vec3f(float(r[0]), float(r[1]), float(r[2]));
        lab[x] = static_cast<std::uint8_t>(caster.objectOf(h) + 1);
      }
    }
  });
  antialiasObjectEdges(caster, eye, rayAt, view);
  return view;
}

}  // namespace fv::detail
