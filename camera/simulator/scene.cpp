#include "camera/simulator/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>

#include "base/data_paths.hpp"
#include "base/errors.hpp"

namespace fv {
namespace {

using nlohmann::json;

constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: every whole number below it is exact in a double

constexpr int kFormatVersion = 1;
constexpr std::size_t kMaxObjects = 64;  // the renderer keeps one bit per object and pixel

// A JSON value with the file and the key path it was reached by, so that
// every complaint can say exactly where in which file it is.
class Node {
 public:
  Node(const json& value, std::string file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput("scene file '" + file_ + "': key '" + path_ + "': " + what);
  }

  bool has(const std::string& key) const { return value_.is_object() && value_.contains(key); }

  Node operator[](const std::string& key) const {
    if (!value_.is_object()) fail("expected an object, got " + typeName());
    if (!value_.contains(key)) {
      throw InvalidInput("scene file '" + file_ + "': missing key '" + join(key) + "'");
    }
    return {value_.at(key), file_, join(key)};
  }

  std::vector<Node> items() const {
    if (!value_.is_array()) fail("expected a list, got " + typeName());
    std::vector<Node> out;
    for (std::size_t i = 0; i < value_.size(); ++i)
      out.emplace_back(value_[i], file_, path_ + "[" + std::to_string(i) + "]");
    return out;
  }

  double number() const {
    if (!value_.is_number()) fail("expected a number, got " + typeName());
    return value_.get<double>();
  }

  /// A whole number of `lo` to `hi`, checked before it is converted (a
  /// seed of 3.4e28 as an unsigned long was undefined, scripts/fuzz).
  double whole(double lo, double hi) const {
    const double v = number();
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      fail("expected a whole number of " + std::to_string(static_cast<long long>(lo)) + " to " +
           std::to_string(static_cast<long long>(hi)) + ", got " + value_.dump().substr(0, 40));
    return v;
  }

  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("expected a positive size, got " + std::to_string(v));
    return v;
  }

  std::string text() const {
    if (!value_.is_string()) fail("expected a string, got " + typeName());
    return value_.get<std::string>();
  }

  cv::Vec3d vec3() const {
    const std::vector<Node> v = items();
    if (v.size() != 3) fail("expected 3 numbers, got " + std::to_string(v.size()));
    return {v[0].number(), v[1].number(), v[2].number()};
  }

  cv::Vec3d positiveVec3() const {
    const cv::Vec3d v = vec3();
    for (int i = 0; i < 3; ++i)
      if (!(v[i] > 0.0)) fail("expected positive sizes, got " + std::to_string(v[i]));
    return v;
  }

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool isText() const { return value_.is_string(); }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string typeName() const { return value_.type_name(); }

  const json& value_;
  std::string file_, path_;
};

int axisIndex(const Node& node) {
  const std::string a = node.text();
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  node.fail("expected x, y or z, got '" + a + "'");
}

std::string checkedName(const Node& node) {
  // Names become mask file names: keep them portable.
  static const std::regex safe("[A-Za-z0-9_-]+");
  const std::string name = node.text();
  if (!std::regex_match(name, safe)) node.fail("expected letters, digits, '-' or '_', got '" + name + "'");
  return name;
}

SceneMaterial parseMaterial(const std::string& name, const Node& node) {
  SceneMaterial m;
  m.name = name;
  m.rgb = node["rgb"].vec3();
  for (int i = 0; i < 3; ++i)
    if (m.rgb[i] < 0 || m.rgb[i] > 255) node["rgb"].fail("expected 0..255, got " + std::to_string(m.rgb[i]));
  if (node.has("specular")) m.specular = node["specular"].number();
  if (node.has("shininess")) m.shininess = node["shininess"].positive();
  return m;
}

using MaterialIndex = std::map<std::string, int>;

int materialOf(const Node& node, const MaterialIndex& materials) {
  const Node key = node["material"];
  const std::string name = key.text();
  const auto it = materials.find(name);
  if (it == materials.end()) key.fail("unknown material '" + name + "' (not in 'materials')");
  return it->second;
}

// Bounds from a centre and full extents.
void setBounds(ScenePrimitive& p, const cv::Vec3d& centre, const cv::Vec3d& extent) {
  p.lo = centre - extent * 0.5;
  p.hi = centre + extent * 0.5;
}

ScenePrimitive parsePrimitive(const Node& node, const MaterialIndex& materials) {
  ScenePrimitive p;
  const std::string type = node["type"].text();
  const cv::Vec3d centre = node["centre"].vec3();
  if (type == "box") {
    p.type = PrimitiveType::Box;
    setBounds(p, centre, node["size"].positiveVec3());
  } else if (type == "cylinder" || type == "bar") {
    // A bar is a cylinder lying along x or z (a handle); a cylinder stands.
    p.type = PrimitiveType::Cylinder;
    p.axis = type == "bar" ? axisIndex(node["axis"]) : 1;
    const double d = 2.0 * node["radius"].positive();
    cv::Vec3d extent(d, d, d);
    extent[p.axis] = node[type == "bar" ? "length" : "height"].positive();
    setBounds(p, centre, extent);
  } else if (type == "plane") {
    p.type = PrimitiveType::Plane;
    p.axis = axisIndex(node["normal"]);
    const std::vector<Node> size = node["size"].items();
    if (size.size() != 2) node["size"].fail("expected 2 numbers (the two in-plane sides)");
    cv::Vec3d extent(0, 0, 0);
    for (int i = 0, k = 0; i < 3; ++i)
      if (i != p.axis) extent[i] = size[k++].positive();
    setBounds(p, centre, extent);
  } else {
    node["type"].fail("unknown primitive type '" + type + "' (expected box, cylinder, bar or plane)");
  }
  p.material = materialOf(node, materials);
  return p;
}

std::vector<ScenePrimitive> parsePrimitives(const Node& list, const MaterialIndex& materials) {
  std::vector<ScenePrimitive> out;
  for (const Node& item : list.items()) out.push_back(parsePrimitive(item, materials));
  return out;
}

cv::Vec3d boundsCentre(const std::vector<ScenePrimitive>& parts) {
  cv::Vec3d lo = parts[0].lo, hi = parts[0].hi;
  for (const ScenePrimitive& p : parts)
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p.lo[i]), hi[i] = std::max(hi[i], p.hi[i]);
  return (lo + hi) * 0.5;
}

cv::Matx33d axisAngle(cv::Vec3d axis, double degrees) {
  cv::Matx33d r;
  cv::Rodrigues(cv::normalize(axis) * (degrees * CV_PI / 180.0), r);
  return r;
}

// "rotate": {"axis": "y" or [x, y, z], "degrees": D, "about": [x, y, z]}:
// the whole object turned about `about` (default: its bounds' centre).
void parseRotation(const Node& node, SceneObject& o) {
  cv::Vec3d axis;
  if (node["axis"].isText()) {
    axis[axisIndex(node["axis"])] = 1;
  } else {
    axis = node["axis"].vec3();
    if (!(cv::norm(axis) > 1e-9)) node["axis"].fail("expected a direction, got a zero vector");
  }
  const double degrees = node["degrees"].number();
  if (!(std::abs(degrees) <= 360)) node["degrees"].fail("expected -360..360 degrees");
  o.rotation = axisAngle(axis, degrees);
  o.pivot = node.has("about") ? node["about"].vec3() : boundsCentre(o.parts);
}

SceneObject parseObject(const Node& node, const MaterialIndex& materials) {
  SceneObject o;
  o.name = checkedName(node["name"]);
  o.cls = node["class"].text();
  o.colour = node["colour"].text();
  o.parts = parsePrimitives(node["parts"], materials);
  if (o.parts.empty()) node["parts"].fail("expected at least one part");
  if (node.has("rotate")) parseRotation(node["rotate"], o);
  return o;
}

// "views": {"rack": {"tilt_degrees": 30, "about": [0, 0, 1]}}.
std::vector<SceneView> parseViews(const Node& node, const json& value) {
  if (!value.is_object()) node.fail("expected an object: view name -> {tilt_degrees, about}");
  std::vector<SceneView> views;
  for (const auto& [name, item] : value.items()) {
    const Node v(item, node.file(), node.path() + "." + name);
    if (name == "straight") v.fail("'straight' is the view every scene has; name the others differently");
    SceneView view;
    view.name = name;
    view.tiltDegrees = v["tilt_degrees"].number();
    if (!(std::abs(view.tiltDegrees) <= 80)) v["tilt_degrees"].fail("expected -80..80 degrees");
    view.about = v["about"].vec3();
    if (!(view.about[2] > 0.05)) v["about"].fail("expected a point in front of the straight camera (z > 0.05 m)");
    views.push_back(view);
  }
  return views;
}

SceneContainer parseContainer(const Node& node) {
  SceneContainer c;
  c.name = checkedName(node["name"]);
  c.lo = node["min"].vec3();
  c.hi = node["max"].vec3();
  for (int i = 0; i < 3; ++i)
    if (!(c.hi[i] > c.lo[i])) node["max"].fail("expected max > min on every axis");
  return c;
}

SceneModelImage parseModelImage(const Node& node) {
  SceneModelImage m;
  m.centre = node["centre"].vec3();
  const std::vector<Node> size = node["size"].items();
  if (size.size() != 2) node["size"].fail("expected [width, height] in metres");
  m.size = {size[0].positive(), size[1].positive()};
  if (node.has("pixels")) {
    const std::vector<Node> px = node["pixels"].items();
    if (px.size() != 2) node["pixels"].fail("expected [width, height] in pixels");
    m.pixels = {static_cast<int>(px[0].whole(1, 8192)), static_cast<int>(px[1].whole(1, 8192))};
  }
  m.seed = static_cast<std::uint64_t>(node["seed"].whole(0, kMaxSeed));
  return m;
}

void checkUniqueNames(const Scene& scene, const Node& objects) {
  std::map<std::string, int> seen;
  for (const SceneObject& o : scene.objects)
    if (++seen[o.name] > 1) objects.fail("duplicate object name '" + o.name + "'");
  if (scene.objects.size() > kMaxObjects)
    objects.fail("expected at most " + std::to_string(kMaxObjects) + " objects, got " +
                 std::to_string(scene.objects.size()));
}

}  // namespace

Scene parseScene(const std::string& jsonText, const std::string& source) {
  json doc;
  try {
    doc = json::parse(jsonText);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number past a double (e.g.
    // 6666666666666e666666).
    throw InvalidInput("scene file '" + source + "': expected JSON: " + e.what());
  }
  const Node root(doc, source, "");
  Scene s;
  s.source = source;
  const int version = static_cast<int>(root["format_version"].whole(1, 1000));
  if (version != kFormatVersion)
    root["format_version"].fail("expected " + std::to_string(kFormatVersion) + ", got " + std::to_string(version));
  s.name = checkedName(root["name"]);
  if (root.has("description")) s.description = root["description"].text();
  if (root.has("seed")) s.seed = static_cast<std::uint64_t>(root["seed"].whole(0, kMaxSeed));
  if (root.has("noise_sigma")) s.noiseSigma = root["noise_sigma"].number();
  const Node lamp = root["lamp"];
  s.lamp.position = lamp["position"].vec3();
  s.lamp.reach = lamp["reach"].positive();

  root["materials"];  // missing key -> InvalidInput naming it
  if (!doc["materials"].is_object()) root["materials"].fail("expected an object: name -> {rgb, specular, shininess}");
  MaterialIndex index;
  for (const auto& [name, value] : doc["materials"].items()) {
    index[name] = static_cast<int>(s.materials.size());
    s.materials.push_back(parseMaterial(name, Node(value, source, "materials." + name)));
  }
  s.surfaces = parsePrimitives(root["surfaces"], index);
  for (const Node& item : root["objects"].items()) s.objects.push_back(parseObject(item, index));
  checkUniqueNames(s, root["objects"]);
  s.container = parseContainer(root["container"]);
  if (root.has("model_image")) s.modelImage = parseModelImage(root["model_image"]);
  if (root.has("views")) s.views = parseViews(root["views"], doc["views"]);
  return s;
}

CameraMount cameraInScene(const SceneView& view) {
  // Tilting down turns the optical axis toward +y (down): a rotation about
  // x by -tilt. The camera then moves so that `about` stays on its old ray.
  const cv::Matx33d r = axisAngle({1, 0, 0}, -view.tiltDegrees);
  return {r, view.about - r * view.about};
}

CameraMount sceneToBase() { return levelCameraMount(); }

CameraMount cameraMountOf(const Scene& scene) { return compose(sceneToBase(), cameraInScene(scene.view)); }

Scene withView(Scene scene, const std::string& name) {
  if (name == "straight") {
    scene.view = SceneView{};
    return scene;
  }
  std::string list = "straight";
  for (const SceneView& v : scene.views) {
    if (v.name == name) {
      scene.view = v;
      return scene;
    }
    list += ", " + v.name;
  }
  throw InvalidInput("scene '" + scene.name + "': expected a view of " + list + ", got '" + name + "'");
}

Scene loadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("scene file '" + path + "': expected a readable file, cannot open it");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path);
}

std::vector<std::string> builtinSceneNames() { return {"fridge", "tray", "library", "microwave"}; }

Scene loadBuiltinScene(const std::string& nameAndView) {
  const std::size_t at = nameAndView.find('@');
  const std::string name = nameAndView.substr(0, at);
  const std::vector<std::string> names = builtinSceneNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InvalidInput("scene: expected one of " + list + " (optionally @VIEW), got '" + nameAndView + "'");
  }
  Scene scene = loadScene(sceneDir() + "/" + name + ".json");
  return at == std::string::npos ? scene : withView(std::move(scene), nameAndView.substr(at + 1));
}

}  // namespace fv
