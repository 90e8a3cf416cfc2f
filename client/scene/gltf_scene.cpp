#include "client/scene/gltf_scene.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

// Debian's libtinygltf2d holds the implementation, built with stb_image;
// its declarations do not need stb's headers (not in libtinygltf-dev).
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include "base/errors.hpp"
#include "client/reports/output_files.hpp"

namespace fv::planning {
namespace {

using tinygltf::Value;

constexpr int kCylinderSegments = 32;

// One mesh's vertices (float x y z), their normals (unit, outwards: a
// viewer shades the shape by them) and triangle indices.
struct MeshData {
  std::vector<float> positions, normals;
  std::vector<std::uint16_t> indices;
  std::uint16_t vertex(const cv::Vec3f& p, const cv::Vec3f& n) {
    positions.insert(positions.end(), {p[0], p[1], p[2]});
    normals.insert(normals.end(), {n[0], n[1], n[2]});
    return std::uint16_t(positions.size() / 3 - 1);
  }
};

// A unit box: -0.5..0.5 on every axis; each face its own four vertices.
MeshData unitBox() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {-0.5f, 0.5f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      cv::Vec3f normal(0, 0, 0);
      normal[axis] = side * 2;
      std::uint16_t corner[4];
      int k = 0;
      for (const auto& [a, b] : {std::pair{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) {
        cv::Vec3f p;
        p[axis] = side, p[u] = a, p[v] = b;
        corner[k++] = m.vertex(p, normal);
      }
      // Counter-clockwise seen from outside.
      const bool flip = side < 0;
      const int quad[6] = {0, 1, 2, 0, 2, 3};
      for (int q = 0; q < 6; ++q) m.indices.push_back(corner[quad[flip ? 5 - q : q]]);
    }
  return m;
}

// A unit cylinder along y: radius 1, from y = -0.5 to 0.5, closed. The
// side and the two caps have vertices of their own, for their normals.
MeshData unitCylinder() {
  MeshData m;
  const int n = kCylinderSegments;
  const auto around = [&](int k) {
    const double a = 2 * CV_PI * (k % n) / n;
    return cv::Vec3f(float(std::cos(a)), 0, float(-std::sin(a)));
  };
  std::vector<std::uint16_t> low, high;
  for (int k = 0; k < n; ++k) {
    const cv::Vec3f r = around(k);
    low.push_back(m.vertex(r + cv::Vec3f(0, -0.5f, 0), r));
    high.push_back(m.vertex(r + cv::Vec3f(0, 0.5f, 0), r));
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    m.indices.insert(m.indices.end(), {low[k], low[k1], high[k1], low[k], high[k1], high[k]});
  }
  for (const float y : {-0.5f, 0.5f}) {
    const cv::Vec3f normal(0, y * 2, 0);
    const std::uint16_t centre = m.vertex({0, y, 0}, normal);
    std::vector<std::uint16_t> rim;
    for (int k = 0; k < n; ++k) rim.push_back(m.vertex(around(k) + cv::Vec3f(0, y, 0), normal));
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      if (y < 0)
        m.indices.insert(m.indices.end(), {centre, rim[k1], rim[k]});
      else
        m.indices.insert(m.indices.end(), {centre, rim[k], rim[k1]});
    }
  }
  return m;
}

// Appends `mesh` to the model's one buffer as a mesh of one primitive with
// material `material`; its index.
int addMesh(tinygltf::Model& model, const MeshData& mesh, const std::string& name, int material) {
  tinygltf::Buffer& buffer = model.buffers.front();
  const auto append = [&](const void* data, std::size_t bytes, int target) {
    while (buffer.data.size() % 4) buffer.data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0, view.byteOffset = buffer.data.size(), view.byteLength = bytes, view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.data.insert(buffer.data.end(), p, p + bytes);
    model.bufferViews.push_back(view);
    return int(model.bufferViews.size() - 1);
  };
  tinygltf::Accessor positions;
  positions.bufferView = append(mesh.positions.data(), mesh.positions.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  positions.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  positions.count = mesh.positions.size() / 3;
  positions.type = TINYGLTF_TYPE_VEC3;
  positions.minValues = {1e9, 1e9, 1e9}, positions.maxValues = {-1e9, -1e9, -1e9};
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    positions.minValues[i % 3] = std::min(positions.minValues[i % 3], double(mesh.positions[i]));
    positions.maxValues[i % 3] = std::max(positions.maxValues[i % 3], double(mesh.positions[i]));
  }
  model.accessors.push_back(positions);
  const int positionAccessor = int(model.accessors.size() - 1);
  tinygltf::Accessor normals = positions;
  normals.bufferView = append(mesh.normals.data(), mesh.normals.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  normals.minValues.clear(), normals.maxValues.clear();  // optional but for POSITION
  model.accessors.push_back(normals);
  const int normalAccessor = int(model.accessors.size() - 1);
  tinygltf::Accessor indices;
  indices.bufferView = append(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint16_t),
                              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  indices.count = mesh.indices.size();
  indices.type = TINYGLTF_TYPE_SCALAR;
  model.accessors.push_back(indices);
  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = positionAccessor;
  primitive.attributes["NORMAL"] = normalAccessor;
  primitive.indices = int(model.accessors.size() - 1);
  primitive.material = material;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh out;
  out.name = name;
  out.primitives.push_back(primitive);
  model.meshes.push_back(out);
  return int(model.meshes.size() - 1);
}

int addMaterial(tinygltf::Model& model, const std::string& name, const std::vector<double>& rgba) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = rgba;
  m.pbrMetallicRoughness.metallicFactor = 0;
  if (rgba[3] < 1) m.alphaMode = "BLEND";
  model.materials.push_back(m);
  return int(model.materials.size() - 1);
}

Value numbers(const std::vector<double>& values) {
  Value::Array a;
  for (double v : values) a.emplace_back(v);
  return Value(a);
}

Value vec(const cv::Vec3d& v) { return numbers({v[0], v[1], v[2]}); }

// A node placing a unit mesh: its pose in glTF's axes (under the root's
// turn the node's own frame is the robot's: it keeps the primitive's
// frame, turned so that the unit cylinder's y is the primitive's z).
tinygltf::Node nodeOf(const std::string& name, const Primitive& p, int mesh) {
  tinygltf::Node node;
  node.name = name;
  node.mesh = mesh;
  cv::Matx33d r = p.rotation;
  cv::Vec3d scale = p.size;
  if (p.kind == Primitive::Cylinder) {
    // The unit cylinder runs along y: the node's y must be the primitive's
    // z, so the node's frame is the primitive's turned (x, y, z) -> (x, z, -y).
    const cv::Matx33d yToZ(1, 0, 0, 0, 0, -1, 0, 1, 0);
    r = p.rotation * yToZ;
    scale = {p.size[0], p.size[1], p.size[0]};
  }
  const cv::Vec4d q = quaternionOf(r);
  node.translation = {p.centre[0], p.centre[1], p.centre[2]};
  node.rotation = {q[0], q[1], q[2], q[3]};
  node.scale = {scale[0], scale[1], scale[2]};
  return node;
}

}  // namespace

cv::Matx33d robotToGltf() { return {0, -1, 0, 0, 0, 1, -1, 0, 0}; }

std::string gltfOf(const Scene& scene) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "friend-vision";
  model.buffers.emplace_back();
  // Materials and meshes made when first used: the validator counts one
  // that nothing uses.
  std::map<std::string, int> made;
  const auto once = [&](const std::string& name, const std::function<int()>& make) {
    const auto it = made.find(name);
    return it != made.end() ? it->second : made[name] = make();
  };
  const auto material = [&](bool part) {
    return once(part ? "part colour" : "object colour", [&] {
      return part ? addMaterial(model, "container part", {0.8, 0.8, 0.8, 0.35})
                  : addMaterial(model, "object", {0.1, 0.6, 0.9, 1.0});
    });
  };
  const auto mesh = [&](bool part, Primitive::Kind kind) {
    const std::string name = std::string(part ? "part " : "object ") + (kind == Primitive::Box ? "box" : "cylinder");
    return once(name, [&] { return addMesh(model, kind == Primitive::Box ? unitBox() : unitCylinder(), name, material(part)); });
  };

  tinygltf::Node root;
  root.name = "robot base (" + scene.frame + ")";
  root.rotation = [] {
    const cv::Vec4d q = quaternionOf(robotToGltf());
    return std::vector<double>{q[0], q[1], q[2], q[3]};
  }();
  Value::Object rootExtras{{"frame", Value(scene.frame)}, {"scene", Value(scene.name)}};
  root.extras = Value(rootExtras);
  model.nodes.push_back(root);
  const auto addChild = [&](tinygltf::Node node) {
    model.nodes.push_back(std::move(node));
    model.nodes.front().children.push_back(int(model.nodes.size() - 1));
  };
  for (const Container& c : scene.containers)
    for (const PlacedBox& part : c.parts) {
      tinygltf::Node node = nodeOf(c.name + "/" + part.name, primitiveOf(part), mesh(true, Primitive::Box));
      Value::Object extras{{"kind", Value(std::string("container part"))}, {"container", Value(c.name)},
                           {"part", Value(part.name)}, {"size_m", vec(part.size)},
                           {"age_s", Value(c.ageSeconds)}};
      node.extras = Value(extras);
      addChild(std::move(node));
    }
  for (const Object& o : scene.objects) {
    const Primitive p = primitiveOf(o.shape);
    tinygltf::Node node = nodeOf(o.id, p, mesh(false, p.kind));
    const cv::Vec4d grasp = quaternionOf(o.graspRotation);
    Value::Object extras{{"kind", Value(std::string("object"))},
                         {"class", Value(o.shape.cls)},
                         {"shape", Value(toString(o.shape.shape))},
                         {"container", Value(o.container)},
                         {"dimensions_m", numbers(o.shape.dimensions)},
                         {"dimension_sigmas_m", numbers(o.shape.dimensionSigmas)},
                         {"origin_m", vec(o.shape.position)},
                         {"origin_sigma_m", vec(o.shape.positionSigma)},
                         {"axis_sigma_deg", Value(o.shape.axisSigmaDegrees)},
                         {"grasp_position_m", vec(o.graspPosition)},
                         {"grasp_rotation_xyzw", numbers({grasp[0], grasp[1], grasp[2], grasp[3]})},
                         {"age_s", Value(o.ageSeconds)}};
    node.extras = Value(extras);
    addChild(std::move(node));
  }
  tinygltf::Scene s;
  s.name = scene.name;
  s.nodes = {0};
  model.scenes.push_back(s);
  model.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw RuntimeFailure("the glTF writer failed on the scene '" + scene.name + "'");
  return out.str();
}

void saveGltfScene(const Scene& scene, const std::string& path) {
  OutputFiles files;
  files.stageText(path, gltfOf(scene));
  files.commit();
}

}  // namespace fv::planning
