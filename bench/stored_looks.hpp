#pragma once
// Looks like the monitor loop's, for the World Model benchmarks
// (bench_world_model.cpp, bench_scene.cpp): a frame, a container ROI, a
// robust segmentation of 180 samples and one to three classified objects,
// the containers round-robin. With shapes, each object also has its
// class's fitted shape in the base frame and the ROI the model pose
// DefineROI measured, as the scene needs.
#include <cmath>
#include <string>
#include <vector>

#include "worldmodel/records.hpp"

namespace fv::bench {

/// The catalogue's containers (skills/containers), so that a scene can be made of them.
inline const char* const kContainers[] = {"fridge", "book-shelf", "box"};
struct Kind {
  const char* objectClass;
  const char* colour;
  int lo;
  const char* shape;                 ///< its class model's (toString(ShapeKind))
  std::vector<double> dimensions;    ///< metres, dimensionsOf(shape) order
};
inline const Kind kKinds[] = {{"bottle", "green", 56, "standing_cylinder", {0.036, 0.28}},
                              {"glass", "blue", 102, "standing_cylinder", {0.036, 0.126}},
                              {"handle", "red", 162, "lying_bar", {0.011, 0.18}},
                              {"book", "red", 170, "box", {0.03, 0.2, 0.24}}};

/// A robust characteristic: a smooth count per increment, n8 a little below n.
inline std::vector<CharacteristicCount> characteristic(int seed) {
  std::vector<CharacteristicCount> samples;
  for (int i = 0; i < 180; ++i) {
    const auto n = static_cast<std::int64_t>(20000 + 15000 * std::sin((i + seed % 7) * 0.07));
    samples.push_back({n, n - 40 - (i * 13 + seed) % 200});
  }
  return samples;
}

inline ShapeRecord shapeOf(const Kind& kind, int k) {
  ShapeRecord s;
  s.kind = kind.shape;
  s.position = {1.0 + (k % 7) * 0.01, 0.1, -0.1};
  s.rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.dimensions = kind.dimensions;
  s.positionSigma = {0.002, 0.001, 0.001};
  s.axisSigmaDegrees = 0.5;
  s.dimensionSigmas.assign(kind.dimensions.size(), 0.001);
  return s;
}

inline ObjectRecord object(const Kind& kind, int k, const std::string& container, bool withShape) {
  ObjectRecord o;
  o.container = container;
  o.objectClass = kind.objectClass;
  o.colour = kind.colour;
  o.intervalLo = kind.lo;
  o.intervalHi = (kind.lo + 20) % 180;
  o.increment = kind.lo;
  o.uncertainty = 0.02 + (k % 10) * 0.001;
  o.area = 4000 + k % 1000;
  o.bbox = {200 + k % 50, 100, 60, 230};
  o.extent = o.bbox;
  o.centroid = {230.5, 215.25};
  o.hu = {0.2, 0.01, 1e-4, 1e-5, 1e-9, 1e-6, -1e-10};
  o.metric = MetricRecord{-0.13, 0.01, 1.0, 0.276, 0.073, 0.004, 0.003};
  if (withShape) o.shape = shapeOf(kind, k);
  return o;
}

/// Look `k`, 20 a second from 1.7e9 s on.
inline LookRecord look(int k, bool withShapes) {
  const std::string container = kContainers[k % 3];
  LookRecord l;
  l.frame = {0, 1.7e9 + k * 0.05, "synthetic", "synthetic-bumblebee2-1024x768", 1024, 768, 0, std::nullopt};
  l.roi.source = RoiSource::Container;
  l.roi.container = container;
  l.roi.rect = {225, 0, 574, 587};
  l.roi.corners = {{225.5, 0.25}, {799.0, 0.5}, {798.5, 587.0}, {226.0, 586.5}};
  l.roi.inliers = 81;
  l.roi.confidence = 0.9;
  // camera <- model: the model image upright 1.2 m ahead.
  if (withShapes) l.roi.modelPose = std::array<double, 12>{1, 0, 0, 0, 1, 0, 0, 0, 1, -0.1, -0.3, 1.2};
  l.segmentation.mode = "robust";
  l.segmentation.characteristic = characteristic(k);
  for (int j = 0; j <= k % 3; ++j) l.objects.push_back(object(kKinds[(k + j) % 4], k, container, withShapes));
  l.key = "bench look " + std::to_string(k);
  return l;
}

}  // namespace fv::bench
