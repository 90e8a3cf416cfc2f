#include "skills/roi/container_catalogue.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <opencv2/core/persistence.hpp>

#include "base/errors.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void bad(const std::string& file, const std::string& key, const std::string& what) {
  throw InvalidInput("container catalogue '" + file + "', key '" + key + "': " + what);
}

double readNumber(const cv::FileNode& node, const std::string& file, const std::string& key) {
  if (node.empty() || !(node.isReal() || node.isInt())) bad(file, key, "expected a number");
  return double(node);
}

cv::Point3d readPoint(const cv::FileNode& node, const std::string& file, const std::string& key) {
  if (!node.isSeq() || node.size() != 3) bad(file, key, "expected [x, y, z] in metres");
  return {readNumber(node[0], file, key), readNumber(node[1], file, key),
          readNumber(node[2], file, key)};
}

std::string readString(const cv::FileNode& node, const std::string& file, const std::string& key) {
  if (node.empty() || !node.isString() || std::string(node).empty())
    bad(file, key, "expected a non-empty string");
  return std::string(node);
}

/// Replaces every ${NAME} that has a value; one without is left as it is,
/// so that a catalogue can be loaded for its sizes and boxes when some
/// entries' images are elsewhere (a rendered scene's model image, given in
/// memory). ContainerModel(spec) names the placeholder if the image is read.
std::string substitute(std::string path, const PathVariables& variables, const std::string& file) {
  for (size_t start = 0; (start = path.find("${", start)) != std::string::npos;) {
    const size_t end = path.find('}', start);
    if (end == std::string::npos) bad(file, "model.image", "unclosed ${ in '" + path + "'");
    const std::string name = path.substr(start + 2, end - start - 2);
    const char* value = nullptr;
    if (const auto it = variables.find(name); it != variables.end()) {
      value = it->second.c_str();
    } else if (const char* env = std::getenv(name.c_str()); env && *env) {
      value = env;
    }
    if (!value) {
      start = end + 1;
      continue;
    }
    path.replace(start, end - start + 1, value);
    start += std::strlen(value);
  }
  return path;
}

}  // namespace

bool hasPlaceholder(const std::string& path) { return path.find("${") != std::string::npos; }

std::string sceneModelName(const std::string& modelImage) {
  constexpr const char* kPrefix = "scene:";
  return modelImage.rfind(kPrefix, 0) == 0 ? modelImage.substr(std::strlen(kPrefix)) : "";
}

namespace {
ContainerSpec readSpec(const cv::FileStorage& fsFile, const std::string& file, const PathVariables& variables);
}  // namespace

ContainerSpec loadContainerSpec(const std::string& file, const PathVariables& variables) {
  cv::FileStorage fsFile;
  try {
    fsFile.open(file, cv::FileStorage::READ);
  } catch (const std::exception& e) {
    // cv::Exception, and std::length_error from OpenCV's parser on a
    // crafted file.
    throw InvalidInput("container catalogue '" + file + "' is not valid YAML: " + e.what());
  }
  if (!fsFile.isOpened()) throw InvalidInput("container catalogue '" + file + "' cannot be read");
  // OpenCV's reader asserts on nodes of the wrong kind (a list where a map
  // belongs): a malformed file, not a bug.
  try {
    return readSpec(fsFile, file, variables);
  } catch (const cv::Exception& e) {
    throw InvalidInput("container catalogue '" + file + "' is malformed: " + e.err);
  }
}

namespace {

ContainerSpec readSpec(const cv::FileStorage& fsFile, const std::string& file, const PathVariables& variables) {
  ContainerSpec spec;
  spec.name = readString(fsFile["name"], file, "name");
  const cv::FileNode model = fsFile["model"];
  fs::path image = substitute(readString(model["image"], file, "model.image"), variables, file);
  const bool isFile = !hasPlaceholder(image.string()) && sceneModelName(image.string()).empty();
  if (isFile && image.is_relative()) image = fs::path(file).parent_path() / image;
  spec.modelImage = isFile ? image.lexically_normal().string() : image.string();
  spec.modelWidth = readNumber(model["width"], file, "model.width");
  if (!model["height"].empty()) spec.modelHeight = readNumber(model["height"], file, "model.height");
  spec.boxMin = readPoint(fsFile["box"]["min"], file, "box.min");
  spec.boxMax = readPoint(fsFile["box"]["max"], file, "box.max");
  return spec;
}

}  // namespace

std::vector<ContainerSpec> loadCatalogue(const std::string& folder, const PathVariables& variables) {
  if (!fs::is_directory(folder))
    throw InvalidInput("container catalogue folder '" + folder + "' does not exist");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".yml" || ext == ".yaml"))
      files.push_back(entry.path().string());
  }
  if (files.empty())
    throw InvalidInput("container catalogue folder '" + folder + "' holds no .yml entry");
  std::sort(files.begin(), files.end());
  std::vector<ContainerSpec> catalogue;
  for (const auto& file : files) {
    catalogue.push_back(loadContainerSpec(file, variables));
    for (size_t k = 0; k + 1 < catalogue.size(); ++k)
      if (catalogue[k].name == catalogue.back().name)
        throw InvalidInput("container catalogue '" + folder + "': two entries are called '" +
                           catalogue.back().name + "' (" + file + ")");
  }
  return catalogue;
}

const ContainerSpec& findSpec(const std::vector<ContainerSpec>& catalogue, const std::string& name) {
  std::string names;
  for (const auto& spec : catalogue) {
    if (spec.name == name) return spec;
    names += (names.empty() ? "" : ", ") + spec.name;
  }
  throw InvalidInput("no container '" + name + "' in the catalogue; it has: " +
                     (names.empty() ? "none" : names));
}

}  // namespace fv
