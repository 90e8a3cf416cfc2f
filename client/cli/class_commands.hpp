#pragma once
// `friend-vision classes`: what the World Model knows of each object class
// (skills/classes, skills/reconstruction/class_model.hpp).
#include <iosfwd>
#include <string>

namespace CLI { class App; }

namespace fv {

struct ClassesRequest {
  std::string name;    ///< one class ("": every one)
  std::string folder;  ///< the class models' folder ("": the shipped ones)
  bool json = false;
};

/// Prints the class models, a line each (or JSON). InvalidInput naming the
/// file and key of a model that is not valid, or listing the classes for
/// an unknown name.
void runClasses(const ClassesRequest& request, std::ostream& out);

void addClassCommands(CLI::App& app);

}  // namespace fv
