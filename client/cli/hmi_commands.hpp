#pragma once
// The HMI's remote calls (the user's side of FRIEND II), and the local
// World Model query:
//   friend-vision ask CLASS [--container C] --naming ...   "is there a bottle in the fridge?"
//   friend-vision click X Y --naming ...                   the object under a pixel
//   friend-vision query --db FILE [--container C | --class K | --colour X]
namespace CLI { class App; }

namespace fv {

void addHmiCommands(CLI::App& app);

}  // namespace fv
