#pragma once
// The container catalogue: one YAML data file per container (model image,
// its metric size, the container's 3D box in the model's frame), so that a
// new container is a new file, not new code. The format is in docs/roi.md
// and skills/containers/box.yml is an example. The shipped catalogue is
// fv::catalogueDir() (base/data_paths.hpp), share/friend-vision/containers
// beside the program.
#include <map>
#include <string>
#include <vector>

#include "skills/roi/container.hpp"

namespace fv {

/// `${NAME}` in a model image path is replaced by variables.at(NAME), else
/// by the environment variable NAME (e.g. ${FRIEND_VISION_DATA}, the folder
/// of the opencv-doc samples). Without either it stays in the path: the
/// entry still loads (for ContainerModel(spec, image) with an image in
/// memory) and ContainerModel(spec) names the placeholder. A relative path
/// is relative to the file.
using PathVariables = std::map<std::string, std::string>;

/// Reads one entry. InvalidInput naming the file and the key when the file
/// cannot be read or a key is missing or malformed. The model image itself
/// is read by ContainerModel.
ContainerSpec loadContainerSpec(const std::string& file, const PathVariables& variables = {});

/// Every *.yml / *.yaml file of `folder`, sorted by name. InvalidInput when
/// the folder does not exist, holds no entry, or two entries share a name.
std::vector<ContainerSpec> loadCatalogue(const std::string& folder,
                                         const PathVariables& variables = {});

/// The entry called `name`; InvalidInput listing the names there are.
const ContainerSpec& findSpec(const std::vector<ContainerSpec>& catalogue, const std::string& name);

/// True while `path` holds a ${NAME} that had no value at load.
bool hasPlaceholder(const std::string& path);

/// A model image written "scene:NAME" is the generated model texture of the
/// built-in synthetic scene NAME (camera's builtinSceneModelImage), not a
/// file: the synthetic fridge and book shelf are served by any `serve`,
/// whatever its camera source. Gives NAME, or "" for a file path.
std::string sceneModelName(const std::string& modelImage);

}  // namespace fv
