#pragma once
// `friend-vision scene list | render` and `friend-vision evaluate`.
namespace CLI { class App; }

namespace fv {

void addSceneCommands(CLI::App& app);

}  // namespace fv
