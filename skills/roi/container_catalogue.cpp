#include "skills/roi/container_catalogue.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "base/data_file.hpp"
#include "base/errors.hpp"

namespace fv {
namespace {

namespace fs = std::filesystem;

/// Replaces every ${NAME} that has a value; one without is left as it is,
/// so that a catalogue can be loaded for its sizes and boxes when some
/// entries' images are elsewhere (a rendered scene's model image, given in
/// memory). ContainerModel(spec) names the placeholder if the image is read.
std::string substitute(std::string path, const PathVariables& variables, const DataFile& file) {
  for (size_t start = 0; (start = path.find("${", start)) != std::string::npos;) {
    const size_t end = path.find('}', start);
    if (end == std::string::npos) file.bad("model.image", "unclosed ${ in '" + path + "'");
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

ContainerSpec readSpec(const DataFile& file, const PathVariables& variables) {
  ContainerSpec spec;
  spec.name = file.text(file["name"], "name");
  const cv::FileNode model = file["model"];
  fs::path image = substitute(file.text(model["image"], "model.image"), variables, file);
  const bool isFile = !hasPlaceholder(image.string()) && sceneModelName(image.string()).empty();
  if (isFile && image.is_relative()) image = fs::path(file.file()).parent_path() / image;
  spec.modelImage = isFile ? image.lexically_normal().string() : image.string();
  spec.modelWidth = file.number(model["width"], "model.width");
  if (!model["height"].empty()) spec.modelHeight = file.number(model["height"], "model.height");
  spec.boxMin = file.point(file["box"]["min"], "box.min");
  spec.boxMax = file.point(file["box"]["max"], "box.max");
  return spec;
}

}  // namespace

ContainerSpec loadContainerSpec(const std::string& path, const PathVariables& variables) {
  const DataFile file("container catalogue", path);
  return file.read([&] { return readSpec(file, variables); });
}

std::vector<ContainerSpec> loadCatalogue(const std::string& folder, const PathVariables& variables) {
  const auto load = [&](const std::string& file) { return loadContainerSpec(file, variables); };
  return loadNamedEntries(folder, "container catalogue", load, [&](const std::string& name, const std::string& file) {
    throw InvalidInput("container catalogue '" + folder + "': two entries are called '" + name + "' (" + file + ")");
  });
}

const ContainerSpec& findSpec(const std::vector<ContainerSpec>& catalogue, const std::string& name) {
  return findNamedEntry(catalogue, name, [&](const std::string& names) {
    throw InvalidInput("no container '" + name + "' in the catalogue; it has: " + names);
  });
}

}  // namespace fv
